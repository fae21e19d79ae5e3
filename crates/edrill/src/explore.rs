//! Design exploration: the cases of a sweep (a full grid, random sampling or a Latin hypercube
//! over given distributions, from a seed), the figures of one job as a sweep's row, and the
//! statistics of a sweep's results (quantiles, rank correlations).
//!
//! Sampling is by the inverse distribution function: a case is a point `u` of the open unit cube
//! and each parameter takes `F⁻¹(u)`. Random sampling draws `u` uniformly (ChaCha8, reproducible
//! from the seed on every platform); a Latin hypercube (McKay, Beckman & Conover 1979) cuts each
//! axis into as many equal strata as there are cases and puts exactly one case in each, in an
//! independent random order per axis. A normal or lognormal distribution may be truncated to
//! `[min, max]`: it is sampled exactly (`u` mapped into `[F(min), F(max)]`), never clamped.
//!
//! Quantiles interpolate linearly between order statistics (Hyndman & Fan 1996, type 7, the
//! default of NumPy and R); the rank correlation is Spearman's ρ with average ranks for ties.
//!
//! The optimiser ([`minimize`]) is argmin's Nelder–Mead simplex (Nelder & Mead 1965) over the
//! unit cube of the variables, from a feasible start: a point outside the cube or where the job
//! is not feasible (a limit stopped it, the pack ran out) costs more than the start, so the
//! simplex turns back from it, and the point returned is the best feasible one evaluated.
//!
//! Left out: quasi-random (Sobol) sequences, correlated inputs, variance-based sensitivity
//! indices (Sobol's), which need designed samples of their own.

use crate::Error;
use crate::mission::state::{Activity, PhaseKind};
use crate::mission::{Ending, Interruption, Job, JobResult};
use rand::{Rng, SeedableRng, seq::SliceRandom};
use rand_chacha::ChaCha8Rng;
use statrs::distribution::{ContinuousCDF, Normal};
use std::cell::RefCell;
use std::rc::Rc;

/// A parameter's distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Uniform on `[min, max]`.
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// Normal with this mean and standard deviation, optionally truncated to `[lo, hi]`.
    Normal {
        /// Mean of the untruncated distribution.
        mean: f64,
        /// Standard deviation of the untruncated distribution, > 0.
        sd: f64,
        /// Truncation (`-inf, inf` for none).
        lo: f64,
        /// Truncation (`-inf, inf` for none).
        hi: f64,
    },
    /// Lognormal: `ln x` is normal with `mu` and `sigma`, optionally truncated to `[lo, hi]`.
    LogNormal {
        /// Mean of `ln x`.
        mu: f64,
        /// Standard deviation of `ln x`, > 0.
        sigma: f64,
        /// Truncation in x (`0, inf` for none).
        lo: f64,
        /// Truncation in x (`0, inf` for none).
        hi: f64,
    },
    /// Triangular on `[min, max]` with its peak at `mode`.
    Triangular {
        /// Lower end.
        min: f64,
        /// Most likely value.
        mode: f64,
        /// Upper end.
        max: f64,
    },
}

fn finite(what: &str, x: f64) -> Result<f64, Error> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::BadDistribution(format!(
            "{what} must be a finite number, got {x}"
        )))
    }
}

fn ordered(lo_name: &str, lo: f64, hi_name: &str, hi: f64) -> Result<(), Error> {
    if lo < hi {
        Ok(())
    } else {
        Err(Error::BadDistribution(format!(
            "{lo_name} ({lo}) must be below {hi_name} ({hi})"
        )))
    }
}

impl Distribution {
    /// Uniform on `[min, max]`, `min < max`.
    pub fn uniform(min: f64, max: f64) -> Result<Self, Error> {
        ordered("min", finite("min", min)?, "max", finite("max", max)?)?;
        Ok(Self::Uniform { min, max })
    }

    /// Normal with `mean` and `sd > 0`, truncated to `[lo, hi]` where given.
    pub fn normal(mean: f64, sd: f64, lo: Option<f64>, hi: Option<f64>) -> Result<Self, Error> {
        finite("mean", mean)?;
        if !(finite("sd", sd)? > 0.0) {
            return Err(Error::BadDistribution(format!(
                "sd must be positive, got {sd}"
            )));
        }
        let d = Self::Normal {
            mean,
            sd,
            lo: lo
                .map(|x| finite("min", x))
                .transpose()?
                .unwrap_or(f64::NEG_INFINITY),
            hi: hi
                .map(|x| finite("max", x))
                .transpose()?
                .unwrap_or(f64::INFINITY),
        };
        d.check_truncation()?;
        Ok(d)
    }

