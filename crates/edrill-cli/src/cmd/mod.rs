//! One file per command.

pub mod battery;
pub mod calibrate;
pub mod calibrations;
pub mod check;
pub mod compare;
pub mod design;
pub mod envelope;
pub mod example;
pub mod fmu;
pub mod frac_out;
pub mod new;
pub mod optimize;
pub mod plan;
pub mod pullback;
pub mod report;
pub mod run;
pub mod schema;
pub mod serve;
pub mod sweep;
pub mod torque_drag;
pub mod torsion;
pub mod track;

use anyhow::Result;
use edrill_study::{Finding, Progress, Study, Verdict};
use std::io::Write;
use std::ops::ControlFlow;
use std::path::Path;

/// A check's verdict was a fail, printed already: `edrill` exits with code 1.
#[derive(Debug)]
pub struct Failed;

impl std::fmt::Display for Failed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the verdict is FAIL")
    }
}

impl std::error::Error for Failed {}

/// Ends a checking command. In text (`out`), the findings that fail or warn (every finding
/// with `all`; the scenario's warnings were on stderr unless `all`) and the verdict; a fail
/// makes the command exit with code 1.
pub fn conclude(
    out: Option<&mut dyn Write>,
    verdict: Verdict,
    findings: &[Finding],
    all: bool,
) -> Result<()> {
    if let Some(out) = out {
        if all {
            writeln!(out, "verdict: {}", verdict.words())?;
        }
        let width = findings.iter().map(|f| f.check.len()).fold(10, usize::max);
        for f in findings {
            let shown = all || (f.verdict != Verdict::Pass && f.check != "scenario");
            if !shown {
                continue;
            }
            let tag = match f.verdict {
                Verdict::Pass => "pass",
                Verdict::PassWithWarnings => "warn",
                Verdict::Fail => "FAIL",
            };
            writeln!(out, "  {tag:<4}  {:<width$} {}", f.check, f.message)?;
            if let Some(change) = &f.change {
                writeln!(out, "  {:<4}  {:<width$} change: {change}", "", "")?;
            }
        }
        if !all {
            writeln!(out, "verdict: {}", verdict.words())?;
        }
    }
    match verdict {
        Verdict::Fail => Err(Failed.into()),
        _ => Ok(()),
    }
}

/// A progress bar on stderr over a share from 0 to 1, hidden off a terminal or when `quiet`;
/// cleared when dropped.
pub struct Bar(indicatif::ProgressBar);

impl Bar {
    /// A bar for `what`.
    pub fn new(quiet: bool, what: &str) -> Self {
        Bar(crate::output::progress_share(quiet, what))
    }
}

impl Progress for Bar {
    fn advance(&mut self, fraction: f64) -> ControlFlow<()> {
        crate::output::set_fraction(&self.0, fraction);
        ControlFlow::Continue(())
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// Prints a study's warnings on stderr.
fn warn(study: &Study) {
    for w in study.warnings() {
        eprintln!("warning: {w}");
    }
}

/// Prints a job's frac-out warnings on stderr (the scenario's were printed when it loaded).
pub fn warn_frac_out(report: &edrill_study::job::JobReport) {
    for w in (report.warnings.iter()).filter(|w| w.kind == edrill_study::WarningKind::FracOut) {
        eprintln!("warning: {w}");
    }
}

/// The study of the scenario in `file`, or of the embedded default job; warnings go to stderr.
pub fn study(file: Option<&Path>) -> Result<Study> {
    let study = match file {
        Some(path) => Study::load(path)?,
        None => Study::default_example()?,
    };
    warn(&study);
    Ok(study)
}

/// The study as built from the locator's rod log `log` (`--as-built`), with the drilled bore
/// against the plan; the study itself without a log.
pub fn as_built(
    study: Study,
    log: Option<&Path>,
) -> Result<(Study, Option<edrill_study::as_built::AsBuiltReport>)> {
    let Some(log) = log else {
        return Ok((study, None));
    };
    let rod = study.scenario().string.rods().rod_length;
    let readings = edrill_scenario::rodlog::load(log, rod)?;
    let (built, report) = study.as_built(&readings, &log.display().to_string())?;
    eprintln!(
        "note: the bore is the one drilled, from {}'s {} rods ({:.1} m against the plan's {:.1} m)",
        report.log, report.rods, report.drilled_length_m, report.planned_length_m
    );
    Ok((built, Some(report)))
}

/// The embedded example `path` names, where no such file exists (`--scenario reference`).
pub fn embedded(path: &Path) -> Option<&'static edrill_scenario::Example> {
    let name = path.to_str()?;
    (!path.exists()).then(|| edrill_scenario::example(name))?
}

/// The study of the scenario in `file`, or of the embedded example `example`; warnings go to
/// stderr.
pub fn study_or(file: Option<&Path>, example: &str) -> Result<Study> {
    match file {
        Some(_) => study(file),
        None => {
            let study = Study::example(example)?;
            warn(&study);
            Ok(study)
        }
    }
}
