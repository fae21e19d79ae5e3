//! Time integration of the chain with its drives, wall friction and tool (see the module doc).
//!
//! Its length (about 1 300 lines) is one right-hand side: the drives, the wall, the tool and
//! the axial chain share the state layout and the scratch of one evaluation, and split apart
//! they would pass that state through a dozen signatures.

use super::chain::{Chain, check_finite, check_non_negative, check_positive};
use super::mud::BinghamMud;
use super::wall_table::WallTable;
use crate::Error;
use crate::bore::Station;
use crate::cutting::{BitRock, CuttingLaw, ToolFace, drilling_power, split_at_k_power};
use crate::friction::laws::{Contact, FrictionLaw};
use crate::friction::{StringFriction, StringGeometry, TorqueDragInput, torque_drag};
use crate::ode;
use crate::rig::RatedCurve;
use std::ops::ControlFlow;

/// The string's contact with the bore wall (soft-string torque & drag).
#[derive(Debug, Clone, PartialEq)]
pub struct WallContact {
    /// Stations rig (s = 0) to tool; the last one is at the tool.
    pub stations: Vec<Station>,
    /// The string's weight and wall friction.
    pub string: StringFriction,
    /// `v_ε`, m/s: regularises the split of slip between rotation and sliding at rest.
    pub slip_band_speed: f64,
}

/// The cutting model at the tool (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuttingLoad {
    /// The tool face (pilot or reamer), for the face area `A`.
    pub face: ToolFace,
    /// Specific energy SE, Pa (J/m³).
    pub specific_energy: f64,
    /// Tool efficiency η.
    pub efficiency: f64,
    /// Teale split `k_power = W_md/W_rd` at the nominal point.
    pub k_power: f64,
    /// Nominal advance `v₀`, m/s (toward the rig).
    pub nominal_advance: f64,
    /// Nominal rotary speed `ω₀`, rad/s.
    pub nominal_speed: f64,
    /// `ω_ε`, rad/s: keeps the depth of cut finite at rest.
    pub speed_floor: f64,
    /// [`CuttingLaw::Paper`]: the linear law scaled from the nominal Teale split; the bit–rock
    /// law: thrust and torque from the depth of cut (`k_power` is then not used).
    pub law: CuttingLaw,
}

impl CuttingLoad {
    /// `(T₀, P₀)`: torque (N·m) and thrust (N) at the nominal point: the Teale split at
    /// `k_power` for the paper's law, the law's own loads for the bit–rock law.
    pub fn nominal_loads(&self) -> Result<(f64, f64), Error> {
        Ok(match self.prepare()?.law {
            PreparedLaw::Linear { torque, thrust } => (torque, thrust),
            PreparedLaw::BitRock(law) => {
                let depth = std::f64::consts::TAU * self.nominal_advance / self.nominal_speed;
                let l = law.imposed_loads(depth);
                (l.torque, l.thrust)
            }
        })
    }

    /// Depth of cut relative to the nominal one, `b = (v⁺/v₀)(ω₀/√(ω² + ω_ε²))`.
    pub fn bite(&self, advance: f64, omega: f64) -> f64 {
        advance.max(0.0) / self.nominal_advance * self.nominal_speed / omega.hypot(self.speed_floor)
    }

    /// The law ready for a right-hand side: validated once, then evaluated without error.
    pub(super) fn prepare(&self) -> Result<PreparedCut, Error> {
        let law = match self.law {
            CuttingLaw::Paper => {
                let area = self.face.area()?;
                let w = drilling_power(
                    self.specific_energy,
                    area,
                    self.nominal_advance,
                    self.efficiency,
                )?;
                let split =
                    split_at_k_power(w, self.k_power, self.nominal_advance, self.nominal_speed)?;
                PreparedLaw::Linear {
                    torque: split.torque,
                    thrust: split.thrust,
                }
            }
            CuttingLaw::BitRock(contact) => PreparedLaw::BitRock(BitRock::new(
                self.face,
                contact.params(self.specific_energy, self.efficiency),
            )?),
        };
        Ok(PreparedCut { load: *self, law })
    }
}

/// A [`CuttingLoad`] ready to evaluate.
#[derive(Debug, Clone, Copy)]
pub(super) struct PreparedCut {
    load: CuttingLoad,
    law: PreparedLaw,
}

#[derive(Debug, Clone, Copy)]
enum PreparedLaw {
    /// `P = P₀ b`, `T = T₀ b`.
    Linear { torque: f64, thrust: f64 },
    /// The bit–rock law at the imposed depth of cut.
    BitRock(BitRock),
}

impl PreparedCut {
    /// `(P, T)`: face thrust (N) and tool torque capacity (N·m) at the tool's advance `v` (m/s
    /// toward the rig) and speed `ω` (rad/s), with the depth of cut `2π v⁺/√(ω² + ω_ε²)`.
    pub(super) fn loads(&self, advance: f64, omega: f64) -> (f64, f64) {
        let c = &self.load;
        match &self.law {
            PreparedLaw::Linear { torque, thrust } => {
                let bite = c.bite(advance, omega);
                (thrust * bite, torque * bite)
            }
            PreparedLaw::BitRock(law) => {
                let depth = std::f64::consts::TAU * advance.max(0.0) / omega.hypot(c.speed_floor);
                let l = law.imposed_loads(depth);
                (l.thrust, l.torque)
            }
        }
    }

    /// A thrust scale for the wall table, N: the nominal thrust, or the cutters' full-exposure
    /// thrust under the bit–rock law.
    pub(super) fn thrust_scale(&self) -> f64 {
        match &self.law {
            PreparedLaw::Linear { thrust, .. } => *thrust,
            PreparedLaw::BitRock(law) => law.max_cutting_thrust(),
        }
    }
}

/// What resists at the tool.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ToolLoad {
    /// A constant kinetic capacity, N·m (a test load; static part from the friction law).
    Friction {
        /// Kinetic torque capacity `T_c` of the tool contact, N·m.
        kinetic_torque: f64,
    },
    /// The Detournay-type cutting load (`P = P₀b`, `T = T₀b`, see the module doc).
    Cutting(CuttingLoad),
}

/// Rotary motor under a PI speed controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotaryMotor {
    /// Torque-speed envelope at the output.
    pub envelope: RatedCurve,
    /// Rotor and gearbox inertia at the output, kg·m².
    pub inertia: f64,
    /// Speed reference, rad/s.
    pub speed_reference: f64,
    /// The reference rises smoothly from 0 over this time, s.
    pub ramp_time: f64,
    /// `K_p`, N·m·s/rad.
    pub proportional_gain: f64,
    /// `K_i`, N·m/rad.
    pub integral_gain: f64,
    /// Anti-windup back-calculation time `T_t`, s.
    pub tracking_time: f64,
}

