//! `edrill check FILE`: every pre-flight check at once, and the verdict.

use crate::output::print_json;
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    long_about = "Reads the scenario (every input error is located by file, line and field), then \
                  runs every check it has the sections for: the rods' bends and the clearances \
                  (plan), the pipe's stresses and the rig's pull (pullback), the frac-out \
                  check, and the whole job as `edrill run` runs it. Lists every finding at \
                  once, with what to change, and ends with the verdict: PASS, PASS WITH \
                  WARNINGS or FAIL.\n\nExit codes: 0 pass (with or without warnings), 1 fail, \
                  2 the scenario cannot be read or a check cannot start.",
    after_help = "Examples:\n  edrill example crossing > crossing.toml\n  edrill check crossing.toml\n  edrill check crossing.toml --json"
)]
pub struct Args {
    /// Scenario file (TOML).
    pub file: PathBuf,
    /// Print the report as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// The locator's rod log: check the bore as it was drilled (see `edrill plan --help`).
    #[arg(long, value_name = "LOG")]
    pub as_built: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = edrill_study::Study::load(&args.file)?;
    let (study, _) = super::as_built(study, args.as_built.as_deref())?;
    let report = study.check(&mut super::Bar::new(args.quiet, "job"))?;
    if args.json {
        print_json(&report)?;
        return super::conclude(None, report.verdict, &report.findings, false);
    }
    let s = study.scenario();
    writeln!(
        out,
        "{}: \"{}\", bore {:.2} m",
        args.file.display(),
        s.name,
        s.bore.path.length(),
    )?;
    for n in &report.not_checked {
        writeln!(out, "  not checked: {n}")?;
    }
    super::conclude(Some(&mut out), report.verdict, &report.findings, true)
}
