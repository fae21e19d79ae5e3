//! `edrill run [FILE] [--out DIR] [--json]`: the whole job, its power profile and energy per phase.

use crate::output::{FileSet, csv_rows, print_json};
use crate::plot::{Drawing, Figure, Panel, Series};
use anyhow::{Context, Result, anyhow};
use edrill::mission::{Consumers, Ending, Job, JobResult, ProfileStep};
use edrill::units::to_rpm;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Default)]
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

/// One phase's row of the energy table (the paper's Table III) and of phases.csv.
#[derive(Serialize)]
pub struct PhaseRow {
    /// The phase's kind, kebab case (`pilot-bore`).
    pub name: String,
    pub start_h: f64,
    pub duration_h: f64,
    pub energy_kwh: f64,
    /// Mean power, kW: the paper's "hourly energy", kWh/h.
    pub mean_power_kw: f64,
    /// Largest energy drawn in any one hour of the phase, kWh.
    pub max_hourly_kwh: f64,
    pub peak_power_kw: f64,
    pub rods_handled: usize,
}

/// Energy of each consumer, kWh.
#[derive(Serialize)]
pub struct ConsumersKwh {
    pub rotary: f64,
    pub mast: f64,
    pub pump: f64,
    pub traction: f64,
    pub auxiliaries: f64,
    pub drive_losses: f64,
}

impl ConsumersKwh {
    fn from(c: &Consumers, scale: f64) -> Self {
        Self {
            rotary: c.rotary * scale,
            mast: c.mast * scale,
            pump: c.pump * scale,
            traction: c.traction * scale,
            auxiliaries: c.auxiliaries * scale,
            drive_losses: c.drive_losses * scale,
        }
    }
}

/// What `edrill run --json` prints: the job's totals, its phases and its consumers. Each
/// field's name ends in its unit (`_h`, `_kwh`, `_kw`); states of charge are fractions.
#[derive(Serialize)]
pub struct Report {
    pub scenario: String,
    pub ending: Ending,
    pub duration_h: f64,
    pub energy_kwh: f64,
    pub mean_power_kw: f64,
    pub peak_power_kw: f64,
    pub energy_by_consumer_kwh: ConsumersKwh,
    /// Battery: nominal energy, floating charge, state of charge at the end and at its lowest.
    pub battery_kwh: f64,
    pub charger_kw: f64,
    pub final_state_of_charge: Option<f64>,
    pub lowest_state_of_charge: Option<f64>,
    pub phases: Vec<PhaseRow>,
    /// The dynamic string's strokes: how many, how many oscillated, the worst severity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamic_strokes: Option<edrill::mission::DynamicStrokes>,
}

/// One row of power.csv.
#[derive(Serialize)]
struct PowerRow {
    t_s: f64,
    phase: String,
    activity: String,
    tool_position_m: f64,
    mast_position_m: f64,
    axial_speed_m_per_min: f64,
    rotary_speed_rpm: f64,
    rig_force_kn: f64,
    rig_torque_nm: f64,
    pump_pressure_bar: f64,
    flow_l_per_min: f64,
    rotary_kw: f64,
    mast_kw: f64,
    pump_kw: f64,
    rotary_electrical_kw: f64,
    mast_electrical_kw: f64,
    pump_electrical_kw: f64,
    traction_kw: f64,
    auxiliaries_kw: f64,
    drive_losses_kw: f64,
    total_kw: f64,
    state_of_charge: Option<f64>,
}

/// A serialisable value's name as JSON writes it (`pilot-bore`).
pub fn kebab<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .map(|v| match v {
            serde_json::Value::String(s) => s,
            other => other.to_string(),
        })
        .unwrap_or_default()
}

/// The scenario's job, simulated on its battery.
pub fn simulate(s: &edrill_scenario::Scenario) -> Result<(Job, JobResult)> {
    simulate_quiet(s, true)
}

/// As [`simulate`], with a progress bar on stderr unless `quiet`.
pub fn simulate_quiet(s: &edrill_scenario::Scenario, quiet: bool) -> Result<(Job, JobResult)> {
    let job = s.job().ok_or_else(|| {
        anyhow!(
            "{}: the scenario has no [job] section (see `edrill example reference`)",
            s.name
        )
    })?;
    let mut pack = s.battery()?;
    let r = super::simulate_job(&job, Some(&mut pack), quiet)?;
    Ok((job, r))
}

