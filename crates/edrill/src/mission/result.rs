//! What a job gives back: its power per step, its phases' energies and powers (the paper's
//! Table III read as mean and peak power), how it ended, and its power as the battery's
//! samples.

use super::state::{Activity, Interruption, PhaseKind};
use crate::rig::Rig;
use serde::Serialize;

/// Power (W) or energy (J, or kWh where a field's name says so) of each consumer.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Consumers {
    /// The rotary's mechanical output.
    pub rotary: f64,
    /// The mast's mechanical output.
    pub mast: f64,
    /// The pump's hydraulic shaft power.
    pub pump: f64,
    /// The tracks.
    pub traction: f64,
    /// Always-on loads, the rod loader, anchoring.
    pub auxiliaries: f64,
    /// Losses of every drive.
    pub drive_losses: f64,
}

impl Consumers {
    /// Each consumer with its name, in the order tables list them.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("rotary", self.rotary),
            ("mast", self.mast),
            ("pump", self.pump),
            ("traction", self.traction),
            ("auxiliaries", self.auxiliaries),
            ("drive losses", self.drive_losses),
        ]
    }

    /// Every consumer times `factor` (a change of unit).
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            rotary: self.rotary * factor,
            mast: self.mast * factor,
            pump: self.pump * factor,
            traction: self.traction * factor,
            auxiliaries: self.auxiliaries * factor,
            drive_losses: self.drive_losses * factor,
        }
    }

    /// Sum of the consumers: the electrical draw.
    pub fn total(&self) -> f64 {
        self.rotary + self.mast + self.pump + self.traction + self.auxiliaries + self.drive_losses
    }

    /// Electrical input of the rotary, mast and pump drives for these outputs, W: each output
    /// through its drive ([`crate::rig::Drive::input_power`]: over `η_gb·η_m`, plus the no-load
    /// loss; the pump's output is over `η_pump` already), as the job draws it; with the
    /// traction, the auxiliaries and the traction drive's loss they make up
    /// [`Consumers::total`].
    pub fn drive_inputs(&self, rig: &Rig) -> DriveInputs {
        DriveInputs {
            rotary: rig.rotary.input_power(self.rotary),
            mast: rig.mast.input_power(self.mast),
            pump: rig.pump_drive.input_power(self.pump),
        }
    }

    pub(super) fn add_scaled(&mut self, other: &Consumers, k: f64) {
        self.rotary += k * other.rotary;
        self.mast += k * other.mast;
        self.pump += k * other.pump;
        self.traction += k * other.traction;
        self.auxiliaries += k * other.auxiliaries;
        self.drive_losses += k * other.drive_losses;
    }
}

/// The electrical input of the drives a rig's inverters log, W.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DriveInputs {
    /// The rotary drive's.
    pub rotary: f64,
    /// The mast drive's.
    pub mast: f64,
    /// The pump drive's.
    pub pump: f64,
}

/// One step of the power profile; the power holds over `[t, t + dt)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ProfileStep {
    /// Start of the step, s.
    pub t: f64,
    /// Length of the step, s.
    pub dt: f64,
    /// Index of the phase in the plan.
    pub phase: usize,
    /// What the rig does.
    pub activity: Activity,
    /// Tool position from the entry, m.
    pub tool_position: f64,
    /// Carriage position along the mast from its back end, m.
    pub mast_position: f64,
    /// Tool speed, m/s (positive toward the rig): the pass's advance, or on the dynamic string
    /// the tool's own.
    pub axial_speed: f64,
    /// Rotary speed, rad/s: the pass's, or on the dynamic string the rotary's own (it slows
    /// into a stall).
    pub rotary_speed: f64,
    /// Axial force at the rig, N (tension positive).
    pub rig_force: f64,
    /// Torque at the rig, N·m.
    pub rig_torque: f64,
    /// Pump pressure, Pa.
    pub pump_pressure: f64,
    /// Pump flow, m³/s.
    pub flow: f64,
    /// Power of each consumer, W. For a long step of a stroke, this and the loads above are
    /// the mean of the step's ends (the positions are at its start).
    pub power: Consumers,
    /// Highest electrical power within the step, W: the larger of the two ends of a long
    /// stroke step; the step's power otherwise.
    pub peak_power: f64,
    /// State of charge after the step, when a battery is simulated.
    pub state_of_charge: Option<f64>,
}

