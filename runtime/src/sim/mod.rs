//! Simulation on the forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` of any
//! [`Robot`]: explicit RK4 and semi-implicit (symplectic) Euler steps of the
//! joint state under a torque callback, and the RK4 kinematic step of an arm
//! under joint-velocity commands ([`step_kinematic`]). Nothing allocates.
//!
//! The torque callback `τ(t, x)` is part of the vector field: RK4 calls it at
//! each of its four stages (a continuous-time controller). A sampled-data
//! controller computes `τ` once per step and passes `|_, _| tau` (zero-order hold).
//!
//! Energy: over 2 s of torque-free motion at `dt = 1 ms` from a moving state,
//! RK4 keeps `T + V` within 3.2·10⁻⁸ of the initial kinetic energy on the
//! PUMA 560 and 9.3·10⁻⁶ on the Panda (its light wrist turns fastest);
//! semi-implicit Euler drifts by 23 % on the PUMA (`tests/control.rs` bounds
//! these by 10⁻⁷, 3·10⁻⁵ and checks the Euler drift is visible).
//!
//! Order: halving `dt` divides the error of 0.2 s of free PUMA motion by 15.8
//! (RK4, fourth order) and by 2.00 (semi-implicit Euler, first order).
//!
//! Divergence: [`step`] and [`simulate`] stop with an `Err` at the first state
//! that holds a NaN or an infinity, or that moves a joint by more than π in one
//! step (`|q̇ᵢ| dt > π`: a motion the step cannot resolve, the mark of an unstable
//! integration), and leave `state` at the last good one.
//!
//! Choosing `dt` against the gains: a controller's damping `K_d` adds the modes
//! `M(q) q̈ = −K_d q̇`, which decay at the eigenvalues `λ` of `M(q)⁻¹ K_d`. The explicit
//! steps follow the stiffest, `λ_max`, only while `dt λ_max ≤ 2.785` (RK4) or `≤ 2`
//! (semi-implicit Euler); beyond, the integration explodes however well damped
//! the real arm is. A light link under uniform gains makes `λ_max` large: with
//! `K_d = 20` on every joint, the Panda in its ready pose has `λ_max = 3.1·10³ s⁻¹`
//! (its last joint), an RK4 bound of 0.91 ms, and PD + gravity (`K_p = 100`) at
//! `dt = 1 ms` diverges: joint 7 passes π a step at step 19 (`tests/control.rs`
//! runs it 10 % either side of the bound).
//! [`max_stable_dt`] computes the bound at a configuration; take `dt` below it
//! with a margin (it moves with `q`), or scale the gains with the mass matrix
//! (`K_d,i ∝ Mᵢᵢ`). `K_p` adds the frequencies `ω = √λ(M⁻¹ K_p)`, which need
//! `dt ω < 2.8` (RK4) or `< 2` (semi-implicit Euler) in the same way.

use crate::control::{array, JointState};
use crate::{Real, Robot};
use core::fmt;
use core::ops::{Add, Mul};
use nalgebra::allocator::Allocator;
use nalgebra::{Cholesky, Const, DefaultAllocator, DimDiff, DimSub, RealField, SMatrix, SVector, U1};