/// How node 0 is driven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RotaryDrive {
    /// A rotary motor with its envelope and inertia under a PI speed controller.
    Motor(RotaryMotor),
    /// Node 0 turns at this speed whatever the load, rad/s (an ideal top drive).
    PrescribedSpeed {
        /// Speed of node 0, rad/s.
        speed: f64,
    },
    /// A torque applied on node 0 from outside: a motor and its controller modelled elsewhere
    /// (a co-simulation), applied as given, with no envelope.
    Torque(AppliedTorque),
}

/// A torque applied on the rotary from outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedTorque {
    /// Rotor and gearbox inertia at the output, kg·m².
    pub inertia: f64,
    /// Drive torque at the output, N·m.
    pub torque: f64,
}

/// The mast: an axial speed-controlled drive with a force envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mast {
    /// Force-speed envelope.
    pub envelope: RatedCurve,
    /// Carriage plus string mass, kg.
    pub moving_mass: f64,
    /// Commanded advance, m/s (positive toward the rig: reaming).
    pub advance_reference: f64,
    /// Time the feed waits before its ramp starts (the rotary turns off bottom first), s.
    pub start_time: f64,
    /// s.
    pub ramp_time: f64,
    /// N·s/m.
    pub proportional_gain: f64,
    /// N/m.
    pub integral_gain: f64,
    /// s.
    pub tracking_time: f64,
    /// Automatic feed back-off (anti-stall), `None`: the paper's mast, which holds its speed.
    pub back_off: Option<FeedBackOff>,
}

/// Automatic feed back-off, the driller's anti-stall: the mast's speed reference is scaled by a
/// feed factor `φ`, `φ̇ = (φ* − φ)/τ`, with `φ* = 1 − (1 + r) max(e_T, e_ω)` where
/// `e_T = clamp((T/T_max(ω) − a_T)/(1 − a_T), 0, 1)` measures how near the rotary torque is to its
/// envelope and `e_ω = clamp((a_ω − ω_tool/ω_ref)/a_ω, 0, 1)` how far the tool has slowed. At
/// full alarm the mast reverses at `r` times the advance reference, lifting the tool off the face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedBackOff {
    /// `a_T`: fraction of the rotary's torque limit where the back-off starts (0-1).
    pub torque_fraction: f64,
    /// `a_ω`: fraction of the rotary speed reference below which the tool counts as slowing (0-1).
    pub speed_fraction: f64,
    /// `τ`, s.
    pub time_constant: f64,
    /// `r`: largest reverse feed as a fraction of the advance reference (≥ 0).
    pub max_reverse: f64,
}

impl FeedBackOff {
    /// Back off from 85 % of the torque limit or 70 % of the speed, over 0.5 s, reversing up to
    /// half the advance reference (stated choices).
    pub fn reference() -> Self {
        Self {
            torque_fraction: 0.85,
            speed_fraction: 0.7,
            time_constant: 0.5,
            max_reverse: 0.5,
        }
    }
}

/// Axial motion of the string.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxialDrive {
    /// The string does not move axially.
    Still,
    /// The mast drives the string axially under a PI speed controller.
    Mast(Mast),
    /// A force applied on the carriage from outside (a co-simulated mast drive), as given,
    /// with no envelope.
    Force(AppliedForce),
}

/// A force applied on the carriage from outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedForce {
    /// Carriage plus string mass, kg (the carriage alone with an axial chain), as [`Mast`]'s.
    pub moving_mass: f64,
    /// Force toward the rig (pulling), N.
    pub force: f64,
}

/// Everything a torsion run needs (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionInput {
    /// The lumped torsional chain: node inertias, springs and dampers.
    pub chain: Chain,
    /// The wall contact; `None`: no wall friction (a string turning in free space).
    pub wall: Option<WallContact>,
    /// What the tool resists with: a friction capacity or the cutting model.
    pub tool: ToolLoad,
    /// How node 0 (the rotary) is driven.
    pub rotary: RotaryDrive,
    /// How the string moves axially: held still or driven by the mast.
    pub axial: AxialDrive,
    /// Law for every contact (wall and tool).
    pub law: FrictionLaw,
    /// The string's axial chain (node masses kg, springs `n E A/L` N/m, dampers N·s/m), node 0
    /// at the rig; the mast's `moving_mass` is then the carriage alone. `None`: the string is
    /// axially rigid and moves with the carriage (its mass then belongs in `moving_mass`).
    pub axial_chain: Option<Chain>,
    /// Viscous torque of the mud on the rotating string (needs `wall` for the node lengths).
    pub mud: Option<BinghamMud>,
    /// Simulated time, s.
    pub duration: f64,
    /// Time between output samples, s.
    pub output_interval: f64,
    /// Relative tolerance of the solver (absolute ones follow from it and the state's scales).
    pub relative_tolerance: f64,
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TorsionSample {
    /// Simulated time, s.
    pub time_s: f64,
    /// Node 0 speed, rad/s.
    pub rotary_speed_rad_s: f64,
    /// Tool node speed, rad/s.
    pub tool_speed_rad_s: f64,
    /// θ_0 − θ_tool, rad.
    pub windup_rad: f64,
    /// Drive torque at node 0, N·m.
    pub rotary_torque_nm: f64,
    /// Drive power at node 0 `T·ω`, W.
    pub rotary_power_w: f64,
    /// Advance speed, m/s (toward the rig).
    pub advance_m_s: f64,
    /// Distance advanced, m.
    pub advance_distance_m: f64,
    /// Mast force, N.
    pub mast_force_n: f64,
    /// Face thrust at the tool, N.
    pub thrust_n: f64,
    /// Torque the tool's contact resists with, N·m.
    pub tool_torque_nm: f64,
    /// Sum of the wall friction torques, N·m.
    pub wall_torque_nm: f64,
    /// Work the rotary has done since the run's start, `∫T·ω dt`, J (integrated with the state).
    pub rotary_work_j: f64,
    /// Work the mast has done since the run's start, `∫F·v dt`, J.
    pub mast_work_j: f64,
}

