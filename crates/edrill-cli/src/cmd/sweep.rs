//! `edrill sweep SPEC`: the whole job over a sweep's cases, in parallel, as one row per case in
//! Parquet (or CSV), with the distribution of each result and the inputs that move it most.

use crate::output::{FileSet, stdout};
use anyhow::{Context, Result, anyhow, bail};
use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use edrill_scenario::sweep::Sweep;
use edrill_study::sweep::{SweepOutput, SweepRow, Values, run_cases, shard_cases, summary, table};
use std::collections::HashMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(clap::Args)]
#[command(after_help = "\
Columns (Parquet or CSV, one row per case): `case` (1-based, in the whole sweep), one column per \
parameter named by its scenario path (a number in the parameter's unit, or the value as text), \
then duration_h, energy_kwh, mean_power_kw, peak_power_kw, lowest_soc_pct and final_soc_pct \
(%), status (finished | interrupted), reason (rotary-limit, battery-empty, ...), \
reason_message, rotary_use_pct, mast_use_pct and pump_use_pct (the largest load in the strokes, \
% of its limit), binding_limit, \
and the energy per kind of phase (installation_kwh, pilot_bore_kwh, tool_change_kwh, \
reaming_kwh, pullback_kwh, uninstall_kwh). Each Parquet field carries its unit in its metadata \
(`unit`), and the file the sweep's name, sampling, seed, shard and number of cases.

Shards: `--shard i/n` runs the cases i, i+n, i+2n, ... (1-based), the same in every run; without \
it, JOB_COMPLETION_INDEX (Kubernetes Indexed Job, 0-based) or SLURM_ARRAY_TASK_ID (minus \
SLURM_ARRAY_TASK_MIN) give i, and `--shards n` or SLURM_ARRAY_TASK_COUNT give n. Each shard \
writes DIR/sweep-IIII-of-NNNN.parquet; together they are the unsharded run, row for row.

The summary's statistics (mean, quantiles, Spearman's rho) are over the finished jobs only; the \
interrupted are counted apart, by their reason, and keep their rows in the files.\n\nExamples:\n  edrill sweep scenarios/sweep.toml --out sweep\n  edrill sweep scenarios/sweep.toml --out sweep --shard 2/4 --csv")]
pub struct Args {
    /// Sweep file (TOML): `scenario`, `sampling`, `cases`, `seed` and `[[parameter]]` tables.
    pub spec: PathBuf,
    /// Write this shard's rows into this folder (sweep-IIII-of-NNNN.parquet, or .csv).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write CSV instead of Parquet.
    #[arg(long)]
    pub csv: bool,
    /// Run one shard of the cases: `i/n`, 1 ≤ i ≤ n.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Number of shards, with the shard's index from the environment (Kubernetes, SLURM).
    #[arg(long, value_name = "N")]
    pub shards: Option<usize>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Which shard this run is: (i, n), 1-based.
fn shard(args: &Args, env: &dyn Fn(&str) -> Option<String>) -> Result<(usize, usize)> {
    shard_of(args.shard.as_deref(), args.shards, env)
}

/// Which shard a run is, from `--shard i/n`, or from `--shards n` and the index Kubernetes or
/// SLURM sets: (i, n), 1-based; (1, 1) without either.
pub fn shard_of(
    shard: Option<&str>,
    shards: Option<usize>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<(usize, usize)> {
    let count = |what: &str, v: &str| -> Result<usize> {
        v.trim()
            .parse::<usize>()
            .map_err(|_| anyhow!("{what} = {v:?}: expected a whole number"))
    };
    if let Some(s) = shard {
        if shards.is_some() {
            bail!("--shard i/n and --shards n: give one");
        }
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| anyhow!("--shard {s:?}: expected i/n, e.g. 2/8"))?;
        let (i, n) = (count("--shard i", i)?, count("--shard n", n)?);
        if !(1..=n).contains(&i) {
            bail!("--shard {s}: expected 1 ≤ i ≤ n");
        }
        return Ok((i, n));
    }
    let index = match (env("JOB_COMPLETION_INDEX"), env("SLURM_ARRAY_TASK_ID")) {
        (Some(k), _) => Some(("JOB_COMPLETION_INDEX", count("JOB_COMPLETION_INDEX", &k)?)),
        (None, Some(id)) => {
            let id = count("SLURM_ARRAY_TASK_ID", &id)?;
            let min = env("SLURM_ARRAY_TASK_MIN")
                .map(|m| count("SLURM_ARRAY_TASK_MIN", &m))
                .transpose()?
                .unwrap_or(0);
            let k = id.checked_sub(min).ok_or_else(|| {
                anyhow!("SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}")
            })?;
            Some(("SLURM_ARRAY_TASK_ID", k))
        }
        (None, None) => None,
    };
    let n = match shards {
        Some(n) => Some(n),
        None => env("SLURM_ARRAY_TASK_COUNT")
            .filter(|_| index.is_some_and(|(v, _)| v == "SLURM_ARRAY_TASK_ID"))
            .map(|c| count("SLURM_ARRAY_TASK_COUNT", &c))
            .transpose()?,
    };
    match (index, n) {
        (None, None) => Ok((1, 1)),
        (None, Some(n)) => bail!(
            "--shards {n} without the shard's index: set JOB_COMPLETION_INDEX or \
             SLURM_ARRAY_TASK_ID, or give --shard i/{n}"
        ),
        (Some((var, _)), None) => {
            bail!("{var} is set: give the number of shards with --shards N (or --shard i/n)")
        }
        (Some((var, k)), Some(n)) if k >= n => {
            bail!(
                "{var} gives shard {} of {n}: expected an index below {n}",
                k + 1
            )
        }
        (Some((_, k)), Some(n)) => Ok((k + 1, n)),
    }
}

/// The rows as one Arrow batch ([`table`]), units in each field's metadata.
fn batch(sweep: &Sweep, rows: &[SweepRow], shard: (usize, usize)) -> Result<RecordBatch> {
    let mut fields = Vec::new();
    let mut columns: Vec<ArrayRef> = Vec::new();
    for c in table(sweep, rows) {
        let (kind, array): (DataType, ArrayRef) = match c.values {
            Values::Count(v) => (DataType::UInt64, Arc::new(UInt64Array::from(v))),
            Values::Number(v) => (DataType::Float64, Arc::new(Float64Array::from(v))),
            Values::Text(v) => (DataType::Utf8, Arc::new(StringArray::from(v))),
        };
        let field = Field::new(&c.name, kind, c.optional);
        fields.push(match c.unit {
            Some(u) => field.with_metadata(HashMap::from([("unit".to_string(), u)])),
            None => field,
        });
        columns.push(array);
    }
    let sampling = sweep.sampling_name().to_string();
    let metadata = HashMap::from([
        ("edrill.sweep".to_string(), sweep.name.clone()),
        ("edrill.scenario".to_string(), sweep.base_name.clone()),
        ("edrill.sampling".to_string(), sampling),
        ("edrill.seed".to_string(), sweep.seed.to_string()),
        (
            "edrill.shard".to_string(),
            format!("{}/{}", shard.0, shard.1),
        ),
        ("edrill.cases".to_string(), sweep.cases.len().to_string()),
    ]);
    let schema = Arc::new(Schema::new_with_metadata(fields, metadata));
    Ok(RecordBatch::try_new(schema, columns)?)
}

fn parquet_bytes(batch: &RecordBatch) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let mut writer = parquet::arrow::ArrowWriter::try_new(&mut bytes, batch.schema(), None)?;
    writer.write(batch)?;
    writer.close()?;
    Ok(bytes)
}

