//! Iterative LQR with box limits on the control (control-limited DDP: Tassa,
//! Mansard and Todorov, ICRA 2014): minimises
//! `J = Σₖ₌₀^{H−1} ℓ(k, xₖ, uₖ) + ℓ_f(x_H)` over `u₀ … u_{H−1}` in the box, with
//! `xₖ₊₁ = f(xₖ, uₖ)` from a given `x₀`.
//!
//! An iteration linearises `f` along the trajectory, runs the backward pass
//! `Q_x = ℓ_x + AᵀV_x`, `Q_u = ℓ_u + BᵀV_x`, `Q_xx = ℓ_xx + AᵀV_xxA`,
//! `Q_uu = ℓ_uu + BᵀV_xxB`, `Q_ux = ℓ_ux + BᵀV_xxA`, takes the step `δuₖ = kₖ + Kₖ δxₖ`
//! from the box QP `min ½ δuᵀ(Q_uu + μI)δu + Q_uᵀδu` over the box about `uₖ`
//! (its feedback `K` is zero on the clamped controls, `−Q_uu,ff⁻¹ Q_ux,f` on the
//! free ones), carries `V_x = Q_x + KᵀQ_uu k + KᵀQ_u + Q_uxᵀk`,
//! `V_xx = Q_xx + KᵀQ_uu K + KᵀQ_ux + Q_uxᵀK` back, and searches the rollout
//! `ûₖ = clamp(uₖ + α kₖ + Kₖ (x̂ₖ − xₖ))` over `α = 1, ½, …, 2⁻¹⁰`: a step is accepted
//! when the cost falls by at least 10⁻⁴ of the predicted `−(α Σ kᵀQ_u + α²/2 Σ kᵀQ_uu k)`.
//! A backward pass that meets a `Q_uu + μI` not positive definite, or a line
//! search that fails, raises the regularisation `μ` tenfold; an accepted step lowers it.
//!
//! Convergence: the norm of the gradient of `J` in the controls, projected onto
//! the box (zero on a control at a bound the gradient pushes against), from the
//! adjoints `λ_H = ℓ_f,x`, `λₖ = ℓ_x + Aᵀλₖ₊₁`, `∂J/∂uₖ = ℓ_u + Bᵀλₖ₊₁`; or an
//! expected improvement below the tolerance.
//!
//! The trajectories live in buffers allocated once, by [`Ilqr::new`]: an
//! iteration allocates nothing.

use super::{box_qp, Bounds, Curvature, Dynamics, Error, RunningCost, RunningExpansion, TerminalCost};
use nalgebra::{RealField, SMatrix, SVector};

/// The line search's steps `α = 2⁻ⁱ`, `i < LINE_SEARCH`.
const LINE_SEARCH: usize = 11;
/// The fraction of the predicted decrease a step must achieve.
const ACCEPT: f64 = 1e-4;
/// The regularisation's factor up (a failure) and down (a success).
const REGULARISATION_FACTOR: f64 = 10.0;
/// Below this the regularisation is dropped to 0.
const REGULARISATION_MIN: f64 = 1e-8;

/// What the optimiser minimises: dynamics, costs and the box of the controls.
#[derive(Debug)]
pub struct Problem<'a, D, L, F, T: RealField + Copy, const NU: usize> {
    /// `x⁺ = f(x, u)`.
    pub dynamics: &'a D,
    /// `ℓ(k, x, u)`.
    pub running: &'a L,
    /// `ℓ_f(x)`.
    pub terminal: &'a F,
    /// The limits of every `uₖ`.
    pub bounds: Bounds<T, NU>,
}

impl<D, L, F, T: RealField + Copy, const NU: usize> Clone for Problem<'_, D, L, F, T, NU> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<D, L, F, T: RealField + Copy, const NU: usize> Copy for Problem<'_, D, L, F, T, NU> {}

