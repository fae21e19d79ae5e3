//! One file per command.

pub mod battery;
pub mod calibrate;
pub mod calibrations;
pub mod check;
pub mod compare;
pub mod envelope;
pub mod example;
pub mod frac_out;
pub mod optimize;
pub mod plan;
pub mod pullback;
pub mod report;
pub mod run;
pub mod schema;
pub mod sweep;
pub mod torque_drag;
pub mod torsion;
pub mod track;

use anyhow::Result;
use edrill_study::{Progress, Study};
use std::ops::ControlFlow;
use std::path::Path;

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
