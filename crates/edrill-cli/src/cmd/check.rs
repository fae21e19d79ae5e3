//! `edrill check FILE`: validation only.

use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  edrill example crossing > crossing.toml\n  edrill check crossing.toml"
)]
pub struct Args {
    /// Scenario file (TOML).
    pub file: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = super::study(Some(&args.file))?;
    let s = study.scenario();
    writeln!(
        out,
        "{}: ok — \"{}\", bore {:.2} m, tool at {:.2} m",
        args.file.display(),
        s.name,
        s.bore.path.length(),
        s.operation.tool_position
    )?;
    Ok(())
}