    /// Lognormal with the given mean and standard deviation of the variable itself (not of its
    /// logarithm): `σ² = ln(1 + sd²/mean²)`, `μ = ln mean − σ²/2`; truncated to `[lo, hi]`.
    pub fn lognormal(mean: f64, sd: f64, lo: Option<f64>, hi: Option<f64>) -> Result<Self, Error> {
        if !(finite("mean", mean)? > 0.0) || !(finite("sd", sd)? > 0.0) {
            return Err(Error::BadDistribution(format!(
                "a lognormal needs a positive mean and sd, got mean {mean} and sd {sd}"
            )));
        }
        let sigma2 = (sd * sd / (mean * mean)).ln_1p();
        let d = Self::LogNormal {
            mu: mean.ln() - 0.5 * sigma2,
            sigma: sigma2.sqrt(),
            lo: lo.map(|x| finite("min", x)).transpose()?.unwrap_or(0.0),
            hi: hi
                .map(|x| finite("max", x))
                .transpose()?
                .unwrap_or(f64::INFINITY),
        };
        d.check_truncation()?;
        Ok(d)
    }

    /// Triangular on `[min, max]` with `min ≤ mode ≤ max`, `min < max`.
    pub fn triangular(min: f64, mode: f64, max: f64) -> Result<Self, Error> {
        ordered("min", finite("min", min)?, "max", finite("max", max)?)?;
        if !(min <= finite("mode", mode)? && mode <= max) {
            return Err(Error::BadDistribution(format!(
                "mode ({mode}) must lie in [min, max] = [{min}, {max}]"
            )));
        }
        Ok(Self::Triangular { min, mode, max })
    }

    /// The standard normal variable's bounds of a truncated (log)normal: `(α, β, μ, σ)`.
    fn standardised(&self) -> Option<(f64, f64, f64, f64)> {
        match *self {
            Self::Normal { mean, sd, lo, hi } => {
                Some(((lo - mean) / sd, (hi - mean) / sd, mean, sd))
            }
            Self::LogNormal { mu, sigma, lo, hi } => {
                Some(((lo.ln() - mu) / sigma, (hi.ln() - mu) / sigma, mu, sigma))
            }
            _ => None,
        }
    }

    fn check_truncation(&self) -> Result<(), Error> {
        let (a, b, ..) = self.standardised().expect("a (log)normal");
        let z = standard_normal();
        if !(a < b) || !(z.cdf(b) - z.cdf(a) > 1e-12) {
            return Err(Error::BadDistribution(format!(
                "the truncation [min, max] leaves no probability (it must contain values the \
                 distribution gives: standardised bounds {a:.3} to {b:.3})"
            )));
        }
        Ok(())
    }

    /// The value at cumulative probability `p` in (0, 1) (the inverse distribution function).
    pub fn quantile(&self, p: f64) -> f64 {
        match *self {
            Self::Uniform { min, max } => min + p * (max - min),
            Self::Triangular { min, mode, max } => {
                let f = (mode - min) / (max - min);
                if p < f {
                    min + (p * (max - min) * (mode - min)).sqrt()
                } else {
                    max - ((1.0 - p) * (max - min) * (max - mode)).sqrt()
                }
            }
            Self::Normal { .. } | Self::LogNormal { .. } => {
                let (a, b, mu, sigma) = self.standardised().expect("a (log)normal");
                let z = standard_normal();
                let (fa, fb) = (z.cdf(a), z.cdf(b));
                let x = mu + sigma * z.inverse_cdf(fa + p * (fb - fa)).clamp(a, b);
                match self {
                    Self::LogNormal { .. } => x.exp(),
                    _ => x,
                }
            }
        }
    }
}

fn standard_normal() -> Normal {
    Normal::standard()
}

/// How the cases of a sweep are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Every combination of every parameter's levels.
    Grid,
    /// Independent uniform points of the unit cube.
    Random,
    /// One case in each of `n` equal strata of every axis.
    LatinHypercube,
}

/// Most cases a design may have.
pub const MAX_CASES: usize = 10_000_000;