/// The job's totals, phases and consumers as `edrill run --json` prints them.
pub fn summary(s: &edrill_scenario::Scenario, r: &JobResult) -> Report {
    let kwh = 1.0 / 3.6e6;
    let phases: Vec<PhaseRow> = r
        .phases
        .iter()
        .map(|p| PhaseRow {
            name: kebab(&p.kind),
            start_h: p.start / 3600.0,
            duration_h: p.duration / 3600.0,
            energy_kwh: p.energy * kwh,
            mean_power_kw: p.mean_power / 1e3,
            max_hourly_kwh: p.max_hourly_energy * kwh,
            peak_power_kw: p.peak_power / 1e3,
            rods_handled: p.rods_handled,
        })
        .collect();
    let duration = r.duration();
    Report {
        scenario: s.name.clone(),
        ending: r.ending.clone(),
        duration_h: duration / 3600.0,
        energy_kwh: r.energy() * kwh,
        mean_power_kw: r.mean_power() / 1e3,
        peak_power_kw: r.peak_power() / 1e3,
        energy_by_consumer_kwh: ConsumersKwh::from(&r.energy_by_consumer(), kwh),
        battery_kwh: s.battery.pack.nominal_energy * kwh,
        charger_kw: s.battery.charger.power / 1e3,
        final_state_of_charge: r.final_state_of_charge(),
        lowest_state_of_charge: r.lowest_state_of_charge(),
        phases,
        dynamic_strokes: r.dynamic_strokes,
    }
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let s = super::scenario(args.file.as_deref())?;
    for w in super::frac_out::warnings(&s) {
        eprintln!("warning: {w}");
    }
    let (job, r) = simulate_quiet(&s, args.quiet)?;
    let report = summary(&s, &r);
    if let Some(dir) = &args.out {
        write_outputs(dir, &s.name, &job.rig, &r, &report, args.png)?;
    }
    if args.json {
        return print_json(&report);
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
        "phase", "time [h]", "energy", "hourly energy", "max hourly", "peak", "rods"
    )?;
    for p in &report.phases {
        writeln!(
            out,
            "  {:<13} {:>9.2} {:>7.1} kWh {:>11.1} kWh {:>10.1} kWh {:>7.1} kW {:>5}",
            p.name,
            p.duration_h,
            p.energy_kwh,
            p.mean_power_kw,
            p.max_hourly_kwh,
            p.peak_power_kw,
            p.rods_handled
        )?;
    }
    let c = &report.energy_by_consumer_kwh;
    let total = report.energy_kwh.max(1e-12);
    writeln!(out)?;
    writeln!(out, "  energy by consumer:")?;
    for (name, e) in [
        ("rotary", c.rotary),
        ("mast", c.mast),
        ("pump", c.pump),
        ("traction", c.traction),
        ("auxiliaries", c.auxiliaries),
        ("drive losses", c.drive_losses),
    ] {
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
    Ok(())
}

fn write_outputs(
    dir: &Path,
    name: &str,
    rig: &edrill::rig::Rig,
    r: &JobResult,
    report: &Report,
    png: bool,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let rows: Vec<PowerRow> = r
        .samples
        .iter()
        .map(|s| (s, s.power.drive_inputs(rig)))
        .map(|(s, inputs)| PowerRow {
            t_s: s.t,
            phase: kebab(&r.plan[s.phase]),
            activity: kebab(&s.activity),
            tool_position_m: s.tool_position,
            mast_position_m: s.mast_position,
            axial_speed_m_per_min: s.axial_speed * 60.0,
            rotary_speed_rpm: to_rpm(s.rotary_speed),
            rig_force_kn: s.rig_force / 1e3,
            rig_torque_nm: s.rig_torque,
            pump_pressure_bar: s.pump_pressure / 1e5,
            flow_l_per_min: s.flow * 6e4,
            rotary_kw: s.power.rotary / 1e3,
            mast_kw: s.power.mast / 1e3,
            pump_kw: s.power.pump / 1e3,
            rotary_electrical_kw: inputs.rotary / 1e3,
            mast_electrical_kw: inputs.mast / 1e3,
            pump_electrical_kw: inputs.pump / 1e3,
            traction_kw: s.power.traction / 1e3,
            auxiliaries_kw: s.power.auxiliaries / 1e3,
            drive_losses_kw: s.power.drive_losses / 1e3,
            total_kw: s.power.total() / 1e3,
            state_of_charge: s.state_of_charge,
        })
        .collect();
    // The files are written to temporaries, then renamed together: a failure leaves the
    // folder's previous set.
    let mut set = FileSet::default();
    set.add(&dir.join("power.csv"), |w| csv_rows(w, &rows))?;
    set.add(&dir.join("phases.csv"), |w| csv_rows(w, &report.phases))?;
    let mut figures = vec![("power", power_figure(r, name))];
    if let Some(mast) = mast_figure(r, name) {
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

/// At most ~4000 points a line keeps a figure small; a rod-handling dip (about a minute)
/// stays visible.
fn stride(r: &JobResult) -> usize {
    (r.samples.len() / 4000).max(1)
}

/// Figure 15: the electrical power over the job, in total and by consumer.
pub fn power_figure(r: &JobResult, name: &str) -> Figure {
    let line = |label: &str, f: &dyn Fn(&ProfileStep) -> f64| Series {
        label: label.to_string(),
        points: r
            .samples
            .iter()
            .step_by(stride(r))
            .map(|s| (s.t / 3600.0, f(s)))
            .collect(),
    };
    Figure::new(
        format!("Power: {name}"),
        "time [h]",
        vec![
            Panel {
                y_label: "electrical power [kW]".into(),
                series: vec![line("total", &|s| s.power.total() / 1e3)],
            },
            Panel {
                y_label: "power by consumer [kW]".into(),
                series: vec![
                    line("rotary", &|s| s.power.rotary / 1e3),
                    line("pump", &|s| s.power.pump / 1e3),
                    line("mast", &|s| s.power.mast / 1e3),
                    line("traction", &|s| s.power.traction / 1e3),
                    line("drive losses", &|s| s.power.drive_losses / 1e3),
                ],
            },
        ],
    )
}

/// Figure 16: the mast's sawtooth over the first hour of the most demanding drilling phase
/// (`None`: no phase handled rods).
pub fn mast_figure(r: &JobResult, name: &str) -> Option<Figure> {
    let i = r
        .phases
        .iter()
        .enumerate()
        .filter(|(_, p)| p.rods_handled > 0)
        .max_by(|a, b| a.1.mean_power.total_cmp(&b.1.mean_power))
        .map(|(i, _)| i)?;
    let start = r.phases[i].start;
    let phase = r.phases[i].phase;
    let window: Vec<&ProfileStep> = r
        .samples
        .iter()
        .filter(|s| s.phase == phase && s.t < start + 3600.0)
        .collect();
    let pts = |f: &dyn Fn(&ProfileStep) -> f64| {
        window
            .iter()
            .map(|s| ((s.t - start) / 60.0, f(s)))
            .collect()
    };
    Some(Figure::new(
        format!(
            "Mast run, first hour of {}: {name}",
            kebab(&r.phases[i].kind)
        ),
        "time from the start of the phase [min]",
        vec![
            Panel {
                y_label: "carriage position [m]".into(),
                series: vec![Series {
                    label: "mast".into(),
                    points: pts(&|s| s.mast_position),
                }],
            },
            Panel {
                y_label: "tool position [m]".into(),
                series: vec![Series {
                    label: "tool".into(),
                    points: pts(&|s| s.tool_position),
                }],
            },
        ],
    ))
}

/// The battery's state of charge over the job (`None`: the job ran without a battery).
pub fn soc_figure(r: &JobResult, name: &str) -> Option<Figure> {
    let points: Vec<(f64, f64)> = r
        .samples
        .iter()
        .step_by(stride(r))
        .filter_map(|s| {
            s.state_of_charge
                .map(|soc| ((s.t + s.dt) / 3600.0, 100.0 * soc))
        })
        .collect();
    (!points.is_empty()).then(|| {
        Figure::new(
            format!("State of charge: {name}"),
            "time [h]",
            vec![Panel {
                y_label: "state of charge [%]".into(),
                series: vec![Series {
                    label: "battery".into(),
                    points,
                }],
            }],
        )
    })
}
