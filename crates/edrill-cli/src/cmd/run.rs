//! `edrill run [FILE] [--out DIR] [--json]`: the whole job, its power profile and energy per phase.

use crate::output::{FileSet, csv_rows, print_json};
use crate::plot::Drawing;
use anyhow::{Context, Result};
use edrill::mission::Ending;
use edrill_study::job::JobStudy;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Default)]
#[command(after_help = "Examples:\n  edrill\n  edrill run job.toml --out job --png")]
pub struct Args {
    /// Scenario file (TOML) with a `[job]` section; default: the embedded reference job.
    pub file: Option<PathBuf>,
    /// Write power.csv, phases.csv, power.svg and mast.svg into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// With --out, also write each figure as PNG beside its SVG (power.png, mast.png).
    #[arg(long, requires = "out")]
    pub png: bool,
    /// Print a JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bar on stderr (it is hidden anyway when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = super::study(args.file.as_deref())?;
    let ran = study.run(&mut super::Bar::new(args.quiet, "job"))?;
    let (s, r, report) = (study.scenario(), &ran.result, &ran.report);
    if let Some(dir) = &args.out {
        write_outputs(dir, &ran, args.png)?;
    }
    if args.json {
        print_json(&report)?;
        return super::conclude(None, report.verdict, &report.findings, false);
    }
    writeln!(out, "{} — the whole job", s.name)?;
    match &r.ending {
        Ending::Finished => writeln!(out, "  finished in {:.2} h", report.duration_h)?,
        Ending::Interrupted(why) => {
            writeln!(out, "  INTERRUPTED after {:.2} h: {why}", report.duration_h)?
        }
    }
    writeln!(
        out,
        "  energy {:.1} kWh, mean {:.1} kW, peak {:.1} kW",
        report.energy_kwh, report.mean_power_kw, report.peak_power_kw
    )?;
    writeln!(
        out,
        "  battery {:.0} kWh with {:.1} kW floating charge while anchored: state of charge {:.0} % at the end, lowest {:.0} %",
        report.battery_kwh,
        report.charger_kw,
        100.0 * report.final_state_of_charge.unwrap_or(0.0),
        100.0 * report.lowest_state_of_charge.unwrap_or(0.0)
    )?;
    if let Some(d) = &report.dynamic_strokes {
        writeln!(
            out,
            "  dynamic string: {} strokes, {} in torsional oscillation (stick-slip severity ≥ {}), worst {:.2} with {:.0} m in the hole",
            d.strokes,
            d.oscillating,
            edrill::mission::OSCILLATING_SEVERITY,
            d.worst_severity,
            d.worst_at_m
        )?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "  {:<13} {:>9} {:>11} {:>15} {:>14} {:>10} {:>5}",
        "phase", "time [h]", "energy", "mean power", "busiest hour", "peak", "rods"
    )?;
    for p in &report.phases {
        let busiest = match p.busiest_hour_kwh {
            Some(e) => format!("{e:.1} kWh"),
            None => "—".into(),
        };
        writeln!(
            out,
            "  {:<13} {:>9.2} {:>7.1} kWh {:>12.1} kW {:>14} {:>7.1} kW {:>5}",
            p.name,
            p.duration_h,
            p.energy_kwh,
            p.mean_power_kw,
            busiest,
            p.peak_power_kw,
            p.rods_handled
        )?;
    }
    let c = &report.energy_by_consumer_kwh;
    let total = report.energy_kwh.max(1e-12);
    writeln!(out)?;
    writeln!(out, "  energy by consumer:")?;
    for (name, e) in c.named() {
        writeln!(
            out,
            "    {name:<13} {e:>8.1} kWh {:>5.1} %",
            100.0 * e / total
        )?;
    }
    if let Some(dir) = &args.out {
        writeln!(
            out,
            "\n  wrote power.csv, phases.csv, power.svg, mast.svg{} into {}",
            if args.png {
                ", power.png, mast.png"
            } else {
                ""
            },
            dir.display()
        )?;
    }
    super::conclude(Some(&mut out), report.verdict, &report.findings, false)
}

fn write_outputs(dir: &Path, ran: &JobStudy, png: bool) -> Result<()> {
    let (name, r, report) = (&ran.report.scenario, &ran.result, &ran.report);
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let rows = ran.power_rows();
    // The files are written to temporaries, then renamed together: a failure leaves the
    // folder's previous set.
    let mut set = FileSet::default();
    set.add(&dir.join("power.csv"), |w| csv_rows(w, &rows))?;
    set.add(&dir.join("phases.csv"), |w| csv_rows(w, &report.phases))?;
    let mut figures = vec![("power", edrill_report::figures::power_figure(r, name))];
    if let Some(mast) = edrill_report::figures::mast_figure(r, name) {
        figures.push(("mast", mast));
    }
    for (stem, figure) in &figures {
        let svg = figure.svg()?;
        set.add(&dir.join(format!("{stem}.svg")), |w| {
            Ok(w.write_all(svg.as_bytes())?)
        })?;
        if png {
            let bytes = figure.png()?;
            set.add(&dir.join(format!("{stem}.png")), |w| {
                Ok(w.write_all(&bytes)?)
            })?;
        }
    }
    set.commit()
}