/// The combinations of a full grid over parameters with these numbers of levels, the first
/// parameter varying slowest: `levels.iter().product()` rows of level indices.
pub fn grid(levels: &[usize]) -> Result<Vec<Vec<usize>>, Error> {
    if levels.is_empty() || levels.contains(&0) {
        return Err(Error::BadDesign(
            "a grid needs at least one parameter, each with at least one level".into(),
        ));
    }
    let total = levels
        .iter()
        .try_fold(1usize, |n, &k| n.checked_mul(k).filter(|&n| n <= MAX_CASES))
        .ok_or_else(|| {
            Error::BadDesign(format!(
                "the grid has more than {MAX_CASES} cases: fewer levels, or random sampling"
            ))
        })?;
    Ok((0..total)
        .map(|mut k| {
            let mut row = vec![0; levels.len()];
            for (slot, &n) in row.iter_mut().zip(levels).rev() {
                *slot = k % n;
                k /= n;
            }
            row
        })
        .collect())
}

/// `cases` points of the open unit cube in `dims` dimensions, by random sampling or a Latin
/// hypercube, from `seed` (the same seed gives the same points).
pub fn unit_points(
    sampling: Sampling,
    cases: usize,
    dims: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>, Error> {
    if cases == 0 || cases > MAX_CASES || dims == 0 {
        return Err(Error::BadDesign(format!(
            "a sample needs 1 to {MAX_CASES} cases and at least one parameter, got {cases} cases \
             of {dims} parameters"
        )));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let open01 = |rng: &mut ChaCha8Rng| rng.sample(rand::distr::Open01);
    let mut points = vec![vec![0.0; dims]; cases];
    match sampling {
        Sampling::Grid => {
            return Err(Error::BadDesign(
                "a grid has levels, not sampled points (see `grid`)".into(),
            ));
        }
        Sampling::Random => {
            for p in &mut points {
                for u in p.iter_mut() {
                    *u = open01(&mut rng);
                }
            }
        }
        Sampling::LatinHypercube => {
            let mut strata: Vec<usize> = (0..cases).collect();
            for d in 0..dims {
                strata.shuffle(&mut rng);
                for (p, &k) in points.iter_mut().zip(&strata) {
                    p[d] = (k as f64 + open01(&mut rng)) / cases as f64;
                }
            }
        }
    }
    Ok(points)
}

/// The value at probability `p` of a sample (type 7: linear between order statistics).
/// `sorted` must be sorted and not empty; `p` in [0, 1].
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let (i, f) = (h.floor() as usize, h - h.floor());
    match sorted.get(i + 1) {
        Some(next) => sorted[i] + f * (next - sorted[i]),
        None => sorted[i],
    }
}

/// Ranks from 1, ties given their average rank.
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let j = i + order[i..]
            .iter()
            .take_while(|&&k| x[k] == x[order[i]])
            .count();
        let average = 0.5 * ((i + 1) + j) as f64;
        for &k in &order[i..j] {
            r[k] = average;
        }
        i = j;
    }
    r
}

/// Spearman's rank correlation of two equally long samples: Pearson's correlation of their
/// ranks. `None` when fewer than 3 pairs or either sample is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let mean = (x.len() + 1) as f64 / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mean) * (b - mean);
        sxx += (a - mean) * (a - mean);
        syy += (b - mean) * (b - mean);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// How close the job came to each drive's and the pump's limit: the largest ratio of load to
/// limit over its strokes (1 where the limit stopped it). A step's load is its mean over the
/// step (half a rod at most, [`crate::mission::Stepping`]); the job's own limit checks, which
/// end it, are at each step's ends.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct LimitUse {
    /// Rotary torque over the torque its envelope gives at that speed.
    pub rotary: f64,
    /// Mast force over the force its envelope gives at that speed.
    pub mast: f64,
    /// The pump's most used limit: flow, pressure or shaft power.
    pub pump: f64,
}

impl LimitUse {
    /// The limit closest to binding: `"rotary"`, `"mast"` or `"pump"`.
    pub fn binding(&self) -> &'static str {
        [
            ("rotary", self.rotary),
            ("mast", self.mast),
            ("pump", self.pump),
        ]
        .into_iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or("rotary", |(name, _)| name)
    }

    /// The use of the limit closest to binding.
    pub fn most(&self) -> f64 {
        self.rotary.max(self.mast).max(self.pump)
    }
}

