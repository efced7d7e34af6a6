//! Numerical inverse kinematics over any [`Robot`]: iterate `q ← Π(q + Δq)` on the
//! task error `e(q)` ([`super::task`]) until `|e_p| ≤ tol_p` and `|e_o| ≤ tol_o`,
//! `Π` the projection onto the joint limits.
//!
//! Steps (`J` the task rows of the tip Jacobian at `q`, `e` the task error):
//! - [`Method::NewtonRaphson`]: `Δq = J⁻¹ e`, square `J` (task dimension = DoF),
//!   quadratic convergence near a solution, nothing against singularities.
//! - [`Method::LevenbergMarquardt`] (the default): damped least squares
//!   `Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e` with Sugihara's adaptive damping `λ = w|e|² + λ̄`
//!   (T. Sugihara, "Solvability-unconcerned inverse kinematics by the
//!   Levenberg–Marquardt method", IEEE T-RO 2011; his `w` is ½, here 0.05), the
//!   floor `λ̄` scaled by `min(1, |e|)`: `λ = w|e|² + λ̄ min(1, |e|)`. Damped far
//!   from the target, Gauss–Newton (quadratic convergence) close to it, also at targets
//!   near a singularity, where a fixed floor converges only linearly (on the UR5,
//!   the fixed floor left 9 of 1000 random targets at 1e-6..5e-5 after 100
//!   iterations even with 50 restarts; the scaled floor leaves none). Any DoF, any
//!   rank. Sugihara's `w = ½` damps the long first steps from a distant home
//!   pose more than they need: on 1000 random targets from home (Panda / UR5),
//!   `w = 0.05` solves 81.6 % / 80.0 % by the first descent against 78.4 % /
//!   66.9 % for `w = ½`, and all of them in 18.4 / 18.0 iterations per target with
//!   restarts against 23.7 / 24.7 (0.02 and 0.1 within 1 iteration of 0.05).
//! - [`Method::NullSpace`]: `Δq = J⁺ e + (I − J⁺ J) k ∇w` with the damped
//!   pseudoinverse `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹` and Nakamura–Hanafusa's
//!   manipulability-dependent damping `λ = λ₀ (1 − w/w₀)` for `w = √det(J Jᵀ) < w₀`
//!   (else 0): the secondary objective `w` ([`Objective`]) climbs in the null space
//!   of the task on the way.
//!
//! Each step is scaled so that no joint moves more than `max_step`. Joint limits
//! are kept by clamping: for the damped methods a joint whose step would cross a
//! limit is moved onto it and frozen, and the step of the other joints is solved
//! again for the rest of the error (Baerlocher and Boulic's clamping loop), so the
//! solver slides along the limits instead of stalling on them; Newton–Raphson
//! clamps only. Every iterate, and so every solution, is within the limits.
//!
//! A descent can end in a local minimum of `|e|` (the arm would have to pass
//! through a singularity or a limit to reach the target's branch): about one
//! random target in five from a fixed home pose on the Panda and the UR5. The
//! solver then restarts from guesses drawn within the limits (`Options::restarts`,
//! seeded, so a solve is reproducible), and a descent that stops halving `|e|`
//! is abandoned after `stall_window` steps, so a failed attempt costs a few
//! iterations only. `restarts: 0` gives the local descent alone (the nearest
//! solution, for tracking a moving target).
//!
//! Nothing allocates: fixed-size nalgebra types only, `no_std`.
//!
//! ```
//! use articulate_runtime::ik::numerical::{Options, Solver};
//! use articulate_runtime::ik::task::Target;
//! # use articulate_runtime::{GenericRobot, Robot, ik::limits};
//! # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/puma560.toml")).unwrap();
//! # let limits = limits::of_model::<6>(&model).unwrap();
//! # let puma = GenericRobot::<6>::new(model).unwrap();
//! // `puma` implements `Robot<6>`; `limits` is `[[lower, upper]; 6]`
//! let target = Target::Pose(puma.fk(&[0.3, -0.5, 0.4, 0.2, 0.6, -0.1]));
//! let solver = Solver::new(&puma, limits, Options::default())?;
//! let solution = solver.solve(&target, &[0.0; 6])?;
//! assert!(solution.converged());
//! assert!(solution.position_error <= 1e-6 && solution.orientation_error <= 1e-6);
//! # Ok::<(), articulate_runtime::ik::Error>(())
//! ```

