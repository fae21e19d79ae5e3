//! Physical bounds and resource budgets, in one place (issue 16).
//!
//! A value outside a physical bound is nonsense for an HDD rig (a rod of 1 mm, a 1 km rod, a
//! damping ratio of 1e300) and is refused at its field. A budget bounds what a run would need,
//! computed up front from the inputs: the torque & drag stations (bore length / `bore.step`), the
//! job's controller steps (its duration / `job.control_step`), the torsion run's samples
//! (`torsion.duration` / `torsion.output_interval`). Over a budget the refusal gives the figure
//! and the keys that change it. Nothing is clamped.
//!
//! | bound | value | keys |
//! |---|---|---|
//! | file size | [`MAX_FILE_BYTES`] (16 MiB) | the scenario file |
//! | bore length | ≤ [`MAX_BORE_LENGTH`] (20 km) | `bore.*` |
//! | bend radius | ≥ [`MIN_BEND_RADIUS`] (1 m) | `bore.*` |
//! | torque & drag stations | ≤ [`MAX_STATIONS`] (bore length / step) | `bore.step` |
//! | rod length | [`ROD_LENGTH`] (0.5 to 20 m) | `rods.length` |
//! | rod outer diameter | ≤ [`MAX_ROD_DIAMETER`] (0.5 m) | `rods.outer_diameter`, `rods.contact_diameter` |
//! | tool diameter | ≤ [`MAX_TOOL_DIAMETER`] (5 m) | `job.*.diameter`, `torsion.*_diameter`, `tool.*diameter` |
//! | advance | ≤ [`MAX_ADVANCE`] (60 m/min) | `operation.advance`, `job.*.advance` |
//! | rotary speed | ≤ [`MAX_ROTARY_SPEED`] (1000 rpm) | `operation.rotary_speed`, `job.*.rotary_speed` |
//! | job controller steps | ≤ [`MAX_JOB_STEPS`] | `job.control_step`, the advances, the bore |
//! | torsion elements | 1 to [`MAX_TORSION_ELEMENTS`] | `torsion.elements` |
//! | torsion damping ratio | 0 to [`MAX_DAMPING_RATIO`] | `torsion.damping_ratio` |
//! | tool efficiency | ≥ [`MIN_TOOL_EFFICIENCY`] (1 %) | `tool.efficiency`, `torsion.efficiency`, `job.*.efficiency` |
//! | torsion duration | [`TORSION_DURATION`] (0.01 s to 1 h) | `torsion.duration` |
//! | torsion samples | ≤ [`MAX_TORSION_SAMPLES`] | `torsion.output_interval`, `torsion.duration` |

use crate::error::{ScenarioError, Source};
use crate::raw::*;
use crate::text::Q;
use crate::{Motion, Scenario};
use edrill::cutting::ToolFace;
use edrill::mission::{Job, Phase, Traction};
use toml::Spanned;

type R<T> = Result<T, ScenarioError>;

/// Largest scenario file read, bytes: a larger one is refused before it is read whole.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;
/// Longest bore, m (the longest HDD crossings are about 4 km).
pub const MAX_BORE_LENGTH: f64 = 20e3;
/// Most torque & drag stations along the bore (bore length / `bore.step`).
pub const MAX_STATIONS: f64 = 200e3;
/// Tightest bend of the bore, m: no drill rod bends tighter (a 73 mm rod allows about 90 m); a
/// survey whose stations turn sharply within a few millimetres is a typing error.
pub const MIN_BEND_RADIUS: f64 = 1.0;
/// Shortest and longest rod, m.
pub const ROD_LENGTH: (f64, f64) = (0.5, 20.0);
/// Largest rod outer (or contact) diameter, m.
pub const MAX_ROD_DIAMETER: f64 = 0.5;
/// Largest tool (bit, reamer) diameter, m.
pub const MAX_TOOL_DIAMETER: f64 = 5.0;
/// Fastest advance of the tool along the bore, m/s (60 m/min).
pub const MAX_ADVANCE: f64 = 1.0;
/// Fastest rotary speed, rad/s (1000 rpm; HDD rotaries turn below about 300 rpm).
pub const MAX_ROTARY_SPEED: f64 = 1000.0 * std::f64::consts::PI / 30.0;
/// Most controller steps of a job (its duration / `job.control_step`, plus a few per rod): the
/// steps of the fixed stepping, which bound the adaptive one's (it takes far fewer, but falls
/// back to controller steps wherever something switches).
pub const MAX_JOB_STEPS: f64 = 2e6;
/// Most lumped elements n_d of the torsional string.
pub const MAX_TORSION_ELEMENTS: i64 = 200;
/// Largest damping ratio of the lowest torsional mode (10: far beyond critical damping).
pub const MAX_DAMPING_RATIO: f64 = edrill::torsion::MAX_DAMPING_RATIO;
/// Lowest tool efficiency η_tool: below 1 % the tool would spend over a hundred times the rock's
/// specific energy, a typing error (the paper's reamer has 0.35).
pub const MIN_TOOL_EFFICIENCY: f64 = 0.01;

