//! `edrill envelope [FILE]`: the feasible (rotary speed, advance speed) region for each thrust
//! and string length, its best point and the constraint that binds there.

use crate::output::{print_json, write_csv};
use crate::plot::Drawing;
use anyhow::{Context, Result, anyhow};
use edrill::envelope::{Constraint, OperatingEnvelope};
use edrill::units::to_rpm;
use edrill_study::envelope::EnvelopeStudy;
use plotters::coord::Shift;
use plotters::prelude::*;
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

/// The envelopes' figure: one panel per thrust, with each best point.
pub fn figure(computed: &EnvelopeStudy) -> EnvelopeFigure<'_> {
    EnvelopeFigure {
        title: &computed.report.scenario,
        thrusts: &computed.thrusts,
        labels: computed
            .thrusts
            .iter()
            .map(|&t| thrust_label(computed.set_thrust.then_some(t)))
            .collect(),
        envelopes: &computed.envelopes,
    }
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
        args.out.write_figure(&figure(&computed))?;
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
            thrust_label(c.thrust_n),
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

/// Each constraint's colour (a match, so that a new constraint cannot be left without one).
fn colour(c: Constraint) -> RGBColor {
    match c {
        Constraint::KPower => RGBColor(127, 127, 127),
        Constraint::ToolMinSpeed | Constraint::ToolMaxSpeed => RGBColor(148, 103, 189),
        Constraint::PumpFlow => RGBColor(31, 119, 180),
        Constraint::PumpPressure => RGBColor(23, 190, 207),
        Constraint::PumpPower => RGBColor(0, 80, 160),
        Constraint::RotaryTorque => RGBColor(214, 39, 40),
        Constraint::RotaryPower => RGBColor(255, 127, 14),
        Constraint::RotarySpeed => RGBColor(140, 86, 75),
        Constraint::MastForce => RGBColor(44, 160, 44),
        Constraint::MastPower => RGBColor(0, 110, 0),
        Constraint::MastSpeed => RGBColor(188, 189, 34),
        Constraint::DepthOfCut => RGBColor(227, 119, 194),
        Constraint::SweepLimit => RGBColor(0, 0, 0),
    }
}

/// Boundary pieces of one envelope: polylines in (rpm, m/min), each with the constraint met
/// just outside it.
fn boundary(e: &OperatingEnvelope) -> Vec<(Constraint, Vec<(f64, f64)>)> {
    let n_v = e.advance_speeds.len();
    let n_w = e.rotary_speeds.len();
    let top: Vec<Option<usize>> = (0..n_w)
        .map(|j| (0..n_v).rev().find(|&i| e.status_at(i, j).is_none()))
        .collect();
    let xy = |i: usize, j: usize| (to_rpm(e.rotary_speeds[j]), e.advance_speeds[i] * 60.0);
    let mut pieces: Vec<(Constraint, Vec<(f64, f64)>)> = Vec::new();
    let mut last: Option<(usize, Constraint)> = None;
    for j in 0..n_w {
        let Some(i) = top[j] else {
            last = None;
            continue;
        };
        let above = if i + 1 < n_v {
            e.status_at(i + 1, j).unwrap_or(Constraint::SweepLimit)
        } else {
            Constraint::SweepLimit
        };
        match (last, pieces.last_mut()) {
            (Some((jp, c)), Some(piece)) if jp + 1 == j && c == above => piece.1.push(xy(i, j)),
            (Some((jp, _)), _) if jp + 1 == j => {
                let prev = xy(top[jp].expect("previous column had a top"), jp);
                pieces.push((above, vec![prev, xy(i, j)]));
            }
            _ => pieces.push((above, vec![xy(i, j)])),
        }
        last = Some((j, above));
    }
    // Sides: where a feasible column meets an infeasible one.
    for j in 0..n_w {
        let Some(i_top) = top[j] else { continue };
        let i_bottom = (0..n_v)
            .find(|&i| e.status_at(i, j).is_none())
            .expect("a top implies a feasible point");
        for (neighbour, exists) in [(j.wrapping_sub(1), j > 0), (j + 1, j + 1 < n_w)] {
            if exists
                && top[neighbour].is_none()
                && let Some(c) = e.status_at(i_bottom, neighbour)
            {
                pieces.push((c, vec![xy(i_bottom, j), xy(i_top, j)]));
            }
        }
    }
    pieces
}