/// A job's figures as one row of a sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct JobFigures {
    /// Duration, s.
    pub duration: f64,
    /// Energy drawn, J.
    pub energy: f64,
    /// Mean power, W.
    pub mean_power: f64,
    /// Peak power, W.
    pub peak_power: f64,
    /// Lowest state of charge on a battery.
    pub lowest_state_of_charge: Option<f64>,
    /// State of charge at the end on a battery.
    pub final_state_of_charge: Option<f64>,
    /// Whether every phase was done.
    pub finished: bool,
    /// Why the job stopped, in kebab case (`rotary-limit`, `battery-empty`, …), if it did.
    pub reason: Option<&'static str>,
    /// The reason's sentence, if it stopped.
    pub reason_message: Option<String>,
    /// How close each limit came.
    pub limit_use: LimitUse,
    /// Energy per kind of phase, J, in the order of [`PHASE_KINDS`] (the reaming passes added).
    pub energy_by_phase: [f64; 7],
}

/// The kinds of phase of [`JobFigures::energy_by_phase`], in its order.
pub const PHASE_KINDS: [PhaseKind; 7] = [
    PhaseKind::Installation,
    PhaseKind::PilotBore,
    PhaseKind::ToolChange,
    PhaseKind::Reaming,
    PhaseKind::TripIn,
    PhaseKind::Pullback,
    PhaseKind::Uninstall,
];

impl JobFigures {
    /// Whether the job is feasible for an optimisation: it finished (no limit stopped it, the
    /// pack did not run out) and no drive or pump used more than `1 − margin` of its limit.
    pub fn feasible(&self, margin: f64) -> bool {
        let (u, most) = (&self.limit_use, 1.0 - margin);
        self.finished && u.rotary <= most && u.mast <= most && u.pump <= most
    }

    /// The figures of `result`, the simulation of `job`.
    pub fn of(job: &Job, result: &JobResult) -> Self {
        let mut limit_use = LimitUse::default();
        let rig = &job.rig;
        for s in result
            .samples
            .iter()
            .filter(|s| s.activity == Activity::Stroke)
        {
            let rotary = rig.rotary.max_output_effort(s.rotary_speed);
            let mast = rig.mast.max_output_effort(s.axial_speed.abs());
            let pump = &rig.pump;
            limit_use.rotary = limit_use.rotary.max(s.rig_torque / rotary);
            limit_use.mast = limit_use.mast.max(s.rig_force.abs() / mast);
            limit_use.pump = limit_use
                .pump
                .max(s.flow / pump.max_flow)
                .max(s.pump_pressure / pump.max_pressure)
                .max(pump.power(s.flow, s.pump_pressure) / pump.max_power);
        }
        let (reason, reason_message) = match &result.ending {
            Ending::Finished => (None, None),
            Ending::Interrupted(why) => {
                match why {
                    Interruption::RotaryLimit { .. } => {
                        limit_use.rotary = limit_use.rotary.max(1.0)
                    }
                    Interruption::MastLimit { .. } => limit_use.mast = limit_use.mast.max(1.0),
                    Interruption::PumpLimit { .. } => limit_use.pump = limit_use.pump.max(1.0),
                    _ => {}
                }
                (Some(reason_kind(why)), Some(why.to_string()))
            }
        };
        let mut energy_by_phase = [0.0; 7];
        for p in &result.phases {
            if let Some(k) = PHASE_KINDS.iter().position(|&k| k == p.kind) {
                energy_by_phase[k] += p.energy;
            }
        }
        Self {
            duration: result.duration(),
            energy: result.energy(),
            mean_power: result.mean_power(),
            peak_power: result.peak_power(),
            lowest_state_of_charge: result.lowest_state_of_charge(),
            final_state_of_charge: result.final_state_of_charge(),
            finished: result.ending == Ending::Finished,
            reason,
            reason_message,
            limit_use,
            energy_by_phase,
        }
    }
}

/// What an optimisation's objective gives at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// The value to minimise (meaningful where feasible).
    pub objective: f64,
    /// Whether the point meets every constraint.
    pub feasible: bool,
}

/// The best feasible point an optimisation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Its coordinates in the unit cube.
    pub point: Vec<f64>,
    /// Its objective.
    pub objective: f64,
    /// Points evaluated in all.
    pub evaluations: usize,
}

/// Smallest spread of the simplex's objective values at which the search stops.
pub const OBJECTIVE_TOLERANCE: f64 = 1e-9;

struct Problem<F> {
    f: F,
    /// Most evaluations of `f`; once spent, every point costs the penalty unevaluated.
    budget: usize,
    /// The start, evaluated before the search: the first simplex's vertex is not run again.
    start: Vec<f64>,
    start_objective: f64,
    best: Rc<RefCell<Optimum>>,
    failure: Rc<RefCell<Option<String>>>,
}