/// Energy integrals over the run, J.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Energies {
    /// Work of the rotary drive on node 0, `∫T·ω₀ dt`, J.
    pub rotary_drive: f64,
    /// Work of the mast on the string, `∫F·v dt`, J.
    pub mast_drive: f64,
    /// Energy lost to wall friction torque, J.
    pub wall_friction: f64,
    /// Energy lost to axial wall drag, J.
    pub axial_drag: f64,
    /// Energy lost in the chain's dampers (torsional and axial), J.
    pub damping: f64,
    /// Work of the tool's cut and contact, J.
    pub cutting: f64,
    /// Work against the string's weight along the path, J.
    pub gravity: f64,
    /// Viscous work of the mud on the rotating string.
    pub mud: f64,
    /// Kinetic energy at the end minus at the start.
    pub kinetic_change: f64,
    /// Elastic energy at the end minus at the start.
    pub elastic_change: f64,
}

impl Energies {
    /// Drive energy minus everything it went into, J (zero up to the solver tolerance).
    pub fn imbalance(&self) -> f64 {
        self.rotary_drive + self.mast_drive
            - (self.wall_friction
                + self.axial_drag
                + self.damping
                + self.cutting
                + self.gravity
                + self.mud
                + self.kinetic_change
                + self.elastic_change)
    }
}

/// A finished run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TorsionRun {
    /// Natural frequencies fixed at the rotary, Hz, lowest first.
    pub natural_frequencies_hz: Vec<f64>,
    /// Tool and advance both below 2 % of their references from `time_to_stall_s` to the end,
    /// for at least two output intervals and 5 % of the run.
    pub stalled: bool,
    /// Time from which the run stays stalled to the end, s (`None`: not stalled at the end).
    pub time_to_stall_s: Option<f64>,
    /// Largest |θ_0 − θ_tool| over the output samples, rad.
    pub max_windup_rad: f64,
    /// Stick-slip severity of the tool over the second half of the run,
    /// `(ω_max − ω_min)/(2 ω̄)` with `ω̄` the mean rotary speed: 0 for steady rotation, about 1 once the tool stops in each
    /// cycle (stick-slip); 0 for a stalled run or one whose tool does not turn.
    pub stick_slip_severity: f64,
    /// Mean rotary drive power over the run (energy ÷ duration), W.
    pub mean_rotary_power_w: f64,
    /// Energy integrals over the run, for the balance check.
    pub energies: Energies,
    /// Accepted solver steps.
    pub steps: usize,
    /// Output samples at t = 0 and every `output_interval` up to the duration.
    pub samples: Vec<TorsionSample>,
}

/// Step budget of one run; a run that needs more is reported as a solver failure. A stroke of
/// ten minutes in full stick-slip needs about 2.5 million.
pub const MAX_STEPS: usize = 6_000_000;

/// Fraction of the reference speeds below which a tool counts as stalled.
pub const STALL_FRACTION: f64 = 0.02;

pub(super) struct Layout {
    pub(super) n: usize,
    pub(super) bristles: bool,
    /// The string has axial degrees of freedom (node speeds 1..=n and element stretches).
    pub(super) axial: bool,
}

impl Layout {
    pub(super) fn omega(&self, i: usize) -> usize {
        i
    }
    pub(super) fn twist(&self, i: usize) -> usize {
        self.n + 1 + i
    }
    pub(super) fn bristle(&self, i: usize) -> usize {
        2 * self.n + 1 + i
    }
    fn base(&self) -> usize {
        2 * self.n + 1 + if self.bristles { self.n + 1 } else { 0 }
    }
    pub(super) fn rotary_integral(&self) -> usize {
        self.base()
    }
    pub(super) fn advance(&self) -> usize {
        self.base() + 1
    }
    pub(super) fn position(&self) -> usize {
        self.base() + 2
    }
    pub(super) fn mast_integral(&self) -> usize {
        self.base() + 3
    }
    fn energy(&self, k: usize) -> usize {
        self.base() + 4 + k
    }
    fn rigid_len(&self) -> usize {
        self.base() + 4 + ENERGY_TERMS
    }
    /// Axial speed of node i toward the rig, m/s (node 0 is the carriage: `advance`).
    pub(super) fn axial_speed(&self, i: usize) -> usize {
        if i == 0 {
            self.advance()
        } else {
            self.rigid_len() + i - 1
        }
    }
    /// Stretch of axial element i (nodes i and i+1), m: positive in tension.
    pub(super) fn stretch(&self, i: usize) -> usize {
        self.rigid_len() + self.n + i
    }
    /// The mast's feed factor φ (1 without back-off).
    pub(super) fn feed(&self) -> usize {
        self.rigid_len() + if self.axial { 2 * self.n } else { 0 }
    }
    pub(super) fn len(&self) -> usize {
        self.feed() + 1
    }
}

const ENERGY_TERMS: usize = 8;
const E_ROTARY: usize = 0;
const E_MAST: usize = 1;
const E_WALL: usize = 2;
const E_DRAG: usize = 3;
const E_DAMP: usize = 4;
const E_CUT: usize = 5;
const E_GRAVITY: usize = 6;
const E_MUD: usize = 7;

struct Wall {
    geometry: StringGeometry,
    /// Node receiving each station interval, and the interval's length.
    intervals: Vec<(usize, f64)>,
    contact: WallContact,
    /// Length of string each node carries, m.
    node_lengths: Vec<f64>,
    /// Buoyed weight along the string on each node's share (`∫ w_b sin α ds`, Simpson on each
    /// interval as in torque & drag), N: resists a pull toward the rig.
    node_weights: Vec<f64>,
    /// The contact tabulated for this run (`None`: torque & drag at every evaluation).
    table: Option<WallTable>,
}

/// Work space of one evaluation (no allocation in the right-hand side).
#[derive(Default)]
struct Scratch {
    capacity: Vec<f64>,
    node_drag: Vec<f64>,
    spring: Vec<f64>,
    mud: Vec<f64>,
    lookup: Vec<f64>,
    /// Axial element forces, N (tension positive).
    element_tension: Vec<f64>,
}

/// Prepared system.
pub(super) struct System {
    pub(super) input: TorsionInput,
    pub(super) layout: Layout,
    wall: Option<Wall>,
    cut: Option<PreparedCut>,
    scratch: std::cell::RefCell<Scratch>,
}

/// What one evaluation found besides the derivatives.
#[derive(Default)]
pub(super) struct Loads {
    pub(super) rotary_torque: f64,
    pub(super) mast_force: f64,
    thrust: f64,
    tool_torque: f64,
    pub(super) wall_torque: f64,
}

fn smooth_ramp(t: f64, ramp: f64) -> f64 {
    if t < 0.0 {
        0.0
    } else if ramp <= 0.0 || t >= ramp {
        1.0
    } else {
        let x = t / ramp;
        x * x * (3.0 - 2.0 * x)
    }
}

