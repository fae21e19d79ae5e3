//! `edrill check FILE`: validation only.

use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML).
    pub file: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let s = super::scenario(Some(&args.file))?;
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