/// Why a simulation stopped, or why [`max_stable_dt`] refused its arguments.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// `name` is `value`, which breaks `requirement` (the time, the step, `q` or `K_d`).
    Parameter {
        /// The argument's name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// Step `step` (from 0) ended at `time` with a NaN or an infinity in joint `joint`'s
    /// position or rate.
    NonFinite {
        /// The step's index in the run (0 for a lone [`step`]).
        step: usize,
        /// The time the step ended at.
        time: f64,
        /// The first joint affected.
        joint: usize,
    },
    /// Step `step` ended at `time` with joint `joint` turning at `rate`, more than π
    /// in one step (`|q̇| dt > π`).
    Diverged {
        /// The step's index in the run (0 for a lone [`step`]).
        step: usize,
        /// The time the step ended at.
        time: f64,
        /// The first joint that diverged.
        joint: usize,
        /// Its rate `q̇` (rad/s or m/s).
        rate: f64,
    },
    /// The mass matrix is not positive definite at `q` (massless moving links?).
    SingularMassMatrix,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter { name, value, requirement } => write!(f, "{name} is {value}: it must be {requirement}"),
            Error::NonFinite { step, time, joint } => {
                write!(f, "the simulation diverged: step {step} (t = {time}) left joint {joint} NaN or infinite")
            }
            Error::Diverged { step, time, joint, rate } => write!(
                f,
                "the simulation diverged: step {step} (t = {time}) left joint {joint} at {rate}, more than π a step \
                 (reduce dt below sim::max_stable_dt, or the gains)"
            ),
            Error::SingularMassMatrix => write!(f, "the mass matrix is not positive definite"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

/// The largest stable `dt λ` on the negative real axis: RK4's `1 − z + z²/2 − z³/6 + z⁴/24 = 1`
/// at `z = 2.785…`, semi-implicit Euler's `1 − z = −1`.
fn stability_limit(method: Integrator) -> f64 {
    match method {
        Integrator::Rk4 => 2.785_293_563_405_281_3,
        Integrator::SemiImplicitEuler => 2.0,
    }
}

fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// `Err` unless `x` (named `name`) is finite, and positive if `positive`.
fn check<T: RealField + Copy>(name: &'static str, x: T, positive: bool) -> Result<(), Error> {
    match x.is_finite() && (!positive || x > T::zero()) {
        true => Ok(()),
        false => Err(Error::Parameter {
            name,
            value: to_f64(x),
            requirement: if positive { "finite and > 0" } else { "finite" },
        }),
    }
}

/// How a step advances the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta on `(q, q̇)`: local error `O(dt⁵)`.
    Rk4,
    /// `q̇ ← q̇ + dt q̈(q, q̇)`, then `q ← q + dt q̇`: first order, one dynamics
    /// call a step. Symplectic for a constant mass matrix; stepping `(q, q̇)`
    /// with a configuration-dependent `M(q)` it is not, and its energy drifts (see above).
    SemiImplicitEuler,
}

/// A point `(q, q̇)` of the phase space, or a tangent `(q̇, q̈)`: what RK4 adds and scales.
#[derive(Clone, Copy)]
struct Phase<T: RealField + Copy, const N: usize>(SVector<T, N>, SVector<T, N>);

impl<T: RealField + Copy, const N: usize> Add for Phase<T, N> {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Phase(self.0 + other.0, self.1 + other.1)
    }
}

impl<T: RealField + Copy, const N: usize> Mul<T> for Phase<T, N> {
    type Output = Self;
    fn mul(self, h: T) -> Self {
        Phase(self.0 * h, self.1 * h)
    }
}

/// One classical RK4 step of `ẋ = f(t, x)`:
/// `x + dt/6 (k₁ + 2k₂ + 2k₃ + k₄)`, `k₁ = f(t, x)`, `k₂ = f(t + dt/2, x + dt/2 k₁)`, ….
pub(crate) fn rk4<T: RealField + Copy, X: Copy + Add<Output = X> + Mul<T, Output = X>>(
    t: T,
    dt: T,
    x: X,
    mut f: impl FnMut(T, X) -> X,
) -> X {
    let half: T = nalgebra::convert(0.5);
    let two: T = nalgebra::convert(2.0);
    let k1 = f(t, x);
    let k2 = f(t + dt * half, x + k1 * (dt * half));
    let k3 = f(t + dt * half, x + k2 * (dt * half));
    let k4 = f(t + dt, x + k3 * dt);
    x + (k1 + (k2 + k3) * two + k4) * (dt / nalgebra::convert(6.0))
}

/// The joint acceleration `q̈ = M⁻¹ (τ − C q̇ − g)` under the torque `τ(t, x)`; NaN,
/// without calling the robot, for a state (an RK4 stage) or a torque that is not finite:
/// the step's result is then not finite, an `Err`.
fn acceleration<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    t: T,
    state: &JointState<T, N>,
    torque: &mut impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) -> SVector<T, N> {
    let finite = |v: &SVector<T, N>| v.iter().all(|x| x.is_finite());
    if !(finite(&state.q) && finite(&state.qd)) {
        return SVector::repeat(T::zero() / T::zero());
    }
    let tau = torque(t, state);
    if !finite(&tau) {
        return SVector::repeat(T::zero() / T::zero());
    }
    robot.forward_dynamics(array(&state.q), array(&state.qd), array(&tau))
}

/// Advances `state` from time `t` by `dt` under the torques `torque(t, state)`.
/// `Err` for a `t` not finite or a `dt` not finite and positive, and for a new state
/// that is not finite or moves a joint by more than π (see the module): `state`
/// then stays as it was.
pub fn step<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    t: T,
    dt: T,
    state: &mut JointState<T, N>,
    torque: impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) -> Result<(), Error> {
    check("t", t, false)?;
    check("dt", dt, true)?;
    advance(robot, method, (t, dt, 0), state, torque)
}

