//! The one ODE driver of the crate: diffsol's variable-step BDF with a dense LU, on a Jacobian
//! built by forward differences of the right-hand side. The torsional string and the tracked
//! vehicle both integrate through [`integrate`]; each keeps only its own stepping loop (output
//! sampling, or a controller's zero-order hold).
//!
//! **Jacobian strategy.** diffsol asks for products `J·v`; each is `(f(x + h·v) − f(x))/h` with
//! `h = 10⁻⁷ (1 + max|xᵢ|)/max|vᵢ|`, the maxima over the components that `v` moves. `f(x)` is
//! evaluated once per point and reused for every column of that point. Components marked passive
//! (integrals of a power, a position that nothing reads) have a zero column: they are skipped.
//!
//! Left out: analytic Jacobians, sparse storage (the systems have at most a few hundred states),
//! events and root finding.

use diffsol::error::DiffsolError;
use diffsol::{
    NalgebraLU, NalgebraMat, NalgebraVec, OdeBuilder, OdeEquations, OdeSolverMethod,
    OdeSolverStopReason, Vector,
};
use std::cell::RefCell;
use std::marker::PhantomData;

/// Tolerances and limits of one integration.
pub(crate) struct Settings<'a> {
    /// Relative tolerance.
    pub relative_tolerance: f64,
    /// Absolute tolerance per state, in the state's unit.
    pub absolute_tolerances: &'a [f64],
    /// First step tried, s.
    pub first_step: f64,
    /// Most steps before the solver gives up.
    pub max_steps: usize,
}

/// What one BDF step reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reached {
    /// An internal step short of the stop time.
    Step,
    /// The stop time.
    StopTime,
}

/// The running solver, as the caller's stepping loop sees it.
pub(crate) trait Stepper {
    /// Takes one step.
    fn step(&mut self) -> Result<Reached, DiffsolError>;
    /// Time reached, s.
    fn time(&self) -> f64;
    /// Copies the present state into `out`.
    fn copy_state(&self, out: &mut [f64]);
    /// The state at `t` within the last step (dense output).
    fn interpolate(&self, t: f64) -> Result<Vec<f64>, DiffsolError>;
    /// Sets the time the next steps must stop at.
    fn set_stop_time(&mut self, t: f64) -> Result<(), DiffsolError>;
    /// Replaces the state's derivative (after a held input jumped), so the next step restarts
    /// from it.
    fn set_derivative(&mut self, dy: &[f64]);
    /// Steps taken so far.
    fn steps(&self) -> usize;
}

/// Integrates `dx/dt = f(t, x)` from `y0` at `t = 0`: builds the BDF solver and hands it to
/// `drive`, which steps it. `passive[i]` marks a state no right-hand side reads.
pub(crate) fn integrate<F, R>(
    f: F,
    passive: &[bool],
    y0: &[f64],
    settings: &Settings<'_>,
    drive: impl FnOnce(&mut dyn Stepper) -> R,
) -> Result<R, DiffsolError>
where
    F: Fn(f64, &[f64], &mut [f64]),
{
    let n = y0.len();
    let base = RefCell::new((f64::NAN, Vec::<f64>::new(), Vec::<f64>::new()));
    let shifted = RefCell::new(vec![0.0; n]);
    let rhs = |x: &[f64], _p: &[f64], t: f64, y: &mut [f64]| f(t, x, y);
    let jac = |x: &[f64], _p: &[f64], t: f64, v: &[f64], y: &mut [f64]| {
        let vnorm = v
            .iter()
            .zip(passive)
            .filter(|(_, p)| !**p)
            .fold(0.0f64, |m, (a, _)| m.max(a.abs()));
        if vnorm == 0.0 {
            y.iter_mut().for_each(|a| *a = 0.0);
            return;
        }
        let xs = x
            .iter()
            .zip(v)
            .filter(|(_, b)| **b != 0.0)
            .fold(0.0f64, |m, (a, _)| m.max(a.abs()));
        let h = 1e-7 * (1.0 + xs) / vnorm;
        let mut shifted = shifted.borrow_mut();
        for ((s, a), b) in shifted.iter_mut().zip(x).zip(v) {
            *s = a + h * b;
        }
        // diffsol builds the Jacobian column by column at one (t, x): evaluate f(t, x) once.
        let mut cache = base.borrow_mut();
        let (ct, cx, cf) = &mut *cache;
        if *ct != t || cx.as_slice() != x {
            *ct = t;
            cx.clear();
            cx.extend_from_slice(x);
            cf.resize(x.len(), 0.0);
            f(t, x, cf);
        }
        f(t, &shifted[..], y);
        for (a, b) in y.iter_mut().zip(cf.iter()) {
            *a = (*a - b) / h;
        }
    };
    let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
        .rtol(settings.relative_tolerance)
        .atol(settings.absolute_tolerances.to_vec())
        .h0(settings.first_step)
        .rhs_implicit(rhs, jac)
        .init(
            |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(y0),
            n,
        )
        .build()?;
    problem.ode_options.max_number_timesteps = settings.max_steps;
    let solver = problem.bdf::<NalgebraLU<f64>>()?;
    let mut stepper = Bdf(solver, PhantomData);
    Ok(drive(&mut stepper))
}

/// A diffsol solver behind [`Stepper`].
struct Bdf<S, Eqn>(S, PhantomData<fn() -> Eqn>);

impl<'a, S, Eqn> Stepper for Bdf<S, Eqn>
where
    Eqn: OdeEquations<T = f64, V = NalgebraVec<f64>> + 'a,
    S: OdeSolverMethod<'a, Eqn>,
{
    fn step(&mut self) -> Result<Reached, DiffsolError> {
        Ok(match self.0.step()? {
            OdeSolverStopReason::TstopReached => Reached::StopTime,
            OdeSolverStopReason::InternalTimestep | OdeSolverStopReason::RootFound(..) => {
                Reached::Step
            }
        })
    }

    fn time(&self) -> f64 {
        self.0.state().t
    }

    fn copy_state(&self, out: &mut [f64]) {
        let y = self.0.state().y;
        for (k, v) in out.iter_mut().enumerate() {
            *v = y[k];
        }
    }

    fn interpolate(&self, t: f64) -> Result<Vec<f64>, DiffsolError> {
        Ok(self.0.interpolate(t)?.clone_as_vec())
    }

    fn set_stop_time(&mut self, t: f64) -> Result<(), DiffsolError> {
        self.0.set_stop_time(t)
    }

    fn set_derivative(&mut self, dy: &[f64]) {
        let state = self.0.state_mut();
        for (k, d) in dy.iter().enumerate() {
            state.dy[k] = *d;
        }
    }

    fn steps(&self) -> usize {
        self.0.get_statistics().number_of_steps
    }
}