/// A tool efficiency at or above [`MIN_TOOL_EFFICIENCY`] (its upper bound, 1, is the field's own).
fn tool_efficiency(src: &Source, n: &Option<Spanned<f64>>, field: &str) -> R<()> {
    match n {
        Some(e) if *e.get_ref() < MIN_TOOL_EFFICIENCY => Err(src.error(
            e.span(),
            field,
            format!(
                "{} is below the lowest tool efficiency accepted, {MIN_TOOL_EFFICIENCY}",
                e.get_ref()
            ),
        )),
        _ => Ok(()),
    }
}

/// Shortest and longest torsion run, s.
pub const TORSION_DURATION: (f64, f64) = (0.01, 3600.0);
/// Most output samples of a torsion run (`duration / output_interval`).
pub const MAX_TORSION_SAMPLES: f64 = 1e6;

/// `value` (SI, from `q`) within `[min, max]`, shown in `unit` (`scale` SI per unit).
fn within(
    src: &Source,
    q: &Q,
    field: &str,
    value: f64,
    (min, max): (f64, f64),
    (unit, scale): (&str, f64),
) -> R<()> {
    if value >= min && value <= max {
        return Ok(());
    }
    let bound = if min > 0.0 {
        format!("from {} to {} {unit}", min / scale, max / scale)
    } else {
        format!("at most {} {unit}", max / scale)
    };
    Err(src.error(
        q.span(),
        field,
        format!(
            "{:?} is outside what this field accepts: {bound}",
            q.get_ref().0
        ),
    ))
}

/// The rods' length and diameters.
pub(crate) fn rods(src: &Source, raw: &RawRods, rods: &edrill::rods::Rods) -> R<()> {
    within(
        src,
        &raw.length,
        "rods.length",
        rods.rod_length,
        ROD_LENGTH,
        ("m", 1.0),
    )?;
    within(
        src,
        &raw.outer_diameter,
        "rods.outer_diameter",
        rods.outer_diameter,
        (0.0, MAX_ROD_DIAMETER),
        ("mm", 1e-3),
    )?;
    if let Some(c) = &raw.contact_diameter {
        within(
            src,
            c,
            "rods.contact_diameter",
            rods.contact_diameter,
            (0.0, MAX_ROD_DIAMETER),
            ("mm", 1e-3),
        )?;
    }
    Ok(())
}

/// The string sinks in the fluid: a positive buoyed weight (the torsion model and the soft
/// string's weight split need it). Catalogue rods (`weight_per_length`) can be lighter than the
/// fluid they displace.
pub(crate) fn sinks(
    src: &Source,
    raw: &RawScenario,
    string: &edrill::string::DrillString,
) -> R<()> {
    let w = string.buoyed_weight();
    if w > 0.0 {
        return Ok(());
    }
    let rods = raw.rods.get_ref();
    let (span, field) = match &rods.weight_per_length {
        Some(q) => (q.span(), "rods.weight_per_length"),
        None => (raw.fluid.get_ref().density.span(), "fluid.density"),
    };
    Err(src.error(
        span,
        field,
        format!(
            "the rods weigh {:.1} N/m in the fluid: lighter than the fluid they displace, the \
             string would float (give heavier rods or a lighter fluid)",
            w
        ),
    ))
}