/// Energy and power of one phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PhaseSummary {
    /// Index of the phase in the plan.
    pub phase: usize,
    /// The phase's kind.
    pub kind: PhaseKind,
    /// Start, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Energy drawn, J.
    pub energy: f64,
    /// Mean power, W.
    pub mean_power: f64,
    /// Peak power, W.
    pub peak_power: f64,
    /// Energy drawn in the phase's busiest hour (the most in any 60 min window), J; `None` for a
    /// phase shorter than an hour. Table III's second column is a peak power, not this.
    pub busiest_hour_energy: Option<f64>,
    /// Energy of each consumer, J.
    pub energy_by_consumer: Consumers,
    /// Rods added or removed.
    pub rods_handled: usize,
}

/// One row of the paper's Table III, W. Its first column, "hourly energy demand", is the phase's
/// mean power; its second, "max hourly power demand", a peak power (both printed in kWh; the
/// paper's text gives the job's "mean power demand of about 20-25 kW with instantaneous peaks of
/// no more than 40-50 kW", so the second column is read as kW).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableIiiRow {
    /// The phase.
    pub kind: PhaseKind,
    /// Its mean power, W.
    pub mean_power: f64,
    /// Its peak power, W.
    pub peak_power: f64,
}

impl TableIiiRow {
    /// The paper's row a phase is compared with (section 4.3, Table III). A trip-in has no row
    /// of its own: it is compared within the pullback's, since the paper's five working phases
    /// must take the string to the exit for the pullback somewhere, and the pullback is where
    /// (see [`TableIiiComparison`]).
    pub const fn of(kind: PhaseKind) -> Self {
        let (kind, mean_kw, peak_kw) = match kind {
            PhaseKind::Installation => (kind, 5.0, 10.0),
            PhaseKind::PilotBore => (kind, 10.0, 20.0),
            PhaseKind::Reaming => (kind, 20.0, 32.0),
            PhaseKind::TripIn | PhaseKind::Pullback => (PhaseKind::Pullback, 5.0, 20.0),
            PhaseKind::Uninstall => (kind, 5.0, 10.0),
            PhaseKind::ToolChange => (kind, 0.0, 2.0),
        };
        Self {
            kind,
            mean_power: mean_kw * 1e3,
            peak_power: peak_kw * 1e3,
        }
    }
}

/// The job against one row of Table III: the phases the row covers taken together (every ream,
/// every tool change, a trip-in with the pullback), their mean power (energy over time) and
/// their peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableIiiComparison {
    /// The paper's row.
    pub paper: TableIiiRow,
    /// Time of the job's phases of the row, s.
    pub duration: f64,
    /// Their energy over their time, W.
    pub mean_power: f64,
    /// Their highest power, W.
    pub peak_power: f64,
}

impl TableIiiComparison {
    /// One comparison per row of Table III the job's phases cover, in the order of their first
    /// phase.
    pub fn of(phases: &[PhaseSummary]) -> Vec<Self> {
        let mut rows: Vec<(Self, f64)> = Vec::new();
        for p in phases {
            let paper = TableIiiRow::of(p.kind);
            let at = match rows.iter().position(|(r, _)| r.paper.kind == paper.kind) {
                Some(at) => at,
                None => {
                    rows.push((
                        Self {
                            paper,
                            duration: 0.0,
                            mean_power: 0.0,
                            peak_power: 0.0,
                        },
                        0.0,
                    ));
                    rows.len() - 1
                }
            };
            let (row, energy) = &mut rows[at];
            row.duration += p.duration;
            *energy += p.energy;
            row.peak_power = row.peak_power.max(p.peak_power);
        }
        rows.into_iter()
            .map(|(mut row, energy)| {
                if row.duration > 0.0 {
                    row.mean_power = energy / row.duration;
                }
                row
            })
            .collect()
    }
}

/// How the job ended. JSON: `{"status": "finished"}` or `{"status": "interrupted",
/// "reason": {"kind": …, "message": …, and the figures}}`.
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    /// Every phase done.
    Finished,
    /// Stopped, and why.
    Interrupted(Interruption),
}

