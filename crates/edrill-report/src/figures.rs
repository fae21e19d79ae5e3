//! The figures of the study's reports, as [`plot`](crate::plot) drawings: the bore profile
//! (`edrill plan`), torque & drag, the operating envelope, the pullback, frac-out along the
//! bore, and the job's power, mast and state of charge (Figures 15 and 16 of the paper). Each
//! command draws its own with `--svg`/`--png`, and the report page draws the same ones.

use crate::plot::{Drawing, Figure, Panel, Series, draw_error};
use crate::{Error, Result};
use edrill::envelope::{Constraint, OperatingEnvelope};
use edrill::friction::StationLoad;
use edrill::mission::{JobResult, ProfileStep};
use edrill::units::to_rpm;
use edrill_study::envelope::EnvelopeStudy;
use edrill_study::frac_out::FracOutReport;
use edrill_study::plan::PlanReport;
use edrill_study::pullback::PullbackReport;
use edrill_study::torque_drag::TorqueDragReport;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The envelopes' figure: one panel per thrust, with each best point.
pub fn envelope_figure(computed: &EnvelopeStudy) -> EnvelopeFigure<'_> {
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
pub fn thrust_label(thrust: Option<f64>) -> String {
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
        root.fill(&WHITE).map_err(draw_error)?;
        let root = root
            .titled(&format!("Operating envelope: {title}"), ("sans-serif", 22))
            .map_err(draw_error)?;
        let areas = root.split_evenly((thrusts.len(), 1));
        let first = envelopes
            .first()
            .ok_or_else(|| Error::Draw("no envelope to plot".into()))?;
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
                .map_err(draw_error)?;
            chart
                .configure_mesh()
                .x_desc("rotary speed [rpm]")
                .y_desc("advance speed [m/min]")
                .draw()
                .map_err(draw_error)?;
            let mine: Vec<&OperatingEnvelope> =
                envelopes.iter().filter(|e| e.thrust == thrust).collect();
            let mut labelled: Vec<(usize, Constraint)> = Vec::new();
            for (k, e) in mine.iter().enumerate() {
                let region = region(e);
                if region.len() > 2 {
                    let shade = [BLUE.mix(0.10), GREEN.mix(0.10), RED.mix(0.10)][k % 3];
                    chart
                        .draw_series([Polygon::new(region, shade.filled())])
                        .map_err(draw_error)?;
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
                    .map_err(draw_error)?;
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
                        .map_err(draw_error)?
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
                .map_err(draw_error)?;
        }
        root.present().map_err(draw_error)?;
        Ok(())
    }
}

/// The limit pressure (for each new hole) and the annular pressure of each phase along the bore.
pub fn frac_out_figure(report: &FracOutReport) -> Figure {
    let result = &report.result;
    let mut series = Vec::new();
    for (i, phase) in result.phases.iter().enumerate() {
        let rows = result.stations.iter().filter(|r| r.phase == phase.phase);
        if report.new_hole.get(i).copied().unwrap_or(true) {
            series.push(Series {
                label: format!("limit pressure, {}", phase.phase),
                points: rows
                    .clone()
                    .filter_map(|r| r.allowable_pressure_pa.map(|p| (r.s_m, p / 1e3)))
                    .collect(),
            });
        }
        series.push(Series {
            label: format!("annular pressure, {}", phase.phase),
            points: rows.map(|r| (r.s_m, r.annular_pressure_pa / 1e3)).collect(),
        });
    }
    Figure::new(
        format!("Frac-out: {}", report.scenario),
        "measured length from the rig [m]",
        vec![Panel {
            y_label: "pressure [kPa]".into(),
            y_range: None,
            series,
        }],
    )
}

/// The pull along the bore: F1962's tension and the pull with the hydrokinetic drag.
pub fn pullback_figure(report: &PullbackReport) -> Figure {
    let series = |label: &str, f: fn(&edrill::pipe::PullRow) -> f64| Series {
        label: label.into(),
        points: report
            .check
            .profile
            .iter()
            .map(|r| (r.pulled_in_m, f(r) / 1e3))
            .collect(),
    };
    Figure::new(
        format!("Pullback (ASTM F1962): {}", report.scenario),
        "pipe pulled into the hole [m]",
        vec![Panel {
            y_label: "pull [kN]".into(),
            y_range: None,
            series: vec![
                series("F1962 tension", |r| r.tension_n),
                series("with hydrokinetic drag", |r| r.pull_n),
            ],
        }],
    )
}