/// Step `index` of a run, of `dt` from `t` (both checked): the new state if it is sound.
fn advance<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    (t, dt, index): (T, T, usize),
    state: &mut JointState<T, N>,
    mut torque: impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) -> Result<(), Error> {
    let next = match method {
        Integrator::Rk4 => {
            let Phase(q, qd) = rk4(t, dt, Phase(state.q, state.qd), |t, Phase(q, qd)| {
                Phase(qd, acceleration(robot, t, &JointState { q, qd }, &mut torque))
            });
            JointState { q, qd }
        }
        Integrator::SemiImplicitEuler => {
            let qd = state.qd + acceleration(robot, t, state, &mut torque) * dt;
            JointState { q: state.q + qd * dt, qd }
        }
    };
    let time = to_f64(t + dt);
    for joint in 0..N {
        let (q, qd) = (next.q[joint], next.qd[joint]);
        if !(q.is_finite() && qd.is_finite()) {
            return Err(Error::NonFinite { step: index, time, joint });
        }
        if qd.abs() * dt > T::pi() {
            return Err(Error::Diverged { step: index, time, joint, rate: to_f64(qd) });
        }
    }
    *state = next;
    Ok(())
}

/// Advances the joint positions `q` of a velocity-controlled arm (the joints
/// follow the commanded rate exactly, as under resolved-rate control) from time
/// `t` by `dt` under `q̇ = velocity(t, q)`, by RK4. `Err` as [`step`]: for a `t`
/// or `dt` out of range, and for a new `q` that is not finite or has moved a
/// joint by more than π (the rate `Δq / dt` is reported); `q` then stays.
pub fn step_kinematic<T: RealField + Copy, const N: usize>(
    t: T,
    dt: T,
    q: &mut SVector<T, N>,
    mut velocity: impl FnMut(T, &SVector<T, N>) -> SVector<T, N>,
) -> Result<(), Error> {
    check("t", t, false)?;
    check("dt", dt, true)?;
    let next = rk4(t, dt, *q, |t, q| velocity(t, &q));
    let time = to_f64(t + dt);
    for joint in 0..N {
        if !next[joint].is_finite() {
            return Err(Error::NonFinite { step: 0, time, joint });
        }
        let moved = next[joint] - q[joint];
        if moved.abs() > T::pi() {
            return Err(Error::Diverged { step: 0, time, joint, rate: to_f64(moved / dt) });
        }
    }
    *q = next;
    Ok(())
}

/// `steps` [`step`]s of `dt` from time `t0`, calling `observe(t, state)` after each.
/// `Err` as [`step`], at the first step that fails: `state` is then the last good
/// state (the one last observed).
pub fn simulate<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    (t0, dt, steps): (T, T, usize),
    state: &mut JointState<T, N>,
    mut torque: impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
    mut observe: impl FnMut(T, &JointState<T, N>),
) -> Result<(), Error> {
    check("t0", t0, false)?;
    check("dt", dt, true)?;
    let time = |k: usize| t0 + dt * nalgebra::convert::<f64, T>(k as f64);
    for k in 0..steps {
        advance(robot, method, (time(k), dt, k), state, &mut torque)?;
        observe(time(k + 1), state);
    }
    Ok(())
}

/// `L⁻¹ K L⁻ᵀ` for `M = L Lᵀ` (`K`'s symmetric part), symmetric, with the eigenvalues of
/// `M⁻¹ K`; `None` unless `M` is positive definite and the result finite. (Apart from
/// [`max_stable_dt`]: its where-clause on `Const<N>` hides the solves' impls.)
fn congruence<T: RealField + Copy, const N: usize>(
    m: SMatrix<T, N, N>,
    k: &SMatrix<T, N, N>,
) -> Option<SMatrix<T, N, N>> {
    let l = Cholesky::new(m)?.unpack();
    let half: T = nalgebra::convert(0.5);
    let x = l.solve_lower_triangular(&((k + k.transpose()) * half))?;
    let s = l.solve_lower_triangular(&x.transpose())?;
    Some((s + s.transpose()) * half).filter(|s| s.iter().all(|v| v.is_finite()))
}