impl Serialize for Ending {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(None)?;
        match self {
            Ending::Finished => map.serialize_entry("status", "finished")?,
            Ending::Interrupted(why) => {
                map.serialize_entry("status", "interrupted")?;
                map.serialize_entry(
                    "reason",
                    &Reason {
                        why,
                        message: why.to_string(),
                    },
                )?;
            }
        }
        map.end()
    }
}

#[cfg(feature = "schema")]
impl schemars::JsonSchema for Ending {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Ending".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let reason = generator.subschema_for::<Reason<'static>>();
        schemars::json_schema!({
            "description": "How the job ended: finished, or interrupted with its reason.",
            "oneOf": [
                {
                    "type": "object",
                    "properties": { "status": { "const": "finished" } },
                    "required": ["status"],
                    "additionalProperties": false
                },
                {
                    "type": "object",
                    "properties": { "status": { "const": "interrupted" }, "reason": reason },
                    "required": ["status", "reason"],
                    "additionalProperties": false
                }
            ]
        })
    }
}

/// An interruption with its sentence, for JSON.
#[derive(Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
struct Reason<'a> {
    #[serde(flatten)]
    why: &'a Interruption,
    /// The interruption in words.
    message: String,
}

/// The simulated job.
#[derive(Debug, Clone, PartialEq)]
pub struct JobResult {
    /// The phases planned, in order; `ProfileStep::phase` indexes it.
    pub plan: Vec<PhaseKind>,
    /// The power profile, step by step (with the state of charge on a battery).
    pub samples: Vec<ProfileStep>,
    /// Energy and power per phase.
    pub phases: Vec<PhaseSummary>,
    /// How the job ended.
    pub ending: Ending,
    /// What the dynamic string found over its strokes (`None`: the quasi-static string).
    pub dynamic_strokes: Option<DynamicStrokes>,
}

/// Stick-slip severity from which a stroke counts as oscillating (the tool's speed swings by
/// half the rotary's either side).
pub const OSCILLATING_SEVERITY: f64 = 0.5;

/// The torsional behaviour of a job's dynamic strokes.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DynamicStrokes {
    /// Strokes the torsion model integrated.
    pub strokes: usize,
    /// Strokes whose stick-slip severity reached [`OSCILLATING_SEVERITY`].
    pub oscillating: usize,
    /// Highest stick-slip severity over the strokes ([`crate::torsion::TorsionRun`]).
    pub worst_severity: f64,
    /// String in the hole at that stroke, m.
    pub worst_at_m: f64,
}

impl DynamicStrokes {
    pub(super) fn add(&mut self, severity: f64, string_length: f64) {
        self.strokes += 1;
        if severity >= OSCILLATING_SEVERITY {
            self.oscillating += 1;
        }
        if severity > self.worst_severity {
            self.worst_severity = severity;
            self.worst_at_m = string_length;
        }
    }
}

impl JobResult {
    /// Duration of the job, s.
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t + s.dt)
    }
    /// Energy drawn, J.
    pub fn energy(&self) -> f64 {
        self.phases.iter().map(|p| p.energy).sum()
    }
    /// Mean power over the job, W (0 for an empty job).
    pub fn mean_power(&self) -> f64 {
        let duration = self.duration();
        if duration > 0.0 {
            self.energy() / duration
        } else {
            0.0
        }
    }
    /// Peak power, W.
    pub fn peak_power(&self) -> f64 {
        self.phases.iter().map(|p| p.peak_power).fold(0.0, f64::max)
    }
    /// Energy of each consumer over the job, J.
    pub fn energy_by_consumer(&self) -> Consumers {
        let mut c = Consumers::default();
        for p in &self.phases {
            c.add_scaled(&p.energy_by_consumer, 1.0);
        }
        c
    }
    /// State of charge at the end, when the job ran on a battery.
    pub fn final_state_of_charge(&self) -> Option<f64> {
        self.samples.last().and_then(|s| s.state_of_charge)
    }
    /// Lowest state of charge, when the job ran on a battery.
    pub fn lowest_state_of_charge(&self) -> Option<f64> {
        self.samples
            .iter()
            .filter_map(|s| s.state_of_charge)
            .reduce(f64::min)
    }
    /// The job's power as the battery model's samples, each step's power held over it: a
    /// sample at each step's start, one more [`HOLD_RAMP`] before its end when the step is
    /// longer than twice that, and the last step's at the end. The trapezoids between them
    /// ramp to the next step's power over the last [`HOLD_RAMP`] of a step, or over a whole
    /// step no longer than twice that. The floating charge is available except while tracking.
    pub fn power_samples(&self) -> Vec<crate::battery::PowerSample> {
        let sample = |time: f64, s: &ProfileStep| crate::battery::PowerSample {
            time,
            load: s.power.total(),
            anchored: s.activity != Activity::Tracking,
        };
        let mut out = Vec::with_capacity(self.samples.len() + 1);
        for s in &self.samples {
            out.push(sample(s.t, s));
            if s.dt > 2.0 * HOLD_RAMP {
                out.push(sample(s.t + s.dt - HOLD_RAMP, s));
            }
        }
        if let Some(last) = self.samples.last() {
            out.push(sample(last.t + last.dt, last));
        }
        out
    }
}

