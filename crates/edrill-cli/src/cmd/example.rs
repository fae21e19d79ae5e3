//! `edrill example [NAME]`: print an embedded scenario.

use anyhow::{Result, bail};
use edrill_scenario::{EXAMPLES, example};
use std::io::Write;

#[derive(clap::Args)]
#[command(after_help = "Examples:\n  edrill example\n  edrill example crossing > crossing.toml")]
pub struct Args {
    /// Example to print; without it, the list.
    pub name: Option<String>,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    match &args.name {
        None => {
            writeln!(
                out,
                "Examples (print one with `edrill example NAME > job.toml`):"
            )?;
            for e in EXAMPLES {
                writeln!(out, "  {:<14} {}", e.name, e.summary)?;
            }
        }
        Some(name) => match example(name) {
            Some(e) => write!(out, "{}", e.text)?,
            None => bail!(
                "no example called {name:?}; known: {}",
                EXAMPLES
                    .iter()
                    .map(|e| e.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
    }
    Ok(())
}