fn validate(input: &TorsionInput) -> Result<(), Error> {
    input.chain.validate()?;
    input.law.validate()?;
    check_positive("duration", input.duration)?;
    check_positive("output interval", input.output_interval)?;
    check_positive("relative tolerance", input.relative_tolerance)?;
    let n = input.chain.elements();
    for i in 1..=n {
        check_positive("node inertia", input.chain.inertias[i])?;
    }
    // The rotor's inertia, and with it node 0's.
    let check_rotor = |inertia: f64| {
        check_non_negative("rotary inertia", inertia)?;
        check_positive(
            "rotary plus string-end inertia",
            inertia + input.chain.inertias[0],
        )
    };
    match input.rotary {
        RotaryDrive::Motor(m) => {
            check_rotor(m.inertia)?;
            check_non_negative("rotary speed reference", m.speed_reference)?;
            check_non_negative("rotary ramp time", m.ramp_time)?;
            check_non_negative("rotary proportional gain", m.proportional_gain)?;
            check_non_negative("rotary integral gain", m.integral_gain)?;
            check_positive("rotary tracking time", m.tracking_time)?;
        }
        RotaryDrive::PrescribedSpeed { speed } => check_finite("prescribed speed", speed)?,
        RotaryDrive::Torque(d) => {
            check_rotor(d.inertia)?;
            check_finite("rotary drive torque", d.torque)?;
        }
    }
    if let AxialDrive::Force(f) = input.axial {
        check_positive("mast moving mass", f.moving_mass)?;
        check_finite("mast force", f.force)?;
        if let Some(a) = &input.axial_chain {
            check_positive("carriage plus rig-end mass", f.moving_mass + a.inertias[0])?;
        }
    }
    if let AxialDrive::Mast(m) = input.axial {
        check_positive("mast moving mass", m.moving_mass)?;
        check_non_negative("mast ramp time", m.ramp_time)?;
        check_non_negative("mast start time", m.start_time)?;
        check_non_negative("mast proportional gain", m.proportional_gain)?;
        check_non_negative("mast integral gain", m.integral_gain)?;
        check_positive("mast tracking time", m.tracking_time)?;
        if let Some(b) = m.back_off {
            for (what, value) in [
                ("back-off torque fraction", b.torque_fraction),
                ("back-off speed fraction", b.speed_fraction),
            ] {
                if !(value > 0.0 && value < 1.0) {
                    return Err(Error::invalid(what, "lie strictly between 0 and 1", value));
                }
            }
            check_positive("back-off time constant", b.time_constant)?;
            check_non_negative("back-off largest reverse feed", b.max_reverse)?;
        }
        check_finite("advance reference", m.advance_reference)?;
    }
    match input.tool {
        ToolLoad::Friction { kinetic_torque } => {
            check_non_negative("tool kinetic torque", kinetic_torque)?
        }
        ToolLoad::Cutting(c) => {
            check_positive("nominal advance", c.nominal_advance)?;
            check_positive("nominal speed", c.nominal_speed)?;
            check_positive("cutting speed floor", c.speed_floor)?;
            check_non_negative("k_power", c.k_power)?;
        }
    }
    if let Some(w) = &input.wall {
        if w.stations.len() < 2 {
            return Err(Error::TooFewStations(w.stations.len()));
        }
        check_non_negative("buoyed weight", w.string.buoyed_weight)?;
        check_positive("friction radius", w.string.friction_radius)?;
        check_non_negative("friction factor", w.string.friction_factor)?;
        check_non_negative("lubrication factor", w.string.lubrication_factor)?;
        check_positive("slip band speed", w.slip_band_speed)?;
    }
    if let Some(a) = &input.axial_chain {
        a.validate()?;
        if a.elements() != n {
            return Err(Error::Shape {
                inertias: a.inertias.len(),
                springs: a.elements(),
                dampers: a.damping.len(),
            });
        }
        for i in 1..=n {
            check_positive("axial node mass", a.inertias[i])?;
        }
        if let AxialDrive::Mast(m) = input.axial {
            check_positive("carriage plus rig-end mass", m.moving_mass + a.inertias[0])?;
        }
    }
    if let Some(m) = &input.mud {
        m.validate()?;
        if input.wall.is_none() {
            return Err(Error::invalid(
                "wall stations (mud damping needs the string's stations)",
                "be positive",
                0.0,
            ));
        }
    }
    Ok(())
}

impl System {
    pub(super) fn new(input: &TorsionInput) -> Result<Self, Error> {
        Self::prepare(input, true)
    }

    /// `tabulate`: the wall contact from a [`WallTable`] (else torque & drag at every call).
    pub(super) fn prepare(input: &TorsionInput, tabulate: bool) -> Result<Self, Error> {
        validate(input)?;
        let n = input.chain.elements();
        let layout = Layout {
            n,
            bristles: input.law.has_state(),
            axial: input.axial_chain.is_some(),
        };
        let wall = input.wall.as_ref().map(|w| {
            let s0 = w.stations[0].s;
            let length = w.stations.last().map_or(s0, |s| s.s) - s0;
            let h = length / n as f64;
            let intervals: Vec<(usize, f64)> = w
                .stations
                .windows(2)
                .map(|p| {
                    let mid = 0.5 * (p[0].s + p[1].s) - s0;
                    // Node i covers ((i − ½)h, (i + ½)h).
                    let node = ((mid / h) + 0.5).floor().clamp(0.0, n as f64) as usize;
                    (node, p[1].s - p[0].s)
                })
                .collect();
            let mut node_lengths = vec![0.0; n + 1];
            let mut node_weights = vec![0.0; n + 1];
            let weight_factor = match w.string.model {
                crate::friction::Model::SoftString => 1.0,
                crate::friction::Model::Paper => w.string.lubrication_factor,
            };
            for (p, &(node, h)) in w.stations.windows(2).zip(&intervals) {
                node_lengths[node] += h;
                let mid = 0.5 * (p[0].inclination + p[1].inclination);
                node_weights[node] += weight_factor * w.string.buoyed_weight * h / 6.0
                    * (p[0].inclination.sin() + 4.0 * mid.sin() + p[1].inclination.sin());
            }
            Wall {
                geometry: StringGeometry::from_stations(&w.stations),
                intervals,
                contact: w.clone(),
                node_lengths,
                node_weights,
                table: None,
            }
        });
        let cut = match input.tool {
            ToolLoad::Cutting(c) => Some(c.prepare()?),
            ToolLoad::Friction { .. } => None,
        };
        let mut wall = wall;
        // An axial chain needs the table's tensions (see `WallTable::node_capacity_at_tension`).
        if let (Some(w), true) = (wall.as_mut(), tabulate || layout.axial) {
            // Thrusts up to the mast's largest force or four times the nominal thrust.
            let mast = match input.axial {
                AxialDrive::Mast(m) => m.envelope.max_effort(0.0),
                AxialDrive::Force(f) => f.force.abs(),
                AxialDrive::Still => 0.0,
            };
            let nominal_thrust = cut.as_ref().map_or(0.0, |c| c.thrust_scale());
            let max_thrust = mast.max(4.0 * nominal_thrust).max(1.0);
            w.table = Some(WallTable::build(
                &w.geometry,
                &w.intervals,
                &w.contact,
                n + 1,
                max_thrust,
            ));
        }
        let scratch = Scratch {
            capacity: vec![0.0; n + 1],
            node_drag: vec![0.0; n + 1],
            spring: vec![0.0; n],
            mud: vec![0.0; n + 1],
            lookup: vec![0.0; n + 3],
            element_tension: vec![0.0; n],
        };
        Ok(Self {
            input: input.clone(),
            layout,
            wall,
            cut,
            scratch: std::cell::RefCell::new(scratch),
        })
    }

