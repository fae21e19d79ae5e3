//! Drive logs simulated by edrill's own models, for tests and examples of the calibration: a
//! ream pulled rod by rod (off-bottom rotation, a stroke, a wiper trip, a rod connection), its
//! rig loads from soft-string torque & drag and the paper's cut with known `μ·β` and `SE/η`,
//! plus Gaussian noise of a stated σ (seeded, ChaCha8); [`at_operating_points`] sets each
//! stroke's speeds from a list of set points; [`with_drives`] adds the pump's flow and
//! pressure under a pump law and each drive's electrical power at known efficiencies, and
//! [`noisy`] the noise of every logged load.

use super::DriveLog;
use crate::cutting::ToolFace;
use crate::friction::{StringFriction, StringGeometry, TorqueDragInput, rig_loads_with_tool_at};
use crate::hydraulics::PressureModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What the rig does at one sample of a simulated log (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Tool position at the sample's start, m.
    pub s: f64,
    /// Axial speed, m/s, positive toward the rig.
    pub v: f64,
    /// Rotary speed, rad/s.
    pub omega: f64,
    /// Whether the tool cuts.
    pub cut: bool,
    /// The sample's duration, s.
    pub dt: f64,
}

/// A ream pulled from `length` to the rig in rods of `rod` metres: per rod three samples of
/// off-bottom rotation, the stroke cut in samples of about `sample` metres at `advance` (m/s)
/// and `omega` (rad/s), a wiper trip (pushed 0.5 m in and pulled back over the cut hole without
/// turning, four samples) and two still samples of a rod connection.
pub fn ream_plan(length: f64, rod: f64, sample: f64, advance: f64, omega: f64) -> Vec<Step> {
    let mut out = Vec::new();
    let mut s = length;
    while s > 1e-9 {
        for _ in 0..3 {
            out.push(Step {
                s,
                v: 0.0,
                omega,
                cut: false,
                dt: 10.0,
            });
        }
        let stroke = rod.min(s);
        let n = ((stroke / sample).round() as usize).max(1);
        let ds = stroke / n as f64;
        for k in 0..n {
            out.push(Step {
                s: s - k as f64 * ds,
                v: advance,
                omega,
                cut: true,
                dt: ds / advance,
            });
        }
        s -= stroke;
        let wipe = 1.0 / 60.0;
        for k in 0..2 {
            out.push(Step {
                s: s + 0.25 * k as f64,
                v: -wipe,
                omega: 0.0,
                cut: false,
                dt: 15.0,
            });
        }
        for k in 0..2 {
            out.push(Step {
                s: s + 0.5 - 0.25 * k as f64,
                v: wipe,
                omega: 0.0,
                cut: false,
                dt: 15.0,
            });
        }
        for _ in 0..2 {
            out.push(Step {
                s,
                v: 0.0,
                omega: 0.0,
                cut: false,
                dt: 20.0,
            });
        }
    }
    out
}

/// `plan` with the cutting steps of its `r`-th stroke at `points[r mod n]`'s advance speed (m/s,
/// its sign kept) and rotary speed (rad/s), their durations changed to keep their lengths; no
/// points leave `plan` as it is.
pub fn at_operating_points(plan: &mut [Step], points: &[(f64, f64)]) {
    if points.is_empty() {
        return;
    }
    let mut stroke = 0;
    let mut was_cut = false;
    for st in plan.iter_mut() {
        if st.cut {
            stroke += usize::from(!was_cut);
            let (v, omega) = points[(stroke - 1) % points.len()];
            st.dt *= st.v.abs() / v;
            st.v = v.copysign(st.v);
            st.omega = omega;
        }
        was_cut = st.cut;
    }
}