fn csv_bytes(batch: &RecordBatch) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let schema = batch.schema();
    w.write_record(schema.fields().iter().map(|f| f.name().as_str()))?;
    for i in 0..batch.num_rows() {
        let record: Vec<String> = batch
            .columns()
            .iter()
            .map(|c| {
                if c.is_null(i) {
                    String::new()
                } else if let Some(a) = c.as_any().downcast_ref::<Float64Array>() {
                    a.value(i).to_string()
                } else if let Some(a) = c.as_any().downcast_ref::<UInt64Array>() {
                    a.value(i).to_string()
                } else if let Some(a) = c.as_any().downcast_ref::<StringArray>() {
                    a.value(i).to_string()
                } else {
                    unreachable!("the sweep's columns are f64, u64 or text")
                }
            })
            .collect();
        w.write_record(&record)?;
    }
    w.into_inner().map_err(|e| anyhow!("{e}"))
}

pub fn run(args: &Args) -> Result<()> {
    run_with_env(args, &|k| std::env::var(k).ok())
}

fn run_with_env(args: &Args, env: &dyn Fn(&str) -> Option<String>) -> Result<()> {
    let shard = shard(args, env)?;
    let sweep = edrill_scenario::sweep::load(&args.spec)?;
    let cases = shard_cases(&sweep, shard);
    let bar = crate::output::progress(cases.len(), args.quiet, "sweep");
    let rows = run_cases(&sweep, &cases, &|done| {
        bar.set_position(done as u64);
        std::ops::ControlFlow::Continue(())
    });
    bar.finish_and_clear();
    let rows = rows?;
    let mut files = vec![];
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let batch = batch(&sweep, &rows, shard)?;
        let (ext, bytes) = if args.csv {
            ("csv", csv_bytes(&batch)?)
        } else {
            ("parquet", parquet_bytes(&batch)?)
        };
        let path = dir.join(format!("sweep-{:04}-of-{:04}.{ext}", shard.0, shard.1));
        let mut set = FileSet::default();
        set.add(&path, |w| Ok(w.write_all(&bytes)?))?;
        set.commit()?;
        files.push(path.display().to_string());
    }
    let summary = SweepOutput {
        summary: summary(&sweep, &rows, shard),
        files,
    };
    if args.json {
        return crate::output::print_json(&summary);
    }
    print_summary(&summary)
}

