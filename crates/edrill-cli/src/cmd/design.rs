//! `edrill design [SPEC]`: the rig's parts chosen from a catalogue for a season of jobs.

use crate::output::{print_json, stdout, write_file};
use anyhow::{Context, Result, bail};
use edrill_scenario::design::DesignSpec;
use edrill_study::design::DesignReport;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(
    long_about = "Chooses the rig's rotary, mast, mud pump, battery pack and charger from the \
                  parts catalogue (the shipped one, `edrill example parts`, and the design \
                  file's own) so that every job of the season finishes, within the limits, at \
                  the least cost, mass or season's energy (or their Pareto front). Parts that \
                  cannot give what a job needs are cut by their envelopes before any job runs; \
                  for each drive set, module and charger the smallest pack that does is found \
                  by bisection. `--brute-force` runs every combination instead (the same \
                  answer, slower).",
    after_help = "Examples:\n  edrill design\n  edrill example design > design.toml\n  edrill design design.toml --json"
)]
pub struct Args {
    /// Design file (TOML): `[[jobs]]`, `[limits]`, `[objective]`, `catalogue`; default the
    /// embedded `design` example (a season of the reference job).
    pub spec: Option<PathBuf>,
    /// Run every combination of the catalogue (no pruning, every pack size).
    #[arg(long)]
    pub brute_force: bool,
    /// Run one shard of the search: `i/n`, the groups (drive set, module, charger) i, i+n, …
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Number of shards, with the shard's index from the environment (Kubernetes, SLURM).
    #[arg(long, value_name = "N")]
    pub shards: Option<usize>,
    /// Keep the shard's answer in this folder (design-IIII-of-NNNN.json), for `--merge`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Merge the shards' answers kept in this folder into the whole search, and report it.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["shard", "shards", "out"])]
    pub merge: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A shard's answer as kept for `--merge`.
#[derive(serde::Serialize, serde::Deserialize)]
struct Kept {
    /// The design file's name.
    design: String,
    /// Whether the shard ran the brute force.
    brute_force: bool,
    /// The model's answer.
    answer: edrill::design::Design,
}

fn merge(dir: &std::path::Path, spec: &DesignSpec, brute_force: bool) -> Result<DesignReport> {
    let mut shards = Vec::new();
    let entries = std::fs::read_dir(dir).with_context(|| format!("--merge {}", dir.display()))?;
    for entry in entries {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if !(name.starts_with("design-") && name.ends_with(".json")) {
            continue;
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let kept: Kept = serde_json::from_str(&text).with_context(|| {
            format!(
                "{}: not a shard kept by `edrill design --out`",
                path.display()
            )
        })?;
        if kept.design != spec.name || kept.brute_force != brute_force {
            bail!(
                "{}: a shard of {:?}{}, not of {:?}{}",
                path.display(),
                kept.design,
                if kept.brute_force {
                    " (brute force)"
                } else {
                    ""
                },
                spec.name,
                if brute_force { " (brute force)" } else { "" }
            );
        }
        shards.push(kept.answer);
    }
    if shards.is_empty() {
        bail!("--merge {}: no design-*.json shard in it", dir.display());
    }
    Ok(edrill_study::design::merge(spec, shards, brute_force)?)
}

pub fn run(args: &Args) -> Result<()> {
    run_with_env(args, &|k| std::env::var(k).ok())
}

fn run_with_env(args: &Args, env: &dyn Fn(&str) -> Option<String>) -> Result<()> {
    let spec = match &args.spec {
        None => {
            let e = edrill_scenario::study_example("design").expect("embedded");
            edrill_scenario::design::parse(e.name, e.text, None)?
        }
        Some(p) => match p.to_str().and_then(edrill_scenario::study_example) {
            Some(e) if !p.exists() => edrill_scenario::design::parse(e.name, e.text, None)?,
            _ => edrill_scenario::design::load(p)?,
        },
    };
    let report = match &args.merge {
        Some(dir) => merge(dir, &spec, args.brute_force)?,
        None => {
            let shard = super::sweep::shard_of(args.shard.as_deref(), args.shards, env)?;
            if shard.1 > 1 && args.out.is_none() {
                bail!(
                    "a shard of {}: give --out DIR to keep its answer for --merge",
                    shard.1
                );
            }
            let answer = edrill_study::design::search(
                &spec,
                args.brute_force,
                shard,
                &mut super::Bar::new(args.quiet, "candidates"),
            )?;
            if let Some(dir) = &args.out {
                std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
                let path = dir.join(format!("design-{:04}-of-{:04}.json", shard.0, shard.1));
                let kept = Kept {
                    design: spec.name.clone(),
                    brute_force: args.brute_force,
                    answer: answer.clone(),
                };
                write_file(&path, |w| Ok(serde_json::to_writer(w, &kept)?))?;
            }
            edrill_study::design::report(&spec, &answer, args.brute_force)
        }
    };
    if args.json {
        return print_json(&report);
    }
    let mut out = stdout();
    writeln!(
        out,
        "{}{}: {} combinations; {} candidates run ({} job runs), {} feasible",
        report.name,
        if report.shard.1 > 1 {
            format!(" (shard {}/{})", report.shard.0, report.shard.1)
        } else {
            String::new()
        },
        report.combinations,
        report.candidates_run,
        report.jobs_run,
        report.feasible
    )?;
    let beaten = report
        .pruned
        .iter()
        .filter(|p| p.beaten_by.is_some())
        .count();
    for p in report.pruned.iter().filter(|p| p.beaten_by.is_none()) {
        writeln!(out, "  cut: {} {}: {}", p.kind, p.name, p.why)?;
    }
    if beaten > 0 {
        writeln!(
            out,
            "  cut: {beaten} drives another drive matches or beats on price, mass and losses (--json names them)"
        )?;
    }
    if report.chosen.is_empty() {
        let whole = report.shard.1 == 1;
        writeln!(
            out,
            "{}",
            if whole {
                "no rig of the catalogue does every job:"
            } else {
                "no rig of this shard does every job:"
            }
        )?;
        for f in &report.failures {
            writeln!(out, "  {} candidates: {}", f.candidates, f.reason)?;
        }
        // A shard without a feasible rig is an answer to merge, not a failure.
        return if whole {
            Err(super::Failed.into())
        } else {
            Ok(())
        };
    }
    let front = report.chosen.len() > 1;
    writeln!(
        out,
        "{}",
        if front {
            "the Pareto front:"
        } else {
            "the best rig:"
        }
    )?;
    for r in &report.chosen {
        writeln!(
            out,
            "  price {:.0}, {:.0} kg, {:.0} kWh a season",
            r.cost, r.mass_kg, r.season_energy_kwh
        )?;
        let or_curve = |v: Option<f64>, scale: f64, unit: &str| {
            v.map_or("a tabulated curve".to_string(), |v| {
                format!("{:.1} {unit}", v / scale)
            })
        };
        // A drive assembled from parts: its peak curve, then its continuous rating.
        let continuous = |d: &edrill_study::design::DriveChoice, scale: f64, unit: &str| match (
            d.continuous_effort,
            d.continuous_power_kw,
        ) {
            (Some(e), Some(p)) => {
                format!(" peak; {:.1} {unit}, {p:.1} kW continuous", e / scale)
            }
            _ => String::new(),
        };
        writeln!(
            out,
            "    rotary  {}: {}, {:.0} rpm, {}{}   (Table I: 9000 N m, 190 rpm, 28.3 kW)",
            r.rotary.name,
            or_curve(r.rotary.rated_effort, 1.0, "N m"),
            r.rotary.max_speed,
            or_curve(r.rotary.rated_power_kw, 1.0, "kW"),
            continuous(&r.rotary, 1.0, "N m")
        )?;
        writeln!(
            out,
            "    mast    {}: {}, {:.2} m/s, {}{}   (Table I: 120 kN, 0.83 m/s)",
            r.mast.name,
            or_curve(r.mast.rated_effort, 1e3, "kN"),
            r.mast.max_speed,
            or_curve(r.mast.rated_power_kw, 1.0, "kW"),
            continuous(&r.mast, 1e3, "kN")
        )?;
        writeln!(
            out,
            "    pump    {}: {:.0} L/min, {:.0} bar, {:.0} kW",
            r.pump, r.pump_max_flow_l_per_min, r.pump_max_pressure_bar, r.pump_max_power_kw
        )?;
        writeln!(
            out,
            "    pack    {} x {}: {:.0} kWh   (the reference scenario: 200 kWh)",
            r.modules, r.module, r.pack_kwh
        )?;
        writeln!(out, "    charger {}: {:.1} kW", r.charger, r.charger_kw)?;
        for j in &r.jobs {
            writeln!(
                out,
                "    {}: {:.1} h, {:.0} kWh, pack at {} lowest; closest limit {} at {:.0} %",
                j.name,
                j.duration_h,
                j.energy_kwh,
                j.lowest_state_of_charge
                    .map_or("—".to_string(), |s| format!("{:.0} %", 100.0 * s)),
                j.closest_limit,
                100.0 * j.closest_use
            )?;
        }
    }
    Ok(())
}
