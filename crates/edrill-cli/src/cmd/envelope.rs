//! `edrill envelope [FILE]`: the feasible (rotary speed, advance speed) region for each thrust
//! and string length, its best point and the constraint that binds there.

use crate::output::{print_json, write_csv};
use anyhow::Result;
use edrill::envelope::Constraint;
use edrill::units::to_rpm;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Default)]
#[command(
    after_help = "CSV: every grid point (thrust, length, v, omega, feasible, constraint). SVG: the feasible regions over (omega, v), one panel per thrust.\n\nExamples:\n  edrill envelope --thrust \"20 kN,40 kN\" --length \"0 m,200 m\" --svg envelope.svg"
)]
pub struct Args {
    /// Scenario file (TOML) with a [tool] section; default: the embedded reference job.
    pub file: Option<PathBuf>,
    /// Thrust(s) on the tool face, e.g. "20 kN,40 kN"; default: the scenario's [envelope].
    #[arg(long, value_delimiter = ',')]
    pub thrust: Vec<String>,
    /// String length(s) in the hole, e.g. "0 m,200 m"; default: the scenario's [envelope].
    #[arg(long, value_delimiter = ',')]
    pub length: Vec<String>,
    #[command(flatten)]
    pub out: crate::output::Outputs,
    /// No progress bar on stderr (it is hidden anyway when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Serialize)]
struct Row {
    thrust_n: Option<f64>,
    string_length_m: f64,
    advance_m_per_min: f64,
    rotary_rpm: f64,
    feasible: bool,
    constraint: &'static str,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = super::study(args.file.as_deref())?;
    let s = study.scenario();
    let computed = study.envelope(
        &args.thrust,
        &args.length,
        &mut super::Bar::new(args.quiet, "envelope"),
    )?;
    let (envelopes, set_thrust) = (&computed.envelopes, computed.set_thrust);
    if let Some(path) = &args.out.csv {
        let mut rows = Vec::new();
        for e in envelopes {
            for (i, &v) in e.advance_speeds.iter().enumerate() {
                for (j, &w) in e.rotary_speeds.iter().enumerate() {
                    let st = e.status_at(i, j);
                    rows.push(Row {
                        thrust_n: set_thrust.then_some(e.thrust),
                        string_length_m: e.string_length,
                        advance_m_per_min: v * 60.0,
                        rotary_rpm: to_rpm(w),
                        feasible: st.is_none(),
                        constraint: st.map_or("", Constraint::label),
                    });
                }
            }
        }
        write_csv(path, &rows)?;
    }
    if args.out.wants_figure() {
        args.out
            .write_figure(&edrill_report::figures::envelope_figure(&computed))?;
    }
    let report = &computed.report;
    if args.out.json {
        return print_json(report);
    }
    writeln!(
        out,
        "{} — operating envelope: {} (SE {:.1} kWh/m³), tool {:.0} mm",
        s.name,
        report.soil,
        report.specific_energy_kwh_per_m3,
        report.tool_diameter_m * 1e3
    )?;
    for c in &report.cases {
        write!(
            out,
            "  {}, L = {:.0} m: {} of {} points feasible",
            edrill_report::figures::thrust_label(c.thrust_n),
            c.string_length_m,
            c.feasible_points,
            c.grid_points
        )?;
        match (&c.best, c.binding_constraint, c.best_rotary_range_rpm) {
            (Some(b), Some(binding), Some(range)) => {
                writeln!(
                    out,
                    "\n    best {:.3} m/min at {:.1} rpm (feasible {:.1}-{:.1} rpm there), bound by {}",
                    b.advance * 60.0,
                    to_rpm(b.rotary_speed),
                    range.0,
                    range.1,
                    binding.label()
                )?;
                writeln!(
                    out,
                    "    rotary {:.0} N·m (wall {:.0}), mast {:.1} kN, pump {:.0} L/min at {:.1} bar; \
                     electrical {:.1} kW (rotary {:.1}, mast {:.2}, pump {:.1}){}",
                    b.rotary_torque,
                    b.friction_torque,
                    b.mast_force / 1e3,
                    b.flow * 6e4,
                    b.pressure.total / 1e5,
                    b.total_electric / 1e3,
                    b.rotary_electric / 1e3,
                    b.mast_electric / 1e3,
                    b.pump_electric / 1e3,
                    if b.extrapolated {
                        "; η map extrapolated here"
                    } else {
                        ""
                    }
                )?;
                if let Some(p) = b.pressure.annular_at_tool {
                    writeln!(out, "    annular pressure at the tool {:.1} bar", p / 1e5)?;
                }
            }
            _ => writeln!(out, ": no feasible point")?,
        }
    }
    Ok(())
}