/// Outline of the feasible region (top edge left to right, bottom edge back), in (rpm, m/min).
fn region(e: &OperatingEnvelope) -> Vec<(f64, f64)> {
    let n_v = e.advance_speeds.len();
    let columns: Vec<(f64, f64, f64)> = (0..e.rotary_speeds.len())
        .filter_map(|j| {
            let feasible = |i: &usize| e.status_at(*i, j).is_none();
            let top = (0..n_v).rev().find(feasible)?;
            let bottom = (0..n_v).find(feasible)?;
            Some((
                to_rpm(e.rotary_speeds[j]),
                e.advance_speeds[top] * 60.0,
                e.advance_speeds[bottom] * 60.0,
            ))
        })
        .collect();
    let mut outline: Vec<(f64, f64)> = columns.iter().map(|c| (c.0, c.1)).collect();
    outline.extend(columns.iter().rev().map(|c| (c.0, c.2)));
    outline
}

/// "P = 20.0 kN", or the bit-rock law's thrust.
fn thrust_label(thrust: Option<f64>) -> String {
    match thrust {
        Some(t) => format!("P = {:.1} kN", t / 1e3),
        None => "P from the bit-rock law".to_string(),
    }
}

/// The envelopes' figure: one panel per thrust.
pub struct EnvelopeFigure<'a> {
    title: &'a str,
    thrusts: &'a [f64],
    labels: Vec<String>,
    envelopes: &'a [OperatingEnvelope],
}

impl Drawing for EnvelopeFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 60 + 420 * self.thrusts.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<()> {
        let (title, thrusts, labels, envelopes) =
            (self.title, self.thrusts, &self.labels, self.envelopes);
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let root = root
            .titled(&format!("Operating envelope: {title}"), ("sans-serif", 22))
            .map_err(|e| anyhow!("{e}"))?;
        let areas = root.split_evenly((thrusts.len(), 1));
        let first = envelopes.first().context("no envelope to plot")?;
        let x_max = to_rpm(*first.rotary_speeds.last().expect("grid"));
        let x_min = to_rpm(first.rotary_speeds[0]);
        let y_max = first.advance_speeds.last().expect("grid") * 60.0 * 1.05;
        for ((area, &thrust), label) in areas.iter().zip(thrusts).zip(labels) {
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .caption(format!("thrust {label}"), ("sans-serif", 16))
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x_min..x_max, 0.0..y_max)
                .map_err(|e| anyhow!("{e}"))?;
            chart
                .configure_mesh()
                .x_desc("rotary speed [rpm]")
                .y_desc("advance speed [m/min]")
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            let mine: Vec<&OperatingEnvelope> =
                envelopes.iter().filter(|e| e.thrust == thrust).collect();
            let mut labelled: Vec<(usize, Constraint)> = Vec::new();
            for (k, e) in mine.iter().enumerate() {
                let region = region(e);
                if region.len() > 2 {
                    let shade = [BLUE.mix(0.10), GREEN.mix(0.10), RED.mix(0.10)][k % 3];
                    chart
                        .draw_series([Polygon::new(region, shade.filled())])
                        .map_err(|e| anyhow!("{e}"))?;
                }
                for (c, points) in boundary(e) {
                    let style = colour(c).stroke_width(2);
                    let label = format!("{} (L = {:.0} m)", c.label(), e.string_length);
                    let first_time = !labelled.contains(&(k, c));
                    let dash = (4 + 4 * k as u32, 3 + 2 * k as u32);
                    let drawn = if k == 0 {
                        chart.draw_series(LineSeries::new(points, style))
                    } else {
                        chart.draw_series(DashedLineSeries::new(points, dash.0, dash.1, style))
                    }
                    .map_err(|e| anyhow!("{e}"))?;
                    if first_time {
                        labelled.push((k, c));
                        let drawn = drawn.label(label);
                        if k == 0 {
                            drawn.legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 20, y)], style)
                            });
                        } else {
                            drawn.legend(move |(x, y)| {
                                plotters::element::DashedPathElement::new(
                                    vec![(x, y), (x + 20, y)],
                                    dash.0,
                                    dash.1,
                                    style,
                                )
                            });
                        }
                    }
                }
                if let Some(b) = e.best {
                    let p = (to_rpm(b.loads.rotary_speed), b.loads.advance * 60.0);
                    chart
                        .draw_series([Circle::new(p, 5, BLACK.filled())])
                        .map_err(|e| anyhow!("{e}"))?
                        .label(format!(
                            "best, L = {:.0} m: {:.3} m/min at {:.0} rpm",
                            e.string_length, p.1, p.0
                        ))
                        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        root.present().map_err(|e| anyhow!("{e}"))?;
        Ok(())
    }
}
