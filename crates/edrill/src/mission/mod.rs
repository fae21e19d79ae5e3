//! The whole job: the work-cycle state machine driving the submodels, giving the rig's power
//! profile and its energy per phase (paper section 4, Figures 13, 15, 16, 18, Table III).
//!
//! Steps are taken where something changes ([`Stepping::Adaptive`], the default). A timed
//! activity (rod handling, tracking, turning on site, anchoring, a tool change) draws a constant
//! power: one step
//! for its whole timer. A quasi-static stroke at constant commands has loads that change slowly
//! with the tool's position: steps of [`STROKE_FRACTION`] of a rod (whole controller steps),
//! with the loads at both ends of each step, their mean as its power. Where something switches
//! within a long step the controller step (`Job::control_step`) takes over for its span, as the
//! fixed stepping would: a drive or pump limit broken at either end, a drive that starts or
//! stops delivering power between them (its no-load loss switches), a stratum's boundary crossed
//! (a layered ground's SE, [`Pass::strata`]), a battery that would not
//! deliver the whole step ([`EnergySource::draw_whole`]); the dynamic string's strokes always
//! take controller steps. Steps are cut short so that a stroke ends exactly at the end of the
//! mast's travel, and a timed step exactly on its timer. [`Stepping::Fixed`] takes the
//! controller step throughout: the reference the adaptive steps are tested against (within
//! 0.1 % on every figure). At each step only the submodels the activity needs are evaluated:
//! the string and the cutting model while drilling a stroke, the rotary alone while making or
//! breaking a joint, the traction model while tracking; the others cost nothing. In the
//! quasi-static form (the default) the string's loads are the soft-string torque & drag
//! ([`crate::friction`]) with the tool at its position and the cutting loads
//! ([`crate::cutting`]) at the tool. With [`StringModel::Dynamic`] each
//! reaming stroke is integrated by the lumped torsional string ([`crate::torsion`], its own
//! variable-step solver), whose rotary and mast loads and stall replace the rigid string's, and
//! whose simulated advance moves the tool (the feed may wait for the rotary, lag or back off),
//! and whose work over each step (integrated with its state) is the step's rotary and mast power;
//! each stroke starts from rest, as after a rod change. The mast position runs the sawtooth of
//! Figure 16. Pipe pull in the pullback follows ASTM F1962
//! ([`crate::pullback`]); the pump's pressure, limits and the drives come from
//! [`crate::hydraulics`] and [`crate::rig::Rig`] (with the circuit model a ream's and the
//! pullback's returns split between the two ends of the bore as the frac-out check's do:
//! [`returns`]).
//!
//! Its length (about 1 350 lines) is the state machine's one loop and the step it takes: the
//! phases' loads, the limits, the battery draw and the adaptive stepping act on one step's
//! state; the parts that stand alone are submodules (`state`, the phases' `result`, `returns`).
//!
//! Power of each consumer is its mechanical (or hydraulic shaft) output; each drive's loss is
//! its input less its output ([`Drive::input_power`]: `P/η − P`, plus its no-load loss while it
//! delivers) and is reported as one more consumer, so the consumers add up to the electrical
//! power drawn. After a ream has brought the string home, a trip-in ([`PhaseKind::TripIn`]) runs
//! it back out for the pullback, as a pilot without a cut. A drive that is driven backwards (the mast holding back the string's weight) brakes into
//! a resistor: its power is not recovered.
//!
//! Left out here: a dynamic string in the pilot bore and the pullback, start-up transients of
//! the drives outside the dynamic string, pump circulation while a rod is handled, overnight
//! breaks, the operator's pauses.

mod result;
pub mod state;

use crate::Error;
pub use crate::battery::EnergySource;
use crate::bore::BorePath;
use crate::cutting::{CuttingLaw, ToolFace};
use crate::friction::{StringGeometry, TorqueDragInput, rig_loads_with_tool_at};
use crate::hydraulics::PressureModel;
use crate::pullback::Pullback;
use crate::rig::Drive;
use crate::rig::Rig;
use crate::string::DrillString;
use crate::torsion::StringDynamics;
use crate::tracks::{TerrainSoil, Vehicle};
use crate::units::to_rpm;
pub use result::*;
use serde::Serialize;
pub use state::Interruption;
use state::{Activity, HandlingStep, Observation, PhaseKind, State, Transition};
use std::ops::ControlFlow;

impl Default for Handling {
    /// Typical of an automatic rod loader on a mid-size rig: about 75 s per rod.
    fn default() -> Self {
        Self {
            break_time: 15.0,
            make_time: 15.0,
            joint_torque: 4000.0,
            joint_speed: crate::units::rpm(10.0),
            loader_time: 30.0,
            loader_power: 1500.0,
            mast_return_speed: 0.3,
            carriage_force: 2000.0,
        }
    }
}

/// Durations and loads of the rod-handling steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handling {
    /// Time to break one joint, s.
    pub break_time: f64,
    /// Time to make up the joints, s.
    pub make_time: f64,
    /// Rotary torque while making or breaking a joint, N·m.
    pub joint_torque: f64,
    /// Rotary speed while making or breaking, rad/s.
    pub joint_speed: f64,
    /// Time for the loader to bring or take a rod, s.
    pub loader_time: f64,
    /// Power of the rod loader and grippers, W.
    pub loader_power: f64,
    /// Speed of the carriage running back, m/s.
    pub mast_return_speed: f64,
    /// Force to move the empty carriage, N.
    pub carriage_force: f64,
}

/// How far a job is, as [`Job::simulate_observed`] reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobProgress {
    /// Index of the phase under way.
    pub phase: usize,
    /// Number of phases in the plan.
    pub phases: usize,
    /// Share of a drilling phase's bore done (0 in the other phases).
    pub phase_fraction: f64,
    /// Simulated time, s.
    pub time: f64,
}

impl JobProgress {
    /// Share of the plan done, counting each phase as one and a drilling phase by its bore.
    pub fn fraction(&self) -> f64 {
        ((self.phase as f64 + self.phase_fraction) / self.phases.max(1) as f64).clamp(0.0, 1.0)
    }
}