impl<F: Fn(&[f64]) -> Result<Evaluation, String>> argmin::core::CostFunction for Problem<F> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let penalty = self.start_objective.abs() + 1.0;
        let outside: f64 = x.iter().map(|&u| (-u).max(u - 1.0).max(0.0)).sum();
        if *x == self.start {
            return Ok(self.start_objective);
        }
        let spent = self.best.borrow().evaluations >= self.budget;
        if outside > 0.0 || spent || self.failure.borrow().is_some() {
            return Ok(self.start_objective + penalty * (1.0 + outside));
        }
        self.best.borrow_mut().evaluations += 1;
        match (self.f)(x) {
            Ok(e) if e.feasible && e.objective.is_finite() => {
                let mut best = self.best.borrow_mut();
                if e.objective < best.objective {
                    best.point = x.clone();
                    best.objective = e.objective;
                }
                Ok(e.objective)
            }
            Ok(_) => Ok(self.start_objective + penalty),
            // argmin's Nelder–Mead unwraps a cost's error: the failure is kept, reported after
            // the run, and the points after it are not evaluated.
            Err(why) => {
                *self.failure.borrow_mut() = Some(why);
                Ok(self.start_objective + penalty)
            }
        }
    }
}

/// Minimise `f` over the unit cube from the feasible point `start`, with at most
/// `max_evaluations` evaluations of `f`, the start's included (Nelder–Mead; its first simplex
/// steps 0.1 along each axis, inward). `f` returns the objective and whether the point is
/// feasible, or why it failed.
pub fn minimize<E: std::fmt::Display, F: Fn(&[f64]) -> Result<Evaluation, E>>(
    f: F,
    start: &[f64],
    max_evaluations: usize,
) -> Result<Optimum, Error> {
    use argmin::core::Executor;
    if start.is_empty() || start.iter().any(|u| !(0.0..=1.0).contains(u)) {
        return Err(Error::Optimiser(format!(
            "the start must be a point of the unit cube, got {start:?}"
        )));
    }
    let first = f(start).map_err(|e| Error::Optimiser(e.to_string()))?;
    if !(first.feasible && first.objective.is_finite()) {
        return Err(Error::Optimiser(
            "the start is not feasible: the search needs a feasible start".into(),
        ));
    }
    let mut simplex = vec![start.to_vec()];
    for i in 0..start.len() {
        let mut v = start.to_vec();
        v[i] += if v[i] + 0.1 <= 1.0 { 0.1 } else { -0.1 };
        simplex.push(v);
    }
    let best = Rc::new(RefCell::new(Optimum {
        point: start.to_vec(),
        objective: first.objective,
        evaluations: 1,
    }));
    let failure = Rc::new(RefCell::new(None));
    let problem = Problem {
        f: |u: &[f64]| f(u).map_err(|e| e.to_string()),
        budget: max_evaluations,
        start: start.to_vec(),
        start_objective: first.objective,
        best: best.clone(),
        failure: failure.clone(),
    };
    let solver = argmin::solver::neldermead::NelderMead::new(simplex)
        .with_sd_tolerance(OBJECTIVE_TOLERANCE * (first.objective.abs() + 1.0))
        .map_err(|e| Error::Optimiser(e.to_string()))?;
    // Each iteration evaluates at least one point: as many iterations as evaluations spend the
    // budget, the points after it costing the penalty unevaluated.
    let run = Executor::new(problem, solver)
        .configure(|state| state.max_iters(max_evaluations as u64))
        .run();
    if let Some(why) = failure.borrow_mut().take() {
        return Err(Error::Optimiser(why));
    }
    run.map_err(|e| Error::Optimiser(e.to_string()))?;
    Ok(best.borrow().clone())
}

/// The kebab-case name of an interruption, as its JSON `kind`.
pub fn reason_kind(why: &Interruption) -> &'static str {
    match why {
        Interruption::RotaryLimit { .. } => "rotary-limit",
        Interruption::MastLimit { .. } => "mast-limit",
        Interruption::PumpLimit { .. } => "pump-limit",
        Interruption::CutNotSplit { .. } => "cut-not-split",
        Interruption::ToolStalled { .. } => "tool-stalled",
        Interruption::BatteryEmpty => "battery-empty",
        Interruption::PackLimit { .. } => "pack-limit",
    }
}

#[cfg(test)]
mod tests;
