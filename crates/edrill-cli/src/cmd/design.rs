//! `edrill design [SPEC]`: the rig's parts chosen from a catalogue for a season of jobs.

use crate::output::{print_json, stdout};
use anyhow::Result;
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
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: &Args) -> Result<()> {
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
    let report = edrill_study::design::design(
        &spec,
        args.brute_force,
        &mut super::Bar::new(args.quiet, "candidates"),
    )?;
    if args.json {
        return print_json(&report);
    }
    let mut out = stdout();
    writeln!(
        out,
        "{}: {} combinations; {} candidates run ({} job runs), {} feasible",
        report.name, report.combinations, report.candidates_run, report.jobs_run, report.feasible
    )?;
    for p in &report.pruned {
        writeln!(out, "  cut: {} {}: {}", p.kind, p.name, p.why)?;
    }
    if report.chosen.is_empty() {
        writeln!(out, "no rig of the catalogue does every job:")?;
        for f in &report.failures {
            writeln!(out, "  {} candidates: {}", f.candidates, f.reason)?;
        }
        return Err(super::Failed.into());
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
        writeln!(
            out,
            "    rotary  {}: {}, {:.0} rpm, {}   (Table I: 9000 N m, 190 rpm, 28.3 kW)",
            r.rotary.name,
            or_curve(r.rotary.rated_effort, 1.0, "N m"),
            r.rotary.max_speed,
            or_curve(r.rotary.rated_power_kw, 1.0, "kW")
        )?;
        writeln!(
            out,
            "    mast    {}: {}, {:.2} m/s, {}   (Table I: 120 kN, 0.83 m/s)",
            r.mast.name,
            or_curve(r.mast.rated_effort, 1e3, "kN"),
            r.mast.max_speed,
            or_curve(r.mast.rated_power_kw, 1.0, "kW")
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