/// One drilling pass: pilot bore, a ream or the pullback.
#[derive(Debug, Clone, PartialEq)]
pub struct Pass {
    /// Pilot, ream or pullback.
    pub kind: PhaseKind,
    /// The tool's face (the pullback's reamer or the hole it follows).
    pub tool: ToolFace,
    /// Specific energy of the soil `SE`, Pa (J/m³); zero for a pass that cuts nothing.
    pub specific_energy: f64,
    /// A layered ground: the SE at the tool's depth below the entry (the ground taken level)
    /// in place of `specific_energy`, for a pass that cuts.
    pub strata: Option<crate::soils::Strata>,
    /// Tool efficiency η_tool.
    pub tool_efficiency: f64,
    /// Tool speed along the bore, m/s (magnitude).
    pub advance: f64,
    /// Rotary speed, rad/s.
    pub rotary_speed: f64,
    /// Thrust on the cutting face `P`, N (the constant weight-on-bit of the paper's test); used
    /// by the paper's cutting law only.
    pub thrust: f64,
    /// How the cut's power divides between torque and thrust (the paper's or the bit–rock law).
    pub law: CuttingLaw,
    /// Flow per volume of the tool's face swept `c_hidr` (paper 13): `Q = c_hidr·A·v` with `A`
    /// the tool face. For a pullback that cuts nothing, `A` is the hole and 1 keeps it full.
    pub flow_factor: f64,
    /// A fixed pump flow instead, m³/s.
    pub flow: Option<f64>,
    /// The product pipe pulled in behind the tool (ASTM F1962, [`crate::pullback`]), if any.
    pub pipe: Option<Pullback>,
}

impl Pass {
    /// SE where the tool is `depth` m below the entry, Pa: its stratum's, else the pass's.
    pub fn specific_energy_at(&self, depth: f64) -> f64 {
        match &self.strata {
            Some(s) if self.specific_energy > 0.0 => s.at(depth),
            _ => self.specific_energy,
        }
    }

    /// Pump flow of the pass, m³/s: the fixed flow, or `c_hidr·A·v`.
    pub fn flow(&self) -> Result<f64, Error> {
        Ok(match self.flow {
            Some(q) => q,
            None => self.flow_factor * self.tool.area()? * self.advance,
        })
    }
}

/// How the rig moves on site.
#[derive(Debug, Clone, PartialEq)]
pub enum Traction {
    /// A given ground speed (m/s) and mechanical traction power (W), through the job's traction
    /// drive efficiency.
    Given {
        /// Ground speed, m/s.
        speed: f64,
        /// Mechanical power at the sprockets, W.
        power: f64,
    },
    /// The undercarriage model ([`crate::tracks::transit`]) on level ground at `asked_speed`
    /// (m/s): the speed the motors reach and their electrical power.
    Undercarriage {
        /// The tracked vehicle.
        vehicle: Box<Vehicle>,
        /// The ground it runs on.
        soil: TerrainSoil,
        /// The speed asked for, m/s.
        asked_speed: f64,
    },
}

/// Installation or uninstall on site.
#[derive(Debug, Clone, PartialEq)]
pub struct SiteMove {
    /// Distance tracked, m.
    pub distance: f64,
    /// How the rig tracks.
    pub traction: Traction,
    /// Time to set or lift the anchors, s.
    pub anchoring_time: f64,
    /// Power of the anchoring system, W.
    pub anchoring_power: f64,
    /// Heading the rig turns through on site, rad: to line up with the bore before anchoring,
    /// or to turn away after lifting the anchors (0: none).
    pub turning: f64,
    /// Radius of those turns at the rig's centre, m.
    pub turn_radius: f64,
}

/// A phase of the plan with its data.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)] // a job holds a handful of phases
pub enum Phase {
    /// Tracking into position and anchoring.
    Installation(SiteMove),
    /// A pilot bore, a ream or the pullback.
    Drilling(Pass),
    /// Tool change and setup, with its duration (s).
    ToolChange(f64),
    /// Lifting the anchors and tracking away.
    Uninstall(SiteMove),
}

impl Phase {
    /// The phase's kind in the plan.
    pub fn kind(&self) -> PhaseKind {
        match self {
            Phase::Installation(_) => PhaseKind::Installation,
            Phase::Drilling(p) => p.kind,
            Phase::ToolChange(_) => PhaseKind::ToolChange,
            Phase::Uninstall(_) => PhaseKind::Uninstall,
        }
    }
}

/// How the rod string is modelled while drilling.
#[derive(Debug, Clone, PartialEq)]
pub enum StringModel {
    /// Rigid in torsion: loads from torque & drag and the cutting model at every step (fast).
    QuasiStatic,
    /// The lumped torsional string of [`crate::torsion`] with these settings (the scenario's
    /// `[torsion]` section), integrated with its own variable-step solver over each stroke of a
    /// reaming pass (the pilot bore and the pullback stay quasi-static: the torsion model covers
    /// a tool pulled toward the rig while cutting), down to [`MIN_DYNAMIC_STRING`] of string in
    /// the hole.
    Dynamic(StringDynamics),
}

/// Shortest string the dynamic model integrates, m. Shorter strings are stiff in torsion (their
/// lowest mode with the reamer is above ~20 Hz, against ~8 Hz at 200 m) and turn as one body:
/// their strokes use the rigid string, which the torsion model's own tests match within 2 % in
/// steady state, and avoid the very short solver steps a stiff short string needs.
pub const MIN_DYNAMIC_STRING: f64 = 50.0;

/// How much longer than the commanded stroke a dynamic stroke's run lasts: this factor on the
/// commanded time plus these seconds (the mast's speed loop lags by about 0.1 m, 17 s at the
/// reference ream).
const STROKE_TIME_MARGIN: (f64, f64) = (1.1, 30.0);

/// One stroke integrated by the torsion model, from its start time.
struct DynamicStroke {
    start: f64,
    run: crate::torsion::TorsionRun,
}

impl DynamicStroke {
    /// The torsion model's output at job time `t` (the last sample at or before it).
    fn at(&self, t: f64) -> &crate::torsion::TorsionSample {
        let local = t - self.start;
        let i = self
            .run
            .samples
            .partition_point(|s| s.time_s <= local + 1e-9);
        &self.run.samples[i.saturating_sub(1).min(self.run.samples.len() - 1)]
    }

    /// A quantity of the samples at job time `t`: `value` linear between the samples, and past
    /// the run's end growing at its last `rate`; 0 before the first.
    fn between(
        &self,
        t: f64,
        value: impl Fn(&crate::torsion::TorsionSample) -> f64,
        rate: impl Fn(&crate::torsion::TorsionSample) -> f64,
    ) -> f64 {
        let local = t - self.start;
        let s = &self.run.samples;
        let i = s.partition_point(|x| x.time_s <= local);
        match (i.checked_sub(1).map(|k| &s[k]), s.get(i)) {
            (Some(a), Some(b)) if b.time_s > a.time_s => {
                let w = (local - a.time_s) / (b.time_s - a.time_s);
                value(a) + w * (value(b) - value(a))
            }
            (Some(a), _) => value(a) + rate(a) * (local - a.time_s),
            (None, _) => 0.0,
        }
    }

    /// Distance the tool has advanced by job time `t`, m: past the run's end at its last
    /// advance speed.
    fn distance_at(&self, t: f64) -> f64 {
        self.between(t, |s| s.advance_distance_m, |s| s.advance_m_s.max(0.0))
    }