    fn rotary_inertia(&self) -> f64 {
        match self.input.rotary {
            RotaryDrive::Motor(m) => m.inertia,
            RotaryDrive::Torque(d) => d.inertia,
            RotaryDrive::PrescribedSpeed { .. } => 0.0,
        }
    }

    fn moving_mass(&self) -> f64 {
        match self.input.axial {
            AxialDrive::Mast(m) => m.moving_mass,
            AxialDrive::Force(f) => f.moving_mass,
            AxialDrive::Still => 0.0,
        }
    }

    pub(super) fn initial_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.layout.len()];
        y[self.layout.feed()] = 1.0;
        if let RotaryDrive::PrescribedSpeed { speed } = self.input.rotary {
            y[self.layout.omega(0)] = speed;
        }
        y
    }

    /// The states no right-hand side reads (the position and the energy integrals): their
    /// Jacobian columns are zero.
    pub(super) fn passive(&self) -> Vec<bool> {
        let mut passive = vec![false; self.layout.len()];
        passive[self.layout.position()] = true;
        for k in 0..ENERGY_TERMS {
            passive[self.layout.energy(k)] = true;
        }
        passive
    }

    /// Per-component absolute tolerances.
    pub(super) fn absolute_tolerances(&self) -> Vec<f64> {
        let l = &self.layout;
        let rtol = self.input.relative_tolerance;
        let mut a = vec![0.0; l.len()];
        for i in 0..=l.n {
            a[l.omega(i)] = rtol;
            if l.bristles {
                a[l.bristle(i)] = 1e-3 * rtol;
            }
        }
        for i in 0..l.n {
            a[l.twist(i)] = 1e-2 * rtol;
        }
        a[l.rotary_integral()] = 1e2 * rtol;
        a[l.advance()] = 1e-3 * rtol;
        a[l.position()] = 1e-3 * rtol;
        a[l.mast_integral()] = 1e3 * rtol;
        for k in 0..ENERGY_TERMS {
            a[l.energy(k)] = 1e2 * rtol;
        }
        a[l.feed()] = 1e-3 * rtol;
        if l.axial {
            for i in 1..=l.n {
                a[l.axial_speed(i)] = 1e-3 * rtol;
            }
            for i in 0..l.n {
                a[l.stretch(i)] = 1e-5 * rtol;
            }
        }
        a
    }

    /// Face thrust and tool kinetic capacity at advance `v` and tool speed `omega`.
    fn tool(&self, v: f64, omega: f64) -> (f64, f64) {
        match (self.input.tool, &self.cut) {
            (ToolLoad::Friction { kinetic_torque }, _) => (0.0, kinetic_torque),
            (ToolLoad::Cutting(_), Some(cut)) => cut.loads(v, omega),
            (ToolLoad::Cutting(_), None) => (0.0, 0.0),
        }
    }

    pub(super) fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Loads {
        let l = &self.layout;
        let n = l.n;
        let chain = &self.input.chain;
        let axial_chain = self.input.axial_chain.as_ref();
        let mut loads = Loads::default();
        let v = match self.input.axial {
            AxialDrive::Still => 0.0,
            AxialDrive::Mast(_) | AxialDrive::Force(_) => y[l.advance()],
        };
        // Axial speed of node i toward the rig.
        let node_v = |i: usize| if l.axial { y[l.axial_speed(i)] } else { v };
        let v_tool = node_v(n);
        let omega = &y[0..=n];
        let (thrust, tool_capacity) = self.tool(v_tool, omega[n]);
        loads.thrust = thrust;

        // Wall capacities, per-node axial drag and the rig axial force.
        let mut scratch = self.scratch.borrow_mut();
        let Scratch {
            capacity,
            node_drag,
            spring,
            mud,
            lookup,
            element_tension,
        } = &mut *scratch;
        capacity.iter_mut().for_each(|a| *a = 0.0);
        node_drag.iter_mut().for_each(|a| *a = 0.0);
        mud.iter_mut().for_each(|a| *a = 0.0);
        let (mut rig_force, mut drag, mut weight_force) = (thrust, 0.0, 0.0);
        // Axial element i joins nodes i and i+1; its force pulls node i+1 toward the rig.
        let mut damping_power = 0.0;
        if let Some(a) = axial_chain {
            for (i, f) in element_tension.iter_mut().enumerate() {
                let rel = node_v(i) - node_v(i + 1);
                dy[l.stretch(i)] = rel;
                damping_power += a.damping[i] * rel * rel;
                *f = a.stiffness[i] * y[l.stretch(i)] + a.damping[i] * rel;
            }
        }
        if let Some(w) = &self.wall {
            let c = &w.contact;
            let mu = c.string.friction_factor * c.string.lubrication_factor;
            // `prepare` tabulates the wall for every axial chain.
            if let (true, Some(table)) = (l.axial, &w.table) {
                // Each node's normal force at its own spring tension and slip direction; its slip
                // splits its friction between rotation and sliding.
                for (i, cap) in capacity.iter_mut().enumerate() {
                    let u = (omega[i].abs() * c.string.friction_radius).hypot(c.slip_band_speed);
                    let vi = node_v(i);
                    let tension = match i {
                        0 => element_tension[0],
                        i if i == n => 0.5 * (element_tension[n - 1] + thrust),
                        i => 0.5 * (element_tension[i - 1] + element_tension[i]),
                    };
                    *cap = table.node_capacity_at_tension(i, tension, vi / (vi.abs() + u));
                    let slip = u.hypot(vi);
                    node_drag[i] = mu * *cap * vi / slip;
                    drag += node_drag[i];
                    *cap *= mu * c.string.friction_radius * u / slip;
                }
                weight_force = w.node_weights.iter().sum();
                rig_force = thrust + drag + weight_force;
            } else {
                // The rigid string: one tension profile for the tool's thrust and the mean slip.
                let mean_speed = omega[1..].iter().map(|o| o.abs()).sum::<f64>() / n as f64;
                let rotating = (mean_speed * c.string.friction_radius).hypot(c.slip_band_speed);
                (rig_force, drag) = if let Some(table) = &w.table {
                    table.lookup(thrust, v / (v.abs() + rotating), lookup);
                    capacity.copy_from_slice(&lookup[..=n]);
                    (lookup[n + 1], lookup[n + 2])
                } else {
                    let td = torque_drag(
                        &w.geometry,
                        &TorqueDragInput {
                            string: c.string,
                            axial_speed: v,
                            rotary_speed: rotating / c.string.friction_radius,
                            tool_force: thrust,
                            tool_torque: 0.0,
                        },
                    );
                    for (j, &(node, h)) in w.intervals.iter().enumerate() {
                        capacity[node] += 0.5
                            * (td.stations[j].normal_force_n_per_m
                                + td.stations[j + 1].normal_force_n_per_m)
                            * h;
                    }
                    (td.rig.axial_force, td.rig.drag_force)
                };
                let share = rotating / rotating.hypot(v);
                let scale = mu * c.string.friction_radius * share;
                for cap in capacity.iter_mut() {
                    *cap *= scale;
                }
                weight_force = rig_force - thrust - drag;
            }
        }

        // Spring-damper torques: element i joins node i and i+1.
        for (i, s) in spring.iter_mut().enumerate() {
            let rel = omega[i] - omega[i + 1];
            *s = chain.stiffness[i] * y[l.twist(i)] + chain.damping[i] * rel;
            damping_power += chain.damping[i] * rel * rel;
            dy[l.twist(i)] = rel;
        }

        // Mud torque on each node's share of the string.
        let mut mud_power = 0.0;
        if let (Some(m), Some(w)) = (&self.input.mud, &self.wall) {
            let band = w.contact.slip_band_speed / w.contact.string.friction_radius;
            for i in 0..=n {
                mud[i] = m.torque(omega[i], w.node_lengths[i], band);
                mud_power += mud[i] * omega[i];
            }
        }

        // Rotary drive.
        let law = &self.input.law;
        let mut wall_power = 0.0;
        let mut cut_power = 0.0;
        let mut node_friction = |i: usize, applied: f64, inertia: f64, loads: &mut Loads| -> f64 {
            let tool_cap = if i == n { tool_capacity } else { 0.0 };
            let total = capacity[i] + tool_cap;
            let contact = Contact {
                applied_torque: applied,
                inertia,
                bristle: if l.bristles { y[l.bristle(i)] } else { 0.0 },
            };
            let f = law.torque(omega[i], total, &contact);
            let (wall_part, tool_part) = if total > 0.0 {
                (f * capacity[i] / total, f * tool_cap / total)
            } else {
                // Only viscous terms of the law remain: count them as wall friction.
                (f, 0.0)
            };
            wall_power += wall_part * omega[i];
            cut_power += tool_part * omega[i];
            loads.wall_torque += wall_part;
            if i == n {
                loads.tool_torque = tool_part;
            }
            f
        };
        let below0 = spring[0];
        match self.input.rotary {
            RotaryDrive::Motor(m) => {
                let reference = m.speed_reference * smooth_ramp(t, m.ramp_time);
                let e = reference - omega[0];
                let command = m.proportional_gain * e + y[l.rotary_integral()];
                let limit = m.envelope.max_effort(omega[0]);
                let torque = command.clamp(-limit, limit);
                dy[l.rotary_integral()] =
                    m.integral_gain * e + (torque - command) / m.tracking_time;
                let inertia = chain.inertias[0] + m.inertia;
                let applied = torque - below0 - mud[0];
                let f = node_friction(0, applied, inertia, &mut loads);
                dy[l.omega(0)] = (applied - f) / inertia;
                loads.rotary_torque = torque;
            }
            RotaryDrive::PrescribedSpeed { .. } => {
                let f = node_friction(0, -below0 - mud[0], chain.inertias[0], &mut loads);
                dy[l.omega(0)] = 0.0;
                dy[l.rotary_integral()] = 0.0;
                loads.rotary_torque = f + below0 + mud[0];
            }
            RotaryDrive::Torque(d) => {
                let inertia = chain.inertias[0] + d.inertia;
                let applied = d.torque - below0 - mud[0];
                let f = node_friction(0, applied, inertia, &mut loads);
                dy[l.omega(0)] = (applied - f) / inertia;
                dy[l.rotary_integral()] = 0.0;
                loads.rotary_torque = d.torque;
            }
        }
        for i in 1..=n {
            let applied = spring[i - 1] - if i < n { spring[i] } else { 0.0 } - mud[i];
            let f = node_friction(i, applied, chain.inertias[i], &mut loads);
            dy[l.omega(i)] = (applied - f) / chain.inertias[i];
        }
        if l.bristles {
            for i in 0..=n {
                dy[l.bristle(i)] = law.bristle_rate(omega[i], y[l.bristle(i)]);
            }
        }
        cut_power += thrust * v_tool;

        // Axial elements: tension (positive pulling node i+1 toward the rig).
        let mut tension0 = 0.0;
        let (mut drag_power, mut weight_power) = (0.0, 0.0);
        if let Some(a) = axial_chain {
            let mut upper = 0.0;
            for i in 0..=n {
                let below = if i < n { element_tension[i] } else { thrust };
                let weight = self.wall.as_ref().map_or(0.0, |w| w.node_weights[i]);
                drag_power += node_drag[i] * node_v(i);
                weight_power += weight * node_v(i);
                if i == 0 {
                    tension0 = below + node_drag[0] + weight;
                } else {
                    dy[l.axial_speed(i)] = (upper - below - node_drag[i] - weight) / a.inertias[i];
                }
                upper = below;
            }
        } else {
            drag_power = drag * v;
            weight_power = weight_force * v;
        }

        // Axial drive.
        dy[l.feed()] = 0.0;
        match self.input.axial {
            AxialDrive::Still => {
                dy[l.advance()] = 0.0;
                dy[l.position()] = 0.0;
                dy[l.mast_integral()] = 0.0;
            }
            AxialDrive::Mast(m) => {
                let feed = y[l.feed()];
                if let Some(b) = m.back_off {
                    let (torque_ratio, speed_ratio) = match self.input.rotary {
                        RotaryDrive::Motor(r) => {
                            let reference = r.speed_reference * smooth_ramp(t, r.ramp_time);
                            let limit = r.envelope.max_effort(omega[0]);
                            (
                                if limit > 0.0 {
                                    loads.rotary_torque.abs() / limit
                                } else {
                                    1.0
                                },
                                if reference > 0.0 {
                                    omega[n] / reference
                                } else {
                                    1.0
                                },
                            )
                        }
                        RotaryDrive::PrescribedSpeed { speed } => {
                            (0.0, if speed != 0.0 { omega[n] / speed } else { 1.0 })
                        }
                        // No envelope and no reference: nothing to back off from.
                        RotaryDrive::Torque(_) => (0.0, 1.0),
                    };
                    let e_t = ((torque_ratio - b.torque_fraction) / (1.0 - b.torque_fraction))
                        .clamp(0.0, 1.0);
                    let e_w = ((b.speed_fraction - speed_ratio) / b.speed_fraction).clamp(0.0, 1.0);
                    let target = 1.0 - (1.0 + b.max_reverse) * e_t.max(e_w);
                    dy[l.feed()] = (target - feed) / b.time_constant;
                }
                let reference =
                    m.advance_reference * smooth_ramp(t - m.start_time, m.ramp_time) * feed;
                let e = reference - v;
                let command = m.proportional_gain * e + y[l.mast_integral()];
                let limit = m.envelope.max_effort(v);
                let force = command.clamp(-limit, limit);
                dy[l.mast_integral()] = m.integral_gain * e + (force - command) / m.tracking_time;
                dy[l.advance()] = match axial_chain {
                    Some(a) => (force - tension0) / (m.moving_mass + a.inertias[0]),
                    None => (force - rig_force) / m.moving_mass,
                };
                dy[l.position()] = v;
                loads.mast_force = force;
            }
            AxialDrive::Force(f) => {
                dy[l.mast_integral()] = 0.0;
                dy[l.advance()] = match axial_chain {
                    Some(a) => (f.force - tension0) / (f.moving_mass + a.inertias[0]),
                    None => (f.force - rig_force) / f.moving_mass,
                };
                dy[l.position()] = v;
                loads.mast_force = f.force;
            }
        }

        dy[l.energy(E_ROTARY)] = loads.rotary_torque * omega[0];
        dy[l.energy(E_MAST)] = loads.mast_force * v;
        dy[l.energy(E_WALL)] = wall_power;
        dy[l.energy(E_DRAG)] = drag_power;
        dy[l.energy(E_DAMP)] = damping_power;
        dy[l.energy(E_CUT)] = cut_power;
        dy[l.energy(E_GRAVITY)] = weight_power;
        dy[l.energy(E_MUD)] = mud_power;
        loads
    }

    fn kinetic_and_elastic(&self, y: &[f64]) -> (f64, f64) {
        let l = &self.layout;
        let chain = &self.input.chain;
        let mut kinetic = 0.0;
        for i in 0..=l.n {
            let mut j = chain.inertias[i];
            if i == 0 {
                j += self.rotary_inertia();
            }
            kinetic += 0.5 * j * y[l.omega(i)].powi(2);
        }
        if !matches!(self.input.axial, AxialDrive::Still) {
            let rig_end = self
                .input
                .axial_chain
                .as_ref()
                .map_or(0.0, |a| a.inertias[0]);
            kinetic += 0.5 * (self.moving_mass() + rig_end) * y[l.advance()].powi(2);
        }
        let mut elastic: f64 = (0..l.n)
            .map(|i| 0.5 * chain.stiffness[i] * y[l.twist(i)].powi(2))
            .sum();
        if let Some(a) = self.input.axial_chain.as_ref().filter(|_| l.axial) {
            for i in 1..=l.n {
                kinetic += 0.5 * a.inertias[i] * y[l.axial_speed(i)].powi(2);
            }
            for i in 0..l.n {
                elastic += 0.5 * a.stiffness[i] * y[l.stretch(i)].powi(2);
            }
        }
        (kinetic, elastic)
    }

    pub(super) fn sample(&self, t: f64, y: &[f64]) -> TorsionSample {
        let l = &self.layout;
        let mut dy = vec![0.0; l.len()];
        let loads = self.eval(t, y, &mut dy);
        let windup = (0..l.n).map(|i| y[l.twist(i)]).sum();
        TorsionSample {
            time_s: t,
            rotary_speed_rad_s: y[l.omega(0)],
            tool_speed_rad_s: y[l.omega(l.n)],
            windup_rad: windup,
            rotary_torque_nm: loads.rotary_torque,
            rotary_power_w: loads.rotary_torque * y[l.omega(0)],
            advance_m_s: y[l.advance()],
            advance_distance_m: y[l.position()],
            mast_force_n: loads.mast_force,
            thrust_n: loads.thrust,
            tool_torque_nm: loads.tool_torque,
            wall_torque_nm: loads.wall_torque,
            rotary_work_j: y[l.energy(E_ROTARY)],
            mast_work_j: y[l.energy(E_MAST)],
        }
    }
}