use super::limits::{self, JointLimits};
use super::random::Xorshift64;
use super::redundancy::{
    damped_least_squares, damped_pseudo_inverse, manipulability_damping, manipulability_gradient, max_abs,
    null_space_motion,
};
use super::task::{pose_error, Target};
use super::Error;
use crate::manipulability::manipulability_of;
use crate::spatial::Transform;
use crate::{Real, Robot};
use nalgebra::{ComplexField, RealField, SMatrix, SVector};

/// The secondary objective `w(q)` of [`Method::NullSpace`], climbed by its gradient.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Liégeois' distance from the joint limits ([`limits::centering`]).
    JointLimits,
    /// Yoshikawa's manipulability of the task Jacobian, gradient by central differences.
    Manipulability,
}

/// How each step is computed (see the module documentation for the equations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method<T> {
    /// `Δq = J⁻¹ e`; the task dimension must equal the DoF.
    NewtonRaphson,
    /// `Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e`, `λ = error_weight |e|² + bias · min(1, |e|)`
    /// (`error_weight ≥ 0`, `bias > 0`).
    LevenbergMarquardt {
        /// The weight of `|e|²` in the damping `λ`.
        error_weight: T,
        /// The damping's constant part, scaled by `min(1, |e|)`.
        bias: T,
    },
    /// `Δq = J⁺ e + (I − J⁺ J) gain ∇w`, `J⁺` damped by `λ = max_damping (1 − w/threshold)`
    /// below the manipulability `threshold`.
    NullSpace {
        /// The secondary objective `w(q)` climbed in the null space.
        objective: Objective,
        /// The gain on `∇w` in the null-space term.
        gain: T,
        /// The damping `λ₀` of `J⁺` at zero manipulability.
        max_damping: T,
        /// The manipulability `w₀` below which `J⁺` is damped.
        threshold: T,
    },
}

impl<T: RealField + Copy> Method<T> {
    /// Levenberg–Marquardt with `λ̄ = 1e-3`, Sugihara's value for errors in m and rad
    /// (1e-4 and 1e-2 gave the same success rates within 0.6 % on the Panda and the UR5).
    pub fn levenberg_marquardt() -> Self {
        Method::LevenbergMarquardt { error_weight: nalgebra::convert(0.05), bias: nalgebra::convert(1e-3) }
    }

    /// The null-space method for `objective` with gain 1, `λ₀ = 0.05`, `w₀ = 1e-3`.
    pub fn null_space(objective: Objective) -> Self {
        Method::NullSpace {
            objective,
            gain: T::one(),
            max_damping: nalgebra::convert(0.05),
            threshold: nalgebra::convert(1e-3),
        }
    }
}

/// Solver settings; [`Options::default`] gives the defaults in parentheses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options<T> {
    /// The step rule (`Method::levenberg_marquardt()`).
    pub method: Method<T>,
    /// Converged when `|p_t − p| ≤ position_tolerance` (1e-6 m) ...
    pub position_tolerance: T,
    /// ... and `|log(R_t Rᵀ)| ≤ orientation_tolerance` (1e-6 rad) (pose targets).
    pub orientation_tolerance: T,
    /// Steps of one descent before giving up (100); each restart has its own.
    pub max_iterations: usize,
    /// The largest change of any joint in one step (0.5 rad or m); larger steps are scaled down.
    pub max_step: T,
    /// Stalled when no joint moves more than this in a step (1e-12 rad or m) ...
    pub min_step: T,
    /// ... or when `|e|` has not halved over this many steps (8): a local minimum,
    /// better left for a restart than iterated to `max_iterations`.
    pub stall_window: usize,
    /// Further initial guesses tried, one after another, while the descent from
    /// the caller's guess has not converged (50); 0: the local descent alone. A
    /// target out of reach pays for all of them (the Panda, a position 3 m from
    /// its base: 51 attempts, 408 iterations): lower it where targets may be unreachable.
    pub restarts: usize,
    /// The seed of the guesses' generator (1), mixed with the target's numbers, so
    /// that different targets try different guesses while `solve` stays a pure
    /// function of the target, the initial guess and the options.
    pub seed: u64,
}