fn print_summary(summary: &SweepOutput) -> Result<()> {
    let (s, files) = (&summary.summary, &summary.files);
    let mut out = stdout();
    writeln!(
        out,
        "{} on {}: {} cases ({}, seed {}), shard {}",
        s.sweep, s.scenario, s.cases, s.sampling, s.seed, s.shard
    )?;
    let stopped: Vec<String> = s
        .interrupted
        .iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect();
    writeln!(
        out,
        "  {} finished, {} interrupted{}; the statistics are of the finished jobs",
        s.finished,
        s.cases - s.finished,
        if stopped.is_empty() {
            String::new()
        } else {
            format!(" ({})", stopped.join(", "))
        }
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "  {:<16} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}   moved most by (Spearman's ρ)",
        "result", "unit", "mean", "p5", "median", "p95", "min", "max"
    )?;
    for d in &s.results {
        let moved: Vec<String> = d
            .moved_by
            .iter()
            .take(3)
            .map(|(p, rho)| format!("{p} {rho:+.2}"))
            .collect();
        writeln!(
            out,
            "  {:<16} {:>5} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4}   {}",
            d.result,
            d.unit,
            d.mean,
            d.p5,
            d.p50,
            d.p95,
            d.min,
            d.max,
            moved.join(", ")
        )?;
    }
    for f in files {
        writeln!(out, "  wrote {f}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(shard: Option<&str>, shards: Option<usize>) -> Args {
        Args {
            spec: PathBuf::from("x.toml"),
            out: None,
            csv: false,
            shard: shard.map(String::from),
            shards,
            json: false,
            quiet: true,
        }
    }

    fn env(vars: &'static [(&'static str, &'static str)]) -> impl Fn(&str) -> Option<String> {
        move |k| vars.iter().find(|v| v.0 == k).map(|v| v.1.to_string())
    }

    #[test]
    fn the_shard_comes_from_the_flag_or_the_cluster_environment() {
        let none = env(&[]);
        assert_eq!(shard(&args(None, None), &none).unwrap(), (1, 1));
        assert_eq!(shard(&args(Some("2/3"), None), &none).unwrap(), (2, 3));
        let k8s = env(&[("JOB_COMPLETION_INDEX", "0")]);
        assert_eq!(shard(&args(None, Some(4)), &k8s).unwrap(), (1, 4));
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ]);
        assert_eq!(shard(&args(None, None), &slurm).unwrap(), (3, 3));
        for (a, e) in [
            (args(Some("0/3"), None), env(&[])),
            (args(Some("4/3"), None), env(&[])),
            (args(Some("2"), None), env(&[])),
            (args(Some("1/2"), Some(2)), env(&[])),
            (args(None, Some(2)), env(&[])),
            (args(None, None), env(&[("JOB_COMPLETION_INDEX", "1")])),
            (args(None, Some(2)), env(&[("JOB_COMPLETION_INDEX", "2")])),
            (args(None, Some(2)), env(&[("JOB_COMPLETION_INDEX", "x")])),
        ] {
            assert!(shard(&a, &e).is_err());
        }
    }
}