/// The largest step at which `method` follows the stiffest damping mode at `q`:
/// `c / λ_max`, `λ_max` the largest eigenvalue of `M(q)⁻¹ K_d` (`K_d`'s symmetric part;
/// a diagonal `K_d` is `SMatrix::from_diagonal(gains.kd())`), `c = 2.785` for RK4 and
/// 2 for semi-implicit Euler (see the module). `∞` when `K_d` damps no mode; `Err`
/// for a non-finite `q` or `K_d`, or a mass matrix not positive definite.
///
/// ```
/// use articulate_runtime::sim::{max_stable_dt, Integrator};
/// use nalgebra::Matrix2;
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/planar2r.toml")).unwrap();
/// # let arm = articulate_runtime::GenericRobot::<2>::new(model).unwrap();
/// let dt = max_stable_dt(&arm, Integrator::Rk4, &[0.3, 0.5], &Matrix2::from_diagonal_element(20.0))?;
/// assert!(dt > 1e-3); // a 1 kHz RK4 simulation of this arm under K_d = 20 is stable
/// # Ok::<(), articulate_runtime::sim::Error>(())
/// ```
pub fn max_stable_dt<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    q: &[T; N],
    kd: &SMatrix<T, N, N>,
) -> Result<T, Error>
where
    Const<N>: DimSub<U1>,
    DefaultAllocator: Allocator<DimDiff<Const<N>, U1>>,
{
    q.iter().try_for_each(|&x| check("q", x, false))?;
    kd.iter().try_for_each(|&x| check("kd", x, false))?;
    let reduced = congruence(robot.mass_matrix(q), kd).ok_or(Error::SingularMassMatrix)?;
    let fastest = reduced.symmetric_eigenvalues().max();
    let limit: T = nalgebra::convert(stability_limit(method));
    Ok(if fastest > T::zero() { limit / fastest } else { T::one() / T::zero() })
}