impl<T: RealField + Copy> Default for Options<T> {
    fn default() -> Self {
        Options {
            method: Method::levenberg_marquardt(),
            position_tolerance: nalgebra::convert(1e-6),
            orientation_tolerance: nalgebra::convert(1e-6),
            max_iterations: 100,
            max_step: nalgebra::convert(0.5),
            min_step: nalgebra::convert(1e-12),
            stall_window: 8,
            restarts: 50,
            seed: 1,
        }
    }
}

impl<T: RealField + Copy> Options<T> {
    /// `Ok` when every setting is in its range.
    pub fn check(&self) -> Result<(), Error> {
        let positive = |x: T| x > T::zero() && x.is_finite();
        let bad = |what| Err(Error::BadOption { what });
        if !positive(self.position_tolerance) || !positive(self.orientation_tolerance) {
            return bad("tolerances must be positive and finite");
        }
        if !(positive(self.max_step) && self.min_step >= T::zero() && self.min_step < self.max_step) {
            return bad("need 0 < max_step (finite) and 0 <= min_step < max_step");
        }
        if self.stall_window == 0 {
            return bad("stall_window must be at least 1");
        }
        match self.method {
            Method::LevenbergMarquardt { error_weight, bias }
                if !(positive(bias) && error_weight >= T::zero() && error_weight.is_finite()) =>
            {
                bad("Levenberg-Marquardt needs bias > 0 and error_weight >= 0")
            }
            Method::NullSpace { gain, max_damping, threshold, .. }
                if !(gain >= T::zero() && gain.is_finite() && positive(max_damping) && positive(threshold)) =>
            {
                bad("the null-space method needs gain >= 0 and max_damping, threshold > 0")
            }
            _ => Ok(()),
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Within both tolerances.
    Converged,
    /// `max_iterations` steps without converging.
    MaxIterations,
    /// A step moved no joint more than `min_step`, or `|e|` did not halve in
    /// `stall_window` steps (a local minimum of the error, or the limits block every
    /// useful direction).
    Stalled,
    /// Newton–Raphson met a singular Jacobian (the damped methods never do).
    Singular,
}

/// The result of a solve: the last iterate, its residuals and how it ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<T, const N: usize> {
    /// The joint positions, within the limits.
    pub q: [T; N],
    /// `|p_t − p(q)|`.
    pub position_error: T,
    /// `|log(R_t R(q)ᵀ)|` (0 for position targets).
    pub orientation_error: T,
    /// Steps taken, summed over all attempts.
    pub iterations: usize,
    /// Descents run: 1 from the caller's guess, plus the restarts used.
    pub attempts: usize,
    /// How the solve ended.
    pub status: Status,
}

impl<T: RealField + Copy, const N: usize> Solution<T, N> {
    /// Did it end within both tolerances?
    pub fn converged(&self) -> bool {
        self.status == Status::Converged
    }

    /// The residuals' sum, to rank unconverged attempts.
    fn residual(&self) -> T {
        self.position_error + self.orientation_error
    }
}

/// A robot, its joint limits and the settings: solves any number of targets.
#[derive(Clone, Copy, Debug)]
pub struct Solver<'r, R: Robot<N>, const N: usize> {
    robot: &'r R,
    limits: JointLimits<R::Scalar, N>,
    options: Options<R::Scalar>,
}

