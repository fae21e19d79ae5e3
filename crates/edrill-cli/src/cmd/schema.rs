//! `edrill schema [COMMAND] [--out DIR]`: the JSON Schema of a command's `--json` output, from
//! the study API's report types.

use anyhow::{Result, bail};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    after_help = "Examples:\n  edrill schema\n  edrill schema frac-out\n  edrill schema --out docs/schema"
)]
pub struct Args {
    /// The command whose `--json` output to describe (no COMMAND: list them).
    pub command: Option<String>,
    /// Write every command's schema into this folder as COMMAND.schema.json.
    #[arg(long, value_name = "DIR", conflicts_with = "command")]
    pub out: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let schemas = edrill_study::schema::report_schemas();
    let mut out = crate::output::stdout();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)?;
        let mut set = crate::output::FileSet::default();
        for (name, schema) in &schemas {
            let text = serde_json::to_string_pretty(schema)? + "\n";
            set.add(&dir.join(format!("{name}.schema.json")), |w| {
                Ok(w.write_all(text.as_bytes())?)
            })?;
        }
        set.commit()?;
        writeln!(
            out,
            "wrote {} schemas into {}",
            schemas.len(),
            dir.display()
        )?;
        return Ok(());
    }
    match &args.command {
        None => {
            for (name, _) in &schemas {
                writeln!(out, "{name}")?;
            }
            Ok(())
        }
        Some(command) => match schemas.iter().find(|(n, _)| n == command) {
            Some((_, schema)) => crate::output::print_json(schema),
            None => {
                let names: Vec<&str> = schemas.iter().map(|(n, _)| *n).collect();
                bail!("no schema for {command:?}: one of {}", names.join(", "))
            }
        },
    }
}