/// Run the model for `input.duration` seconds.
pub fn simulate(input: &TorsionInput) -> Result<TorsionRun, Error> {
    simulate_from(input, None)
}

/// As [`simulate`], telling `observer` the simulated time (s) after every solver step (for a
/// progress bar); the run stops with [`Error::Stopped`] once it answers
/// [`ControlFlow::Break`] (Ctrl-C).
pub fn simulate_observed(
    input: &TorsionInput,
    observer: &mut dyn FnMut(f64) -> ControlFlow<()>,
) -> Result<TorsionRun, Error> {
    run_system(System::new(input)?, None, observer)
}

/// As [`simulate`], with torque & drag integrated at every evaluation (no wall table; an axially
/// compliant string still takes its normal forces from the table's tensions).
#[cfg(test)]
pub(super) fn simulate_direct(input: &TorsionInput) -> Result<TorsionRun, Error> {
    run_system(System::prepare(input, false)?, None, &mut |_| {
        ControlFlow::Continue(())
    })
}

/// Run the model from a given full state (`None`: at rest, the rotary at its prescribed speed).
pub(super) fn simulate_from(
    input: &TorsionInput,
    start: Option<&[f64]>,
) -> Result<TorsionRun, Error> {
    run_system(System::new(input)?, start, &mut |_| {
        ControlFlow::Continue(())
    })
}