impl<'r, T, R, const N: usize> Solver<'r, R, N>
where
    T: Real + RealField,
    R: Robot<N, Scalar = T>,
{
    /// The solver of `robot` within `limits` (`[lower, upper]` per joint, e.g. a
    /// generated robot's `JOINT_LIMITS`, or [`limits::of_model`]).
    pub fn new(robot: &'r R, limits: JointLimits<T, N>, options: Options<T>) -> Result<Self, Error> {
        limits::check(&limits)?;
        options.check()?;
        Ok(Solver { robot, limits, options })
    }

    /// The settings it solves with.
    pub fn options(&self) -> &Options<T> {
        &self.options
    }

    /// The joint limits `[lower, upper]` it keeps every iterate within.
    pub fn limits(&self) -> &JointLimits<T, N> {
        &self.limits
    }

    /// Solves for `target` from the initial guess `q0` (projected onto the limits
    /// first); while not converged, from up to `restarts` guesses
    /// ([`limits::random_guess`], drawn by a [`Xorshift64`] seeded by `seed` and the target).
    /// Returns the first converged solution, else the one with the smallest residual.
    pub fn solve(&self, target: &Target<T>, q0: &[T; N]) -> Result<Solution<T, N>, Error> {
        if !target.is_finite() {
            return Err(Error::NonFinite { what: "the target" });
        }
        if !q0.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { what: "the initial guess q0" });
        }
        if self.options.method == Method::NewtonRaphson && target.dimension() != N {
            return Err(Error::NotSquare { task: target.dimension(), dof: N });
        }
        let descend = |q: &[T; N]| match target {
            Target::Position(p) => self.iterate::<3>(q, |x| p - x.trans),
            Target::Pose(t) => self.iterate::<6>(q, |x| pose_error(t, x)),
        };
        let mut best = descend(q0);
        let (mut iterations, mut attempts) = (best.iterations, 1);
        let mut rng = Xorshift64::new(guesses_seed(self.options.seed, target));
        while !best.converged() && attempts <= self.options.restarts {
            let next = descend(&limits::random_guess(&mut rng, &self.limits));
            iterations += next.iterations;
            attempts += 1;
            if next.converged() || next.residual() < best.residual() || !best.residual().is_finite() {
                best = next;
            }
        }
        Ok(Solution { iterations, attempts, ..best })
    }

    /// The iteration on a task of dimension `M` (3: position, 6: pose) with error `error`.
    fn iterate<const M: usize>(&self, q0: &[T; N], error: impl Fn(&Transform<T>) -> SVector<T, M>) -> Solution<T, N> {
        let mut q = *q0;
        limits::clamp(&mut q, &self.limits);
        let mut e = error(&self.robot.fk(&q));
        let mut status = Status::MaxIterations;
        let mut iterations = 0;
        let mut checkpoint = e.norm();
        while !self.within_tolerance(&e) && iterations < self.options.max_iterations {
            let j = self.robot.jacobian(&q).fixed_rows::<M>(0).into_owned();
            let Some(dq) = self.step(&j, &e, &q) else {
                status = Status::Singular;
                break;
            };
            let mut next: [T; N] = core::array::from_fn(|i| q[i] + dq[i]);
            limits::clamp(&mut next, &self.limits);
            let moved = (0..N).fold(T::zero(), |m, i| m.max(ComplexField::abs(next[i] - q[i])));
            q = next;
            iterations += 1;
            e = error(&self.robot.fk(&q));
            if iterations % self.options.stall_window == 0 {
                let progress = e.norm() <= checkpoint * nalgebra::convert(0.5);
                checkpoint = e.norm();
                if !progress && !self.within_tolerance(&e) {
                    status = Status::Stalled;
                    break;
                }
            }
            if moved <= self.options.min_step {
                status = Status::Stalled;
                break;
            }
        }
        if self.within_tolerance(&e) {
            status = Status::Converged;
        }
        let (position_error, orientation_error) = split_norms(&e);
        Solution { q, position_error, orientation_error, iterations, attempts: 1, status }
    }

    fn within_tolerance<const M: usize>(&self, e: &SVector<T, M>) -> bool {
        let (p, o) = split_norms(e);
        p <= self.options.position_tolerance && o <= self.options.orientation_tolerance
    }

    /// The step at `q`: Newton–Raphson's, or the damped methods' inside the clamping loop.
    fn step<const M: usize>(&self, j: &SMatrix<T, M, N>, e: &SVector<T, M>, q: &[T; N]) -> Option<SVector<T, N>> {
        if self.options.method == Method::NewtonRaphson {
            // M = N, checked by `solve`
            let square = SMatrix::<T, N, N>::from_fn(|r, c| j[(r, c)]);
            let dq = square.try_inverse()? * SVector::<T, N>::from_fn(|r, _| e[r]);
            return Some(self.scaled(dq));
        }
        let gradient = self.objective_gradient::<M>(q);
        let (mut free, mut fixed, mut rest) = ([true; N], SVector::<T, N>::zeros(), *e);
        for _ in 0..N {
            let mut jf = *j;
            for (c, _) in free.iter().enumerate().filter(|(_, f)| !**f) {
                jf.column_mut(c).fill(T::zero());
            }
            let g = SVector::from_fn(|i, _| if free[i] { gradient[i] } else { T::zero() });
            let dq = self.scaled(self.damped_step(&jf, &rest, &g)?);
            let mut crossed = false;
            for i in 0..N {
                let [lo, hi] = self.limits[i];
                let qi = q[i] + dq[i];
                if free[i] && (qi < lo || qi > hi) {
                    fixed[i] = qi.clamp(lo, hi) - q[i];
                    rest -= j.column(i) * fixed[i];
                    free[i] = false;
                    crossed = true;
                }
            }
            if !crossed {
                return Some(fixed + dq);
            }
        }
        Some(fixed)
    }

    /// The damped step on the free joints' Jacobian `j` for the error `e`, with the
    /// objective gradient `g` for the null-space method.
    fn damped_step<const M: usize>(
        &self,
        j: &SMatrix<T, M, N>,
        e: &SVector<T, M>,
        g: &SVector<T, N>,
    ) -> Option<SVector<T, N>> {
        match self.options.method {
            Method::LevenbergMarquardt { error_weight, bias } => {
                let lambda = e.norm_squared() * error_weight + bias * e.norm().min(T::one());
                damped_least_squares(j, ComplexField::sqrt(lambda), e)
            }
            Method::NullSpace { gain, max_damping, threshold, .. } => {
                let lambda = manipulability_damping(manipulability_of(j), threshold, max_damping);
                let j_pinv = damped_pseudo_inverse(j, lambda)?;
                Some(null_space_motion(j, &j_pinv, e, g, gain))
            }
            Method::NewtonRaphson => None,
        }
    }

    /// `∇w` of the null-space method's objective at `q` (zero for the other methods).
    fn objective_gradient<const M: usize>(&self, q: &[T; N]) -> SVector<T, N> {
        match self.options.method {
            Method::NullSpace { objective: Objective::JointLimits, .. } => limits::centering(q, &self.limits).1,
            Method::NullSpace { objective: Objective::Manipulability, .. } => {
                manipulability_gradient::<T, R, M, N>(self.robot, q, nalgebra::convert(1e-6))
            }
            _ => SVector::zeros(),
        }
    }

    /// `dq` scaled down so that `|dq|∞ ≤ max_step`.
    fn scaled(&self, dq: SVector<T, N>) -> SVector<T, N> {
        let largest = max_abs(&dq);
        if largest > self.options.max_step {
            dq * (self.options.max_step / largest)
        } else {
            dq
        }
    }
}

