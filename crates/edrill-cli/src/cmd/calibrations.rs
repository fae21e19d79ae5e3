//! `edrill calibrations [NAME] [--library FILE] [--json]`: the calibrations kept in a library.

use crate::output::print_json;
use anyhow::Result;
use edrill_study::calibrations::{self, DEFAULT_LIBRARY};
use std::io::Write;
use std::path::PathBuf;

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
    let mut out = crate::output::stdout();
    match &args.name {
        Some(name) => {
            let r = calibrations::get(&args.library, name)?;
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
            let all = calibrations::list(&args.library)?;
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