/// When to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options<T> {
    /// Iterations at most ([`Ilqr::solve`]).
    pub iterations: usize,
    /// Converged when the projected gradient's norm is at most this.
    pub gradient_tolerance: T,
    /// Converged when the expected improvement is at most this times `1 + J`.
    pub improvement_tolerance: T,
    /// Give up when the regularisation `μ` passes this.
    pub max_regularisation: T,
    /// DDP: add the dynamics' second-order terms `Σᵢ λᵢ ∇²fᵢ` ([`Dynamics::curvature`],
    /// contracted with the adjoints) to `Q_xx`, `Q_ux`, `Q_uu`, which makes an
    /// iteration Newton's step (quadratic convergence) instead of Gauss–Newton's.
    pub second_order: bool,
}

impl<T: RealField + Copy> Default for Options<T> {
    /// 200 iterations, gradient tolerance 10⁻⁶, relative improvement 10⁻¹⁰, `μ ≤ 10¹⁰`, iLQR
    /// (Gauss–Newton: no second-order terms of the dynamics).
    fn default() -> Self {
        Options {
            iterations: 200,
            gradient_tolerance: nalgebra::convert(1e-6),
            improvement_tolerance: nalgebra::convert(1e-10),
            max_regularisation: nalgebra::convert(1e10),
            second_order: false,
        }
    }
}

/// What one iteration did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iteration<T> {
    /// The cost after the iteration (the previous one if no step was accepted).
    pub cost: T,
    /// The step `α` accepted, `None` if none was.
    pub step: Option<T>,
    /// The improvement the backward pass predicted for `α = 1`, `−(Σ kᵀQ_u + ½ Σ kᵀQ_uu k)`.
    pub expected_improvement: T,
    /// The projected gradient's norm at the trajectory the iteration started from.
    pub gradient: T,
    /// The regularisation `μ` of the backward pass.
    pub regularisation: T,
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary<T> {
    /// Iterations run.
    pub iterations: usize,
    /// Whether a tolerance was met (else the iteration limit stopped it).
    pub converged: bool,
    /// The last iteration.
    pub last: Iteration<T>,
}

/// The optimiser: a problem, the current trajectory and the buffers of an iteration.
pub struct Ilqr<'a, D, L, F, T: RealField + Copy, const NX: usize, const NU: usize> {
    problem: Problem<'a, D, L, F, T, NU>,
    options: Options<T>,
    x: Vec<SVector<T, NX>>,
    u: Vec<SVector<T, NU>>,
    trial_x: Vec<SVector<T, NX>>,
    trial_u: Vec<SVector<T, NU>>,
    a: Vec<SMatrix<T, NX, NX>>,
    b: Vec<SMatrix<T, NX, NU>>,
    /// The costs' expansions along the trajectory (`ℓ` at every step, then `ℓ_f`).
    expansions: Vec<RunningExpansion<T, NX, NU>>,
    terminal: (SVector<T, NX>, SMatrix<T, NX, NX>),
    curvature: Vec<Curvature<T, NX, NU>>,
    feedforward: Vec<SVector<T, NU>>,
    feedback: Vec<SMatrix<T, NU, NX>>,
    cost: T,
    regularisation: T,
}

/// The sums of the backward pass: `Σ kᵀQ_u` and `Σ kᵀQ_uu k`.
struct Backward<T> {
    linear: T,
    quadratic: T,
}