/// The bore's length and the stations it is cut into.
pub(crate) fn bore(src: &Source, raw: &Spanned<RawBore>, bore: &crate::Bore) -> R<()> {
    let length = bore.path.length();
    if length.is_nan() || length > MAX_BORE_LENGTH {
        return Err(src.error(
            raw.span(),
            "bore",
            format!(
                "the bore is {length:.4e} m long, longer than the {MAX_BORE_LENGTH} m edrill \
                 accepts (check the sections' lengths or the survey's measured lengths)"
            ),
        ));
    }
    if let Some(bend) = bore.path.tight_bends(MIN_BEND_RADIUS).first() {
        return Err(src.error(
            raw.span(),
            "bore",
            format!(
                "the bend from {:.6} m to {:.6} m has a radius of {:.3e} m: tighter than the \
                 {MIN_BEND_RADIUS} m any drill rod allows (check the stations' measured lengths \
                 and angles, or the arcs' radii)",
                bend.s_start, bend.s_end, bend.radius
            ),
        ));
    }
    let stations = length / bore.step;
    if stations > MAX_STATIONS {
        let span = raw.get_ref().step.as_ref().map_or(raw.span(), |q| q.span());
        return Err(src.error(
            span,
            "bore.step",
            format!(
                "a {length:.1} m bore in steps of {} m needs {stations:.3e} torque & drag \
                 stations, more than the budget of {MAX_STATIONS}: raise bore.step to at least \
                 {:.3} m",
                bore.step,
                length / MAX_STATIONS
            ),
        ));
    }
    Ok(())
}

/// The `[torsion]` section's size and run.
pub(crate) fn torsion(src: &Source, raw: Option<&Spanned<RawTorsion>>) -> R<()> {
    let Some(raw) = raw else { return Ok(()) };
    let t = raw.get_ref();
    tool_efficiency(src, &t.efficiency, "torsion.efficiency")?;
    if let Some(n) = &t.elements
        && *n.get_ref() > MAX_TORSION_ELEMENTS
    {
        return Err(src.error(
            n.span(),
            "torsion.elements",
            format!(
                "{}: at most {MAX_TORSION_ELEMENTS} lumped elements (the run's cost grows with \
                 their number; a few tens resolve the lowest modes)",
                n.get_ref()
            ),
        ));
    }
    if let Some(z) = &t.damping_ratio
        && (z.get_ref().is_nan() || *z.get_ref() > MAX_DAMPING_RATIO)
    {
        return Err(src.error(
            z.span(),
            "torsion.damping_ratio",
            format!(
                "{} is beyond the physical range of a damping ratio: at most {MAX_DAMPING_RATIO}",
                z.get_ref()
            ),
        ));
    }
    Ok(())
}