/// How long before the end of a long step [`JobResult::power_samples`] holds its power, s.
pub const HOLD_RAMP: f64 = 1.0;

/// Energy, mean and peak power and the busiest hour per phase, from the samples.
pub(super) fn summarise(
    samples: &[ProfileStep],
    plan: &[PhaseKind],
    rods: &[usize],
) -> Vec<PhaseSummary> {
    let mut out: Vec<PhaseSummary> = Vec::new();
    let mut i = 0;
    while i < samples.len() {
        let phase = samples[i].phase;
        let j = i + samples[i..]
            .iter()
            .position(|s| s.phase != phase)
            .unwrap_or(samples.len() - i);
        let run = &samples[i..j];
        let start = run[0].t;
        let duration: f64 = run.iter().map(|s| s.dt).sum();
        let mut by = Consumers::default();
        for s in run {
            by.add_scaled(&s.power, s.dt);
        }
        let energy = by.total();
        out.push(PhaseSummary {
            phase,
            kind: plan[phase],
            start,
            duration,
            energy,
            mean_power: if duration > 0.0 {
                energy / duration
            } else {
                0.0
            },
            peak_power: run.iter().map(|s| s.peak_power).fold(0.0, f64::max),
            busiest_hour_energy: max_window_energy(run, 3600.0),
            energy_by_consumer: by,
            rods_handled: rods[phase],
        });
        i = j;
    }
    out
}

/// Largest energy drawn in any window of `window` seconds of a run of contiguous steps, the
/// power constant over each step; `None` when the run is shorter than the window. A window's
/// energy is piecewise linear in its start, with a break wherever one of its edges crosses a
/// step boundary, so the largest is found with an edge on a boundary: windows starting at each
/// boundary and windows ending at each, swept with two pointers.
pub(super) fn max_window_energy(run: &[ProfileStep], window: f64) -> Option<f64> {
    let last = run.last()?;
    // Boundaries b[k] (b[n]: the run's end) and the energy drawn before each, e[k].
    let n = run.len();
    let mut b: Vec<f64> = run.iter().map(|s| s.t).collect();
    b.push(last.t + last.dt);
    let mut e = Vec::with_capacity(n + 1);
    e.push(0.0);
    for s in run {
        e.push(e[e.len() - 1] + s.power.total() * s.dt);
    }
    let span = b[n] - b[0];
    if span < window * (1.0 - 1e-12) {
        return None;
    }
    if span <= window * (1.0 + 1e-12) {
        return Some(e[n]);
    }
    // Energy drawn before time x, with `k` the step x lies in (moved forward as x grows).
    let before = |x: f64, k: &mut usize| {
        while *k + 1 < n && b[*k + 1] <= x {
            *k += 1;
        }
        e[*k] + run[*k].power.total() * (x - b[*k]).clamp(0.0, run[*k].dt)
    };
    let mut best = 0.0f64;
    let (mut k, mut j) = (0, 0);
    for i in 0..=n {
        // Starting at b[i], and ending at b[i].
        if b[i] + window <= b[n] {
            best = best.max(before(b[i] + window, &mut k) - e[i]);
        }
        if b[i] - window >= b[0] {
            best = best.max(e[i] - before(b[i] - window, &mut j));
        }
    }
    Some(best)
}