fn run_system(
    system: System,
    start: Option<&[f64]>,
    observer: &mut dyn FnMut(f64) -> ControlFlow<()>,
) -> Result<TorsionRun, Error> {
    let input = &system.input;
    let natural_frequencies_hz = input.chain.natural_frequencies()?;
    let nstates = system.layout.len();
    let y0 = match start {
        Some(y) if y.len() == nstates => y.to_vec(),
        Some(y) => {
            return Err(Error::solver(
                0.0,
                format!(
                    "initial state has {} components, expected {nstates}",
                    y.len()
                ),
            ));
        }
        None => system.initial_state(),
    };
    let atol = system.absolute_tolerances();
    let passive = system.passive();
    let settings = ode::Settings {
        relative_tolerance: input.relative_tolerance,
        absolute_tolerances: &atol,
        first_step: 1e-4_f64.min(input.output_interval),
        max_steps: MAX_STEPS,
    };
    let rhs = |t: f64, x: &[f64], y: &mut [f64]| {
        system.eval(t, x, y);
    };
    let drive = |solver: &mut dyn ode::Stepper| -> Result<_, Error> {
        solver
            .set_stop_time(input.duration)
            .map_err(|e| Error::solver(0.0, e))?;
        let mut samples = vec![system.sample(0.0, &y0)];
        let mut next = input.output_interval;
        let mut steps = 0usize;
        loop {
            let reached = solver.step().map_err(|e| Error::solver(solver.time(), e))?;
            steps += 1;
            let t_now = solver.time();
            if observer(t_now).is_break() {
                return Err(Error::Stopped { time: t_now });
            }
            while next <= t_now + 1e-12 && next <= input.duration + 1e-12 {
                let y = solver
                    .interpolate(next.min(t_now))
                    .map_err(|e| Error::solver(t_now, e))?;
                if y.iter().any(|a| !a.is_finite()) {
                    return Err(Error::solver(next, "the state became non-finite"));
                }
                samples.push(system.sample(next, &y));
                next += input.output_interval;
            }
            if reached == ode::Reached::StopTime {
                break;
            }
        }
        let mut y_end = vec![0.0; nstates];
        solver.copy_state(&mut y_end);
        Ok((samples, solver.time(), y_end, steps))
    };
    let (mut samples, t_end, y_end, steps) = ode::integrate(rhs, &passive, &y0, &settings, drive)
        .map_err(|e| Error::solver(0.0, e))??;
    if y_end.iter().any(|a| !a.is_finite()) {
        return Err(Error::solver(t_end, "the state became non-finite"));
    }
    if samples
        .last()
        .is_none_or(|s| (s.time_s - t_end).abs() > 1e-9)
    {
        samples.push(system.sample(t_end, &y_end));
    }

    let l = &system.layout;
    let (k0, e0) = system.kinetic_and_elastic(&y0);
    let (k1, e1) = system.kinetic_and_elastic(&y_end);
    let energies = Energies {
        rotary_drive: y_end[l.energy(E_ROTARY)],
        mast_drive: y_end[l.energy(E_MAST)],
        wall_friction: y_end[l.energy(E_WALL)],
        axial_drag: y_end[l.energy(E_DRAG)],
        damping: y_end[l.energy(E_DAMP)],
        cutting: y_end[l.energy(E_CUT)],
        gravity: y_end[l.energy(E_GRAVITY)],
        mud: y_end[l.energy(E_MUD)],
        kinetic_change: k1 - k0,
        elastic_change: e1 - e0,
    };

    let (speed_ref, advance_ref) = references(input);
    let stalled_at = |s: &TorsionSample| {
        s.tool_speed_rad_s.abs() < STALL_FRACTION * speed_ref
            && s.advance_m_s.abs() <= STALL_FRACTION * advance_ref
    };
    let mut time_to_stall_s = None;
    for s in samples.iter().rev() {
        if stalled_at(s) {
            time_to_stall_s = Some(s.time_s);
        } else {
            break;
        }
    }
    // A run that is at rest from its very start has not stalled: it never started. A tail of
    // rest shorter than two output intervals or 5 % of the run is a stick phase of stick-slip
    // caught by the last samples, not a stall.
    let shortest_stall = (2.0 * input.output_interval).max(0.05 * input.duration);
    if time_to_stall_s == Some(0.0)
        || samples.len() < 2
        || time_to_stall_s.is_some_and(|t| t_end - t < shortest_stall)
    {
        time_to_stall_s = None;
    }
    let max_windup_rad = samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.windup_rad.abs()));
    let stick_slip_severity = if time_to_stall_s.is_some() {
        0.0
    } else {
        severity(&samples, 0.5 * t_end)
    };
    Ok(TorsionRun {
        natural_frequencies_hz,
        stalled: time_to_stall_s.is_some(),
        time_to_stall_s,
        max_windup_rad,
        stick_slip_severity,
        mean_rotary_power_w: energies.rotary_drive / t_end,
        energies,
        steps,
        samples,
    })
}