/// Axial force, torque and wall normal force along the string.
pub fn torque_drag_figure(report: &TorqueDragReport) -> Figure {
    let series = |label: &str, f: fn(&StationLoad) -> f64| Series {
        label: label.to_string(),
        points: report.stations.iter().map(|st| (st.s_m, f(st))).collect(),
    };
    Figure::new(
        format!("Torque & drag: {}", report.scenario),
        "measured length from the rig [m]",
        vec![
            Panel {
                y_label: "axial force [kN]".into(),
                y_range: None,
                series: vec![series("tension (+) / compression (−)", |st| {
                    st.axial_force_n / 1e3
                })],
            },
            Panel {
                y_label: "torque [kN·m]".into(),
                y_range: None,
                series: vec![series("torque", |st| st.torque_nm / 1e3)],
            },
            Panel {
                y_label: "normal force [N/m]".into(),
                y_range: None,
                series: vec![series("wall normal force", |st| st.normal_force_n_per_m)],
            },
        ],
    )
}

/// A closed polyline around a point (a utility's section), radius at least 0.1 m to be seen.
fn circle(centre: [f64; 2], diameter: f64) -> Vec<(f64, f64)> {
    let r = (0.5 * diameter).max(0.1);
    (0..=24)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 24.0;
            (centre[0] + r * a.cos(), -(centre[1] + r * a.sin()))
        })
        .collect()
}

/// A closed outline at `reach` around a segment (a utility along the profile), in the plot's
/// coordinates (elevation up).
fn around_segment(a: [f64; 2], b: [f64; 2], reach: f64) -> Vec<(f64, f64)> {
    let start = std::f64::consts::FRAC_PI_2 + (b[1] - a[1]).atan2(b[0] - a[0]);
    // Half a circle round each end, joined by the two sides.
    let cap = |c: [f64; 2], from: f64| {
        (0..=12).map(move |k| {
            let t = from + std::f64::consts::PI * k as f64 / 12.0;
            (c[0] + reach * t.cos(), -(c[1] + reach * t.sin()))
        })
    };
    let mut out: Vec<(f64, f64)> = cap(a, start)
        .chain(cap(b, start + std::f64::consts::PI))
        .collect();
    out.push(out[0]);
    out
}

/// The profile: ground, bore, the soil layers' tops and the utilities.
pub fn profile_figure(s: &edrill_scenario::Scenario, report: &PlanReport) -> Figure {
    let result = &report.plan;
    let input = s.plan_input();
    let mut series = vec![
        Series {
            label: "ground".into(),
            points: result
                .profile
                .iter()
                .map(|p| (p.horizontal_m, p.ground_elevation_m))
                .collect(),
        },
        Series {
            label: "bore".into(),
            points: result
                .profile
                .iter()
                .map(|p| (p.horizontal_m, -p.depth_m))
                .collect(),
        },
    ];
    for layer in s
        .crossing
        .frac_out
        .iter()
        .flat_map(|f| &f.soil.layers)
        .skip(1)
    {
        series.push(Series {
            label: format!("top of {}", layer.name),
            points: result
                .profile
                .iter()
                .map(|p| (p.horizontal_m, p.ground_elevation_m - layer.top_depth))
                .collect(),
        });
    }
    for o in &input.obstacles {
        series.push(Series {
            label: o.name.clone(),
            points: match o.end {
                None => circle(o.start, o.diameter),
                Some(end) => vec![(o.start[0], -o.start[1]), (end[0], -end[1])],
            },
        });
        // The zone the bore's hole must keep out of: the utility and its required clearance,
        // which the bore's centreline must clear by half the hole more.
        let reach = 0.5 * o.diameter + o.required_clearance;
        if reach > 0.0 {
            series.push(Series {
                label: format!("{}: required clearance", o.name),
                points: match o.end {
                    None => circle(o.start, 2.0 * reach),
                    Some(end) => around_segment(o.start, end, reach),
                },
            });
        }
    }
    Figure::new(
        format!("Profile: {}", report.scenario),
        "horizontal distance from the entry [m]",
        vec![Panel {
            y_label: "elevation above the entry [m]".into(),
            y_range: None,
            series,
        }],
    )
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
                y_range: None,
                series: vec![line("total", &|s| s.power.total() / 1e3)],
            },
            Panel {
                y_label: "power by consumer [kW]".into(),
                y_range: None,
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
            edrill_study::job::kebab(&r.phases[i].kind)
        ),
        "time from the start of the phase [min]",
        vec![
            Panel {
                y_label: "carriage position [m]".into(),
                y_range: None,
                series: vec![Series {
                    label: "mast".into(),
                    points: pts(&|s| s.mast_position),
                }],
            },
            Panel {
                y_label: "tool position [m]".into(),
                y_range: None,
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
                y_range: Some((0.0, 100.0)),
                series: vec![Series {
                    label: "battery".into(),
                    points,
                }],
            }],
        )
    })
}