impl<'a, D, L, F, T, const NX: usize, const NU: usize> Ilqr<'a, D, L, F, T, NX, NU>
where
    D: Dynamics<T, NX, NU>,
    L: RunningCost<T, NX, NU>,
    F: TerminalCost<T, NX>,
    T: RealField + Copy,
{
    /// The optimiser of `problem` from `x₀` with the initial controls `controls`
    /// (clamped into the box; their number is the horizon). `Err` for an empty
    /// horizon, a non-finite `x₀` or control, or a rollout that fails.
    pub fn new(
        problem: Problem<'a, D, L, F, T, NU>,
        x0: SVector<T, NX>,
        controls: &[SVector<T, NU>],
        options: Options<T>,
    ) -> Result<Self, Error> {
        let horizon = controls.len();
        if horizon == 0 {
            return Err(Error::Parameter { name: "horizon", value: 0.0, requirement: "≥ 1" });
        }
        super::check_finite("x0", x0.iter())?;
        super::check_finite("controls", controls.iter().flat_map(|u| u.iter()))?;
        let (mut x, mut u) = (vec![x0; horizon + 1], vec![SVector::zeros(); horizon]);
        let cost = rollout(&problem, &mut x, &mut u, |k, _| problem.bounds.clamp(&controls[k]))?;
        Ok(Ilqr {
            problem,
            options,
            trial_x: x.clone(),
            trial_u: u.clone(),
            x,
            u,
            a: vec![SMatrix::zeros(); horizon],
            b: vec![SMatrix::zeros(); horizon],
            expansions: vec![
                RunningExpansion {
                    lx: SVector::zeros(),
                    lu: SVector::zeros(),
                    lxx: SMatrix::zeros(),
                    luu: SMatrix::zeros(),
                    lux: SMatrix::zeros(),
                };
                horizon
            ],
            terminal: (SVector::zeros(), SMatrix::zeros()),
            curvature: vec![Curvature { xx: SMatrix::zeros(), ux: SMatrix::zeros(), uu: SMatrix::zeros() }; horizon],
            feedforward: vec![SVector::zeros(); horizon],
            feedback: vec![SMatrix::zeros(); horizon],
            cost,
            regularisation: T::zero(),
        })
    }

    /// The states `x₀ … x_H` of the current trajectory.
    pub fn states(&self) -> &[SVector<T, NX>] {
        &self.x
    }

    /// Its controls `u₀ … u_{H−1}`.
    pub fn controls(&self) -> &[SVector<T, NU>] {
        &self.u
    }

    /// The feedback gains `Kₖ` of the last backward pass: `uₖ + Kₖ (x − xₖ)` tracks the
    /// trajectory (clamp it into the box).
    pub fn gains(&self) -> &[SMatrix<T, NU, NX>] {
        &self.feedback
    }

    /// Its cost `J`.
    pub fn cost(&self) -> T {
        self.cost
    }

    /// Iterates until the projected gradient or the expected improvement is below
    /// its tolerance, or [`Options::iterations`], calling `observe` after each
    /// iteration. `Err` as [`Ilqr::iterate`].
    pub fn solve(&mut self, mut observe: impl FnMut(&Iteration<T>)) -> Result<Summary<T>, Error> {
        let mut iterations = 0;
        loop {
            let last = self.iterate()?;
            observe(&last);
            iterations += 1;
            let converged = last.gradient <= self.options.gradient_tolerance
                || last.expected_improvement <= self.options.improvement_tolerance * (T::one() + self.cost.abs());
            if converged || iterations >= self.options.iterations {
                return Ok(Summary { iterations, converged, last });
            }
        }
    }

    /// One iteration: linearise, the adjoints (the gradient, and DDP's curvature),
    /// backward pass (raising `μ` until it succeeds), line search. `Err` when a
    /// linearisation fails or `μ` passes its maximum.
    pub fn iterate(&mut self) -> Result<Iteration<T>, Error> {
        let horizon = self.u.len();
        for k in 0..horizon {
            let (x, u) = (&self.x[k], &self.u[k]);
            let l = self.problem.dynamics.linearise(x, u)?;
            (self.a[k], self.b[k]) = (l.a, l.b);
            self.expansions[k] = self.problem.running.expansion(k, x, u);
        }
        self.terminal = self.problem.terminal.expansion(&self.x[horizon]);
        let gradient = self.adjoints()?;
        let up: T = nalgebra::convert(REGULARISATION_FACTOR);
        let backward = loop {
            if let Some(b) = self.backward(self.options.second_order) {
                break b;
            }
            if self.options.second_order {
                if let Some(b) = self.backward(false) {
                    break b;
                }
            }
            self.regularisation = (self.regularisation * up).max(nalgebra::convert(REGULARISATION_MIN));
            if self.regularisation > self.options.max_regularisation {
                return Err(Error::NotPositiveDefinite { what: "Q_uu + μI at the largest μ" });
            }
        };
        let mut iteration = Iteration {
            cost: self.cost,
            step: None,
            expected_improvement: -(backward.linear + backward.quadratic * nalgebra::convert(0.5)),
            gradient,
            regularisation: self.regularisation,
        };
        let mut alpha = T::one();
        for _ in 0..LINE_SEARCH {
            let predicted = -(backward.linear + backward.quadratic * alpha * nalgebra::convert(0.5)) * alpha;
            if let Some(cost) = self.trial(alpha) {
                if cost < self.cost && self.cost - cost >= predicted * nalgebra::convert(ACCEPT) {
                    core::mem::swap(&mut self.x, &mut self.trial_x);
                    core::mem::swap(&mut self.u, &mut self.trial_u);
                    self.cost = cost;
                    (iteration.cost, iteration.step) = (cost, Some(alpha));
                    let down = self.regularisation / up;
                    self.regularisation = if down < nalgebra::convert(REGULARISATION_MIN) { T::zero() } else { down };
                    return Ok(iteration);
                }
            }
            alpha *= nalgebra::convert(0.5);
        }
        self.regularisation = (self.regularisation * up).max(nalgebra::convert(REGULARISATION_MIN));
        Ok(iteration)
    }

    /// The rollout of `uₖ + α kₖ + Kₖ (x̂ₖ − xₖ)` into the trial buffers: its cost, `None`
    /// if a step fails.
    fn trial(&mut self, alpha: T) -> Option<T> {
        let (x, ff, fb, bounds) = (&self.x, &self.feedforward, &self.feedback, &self.problem.bounds);
        rollout(&self.problem, &mut self.trial_x, &mut self.trial_u, |k, xk| {
            bounds.clamp(&(self.u[k] + ff[k] * alpha + fb[k] * (xk - x[k])))
        })
        .ok()
    }

    /// The adjoints `λ_H = ℓ_f,x`, `λₖ = ℓ_x + Aᵀλₖ₊₁` along the trajectory: the norm
    /// of the projected gradient `∂J/∂uₖ = ℓ_u + Bᵀλₖ₊₁`, and with
    /// [`Options::second_order`] the curvature of `λₖ₊₁ᵀ f` at every step.
    fn adjoints(&mut self) -> Result<T, Error> {
        let mut adjoint = self.terminal.0;
        let mut gradient_squared = T::zero();
        for k in (0..self.u.len()).rev() {
            let (x, u, l) = (&self.x[k], &self.u[k], &self.expansions[k]);
            gradient_squared +=
                projected(&(l.lu + self.b[k].transpose() * adjoint), u, &self.problem.bounds).norm_squared();
            if self.options.second_order {
                self.curvature[k] = self.problem.dynamics.curvature(x, u, &adjoint)?;
            }
            adjoint = l.lx + self.a[k].transpose() * adjoint;
        }
        Ok(gradient_squared.sqrt())
    }

    /// The backward pass at the regularisation `μ`; `None` when a `Q_uu + μI` is
    /// not positive definite on its free set.
    fn backward(&mut self, second_order: bool) -> Option<Backward<T>> {
        let bounds = self.problem.bounds;
        let horizon = self.u.len();
        let (mut vx, mut vxx) = self.terminal;
        let mut sums = Backward { linear: T::zero(), quadratic: T::zero() };
        let half: T = nalgebra::convert(0.5);
        for k in (0..horizon).rev() {
            let (a, b, u) = (&self.a[k], &self.b[k], &self.u[k]);
            let l = &self.expansions[k];
            let (vxx_a, vxx_b) = (vxx * a, vxx * b);
            let qx = l.lx + a.transpose() * vx;
            let qu = l.lu + b.transpose() * vx;
            let (mut qxx, mut quu, mut qux) =
                (l.lxx + a.transpose() * vxx_a, l.luu + b.transpose() * vxx_b, l.lux + b.transpose() * vxx_a);
            if second_order {
                let c = &self.curvature[k];
                (qxx, quu, qux) = (qxx + c.xx, quu + c.uu, qux + c.ux);
            }
            let regularised = quu + SMatrix::<T, NU, NU>::identity() * self.regularisation;
            let qp = box_qp::solve(&regularised, &qu, &bounds.about(u), &self.feedforward[k])?;
            let free_qux = box_qp::on_free(&qux, &qp.is_free);
            let (kk, gain) = (qp.x, -qp.free.solve_columns(&free_qux));
            vx = qx + gain.transpose() * (quu * kk + qu) + qux.transpose() * kk;
            vxx = qxx + gain.transpose() * (quu * gain + qux) + qux.transpose() * gain;
            vxx = (vxx + vxx.transpose()) * half;
            sums.linear += kk.dot(&qu);
            sums.quadratic += kk.dot(&(quu * kk));
            (self.feedforward[k], self.feedback[k]) = (kk, gain);
        }
        Some(sums)
    }
}

