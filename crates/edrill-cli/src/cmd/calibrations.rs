//! `edrill calibrations [NAME] [--library FILE] [--json]`: the calibrations kept in a library.

use crate::output::print_json;
use anyhow::{Result, anyhow};
use edrill_scenario::library::Library;
use std::io::Write;
use std::path::PathBuf;

/// The library file when `--library` is not given.
pub const DEFAULT_LIBRARY: &str = "edrill-calibrations.sqlite";

#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  edrill calibrations\n  edrill calibrations site-a-ream --library site.sqlite --json"
)]
pub struct Args {
    /// Show this calibration (default: list them all).
    pub name: Option<String>,
    /// The library file (SQLite).
    #[arg(long, value_name = "FILE", default_value = DEFAULT_LIBRARY)]
    pub library: PathBuf,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    if !args.library.exists() {
        return Err(anyhow!(
            "{}: no calibration library here (`edrill calibrate ... --save NAME --library FILE` makes one)",
            args.library.display()
        ));
    }
    let lib = Library::open(&args.library)?;
    let mut out = crate::output::stdout();
    match &args.name {
        Some(name) => {
            let r = lib.get(name)?.ok_or_else(|| {
                anyhow!("{}: no calibration named {name:?}", args.library.display())
            })?;
            if args.json {
                return print_json(&r);
            }
            writeln!(out, "{} — {}, {}", r.name, r.site, r.date)?;
            writeln!(
                out,
                "  soil: {}; rig: {}; tool: {}; log: {}",
                r.soil, r.rig, r.tool, r.log
            )?;
            for p in &r.parameters {
                writeln!(
                    out,
                    "  {:<20} {:>14.6e} {} [{:.6e}, {:.6e}]",
                    p.name, p.value, p.unit, p.low_95, p.high_95
                )?;
            }
        }
        None => {
            let all = lib.list()?;
            if args.json {
                return print_json(&all);
            }
            writeln!(
                out,
                "  {:<24} {:<24} {:<10} {:<20} parameters",
                "name", "site", "date", "soil"
            )?;
            for r in &all {
                writeln!(
                    out,
                    "  {:<24} {:<24} {:<10} {:<20} {}",
                    r.name,
                    r.site,
                    r.date,
                    r.soil,
                    r.parameters.len()
                )?;
            }
        }
    }
    Ok(())
}