/// What needs the whole scenario: the torsion run's samples, the job's steps, the advances and
/// tool sizes, and what `edrill torsion` and `edrill envelope` would refuse.
pub(crate) fn scenario(src: &Source, raw: &RawScenario, s: &Scenario) -> R<()> {
    if let Some(tool) = &raw.tool {
        tool_efficiency(src, &tool.get_ref().efficiency, "tool.efficiency")?;
    }
    if let Some(job) = &raw.job {
        let j = job.get_ref();
        let passes = j.pilot.iter().map(|p| ("job.pilot".to_string(), p));
        let reams = j.reaming.iter().flatten().enumerate();
        let passes = passes
            .chain(reams.map(|(i, p)| (format!("job.reaming[{i}]"), p)))
            .chain(j.pullback.iter().map(|p| ("job.pullback".to_string(), p)));
        for (name, p) in passes {
            tool_efficiency(src, &p.get_ref().efficiency, &format!("{name}.efficiency"))?;
        }
    }
    let t = raw.torsion.as_ref().map(|t| t.get_ref());
    let t_span = |q: Option<&Q>| {
        q.map(|q| q.span())
            .or(raw.torsion.as_ref().map(|t| t.span()))
            .unwrap_or(0..0)
    };
    let duration = s.torsion.duration;
    if !(duration >= TORSION_DURATION.0 && duration <= TORSION_DURATION.1) {
        return Err(src.error(
            t_span(t.and_then(|t| t.duration.as_ref())),
            "torsion.duration",
            format!(
                "{duration} s: a torsion run lasts from {} to {} s",
                TORSION_DURATION.0, TORSION_DURATION.1
            ),
        ));
    }
    let samples = duration / s.torsion.output_interval;
    if samples > MAX_TORSION_SAMPLES {
        return Err(src.error(
            t_span(t.and_then(|t| t.output_interval.as_ref())),
            "torsion.output_interval",
            format!(
                "{duration} s every {} s is {samples:.3e} samples, more than the budget of \
                 {MAX_TORSION_SAMPLES}: raise torsion.output_interval to at least {:.3e} s",
                s.torsion.output_interval,
                duration / MAX_TORSION_SAMPLES
            ),
        ));
    }
    tool_sizes(src, raw, s)?;
    let o = raw.operation.get_ref();
    if let Some(q) = &o.advance {
        within(
            src,
            q,
            "operation.advance",
            s.operation.advance,
            (0.0, MAX_ADVANCE),
            ("m/min", 1.0 / 60.0),
        )?;
    }
    if let Some(q) = &o.rotary_speed {
        within(
            src,
            q,
            "operation.rotary_speed",
            s.operation.rotary_speed,
            (0.0, MAX_ROTARY_SPEED),
            ("rpm", std::f64::consts::PI / 30.0),
        )?;
    }
    // What `edrill torsion` refuses, where it applies (a pull in a soil that cuts).
    if s.operation.motion == Motion::Pull && s.soil.is_some() {
        for (value, q, field, what) in [
            (
                s.operation.advance,
                &o.advance,
                "operation.advance",
                "an advance",
            ),
            (
                s.operation.rotary_speed,
                &o.rotary_speed,
                "operation.rotary_speed",
                "a rotary speed",
            ),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Err(src.error(
                    q.as_ref().map_or(raw.operation.span(), |q| q.span()),
                    field,
                    format!(
                        "a pull that cuts (kind = \"pull\" with a [soil]) needs {what} above \
                         zero (the torsion model's nominal point)"
                    ),
                ));
            }
        }
    }
    // With mud damping the string turns in the pilot hole: the hole must be wider than the rods.
    if s.operation.motion == Motion::Pull && s.soil.is_some() && s.torsion.mud.is_some() {
        let hole = match s.torsion.face {
            ToolFace::Reamer { pilot_diameter, .. } => pilot_diameter,
            ToolFace::Pilot { diameter } => diameter,
        };
        let rods = s.string.rods().outer_diameter;
        if hole.is_nan() || hole <= rods {
            let given = t.and_then(|t| t.pilot_diameter.as_ref().or(t.reamer_diameter.as_ref()));
            let (span, field) = match given {
                Some(q) => (q.span(), "torsion.pilot_diameter"),
                None => (
                    raw.rods.get_ref().outer_diameter.span(),
                    "rods.outer_diameter",
                ),
            };
            return Err(src.error(
                span,
                field,
                format!(
                    "the torsion model's mud fills the pilot hole around the rods: the hole \
                     ({:.1} mm) must be wider than the rods ({:.1} mm)",
                    hole * 1e3,
                    rods * 1e3
                ),
            ));
        }
    }
    // What `edrill envelope` refuses: a string longer than the bore.
    if let (Some(e), Some(p)) = (&raw.envelope, &s.power) {
        let length = s.bore.path.length();
        for (i, (q, &l)) in e
            .get_ref()
            .lengths
            .iter()
            .flatten()
            .zip(&p.envelope.lengths)
            .enumerate()
        {
            if l > length * (1.0 + 1e-9) {
                return Err(src.error(
                    q.span(),
                    &format!("envelope.lengths[{i}]"),
                    format!("{l:.3} m is beyond the end of the bore ({length:.3} m)"),
                ));
            }
        }
    }
    if let (Some(job), Some(raw_job)) = (s.job(), &raw.job) {
        job_steps(src, raw_job, &job)?;
    }
    Ok(())
}

/// Every tool diameter, and every pass's advance, within their bounds.
fn tool_sizes(src: &Source, raw: &RawScenario, s: &Scenario) -> R<()> {
    let tool = |q: &Option<Q>, field: &str, value: f64| -> R<()> {
        match q {
            Some(q) => within(src, q, field, value, (0.0, MAX_TOOL_DIAMETER), ("mm", 1e-3)),
            None => Ok(()),
        }
    };
    if let Some(t) = &raw.torsion {
        let (d, p) = match s.torsion.face {
            ToolFace::Reamer {
                diameter,
                pilot_diameter,
            } => (diameter, pilot_diameter),
            ToolFace::Pilot { diameter } => (diameter, 0.0),
        };
        tool(&t.get_ref().reamer_diameter, "torsion.reamer_diameter", d)?;
        tool(&t.get_ref().pilot_diameter, "torsion.pilot_diameter", p)?;
    }
    if let Some(t) = &raw.tool {
        let t = t.get_ref();
        let diameter = s.power.as_ref().map_or(0.0, |p| p.tool.face.diameter());
        tool(&Some(t.diameter.clone()), "tool.diameter", diameter)?;
    }
    let (Some(raw_job), Some(spec)) = (&raw.job, &s.job) else {
        return Ok(());
    };
    let j = raw_job.get_ref();
    let passes: Vec<(&Spanned<RawPass>, String)> = j
        .pilot
        .iter()
        .map(|p| (p, "job.pilot".to_string()))
        .chain(
            j.reaming
                .iter()
                .flatten()
                .enumerate()
                .map(|(i, p)| (p, format!("job.reaming[{i}]"))),
        )
        .chain(j.pullback.iter().map(|p| (p, "job.pullback".to_string())))
        .collect();
    let drilled = spec.phases.iter().filter_map(|p| match p {
        Phase::Drilling(pass) => Some(pass),
        _ => None,
    });
    for ((raw_pass, name), pass) in passes.iter().zip(drilled) {
        let r = raw_pass.get_ref();
        tool(
            &r.diameter,
            &format!("{name}.diameter"),
            pass.tool.diameter(),
        )?;
        within(
            src,
            &r.advance,
            &format!("{name}.advance"),
            pass.advance,
            (0.0, MAX_ADVANCE),
            ("m/min", 1.0 / 60.0),
        )?;
        within(
            src,
            &r.rotary_speed,
            &format!("{name}.rotary_speed"),
            pass.rotary_speed,
            (0.0, MAX_ROTARY_SPEED),
            ("rpm", std::f64::consts::PI / 30.0),
        )?;
        // What the job refuses: a pass that cuts with a tool that does not turn.
        if pass.specific_energy > 0.0 && (pass.rotary_speed.is_nan() || pass.rotary_speed <= 0.0) {
            return Err(src.error(
                r.rotary_speed.span(),
                &format!("{name}.rotary_speed"),
                format!(
                    "{:?}: a pass that cuts needs the tool to turn, a rotary speed above zero",
                    r.rotary_speed.get_ref().0
                ),
            ));
        }
    }
    Ok(())
}