/// `x₁ … x_H` from `x₀ = x[0]` under `uₖ = control(k, xₖ)` (written into `u`), and the cost.
fn rollout<D, L, F, T, const NX: usize, const NU: usize>(
    problem: &Problem<'_, D, L, F, T, NU>,
    x: &mut [SVector<T, NX>],
    u: &mut [SVector<T, NU>],
    mut control: impl FnMut(usize, &SVector<T, NX>) -> SVector<T, NU>,
) -> Result<T, Error>
where
    D: Dynamics<T, NX, NU>,
    L: RunningCost<T, NX, NU>,
    F: TerminalCost<T, NX>,
    T: RealField + Copy,
{
    let mut cost = T::zero();
    for k in 0..u.len() {
        u[k] = control(k, &x[k]);
        cost += problem.running.value(k, &x[k], &u[k]);
        x[k + 1] = problem.dynamics.step(&x[k], &u[k])?;
    }
    Ok(cost + problem.terminal.value(&x[u.len()]))
}

/// The gradient `g` at `u` projected onto the box: zero where `u` is at a bound
/// that `−g` points out of.
fn projected<T: RealField + Copy, const NU: usize>(
    g: &SVector<T, NU>,
    u: &SVector<T, NU>,
    bounds: &Bounds<T, NU>,
) -> SVector<T, NU> {
    box_qp::on_free(g, &box_qp::free_set(u, g, bounds))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimal::{Linearisation, QuadraticCost, StateCost};
    use core::f64::consts::PI;
    use nalgebra::{Matrix1, Matrix2, Vector1, Vector2};

    /// A pendulum `θ̈ = −(g/l) sin θ + u/(m l²)` (θ from hanging, `m = l = 1`) stepped
    /// by semi-implicit Euler over `h`, with its derivatives by hand.
    struct Pendulum {
        h: f64,
    }

    const G: f64 = 9.81;

    impl Dynamics<f64, 2, 1> for Pendulum {
        fn step(&self, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, Error> {
            let w = x[1] + self.h * (-G * x[0].sin() + u[0]);
            Ok(Vector2::new(x[0] + self.h * w, w))
        }

        fn linearise(&self, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Linearisation<f64, 2, 1>, Error> {
            let (h, c) = (self.h, G * x[0].cos());
            Ok(Linearisation {
                next: self.step(x, u)?,
                a: Matrix2::new(1.0 - h * h * c, h, -h * c, 1.0),
                b: Vector2::new(h * h, h),
            })
        }
    }

    /// The swing-up: 5 s of 20 ms from hanging at rest to upright, `|u| ≤ limit`
    /// (the weight's torque is at most `g = 9.81`).
    fn swing_up(limit: f64) -> (Pendulum, QuadraticCost<f64, 2, 1>, StateCost<f64, 2>, Bounds<f64, 1>) {
        let upright = Vector2::new(PI, 0.0);
        let none = StateCost::new(upright, Matrix2::zeros()).unwrap();
        let running = QuadraticCost::new(none, Vector1::zeros(), Matrix1::new(0.01)).unwrap();
        let terminal = StateCost::new(upright, Matrix2::identity() * 100.0).unwrap();
        (Pendulum { h: 0.02 }, running, terminal, Bounds::symmetric([limit]).unwrap())
    }

    /// Iterates the swing-up under `|u| ≤ limit` to a projected gradient of 10⁻⁶,
    /// checking that every iteration lowers the cost or keeps it (no step accepted).
    fn optimise(limit: f64) -> (Vec<Vector2<f64>>, Vec<Vector1<f64>>) {
        let (pendulum, running, terminal, bounds) = swing_up(limit);
        let problem = Problem { dynamics: &pendulum, running: &running, terminal: &terminal, bounds };
        let mut ilqr = Ilqr::new(problem, Vector2::zeros(), &[Vector1::zeros(); 250], Options::default()).unwrap();
        let (mut cost, mut accepted) = (ilqr.cost(), 0);
        let last = (0..200)
            .map(|_| ilqr.iterate().unwrap())
            .inspect(|it| {
                assert!(it.cost < cost || (it.step.is_none() && it.cost == cost), "{it:?} after {cost}");
                accepted += it.step.is_some() as usize;
                cost = it.cost;
            })
            .find(|it| it.gradient < 1e-6)
            .unwrap();
        assert!(accepted > 5, "{last:?}, {accepted} accepted");
        (ilqr.states().to_vec(), ilqr.controls().to_vec())
    }

    #[test]
    fn the_pendulum_swings_up_within_its_torque_limit() {
        let (x, u) = optimise(2.5);
        let end = x[250];
        assert!((end[0] - PI).abs() < 0.05 && end[1].abs() < 0.1, "{end}");
        assert!(u.iter().all(|u| u[0].abs() <= 2.5));
        assert!(u.iter().filter(|u| u[0].abs() == 2.5).count() >= 5);
        // the limit binds: without it, the optimum reaches 3.08
        let (_, free) = optimise(1e3);
        assert!(free.iter().any(|u| u[0].abs() > 3.0));
    }

    /// The default curvature is the Hessian of `pᵀf`: for the pendulum
    /// `pᵀf = p₀x₀ + (h p₀ + p₁) w` with `w = x₁ + h (u − g sin x₀)`, so only
    /// `∂²/∂x₀² = (h p₀ + p₁) h g sin x₀` is not zero.
    #[test]
    fn the_curvature_is_the_hessian_of_the_contracted_step() {
        let (pendulum, h) = (Pendulum { h: 0.02 }, 0.02);
        let (x, u, p) = (Vector2::new(0.7, -1.3), Vector1::new(0.4), Vector2::new(2.0, -5.0));
        let c = pendulum.curvature(&x, &u, &p).unwrap();
        let exact = (h * p[0] + p[1]) * h * G * x[0].sin();
        assert!((c.xx[(0, 0)] - exact).abs() < 1e-9 * exact.abs(), "{} vs {exact}", c.xx[(0, 0)]);
        let rest = [c.xx[(0, 1)], c.xx[(1, 0)], c.xx[(1, 1)], c.ux[(0, 0)], c.ux[(0, 1)], c.uu[(0, 0)]];
        assert!(rest.iter().all(|v| v.abs() < 1e-9 * exact.abs()), "{c:?}");
    }

    /// DDP converges to iLQR's optimum in fewer iterations, its last step Newton's.
    #[test]
    fn ddp_converges_faster_to_the_same_swing_up() {
        let (pendulum, running, terminal, bounds) = swing_up(2.5);
        let problem = Problem { dynamics: &pendulum, running: &running, terminal: &terminal, bounds };
        let solve = |second_order| {
            let options = Options { second_order, ..Options::default() };
            let mut ilqr = Ilqr::new(problem, Vector2::zeros(), &[Vector1::zeros(); 250], options).unwrap();
            let mut gradients = vec![];
            let summary = ilqr.solve(|it| gradients.push(it.gradient)).unwrap();
            (summary, gradients)
        };
        let ((ddp, gradients), (gauss_newton, _)) = (solve(true), solve(false));
        assert!(ddp.converged && gauss_newton.converged, "{ddp:?} {gauss_newton:?}");
        assert!((ddp.last.cost - gauss_newton.last.cost).abs() < 1e-9 * ddp.last.cost);
        assert!(ddp.iterations < gauss_newton.iterations, "{} vs {}", ddp.iterations, gauss_newton.iterations);
        assert!(ddp.iterations <= 50 && gauss_newton.iterations <= 106, "25 and 53 seen");
        let [.., previous, last] = gradients[..] else { unreachable!() };
        assert!(last < 1e-2 * previous, "the last step is not Newton's: {previous} → {last}");
    }

    #[test]
    fn the_adjoint_gradient_is_the_finite_difference_of_the_cost() {
        let (pendulum, running, terminal, bounds) = swing_up(1e3);
        let problem = Problem { dynamics: &pendulum, running: &running, terminal: &terminal, bounds };
        let controls: Vec<_> = (0..50).map(|k| Vector1::new((k as f64 * 0.3).sin())).collect();
        let cost = |u: &[Vector1<f64>]| {
            let (mut x, mut buffer) = (vec![Vector2::zeros(); 51], vec![Vector1::zeros(); 50]);
            rollout(&problem, &mut x, &mut buffer, |k, _| u[k]).unwrap()
        };
        let eps = 1e-6; // central differences: error ~ eps² J''' ≈ 1e-10, rounding ~ 1e-16 J / eps ≈ 1e-8
        let fd: f64 = (0..50)
            .map(|k| {
                let (mut plus, mut minus) = (controls.clone(), controls.clone());
                plus[k][0] += eps;
                minus[k][0] -= eps;
                ((cost(&plus) - cost(&minus)) / (2.0 * eps)).powi(2)
            })
            .sum::<f64>()
            .sqrt();
        let mut ilqr = Ilqr::new(problem, Vector2::zeros(), &controls, Options::default()).unwrap();
        let it = ilqr.iterate().unwrap();
        assert!((it.gradient - fd).abs() < 1e-6 * fd, "{} vs {fd}", it.gradient);
    }

    /// On a linear system with a quadratic cost, one full step is the optimum.
    #[test]
    fn a_linear_quadratic_problem_converges_in_one_step() {
        struct DoubleIntegrator;
        impl Dynamics<f64, 2, 1> for DoubleIntegrator {
            fn step(&self, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, Error> {
                Ok(self.linearise(x, u)?.next)
            }
            fn linearise(&self, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Linearisation<f64, 2, 1>, Error> {
                let (a, b) = (Matrix2::new(1.0, 0.1, 0.0, 1.0), Vector2::new(0.005, 0.1));
                Ok(Linearisation { next: a * x + b * u, a, b })
            }
        }
        let goal = Vector2::new(1.0, 0.0);
        let tracking = StateCost::new(goal, Matrix2::identity()).unwrap();
        let running = QuadraticCost::new(tracking, Vector1::zeros(), Matrix1::new(0.1)).unwrap();
        let terminal = StateCost::new(goal, Matrix2::identity() * 10.0).unwrap();
        let problem = Problem {
            dynamics: &DoubleIntegrator,
            running: &running,
            terminal: &terminal,
            bounds: Bounds::unbounded(),
        };
        let mut ilqr = Ilqr::new(problem, Vector2::zeros(), &[Vector1::zeros(); 40], Options::default()).unwrap();
        let first = ilqr.iterate().unwrap();
        assert_eq!(first.step, Some(1.0));
        assert!((first.cost - (ilqr.cost())).abs() == 0.0);
        let second = ilqr.iterate().unwrap();
        assert!(second.gradient < 1e-12 * first.gradient && second.expected_improvement < 1e-20, "{second:?}");
        // the predicted improvement was the achieved one: the model is exact
        let start = Ilqr::new(problem, Vector2::zeros(), &[Vector1::zeros(); 40], Options::default()).unwrap().cost();
        assert!((start - first.cost - first.expected_improvement).abs() < 1e-12 * start);
    }
}