/// The models and the truth a log is simulated with (SI).
#[derive(Clone, Copy)]
pub struct Truth<'a> {
    /// The string in the hole.
    pub geometry: &'a StringGeometry,
    /// Weight and friction radius (its μ and β are replaced by `mu_beta`).
    pub string: StringFriction,
    /// The tool face.
    pub face: ToolFace,
    /// The set thrust on the face while cutting, N.
    pub thrust: f64,
    /// The wall friction `μ·β`.
    pub mu_beta: f64,
    /// `SE/η` at a cutting step (its position and speeds), Pa.
    pub quotient: &'a dyn Fn(&Step) -> f64,
}

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let (u, v): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The log of `plan` under `truth`, with Gaussian noise of σ `noise` (N·m on the rig torque, N
/// on the rig force) from `seed`. The axial speed is logged.
pub fn simulate(plan: &[Step], truth: &Truth, noise: (f64, f64), seed: u64) -> DriveLog {
    let area = truth.face.area().expect("a valid face");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut log = DriveLog::default();
    let mut t = 0.0;
    let mut v_log = Vec::new();
    let string = StringFriction {
        friction_factor: truth.mu_beta,
        lubrication_factor: 1.0,
        ..truth.string
    };
    for st in plan {
        let (force, torque) = if st.cut {
            let q = (truth.quotient)(st);
            let force = if st.v > 0.0 {
                truth.thrust
            } else {
                -truth.thrust
            };
            (force, (q * area - truth.thrust) * st.v.abs() / st.omega)
        } else {
            (0.0, 0.0)
        };
        let rig = rig_loads_with_tool_at(
            truth.geometry,
            &TorqueDragInput {
                string,
                axial_speed: st.v,
                rotary_speed: st.omega,
                tool_force: force,
                tool_torque: torque,
            },
            st.s,
        );
        log.time.push(t);
        log.tool_position.push(st.s);
        log.rotary_speed.push(st.omega);
        log.rig_torque.push(rig.torque + noise.0 * gauss(&mut rng));
        log.rig_force
            .push(rig.axial_force + noise.1 * gauss(&mut rng));
        v_log.push(st.v);
        t += st.dt;
    }
    log.axial_speed = Some(v_log);
    log
}

/// The pump and the drives a log is simulated with (SI).
#[derive(Clone, Copy)]
pub struct DriveTruth<'a> {
    /// The pump law, with the rods in the hole the tool's position.
    pub pressure: PressureModel,
    /// The flow at each sample (by index), m³/s; 0 where the pump is off.
    pub flow: &'a dyn Fn(usize) -> f64,
    /// Efficiency of the rotary, of the mast, and of the pump with its drive.
    pub efficiencies: [f64; 3],
    /// No-load loss of each, W, drawn while it delivers.
    pub no_load_losses: [f64; 3],
}

/// `log` (noise-free) with the flow, the pump pressure (0 with the pump off) and each drive's
/// electrical power `P_out/η + P₀` while it delivers, else 0 (no regeneration, as the job),
/// under `truth`.
pub fn with_drives(log: &DriveLog, truth: &DriveTruth) -> DriveLog {
    let v = log.axial_speed();
    let n = log.len();
    let flow: Vec<f64> = (0..n).map(|i| (truth.flow)(i)).collect();
    let pressure: Vec<f64> = (0..n)
        .map(|i| {
            if flow[i] > 0.0 {
                truth
                    .pressure
                    .pressure_unchecked(flow[i], log.tool_position[i].max(0.0), 0.0)
                    .total
            } else {
                0.0
            }
        })
        .collect();
    let [rotary, mast, pump] = truth.efficiencies;
    let [rotary_p0, mast_p0, pump_p0] = truth.no_load_losses;
    let draw = |p: f64, eta: f64, p0: f64| if p > 0.0 { p / eta + p0 } else { 0.0 };
    DriveLog {
        rotary_power: Some(
            (0..n)
                .map(|i| draw(log.rig_torque[i] * log.rotary_speed[i], rotary, rotary_p0))
                .collect(),
        ),
        mast_power: Some(
            (0..n)
                .map(|i| draw(log.rig_force[i] * v[i], mast, mast_p0))
                .collect(),
        ),
        pump_power: Some(
            (0..n)
                .map(|i| draw(flow[i] * pressure[i], pump, pump_p0))
                .collect(),
        ),
        flow: Some(flow),
        pump_pressure: Some(pressure),
        ..log.clone()
    }
}

/// Measurement noise of a log's loads (σ, SI); the kinematics and the flow are exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Rig torque, N·m.
    pub torque: f64,
    /// Rig force, N.
    pub force: f64,
    /// Pump pressure, Pa.
    pub pressure: f64,
    /// Each drive's electrical power, W.
    pub power: f64,
}

/// `log` with Gaussian noise of `noise` on every logged load, from `seed`.
pub fn noisy(log: &DriveLog, noise: &Noise, seed: u64) -> DriveLog {
    correlated(log, noise, 0.0, seed)
}

/// `log` with stationary AR(1) Gaussian noise on every logged load: `e_t = ρ·e_{t−1} +
/// √(1 − ρ²)·σ·z_t` from sample to sample (σ of `noise`, the lag-one autocorrelation `rho` in
/// [0, 1)), as a drive's filtered sensor at 1-10 Hz gives; independent noise at `rho = 0`.
pub fn correlated(log: &DriveLog, noise: &Noise, rho: f64, seed: u64) -> DriveLog {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let innovation = (1.0 - rho * rho).sqrt();
    let mut add = |v: &mut Vec<f64>, sigma: f64| {
        let mut e = 0.0;
        for (i, x) in v.iter_mut().enumerate() {
            let z = sigma * gauss(&mut rng);
            e = if i == 0 { z } else { rho * e + innovation * z };
            *x += e;
        }
    };
    let mut out = log.clone();
    add(&mut out.rig_torque, noise.torque);
    add(&mut out.rig_force, noise.force);
    for (channel, sigma) in [
        (&mut out.pump_pressure, noise.pressure),
        (&mut out.rotary_power, noise.power),
        (&mut out.mast_power, noise.power),
        (&mut out.pump_power, noise.power),
    ] {
        if let Some(v) = channel {
            add(v, sigma);
        }
    }
    out
}