/// `(ω_max − ω_min)/(2 ω̄)` of the tool over the samples from `from` s on, `ω̄` the mean
/// rotary (surface) speed.
fn severity(samples: &[TorsionSample], from: f64) -> f64 {
    let late = samples.iter().filter(|s| s.time_s >= from);
    let (mut lo, mut hi, mut sum, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
    for s in late {
        lo = lo.min(s.tool_speed_rad_s);
        hi = hi.max(s.tool_speed_rad_s);
        sum += s.rotary_speed_rad_s;
        n += 1;
    }
    let mean = if n > 0 { sum / n as f64 } else { 0.0 };
    if mean > 0.0 {
        (hi - lo) / (2.0 * mean)
    } else {
        0.0
    }
}

/// Reference rotary speed and advance used by the stall criterion.
fn references(input: &TorsionInput) -> (f64, f64) {
    let speed = match input.rotary {
        RotaryDrive::Motor(m) => m.speed_reference,
        RotaryDrive::PrescribedSpeed { speed } => speed.abs(),
        RotaryDrive::Torque(_) => 0.0,
    };
    let advance = match input.axial {
        AxialDrive::Still | AxialDrive::Force(_) => 0.0,
        AxialDrive::Mast(m) => m.advance_reference.abs(),
    };
    (speed, advance)
}