    /// Work the rotary and the mast have done by job time `t`, J: the torsion model's integrals,
    /// past the run's end at its last powers.
    fn work_at(&self, t: f64) -> (f64, f64) {
        (
            self.between(t, |s| s.rotary_work_j, |s| s.rotary_power_w),
            self.between(t, |s| s.mast_work_j, |s| s.mast_force_n * s.advance_m_s),
        )
    }

    /// Why the tool stalled, once it has by job time `t`.
    fn stall(&self, t: f64) -> Option<Interruption> {
        let at = self.run.time_to_stall_s?;
        (self.run.stalled && t - self.start >= at).then_some(Interruption::ToolStalled {
            after_s: at,
            windup_rad: self.run.max_windup_rad,
        })
    }
}

/// The whole job (SI): what is drilled, with what string and rig, in which phases.
#[derive(Debug, Clone)]
pub struct Job {
    /// The whole bore, rig to exit.
    pub path: BorePath,
    /// Longest torque & drag element along the bore, m.
    pub step: f64,
    /// Rods, fluid and wall friction.
    pub string: DrillString,
    /// The phases, in order.
    pub phases: Vec<Phase>,
    /// Rotary, mast, pump (its limits and η_pump) and the pump's drive.
    pub rig: Rig,
    /// How the pump pressure grows with the string in the hole (the circuit model splits a
    /// ream's returns: [`returns`]).
    pub pressure: PressureModel,
    /// Traction drives, grid to sprocket.
    pub traction_efficiency: f64,
    /// Rigid or dynamic string while reaming.
    pub string_model: StringModel,
    /// Rod handling times and loads.
    pub handling: Handling,
    /// Always-on load: control, cooling, lights, W.
    pub auxiliaries: f64,
    /// Controller step, s.
    pub control_step: f64,
    /// Long steps where nothing switches, or the controller step throughout.
    pub stepping: Stepping,
}

/// How [`Job::simulate`] steps through the job.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Stepping {
    /// Long steps where nothing switches: a timed activity (constant power) in one step, a
    /// quasi-static stroke in steps of about [`STROKE_FRACTION`] of a rod; the controller step
    /// where a drive or pump limit is met, where the battery would not deliver a long step, and
    /// throughout the dynamic string's strokes. Every figure of the example jobs lies within
    /// 0.01 % of [`Stepping::Fixed`]'s (0.1 % is tested); the reference job runs about a hundred
    /// times faster.
    #[default]
    Adaptive,
    /// The controller step ([`Job::control_step`]) throughout, cut short at the end of a stroke
    /// or a timer: the reference the adaptive steps are tested against.
    Fixed,
}

/// Length of a long step of a quasi-static stroke, as a fraction of a rod (rounded to whole
/// controller steps). The loads change by about 1 % over a rod, nearly linearly; in half-rod
/// steps every figure of the example jobs stays within 0.01 % of the fixed 1 s steps, whose own
/// error (the loads at each step's start) is of that order.
pub const STROKE_FRACTION: f64 = 0.5;

/// What the rig does during one step.
struct StepResult {
    sample: ProfileStep,
    seen: Observation,
    /// Distance the tool moved in a stroke step, m (0 otherwise).
    travel: f64,
    /// A long step of the adaptive stepping (drawn whole from the source, or not taken).
    long: bool,
}

/// The rigid string's loads at one tool position.
#[derive(Debug, Clone)]
struct RigidLoads {
    /// Tool speed, m/s (positive toward the rig); rotary speed, rad/s.
    v: f64,
    omega: f64,
    rig: crate::friction::RigLoads,
    flow: f64,
    pressure: f64,
    stalled: Option<Interruption>,
    /// The SE cut at the tool, Pa.
    specific_energy: f64,
}

/// The rigid string's loads and the electrical power at a tool position (m).
#[derive(Debug, Clone)]
struct Loads {
    tool: f64,
    loads: RigidLoads,
    power: Consumers,
}

/// How far the current activity has got.
struct Progress {
    /// Remaining time of a timed activity, s.
    timer: f64,
    tool: f64,
    carriage: f64,
}

/// What [`Job::simulate`] derives once from the job.
struct Prepared {
    /// The whole bore, rig to exit, for torque & drag.
    bore: StringGeometry,
    friction: crate::friction::StringFriction,
    /// Per phase: the pipe's pull against the length pulled in (empty without a pipe).
    pipe_pull: Vec<Vec<(f64, f64)>>,
    /// Per phase: the site move's tracking, for installation and uninstall.
    tracking: Vec<Option<Tracking>>,
    /// Per phase: the holes of a drilling pass, for the returns ([`returns`]).
    holes: Vec<Option<returns::PassHoles>>,
}

/// A site move's tracking: ground speed (m/s), traction power and drive loss (W); and its
/// turning on site: time (s), traction power and drive loss (W).
#[derive(Debug, Clone, Copy)]
struct Tracking {
    speed: f64,
    power: f64,
    loss: f64,
    turn_time: f64,
    turn_power: f64,
    turn_loss: f64,
}

/// Ramp of the track speeds when a turn starts from rest, m/s² (the tracks' manoeuvres').
const TURN_ACCELERATION: f64 = 0.5;

/// The F1962 pull against the length pulled in, sampled every metre or so (linear between).
fn pipe_pull_table(pull: &Pullback) -> Result<Vec<(f64, f64)>, Error> {
    let length = pull.bore_length();
    let n = (length.ceil() as usize).max(2);
    (0..=n)
        .map(|k| {
            let x = if k == n {
                length
            } else {
                length * k as f64 / n as f64
            };
            pull.pull_at(x).map(|t| (x, t))
        })
        .collect()
}

fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    match points {
        [] => 0.0,
        [only] => only.1,
        _ => {
            let i = points
                .partition_point(|p| p.0 <= x)
                .clamp(1, points.len() - 1);
            let (a, b) = (points[i - 1], points[i]);
            let f = ((x - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
            a.1 + f * (b.1 - a.1)
        }
    }
}

impl Job {
    /// Check the job and derive, once, what the steps use.
    fn prepare(&self) -> Result<Prepared, Error> {
        if self.phases.is_empty() {
            return Err(Error::NoPhases);
        }
        self.pressure.validate()?;
        for (what, value) in [
            ("the controller step", self.control_step),
            ("the torque & drag step", self.step),
            ("the traction drive efficiency", self.traction_efficiency),
            ("the carriage return speed", self.handling.mast_return_speed),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(Error::invalid(what, "be positive", value));
            }
        }
        let whole = self
            .path
            .stations(self.step, f64::INFINITY)
            .map_err(|e| Error::BadPhase {
                phase: 0,
                kind: self.phases[0].kind().to_string(),
                reason: format!("the bore cannot be cut into stations: {e}"),
            })?;
        let mut prepared = Prepared {
            bore: StringGeometry::from_stations(&whole),
            friction: self.string.friction(),
            pipe_pull: Vec::with_capacity(self.phases.len()),
            tracking: Vec::with_capacity(self.phases.len()),
            holes: self.pass_holes_checked()?,
        };
        for (phase, p) in self.phases.iter().enumerate() {
            let bad = |reason: String| Error::BadPhase {
                phase,
                kind: p.kind().to_string(),
                reason,
            };
            let (mut pipe, mut tracking) = (vec![], None);
            match p {
                Phase::Drilling(pass) => {
                    if !(pass.advance > 0.0) || !(pass.rotary_speed >= 0.0) {
                        return Err(bad(
                            "a drilling pass needs a positive advance and a rotary speed ≥ 0"
                                .into(),
                        ));
                    }
                    if pass.specific_energy > 0.0 && !(pass.rotary_speed > 0.0) {
                        return Err(bad("a pass that cuts needs the tool to turn".into()));
                    }
                    pass.flow().map_err(|e| bad(e.to_string()))?;
                    if let Some(pull) = &pass.pipe {
                        pipe = pipe_pull_table(pull).map_err(|e| bad(e.to_string()))?;
                    }
                }
                Phase::Installation(m) | Phase::Uninstall(m) => {
                    tracking = Some(self.tracking(m).map_err(bad)?);
                }
                Phase::ToolChange(d) => {
                    if !(*d >= 0.0) {
                        return Err(bad(format!("duration {d} s must not be negative")));
                    }
                }
            }
            prepared.pipe_pull.push(pipe);
            prepared.tracking.push(tracking);
        }
        Ok(prepared)
    }

    /// Speed and electrical power of a site move, and of its turning on site.
    fn tracking(&self, m: &SiteMove) -> Result<Tracking, String> {
        let mut t = self.straight_tracking(m)?;
        if !(m.turning >= 0.0 && m.turning.is_finite()) {
            return Err(format!("turning {} rad must be finite and ≥ 0", m.turning));
        }
        if m.turning == 0.0 {
            return Ok(t);
        }
        if !(m.turn_radius > 0.0 && m.turn_radius.is_finite()) {
            return Err(format!("turn radius {} m must be positive", m.turn_radius));
        }
        let arc = m.turning * m.turn_radius;
        let eta = self.traction_efficiency;
        match &m.traction {
            // The given speed and power hold in the turns too.
            Traction::Given { speed, power } => {
                let power = power.max(0.0);
                (t.turn_time, t.turn_power, t.turn_loss) =
                    (arc / speed, power, power / eta - power);
            }
            // A turn from rest at the asked speed, by the undercarriage's dynamic model.
            Traction::Undercarriage {
                vehicle,
                soil,
                asked_speed,
            } => {
                if !(*asked_speed > 0.0 && asked_speed.is_finite()) {
                    return Err("turning on site needs a positive speed".into());
                }
                let manoeuvre = crate::tracks::Manoeuvre {
                    name: "turn on site".into(),
                    command: crate::tracks::Command::Turn {
                        radius: m.turn_radius,
                        speed: *asked_speed,
                    },
                    slope: 0.0,
                    duration: arc / asked_speed + asked_speed / TURN_ACCELERATION,
                    reference_acceleration: TURN_ACCELERATION,
                };
                let run = crate::tracks::simulate(vehicle, soil, &manoeuvre, &Default::default())
                    .map_err(|e| format!("turning on site: {e}"))?;
                if run.distance < 0.9 * arc || run.rolled_back || run.overspeed {
                    return Err(format!(
                        "turning on site: the rig covers {:.1} m of the {arc:.1} m turn of radius \
                         {} m in {:.0} s: its tracks cannot turn it at this radius",
                        run.distance, m.turn_radius, run.duration
                    ));
                }
                let electrical = run.energy_drawn / run.duration;
                (t.turn_time, t.turn_power, t.turn_loss) = (
                    run.duration,
                    electrical * eta,
                    electrical - electrical * eta,
                );
            }
        }
        Ok(t)
    }

    /// Speed and electrical power of a site move's straight run.
    fn straight_tracking(&self, m: &SiteMove) -> Result<Tracking, String> {
        let eta = self.traction_efficiency;
        let none = Tracking {
            speed: 0.0,
            power: 0.0,
            loss: 0.0,
            turn_time: 0.0,
            turn_power: 0.0,
            turn_loss: 0.0,
        };
        match &m.traction {
            Traction::Given { speed, .. } if !(*speed > 0.0 && speed.is_finite()) => {
                Err("tracking needs a positive speed".into())
            }
            _ if m.distance <= 0.0 => Ok(none),
            Traction::Given { speed, power } => {
                let power = power.max(0.0);
                Ok(Tracking {
                    speed: *speed,
                    power,
                    loss: power / eta - power,
                    ..none
                })
            }
            Traction::Undercarriage {
                vehicle,
                soil,
                asked_speed,
            } => {
                // There and back on level ground, halved for one leg.
                let both = crate::tracks::transit(vehicle, soil, 0.0, m.distance, *asked_speed)
                    .map_err(|e| format!("tracking: {e}"))?;
                let duration = 0.5 * both.duration;
                let electrical = 0.5 * both.energy_drawn / duration;
                // The undercarriage model gives the electrical power; the job's traction drive
                // efficiency splits it into the sprockets' share and the drives' loss.
                Ok(Tracking {
                    speed: m.distance / duration,
                    power: electrical * eta,
                    loss: electrical - electrical * eta,
                    ..none
                })
            }
        }
    }

    fn bore_length(&self) -> f64 {
        self.path.length()
    }

    fn rod_length(&self) -> f64 {
        self.string.rods().rod_length
    }

    /// Where a drilling phase starts and ends.
    fn run_of(&self, kind: PhaseKind) -> (f64, f64) {
        if kind.adds_rods() {
            (0.0, self.bore_length())
        } else {
            (self.bore_length(), 0.0)
        }
    }

    fn timer_of(&self, phase: &Phase, activity: Activity, tracking: Option<Tracking>) -> f64 {
        let h = &self.handling;
        match (phase, activity) {
            (Phase::Installation(m) | Phase::Uninstall(m), Activity::Tracking)
                if m.distance > 0.0 =>
            {
                m.distance / tracking.map_or(f64::INFINITY, |t| t.speed)
            }
            (Phase::Installation(_) | Phase::Uninstall(_), Activity::Tracking) => 0.0,
            (Phase::Installation(m) | Phase::Uninstall(m), Activity::Anchoring) => m.anchoring_time,
            (Phase::Installation(_) | Phase::Uninstall(_), Activity::Positioning) => {
                tracking.map_or(0.0, |t| t.turn_time)
            }
            (Phase::ToolChange(d), _) => *d,
            (_, Activity::Handling(HandlingStep::BreakJoint)) => h.break_time,
            (_, Activity::Handling(HandlingStep::MakeJoint)) => h.make_time,
            (_, Activity::Handling(HandlingStep::LoadRod | HandlingStep::UnloadRod)) => {
                h.loader_time
            }
            (_, Activity::Handling(HandlingStep::MastReturn)) => {
                self.rod_length() / h.mast_return_speed
            }
            _ => 0.0,
        }
    }

    /// A drive delivering `mechanical` W: (consumer power, loss), the loss its input
    /// ([`Drive::input_power`]) less its output.
    fn drive(mechanical: f64, drive: &Drive) -> (f64, f64) {
        let p = mechanical.max(0.0);
        (p, drive.input_power(p) - p)
    }

    /// The rigid string's loads with the tool at `tool`: torque & drag with the cut and the
    /// pipe's pull at the tool, the pump's flow and pressure, and the limit they break (of
    /// several, the last checked: cut, rotary, mast, pump).
    fn rigid_loads(&self, prepared: &Prepared, pass: &Pass, phase: usize, tool: f64) -> RigidLoads {
        let toward_rig = !pass.kind.adds_rods();
        let v = if toward_rig {
            pass.advance
        } else {
            -pass.advance
        };
        let omega = pass.rotary_speed;
        let mut stalled = None;
        let specific_energy = self.specific_energy_at(pass, tool);
        let cut = if specific_energy > 0.0 {
            match pass.law.loads(
                pass.tool,
                specific_energy,
                pass.tool_efficiency,
                pass.thrust,
                v,
                omega,
            ) {
                Ok(loads) => Some(loads),
                Err(e) => {
                    stalled = Some(Interruption::CutNotSplit {
                        cause: e.to_string(),
                    });
                    None
                }
            }
        } else {
            None
        };
        let (cut_thrust, cut_torque) = cut.map_or((0.0, 0.0), |c| (c.thrust, c.torque));
        let pulled_in = self.bore_length() - tool;
        let pipe = interpolate(&prepared.pipe_pull[phase], pulled_in);
        // Pilot: weight on bit (compression at the tool); reaming: the reamer pulled into the face.
        let tool_force = if toward_rig {
            cut_thrust + pipe
        } else {
            -cut_thrust
        };
        let input = TorqueDragInput {
            string: prepared.friction,
            axial_speed: v,
            rotary_speed: omega,
            tool_force,
            tool_torque: cut_torque,
        };
        let rig = rig_loads_with_tool_at(&prepared.bore, &input, tool);
        let d = &self.rig;
        let torque_limit = d.rotary.max_output_effort(omega);
        if rig.torque > torque_limit {
            stalled = Some(Interruption::RotaryLimit {
                needed_nm: rig.torque,
                available_nm: torque_limit,
                speed_rpm: to_rpm(omega),
            });
        }
        let force_limit = d.mast.max_output_effort(v.abs());
        if rig.axial_force.abs() > force_limit {
            stalled = Some(Interruption::MastLimit {
                needed_n: rig.axial_force.abs(),
                available_n: force_limit,
                speed_m_per_min: v.abs() * 60.0,
            });
        }
        // Validated in `prepare`.
        let flow = pass.flow().unwrap_or(0.0);
        let pressure = self.pump_pressure(prepared, phase, flow, tool);
        if let Some((limit, ratio)) = d.pump.violation(flow, pressure) {
            stalled = Some(Interruption::PumpLimit {
                limit,
                ratio,
                flow_l_per_min: flow * 6e4,
                pressure_bar: pressure / 1e5,
            });
        }
        RigidLoads {
            v,
            omega,
            rig,
            flow,
            pressure,
            stalled,
            specific_energy,
        }
    }

    /// The pass's SE with the tool at measured length `tool` ([`Pass::specific_energy_at`]).
    fn specific_energy_at(&self, pass: &Pass, tool: f64) -> f64 {
        match pass.strata {
            Some(_) => pass.specific_energy_at(self.path.station_at(tool).z),
            None => pass.specific_energy,
        }
    }

    /// Electrical power of each consumer in a stroke, from the rotary's and the mast's
    /// mechanical power and the pump's duty.
    fn stroke_power(
        &self,
        rotary_power: f64,
        mast_power: f64,
        flow: f64,
        pressure: f64,
    ) -> Consumers {
        let d = &self.rig;
        let (rotary, rotary_loss) = Self::drive(rotary_power, &d.rotary);
        let (mast, mast_loss) = Self::drive(mast_power, &d.mast);
        let (pump, pump_loss) = Self::drive(d.pump.power(flow, pressure), &d.pump_drive);
        Consumers {
            rotary,
            mast,
            pump,
            traction: 0.0,
            auxiliaries: self.auxiliaries,
            drive_losses: rotary_loss + mast_loss + pump_loss,
        }
    }

    /// The rigid string's loads and power with the tool at `tool`.
    fn rigid_stroke(&self, prepared: &Prepared, pass: &Pass, phase: usize, tool: f64) -> Loads {
        let loads = self.rigid_loads(prepared, pass, phase, tool);
        let power = self.stroke_power(
            loads.rig.torque * loads.omega,
            loads.rig.axial_force * loads.v,
            loads.flow,
            loads.pressure,
        );
        Loads { tool, loads, power }
    }

    /// Distance left to the end of the stroke and to the end of the run, m.
    fn stroke_left(&self, pass: &Pass, progress: &Progress) -> (f64, f64) {
        let (_, target) = self.run_of(pass.kind);
        let stroke_left = if pass.kind.adds_rods() {
            self.rod_length() - progress.carriage
        } else {
            progress.carriage
        };
        (stroke_left, (progress.tool - target).abs())
    }

    /// Whether the stroke and the run end once the tool has moved `travel` from `progress`.
    fn stroke_seen(&self, pass: &Pass, progress: &Progress, travel: f64) -> Observation {
        let toward_rig = !pass.kind.adds_rods();
        let (_, target) = self.run_of(pass.kind);
        let tool_next = progress.tool + if toward_rig { -travel } else { travel };
        let carriage_next = progress.carriage + if toward_rig { -travel } else { travel };
        Observation {
            activity_done: (carriage_next - if toward_rig { 0.0 } else { self.rod_length() }).abs()
                < 1e-9,
            tool_at_target: (tool_next - target).abs() < 1e-9,
            ..Default::default()
        }
    }

    /// One drilling step of at most `dt`: loads, powers, and how far the tool went.
    #[allow(clippy::too_many_arguments)]
    fn stroke_step(
        &self,
        prepared: &Prepared,
        pass: &Pass,
        progress: &Progress,
        dt: f64,
        t: f64,
        phase: usize,
        dynamic: Option<&DynamicStroke>,
    ) -> StepResult {
        let (stroke_left, run_left) = self.stroke_left(pass, progress);
        // The dynamic string moves the tool by the distance it simulated (the feed may wait,
        // lag or back off); the rigid one by the commanded advance.
        let asked = match dynamic {
            Some(stroke) => (stroke.distance_at(t + dt) - stroke.distance_at(t)).max(0.0),
            None => pass.advance * dt,
        };
        let travel = asked.min(stroke_left).min(run_left);
        let dt = if travel < asked {
            dt * travel / asked
        } else {
            dt
        };
        let loads = self.rigid_loads(prepared, pass, phase, progress.tool);
        let mut seen = self.stroke_seen(pass, progress, travel);
        seen.stalled = loads.stalled.clone();
        // The dynamic string replaces the rigid one's rotary and mast loads, and its stall the
        // envelope checks (its drives saturate instead of failing).
        // Its speeds too: the rotary's and the tool's, which fall in a stall.
        let (rig_torque, rotary_power, rig_force, mast_power, omega, v) = match dynamic {
            Some(stroke) => {
                let sample = stroke.at(t);
                seen.stalled = stroke.stall(t).or(seen
                    .stalled
                    .filter(|r| matches!(r, Interruption::PumpLimit { .. })));
                // The drives' mean power over the step, from the work the model integrated (a
                // sample at the step's start would alias stick-slip's faster swings).
                let ((r0, m0), (r1, m1)) = (stroke.work_at(t), stroke.work_at(t + dt));
                let (rotary, mast) = if dt > 0.0 {
                    ((r1 - r0) / dt, (m1 - m0) / dt)
                } else {
                    (
                        sample.rotary_power_w,
                        sample.mast_force_n * sample.advance_m_s,
                    )
                };
                (
                    sample.rotary_torque_nm,
                    rotary,
                    sample.mast_force_n,
                    mast,
                    sample.rotary_speed_rad_s,
                    sample.advance_m_s.copysign(loads.v),
                )
            }
            None => (
                loads.rig.torque,
                loads.rig.torque * loads.omega,
                loads.rig.axial_force,
                loads.rig.axial_force * loads.v,
                loads.omega,
                loads.v,
            ),
        };
        let power = self.stroke_power(rotary_power, mast_power, loads.flow, loads.pressure);
        StepResult {
            sample: ProfileStep {
                t,
                dt,
                phase,
                activity: Activity::Stroke,
                tool_position: progress.tool,
                mast_position: progress.carriage,
                axial_speed: v,
                rotary_speed: omega,
                rig_force,
                rig_torque,
                pump_pressure: loads.pressure,
                flow: loads.flow,
                power,
                peak_power: power.total(),
                state_of_charge: None,
            },
            seen,
            travel,
            long: false,
        }
    }

    /// A long step of a quasi-static stroke: about [`STROKE_FRACTION`] of a rod, a whole number
    /// of controller steps (so that controller steps after it fall on the fixed run's times),
    /// cut at the stroke's and the run's end. `None` when it would be no longer than a
    /// controller step; `Err(dt)` when a limit is broken at its start or end: the controller
    /// steps take those `dt` seconds instead, and stop where the limit is met.
    ///
    /// The loads are needed at both ends of the step, for the limits; the previous step's end
    /// is this one's start (kept in `ends`), so a step costs one torque & drag evaluation. The
    /// step's loads and power are the mean of its ends (the trapezoid rule), which gives the
    /// energy to second order in the step, as the midpoint would: for the same evaluations
    /// (the midpoint needs one more per step), half-length trapezoid steps have half the
    /// midpoint's error. The step's peak is the larger end.
    fn long_stroke_step(
        &self,
        prepared: &Prepared,
        pass: &Pass,
        progress: &Progress,
        t: f64,
        phase: usize,
        ends: &mut Option<(usize, Loads)>,
    ) -> Result<Option<StepResult>, f64> {
        let c = self.control_step;
        let steps = (STROKE_FRACTION * self.rod_length() / pass.advance / c).round();
        if !(steps >= 2.0) {
            return Ok(None);
        }
        let (stroke_left, run_left) = self.stroke_left(pass, progress);
        let dt = steps * c;
        let asked = pass.advance * dt;
        let travel = asked.min(stroke_left).min(run_left);
        let dt = if travel < asked {
            dt * travel / asked
        } else {
            dt
        };
        if dt <= c {
            return Ok(None);
        }
        let sign = if pass.kind.adds_rods() { 1.0 } else { -1.0 };
        let start = match ends.take() {
            Some((p, loads)) if p == phase && loads.tool == progress.tool => loads,
            _ => self.rigid_stroke(prepared, pass, phase, progress.tool),
        };
        let end = self.rigid_stroke(prepared, pass, phase, progress.tool + sign * travel);
        // A limit met, a drive that starts or stops delivering (its no-load loss switches), or
        // a stratum's boundary crossed.
        let running = |p: &Consumers| (p.rotary > 0.0, p.mast > 0.0, p.pump > 0.0);
        if start.loads.stalled.is_some()
            || end.loads.stalled.is_some()
            || running(&start.power) != running(&end.power)
            || start.loads.specific_energy != end.loads.specific_energy
        {
            return Err(dt);
        }
        let (a, b) = (&start.loads, &end.loads);
        let mut power = Consumers::default();
        power.add_scaled(&start.power, 0.5);
        power.add_scaled(&end.power, 0.5);
        let sample = ProfileStep {
            t,
            dt,
            phase,
            activity: Activity::Stroke,
            tool_position: progress.tool,
            mast_position: progress.carriage,
            axial_speed: a.v,
            rotary_speed: a.omega,
            rig_force: 0.5 * (a.rig.axial_force + b.rig.axial_force),
            rig_torque: 0.5 * (a.rig.torque + b.rig.torque),
            pump_pressure: 0.5 * (a.pressure + b.pressure),
            flow: a.flow,
            power,
            peak_power: start.power.total().max(end.power.total()),
            state_of_charge: None,
        };
        *ends = Some((phase, end));
        Ok(Some(StepResult {
            sample,
            seen: self.stroke_seen(pass, progress, travel),
            travel,
            long: true,
        }))
    }

    /// One step of a timed activity (everything but a stroke).
    #[allow(clippy::too_many_arguments)]
    fn timed_step(
        &self,
        prepared: &Prepared,
        phase_data: &Phase,
        activity: Activity,
        progress: &Progress,
        dt: f64,
        t: f64,
        phase: usize,
    ) -> StepResult {
        let dt = dt.min(progress.timer);
        let h = &self.handling;
        let d = &self.rig;
        let mut power = Consumers {
            auxiliaries: self.auxiliaries,
            ..Default::default()
        };
        let (mut omega, mut torque, mut force) = (0.0, 0.0, 0.0);
        match activity {
            Activity::Tracking => {
                if let Some(tracking) = prepared.tracking[phase] {
                    power.traction = tracking.power;
                    power.drive_losses = tracking.loss;
                }
            }
            Activity::Positioning => {
                if let Some(tracking) = prepared.tracking[phase] {
                    power.traction = tracking.turn_power;
                    power.drive_losses = tracking.turn_loss;
                }
            }
            Activity::Anchoring => {
                if let Phase::Installation(m) | Phase::Uninstall(m) = phase_data {
                    power.auxiliaries += m.anchoring_power;
                }
            }
            Activity::Setup => power.auxiliaries += h.loader_power,
            Activity::Handling(HandlingStep::BreakJoint | HandlingStep::MakeJoint) => {
                (omega, torque) = (h.joint_speed, h.joint_torque);
                let (p, loss) = Self::drive(torque * omega, &d.rotary);
                power.rotary = p;
                power.drive_losses = loss;
            }
            Activity::Handling(HandlingStep::LoadRod | HandlingStep::UnloadRod) => {
                power.auxiliaries += h.loader_power
            }
            Activity::Handling(HandlingStep::MastReturn) => {
                // The tool stands still; the carriage runs back to the start of the next stroke.
                force = h.carriage_force;
                let (p, loss) = Self::drive(force * h.mast_return_speed, &d.mast);
                power.mast = p;
                power.drive_losses = loss;
            }
            Activity::Stroke => unreachable!("strokes are stepped by stroke_step"),
        }
        StepResult {
            sample: ProfileStep {
                t,
                dt,
                phase,
                activity,
                tool_position: progress.tool,
                mast_position: progress.carriage,
                axial_speed: 0.0,
                rotary_speed: omega,
                rig_force: force,
                rig_torque: torque,
                pump_pressure: 0.0,
                flow: 0.0,
                power,
                peak_power: power.total(),
                state_of_charge: None,
            },
            seen: Observation {
                activity_done: progress.timer - dt <= 1e-9,
                ..Default::default()
            },
            travel: 0.0,
            long: false,
        }
    }

    /// Simulate the job, drawing from `source` when given (a battery: the job ends if it runs
    /// out), else from an unlimited supply.
    pub fn simulate(&self, source: Option<&mut dyn EnergySource>) -> Result<JobResult, Error> {
        self.simulate_observed(source, &mut |_| ControlFlow::Continue(()))
    }

    /// As [`simulate`](Self::simulate), telling `observer` how far the job is at every step (for
    /// a progress bar); the job stops with [`Error::Cancelled`] when it answers `Break`.
    pub fn simulate_observed(
        &self,
        mut source: Option<&mut dyn EnergySource>,
        observer: &mut dyn FnMut(JobProgress) -> ControlFlow<()>,
    ) -> Result<JobResult, Error> {
        let prepared = self.prepare()?;
        let plan: Vec<PhaseKind> = self.phases.iter().map(Phase::kind).collect();
        let mut state = state::start(&plan).ok_or(Error::NoPhases)?;
        let mut samples = Vec::new();
        let mut t = 0.0;
        let mut progress = self.enter(&prepared, state, None);
        let mut rods = vec![0usize; plan.len()];
        let mut dynamic: Option<DynamicStroke> = None;
        let mut strokes: Option<DynamicStrokes> = None;
        // Adaptive stepping: the loads at the end of the last long stroke step, and the time
        // until which controller steps stand in for a long step that was not taken.
        let mut ends: Option<(usize, Loads)> = None;
        let mut fine_until = f64::NEG_INFINITY;
        let ending = loop {
            let phase_data = &self.phases[state.phase];
            let seen = JobProgress {
                phase: state.phase,
                phases: plan.len(),
                phase_fraction: match phase_data {
                    Phase::Drilling(pass) => {
                        let (from, to) = self.run_of(pass.kind);
                        let done = (progress.tool - from) / (to - from);
                        if done.is_finite() {
                            done.clamp(0.0, 1.0)
                        } else {
                            0.0
                        }
                    }
                    _ => 0.0,
                },
                time: t,
            };
            let answer = observer(seen);
            if answer.is_break() {
                return Err(Error::Cancelled { t });
            }
            let anchored = !matches!(state.activity, Activity::Tracking);
            if let (Phase::Drilling(pass), Activity::Stroke) = (phase_data, state.activity)
                && let (StringModel::Dynamic(ds), PhaseKind::Reaming, None) =
                    (&self.string_model, pass.kind, &dynamic)
                && progress.tool >= MIN_DYNAMIC_STRING
            {
                // The observer is asked along the stroke's integration too, so that a stop
                // does not wait for the whole stroke.
                let stroke =
                    self.dynamic_stroke(ds, pass, &progress, t, &mut |_| observer(seen))?;
                strokes
                    .get_or_insert_with(DynamicStrokes::default)
                    .add(stroke.run.stick_slip_severity, progress.tool);
                dynamic = Some(stroke);
            }
            let mut long = None;
            if self.stepping == Stepping::Adaptive
                && dynamic.is_none()
                && t >= fine_until - 1e-6 * self.control_step
            {
                let planned = match (phase_data, state.activity) {
                    (Phase::Drilling(pass), Activity::Stroke) => {
                        self.long_stroke_step(&prepared, pass, &progress, t, state.phase, &mut ends)
                    }
                    (_, activity) => {
                        let whole = self.timed_step(
                            &prepared,
                            phase_data,
                            activity,
                            &progress,
                            progress.timer,
                            t,
                            state.phase,
                        );
                        Ok((whole.sample.dt > self.control_step).then_some(StepResult {
                            long: true,
                            ..whole
                        }))
                    }
                };
                match planned {
                    Ok(Some(mut step)) => {
                        // The source delivers the whole step, or nothing is drawn and the
                        // controller steps take it (the battery empties, or a pack limit is met,
                        // within it).
                        let s = &mut step.sample;
                        let whole = match source.as_deref_mut() {
                            Some(src) => src.draw_whole(s.power.total(), s.dt, anchored).map(Some),
                            None => Some(None),
                        };
                        match whole {
                            Some(soc) => {
                                s.state_of_charge = soc;
                                long = Some(step);
                            }
                            None => fine_until = t + s.dt,
                        }
                    }
                    Ok(None) => {}
                    Err(dt) => fine_until = t + dt,
                }
            }
            let mut step = match (long, phase_data, state.activity) {
                (Some(step), _, _) => step,
                (None, Phase::Drilling(pass), Activity::Stroke) => self.stroke_step(
                    &prepared,
                    pass,
                    &progress,
                    self.control_step,
                    t,
                    state.phase,
                    dynamic.as_ref(),
                ),
                (None, _, activity) => self.timed_step(
                    &prepared,
                    phase_data,
                    activity,
                    &progress,
                    self.control_step,
                    t,
                    state.phase,
                ),
            };
            let dt = step.sample.dt;
            // A step of no length (a phase of zero distance or duration) is skipped: it draws
            // nothing. A step whose load meets a limit is not run: the job ends with that limit
            // before the step's energy is drawn or recorded. A long step has been drawn whole.
            let runs = dt > 0.0 && step.seen.stalled.is_none();
            if let Some(src) = source.as_deref_mut().filter(|_| runs && !step.long) {
                step.sample.state_of_charge = src.draw(step.sample.power.total(), dt, anchored);
                if step.sample.state_of_charge.is_none() {
                    match src.stop() {
                        Some(e) => {
                            step.seen.stalled = Some(Interruption::PackLimit {
                                at_s: e.time,
                                limit: e.limit,
                            })
                        }
                        None => step.seen.battery_empty = true,
                    }
                }
            }
            // Advance what moved.
            if state.activity == Activity::Stroke {
                if let Phase::Drilling(pass) = phase_data {
                    let travel = step.travel;
                    let sign = if pass.kind.adds_rods() { 1.0 } else { -1.0 };
                    progress.tool += sign * travel;
                    progress.carriage += sign * travel;
                    let (_, target) = self.run_of(pass.kind);
                    if step.seen.tool_at_target {
                        progress.tool = target;
                    }
                    if step.seen.activity_done {
                        progress.carriage = if pass.kind.adds_rods() {
                            self.rod_length()
                        } else {
                            0.0
                        };
                    }
                }
            } else {
                progress.timer -= dt;
                if let (Phase::Drilling(pass), Activity::Handling(HandlingStep::MastReturn)) =
                    (phase_data, state.activity)
                {
                    let back = if pass.kind.adds_rods() { -1.0 } else { 1.0 };
                    progress.carriage = (progress.carriage
                        + back * self.handling.mast_return_speed * dt)
                        .clamp(0.0, self.rod_length());
                }
            }
            if runs {
                samples.push(step.sample);
            }
            t += dt;
            match state::next(&plan, state, &step.seen) {
                Transition::Stay if dt <= 0.0 => {
                    return Err(Error::NoProgress {
                        t,
                        activity: state.activity.to_string(),
                    });
                }
                Transition::Stay => {}
                Transition::Go(next) => {
                    dynamic = None;
                    fine_until = f64::NEG_INFINITY;
                    if matches!(next.activity, Activity::Handling(s) if s == HandlingStep::BreakJoint)
                    {
                        rods[state.phase] += 1;
                    }
                    let same_phase = next.phase == state.phase;
                    state = next;
                    progress = self.enter(&prepared, state, same_phase.then_some(progress));
                }
                Transition::Finished => break Ending::Finished,
                Transition::Interrupted(reason) => break Ending::Interrupted(reason),
            }
        };
        let phases = summarise(&samples, &plan, &rods);
        Ok(JobResult {
            plan,
            samples,
            phases,
            ending,
            dynamic_strokes: strokes,
        })
    }

    /// Integrate the torsional string over the stroke that starts now.
    fn dynamic_stroke(
        &self,
        dynamics: &StringDynamics,
        pass: &Pass,
        progress: &Progress,
        t: f64,
        observer: &mut dyn FnMut(f64) -> ControlFlow<()>,
    ) -> Result<DynamicStroke, Error> {
        let bad = |cause: Error| match cause {
            Error::Stopped { .. } => Error::Cancelled { t },
            cause => cause.context(format!("the dynamic string at t = {t:.1} s")),
        };
        let area = pass.tool.area().map_err(&bad)?;
        // A layered ground: the SE where the stroke starts.
        let specific_energy = self.specific_energy_at(pass, progress.tool);
        let w = specific_energy * area * pass.advance / pass.tool_efficiency;
        let mast_cut = pass.thrust * pass.advance;
        let envelope = |d: &Drive, what: &'static str| {
            d.output_envelope()
                .ok_or(bad(Error::NotConstantPower { drive: what }))
        };
        // The feed's wait, and a margin for a mast that lags its reference: the stroke ends when
        // the simulated tool has travelled the stroke (past the run, at its last speed).
        let duration = STROKE_TIME_MARGIN.0
            * (progress.carriage / pass.advance).max(self.control_step)
            + dynamics.feed_delay
            + STROKE_TIME_MARGIN.1;
        let case = crate::torsion::ReamingCase {
            path: self.path.clone(),
            string_length: progress.tool,
            string: self.string.clone(),
            face: pass.tool,
            dynamics: *dynamics,
            specific_energy,
            efficiency: pass.tool_efficiency,
            law: pass.law,
            k_power: if w > mast_cut {
                mast_cut / (w - mast_cut)
            } else {
                0.0
            },
            advance: pass.advance,
            rotary_speed: pass.rotary_speed,
            rotary: envelope(&self.rig.rotary, "rotary")?,
            mast: envelope(&self.rig.mast, "mast")?,
            duration,
            output_interval: self.control_step.min(duration),
        };
        let run = crate::torsion::simulate_observed(&case.input().map_err(bad)?, observer)
            .map_err(bad)?;
        if run.samples.is_empty() {
            return Err(bad(Error::Solver {
                time: 0.0,
                cause: "the torsion model returned no samples".into(),
            }));
        }
        Ok(DynamicStroke { start: t, run })
    }

    /// The progress at the start of an activity (carrying the tool and carriage within a phase).
    fn enter(&self, prepared: &Prepared, state: State, within: Option<Progress>) -> Progress {
        let phase = &self.phases[state.phase];
        let timer = self.timer_of(phase, state.activity, prepared.tracking[state.phase]);
        let stroke_start = |p: &Pass| {
            if p.kind.adds_rods() {
                0.0
            } else {
                self.rod_length()
            }
        };
        match (within, phase) {
            (Some(p), Phase::Drilling(pass)) if state.activity == Activity::Stroke => Progress {
                timer,
                carriage: stroke_start(pass),
                ..p
            },
            (Some(p), _) => Progress { timer, ..p },
            (None, Phase::Drilling(pass)) => Progress {
                timer,
                tool: self.run_of(pass.kind).0,
                carriage: if pass.kind.adds_rods() {
                    0.0
                } else {
                    self.rod_length()
                },
            },
            (None, _) => Progress {
                timer,
                tool: 0.0,
                carriage: 0.0,
            },
        }
    }
}

pub mod returns;

#[cfg(test)]
mod tests;