/// The job's controller steps, estimated from its phases: each drilling pass's run over its
/// advance and its rod cycles, each timed phase, over the control step; plus a handful of
/// shortened steps per activity. This is the count of `job.stepping = "fixed"`, and a bound on
/// the default adaptive stepping's, which takes controller steps only where something switches
/// (and in the dynamic string's strokes).
pub fn estimated_job_steps(job: &Job) -> f64 {
    let length = job.path.length();
    let rod = job.string.rods().rod_length;
    let rods = (length / rod).ceil();
    let h = &job.handling;
    let cycle = h.break_time + h.make_time + h.loader_time + rod / h.mast_return_speed;
    let dt = job.control_step;
    let mut steps = 0.0;
    for phase in &job.phases {
        let duration = match phase {
            Phase::Drilling(pass) => {
                steps += 6.0 * rods;
                length / pass.advance + rods * cycle
            }
            Phase::ToolChange(d) => *d,
            Phase::Installation(m) | Phase::Uninstall(m) => {
                let speed = match &m.traction {
                    Traction::Given { speed, .. } => *speed,
                    Traction::Undercarriage { asked_speed, .. } => *asked_speed,
                };
                steps += 2.0;
                m.anchoring_time
                    + if m.distance > 0.0 {
                        m.distance / speed
                    } else {
                        0.0
                    }
            }
        };
        steps += duration / dt;
    }
    steps
}

fn job_steps(src: &Source, raw: &Spanned<RawJob>, job: &Job) -> R<()> {
    let steps = estimated_job_steps(job);
    if steps.is_nan() || steps > MAX_JOB_STEPS {
        let span = raw
            .get_ref()
            .control_step
            .as_ref()
            .map_or(raw.span(), |q| q.span());
        return Err(src.error(
            span,
            "job.control_step",
            format!(
                "the job would take about {steps:.3e} controller steps of {} s, more than the \
                 budget of {MAX_JOB_STEPS}: raise job.control_step (or check the passes' \
                 advances, the phases' durations and the rods' length)",
                job.control_step
            ),
        ));
    }
    Ok(())
}

/// A file's bytes, refused over [`MAX_FILE_BYTES`] without reading more than that.
pub(crate) fn read_bounded(path: &std::path::Path) -> std::io::Result<Result<Vec<u8>, u64>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Ok(Err(MAX_FILE_BYTES));
    }
    Ok(Ok(bytes))
}

/// A data file a scenario names (a survey, an efficiency map) as text: refused over
/// [`MAX_FILE_BYTES`] or when not UTF-8, with a message that names the file.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, String> {
    let shown = path.display();
    let bytes = read_bounded(path)
        .map_err(|e| format!("cannot read {shown}: {e}"))?
        .map_err(|max| format!("{shown} is larger than {} MiB", max >> 20))?;
    String::from_utf8(bytes).map_err(|e| {
        let line = e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        format!("{shown} is not UTF-8 text: an invalid byte on line {line}")
    })
}