/// The seed of a solve's restart guesses: `seed` and the bits of the target's
/// numbers through FNV-1a's multiply and SplitMix64's finaliser.
fn guesses_seed<T: Real + RealField>(seed: u64, target: &Target<T>) -> u64 {
    let bits = |x: &T| nalgebra::try_convert::<T, f64>(*x).map_or(0, f64::to_bits);
    let mut h = target.numbers().fold(seed, |h, x| (h ^ bits(x)).wrapping_mul(0x0000_0100_0000_01B3));
    h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    h ^ (h >> 31)
}

/// `(|e_p|, |e_o|)` of a task error: rows 0–2 position, rows 3.. orientation.
fn split_norms<T: RealField + Copy, const M: usize>(e: &SVector<T, M>) -> (T, T) {
    let p = e.rows(0, 3.min(M)).norm();
    let o = if M > 3 { e.rows(3, M - 3).norm() } else { T::zero() };
    (p, o)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn the_guesses_depend_on_the_seed_and_the_target() {
        let (a, b) = (Target::Position(Vector3::new(0.3, 0.1, 0.5)), Target::Position(Vector3::new(0.3, 0.1, 0.50001)));
        assert_eq!(guesses_seed(1, &a), guesses_seed(1, &a));
        assert_ne!(guesses_seed(1, &a), guesses_seed(1, &b));
        assert_ne!(guesses_seed(1, &a), guesses_seed(2, &a));
    }
}