/// The total energy `½ q̇ᵀ M q̇ − Σ mᵢ gᵀ cᵢ`, conserved by the torque-free dynamics.
pub fn energy<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(robot: &R, state: &JointState<T, N>) -> T {
    robot.kinetic_energy(array(&state.q), array(&state.qd)) + robot.potential_energy(array(&state.q))
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::control::{JointGains, JointReference, PdGravity};
    use crate::model::dh::{DhJoint, DhTable};
    use crate::GenericRobot;
    use core::f64::consts::PI;
    use nalgebra::{Matrix1, Matrix2, Matrix3};

    /// A planar 2R arm whose second link weighs a gram: `M₂₂ ≈ 3.5·10⁻⁶ kg m²`.
    fn stiff_arm() -> GenericRobot<2> {
        let model = DhTable::standard("stiff")
            .gravity([0.0, -9.81, 0.0])
            .joint(DhJoint::revolute(0.5, 0.0, 0.0).body(2.0, [-0.25, 0.0, 0.0], Matrix3::from_diagonal_element(0.05)))
            .joint(DhJoint::revolute(0.1, 0.0, 0.0).body(1e-3, [-0.05, 0.0, 0.0], Matrix3::from_diagonal_element(1e-6)))
            .build()
            .unwrap();
        GenericRobot::new(model).unwrap()
    }

    /// PD + gravity with uniform `K_p = 100`, `K_d = 20` towards `(0.5, −0.3)`, from rest
    /// at 0: the result and the number of states observed, every one checked sound.
    fn regulate(arm: &GenericRobot<2>, method: Integrator, dt: f64, steps: usize) -> (Result<(), Error>, usize) {
        let control = PdGravity::new(JointGains::new([100.0; 2], [20.0; 2]).unwrap());
        let goal = JointReference::set_point([0.5, -0.3]);
        let mut state = JointState::at_rest([0.0; 2]);
        let mut observed = 0;
        let result = simulate(
            arm,
            method,
            (0.0, dt, steps),
            &mut state,
            |_, s| control.torque(arm, s, &goal),
            |_, s| {
                assert!(s.q.iter().all(|x| x.is_finite()) && s.qd.iter().all(|x| x.abs() * dt <= PI), "{s:?}");
                observed += 1;
            },
        );
        assert!(state.q.iter().chain(&state.qd).all(|x| x.is_finite()), "{state:?}");
        (result, observed)
    }

    #[test]
    fn an_unstable_integration_is_an_err_within_a_few_steps() {
        let arm = stiff_arm();
        let kd = Matrix2::from_diagonal_element(20.0);
        for method in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
            let bound = max_stable_dt(&arm, method, &[0.0; 2], &kd).unwrap();
            assert!(bound < 1e-5, "{bound}");
            let (result, observed) = regulate(&arm, method, 1e-4, 10_000);
            let Err(Error::Diverged { step, .. }) = result else { panic!("{method:?}: {result:?}") };
            assert!(step < 10 && step == observed, "{method:?}: step {step}");
            // at half the bound the same run is sound
            assert_eq!(regulate(&arm, method, bound / 2.0, 20_000), (Ok(()), 20_000), "{method:?}");
        }
    }

    #[test]
    fn a_non_finite_state_or_step_is_an_err_and_the_state_stays() {
        let arm = stiff_arm();
        let mut state = JointState::new([0.1, f64::NAN], [0.0; 2]);
        let start = state;
        let e = step(&arm, Integrator::Rk4, 0.0, 1e-3, &mut state, |_, _| SVector::zeros()).unwrap_err();
        assert_eq!(e, Error::NonFinite { step: 0, time: 1e-3, joint: 0 });
        assert!(state.q[0] == start.q[0] && state.q[1].is_nan());
        let mut state = JointState::at_rest([0.0; 2]);
        let nan_torque = |_: f64, _: &JointState<f64, 2>| SVector::from([0.0, f64::NAN]);
        let e = simulate(&arm, Integrator::SemiImplicitEuler, (0.0, 1e-3, 5), &mut state, nan_torque, |_, _| {});
        assert!(matches!(e, Err(Error::NonFinite { step: 0, .. })), "{e:?}");
        assert_eq!(state, JointState::at_rest([0.0; 2]));
        for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            let e = step(&arm, Integrator::Rk4, 0.0, dt, &mut state, |_, _| SVector::zeros()).unwrap_err();
            assert!(matches!(e, Error::Parameter { name: "dt", .. }), "{e}");
        }
        let e = simulate(&arm, Integrator::Rk4, (f64::NAN, 1e-3, 1), &mut state, |_, _| SVector::zeros(), |_, _| {});
        assert!(matches!(e, Err(Error::Parameter { name: "t0", .. })));
    }

    #[test]
    fn a_kinematic_step_that_runs_away_is_an_err_and_q_stays() {
        let mut q = SVector::from([0.1, 0.2]);
        let fast = |_: f64, _: &SVector<f64, 2>| SVector::from([0.0, 4000.0]);
        let e = step_kinematic(0.0, 1e-3, &mut q, fast).unwrap_err();
        assert!(matches!(e, Error::Diverged { joint: 1, .. }), "{e}");
        let nan = |_: f64, _: &SVector<f64, 2>| SVector::from([f64::NAN, 0.0]);
        assert_eq!(step_kinematic(0.0, 1e-3, &mut q, nan), Err(Error::NonFinite { step: 0, time: 1e-3, joint: 0 }));
        assert!(step_kinematic(0.0, -1e-3, &mut q, fast).is_err());
        assert_eq!(q, SVector::from([0.1, 0.2]));
        let slow = |_: f64, _: &SVector<f64, 2>| SVector::from([1.0, -1.0]);
        step_kinematic(0.0, 1e-3, &mut q, slow).unwrap();
        assert!((q - SVector::from([0.101, 0.199])).norm() < 1e-15);
    }

    /// A prismatic joint carrying `m`, no gravity, under `τ = −k_d q̇`: `q̈ = −(k_d / m) q̇`.
    #[test]
    fn max_stable_dt_is_the_analytic_bound_of_one_damped_mass() {
        let (m, kd) = (2.5, 20.0);
        let model = DhTable::standard("slider")
            .gravity([0.0; 3])
            .joint(DhJoint::prismatic(0.0, 0.0, 0.0).body(m, [0.0; 3], Matrix3::from_diagonal_element(0.1)))
            .build()
            .unwrap();
        let slider = GenericRobot::<1>::new(model).unwrap();
        for (method, c) in [(Integrator::Rk4, 2.785_293_563_405_281_3), (Integrator::SemiImplicitEuler, 2.0)] {
            let bound = max_stable_dt(&slider, method, &[0.3], &Matrix1::new(kd)).unwrap();
            assert!((bound - c * m / kd).abs() < 1e-12 * bound, "{method:?}: {bound}");
            // the bound is sharp: 1 % under it the rate decays, 1 % over it grows until the step stops it
            let run = |dt: f64| {
                let mut state = JointState::new([0.0], [1.0]);
                let result = simulate(&slider, method, (0.0, dt, 5000), &mut state, |_, s| s.qd * -kd, |_, _| {});
                (result, state.qd[0].abs())
            };
            let (stable, rate) = run(0.99 * bound);
            assert!(stable.is_ok() && rate < 1e-3, "{method:?}: {stable:?}, |q̇| = {rate}");
            assert!(matches!(run(1.01 * bound).0, Err(Error::Diverged { .. })), "{method:?}");
        }
        let slider_kd = Matrix1::new(f64::NAN);
        assert!(matches!(max_stable_dt(&slider, Integrator::Rk4, &[0.0], &slider_kd), Err(Error::Parameter { .. })));
        assert_eq!(max_stable_dt(&slider, Integrator::Rk4, &[0.0], &Matrix1::new(0.0)), Ok(f64::INFINITY));
    }
}
