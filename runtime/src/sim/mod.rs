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

use crate::control::{array, JointState};
use crate::{Real, Robot};
use core::ops::{Add, Mul};
use nalgebra::{RealField, SVector};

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
fn rk4<T: RealField + Copy, X: Copy + Add<Output = X> + Mul<T, Output = X>>(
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

/// The joint acceleration `q̈ = M⁻¹ (τ − C q̇ − g)` under the torque `τ(t, x)`.
fn acceleration<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    t: T,
    state: &JointState<T, N>,
    torque: &mut impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) -> SVector<T, N> {
    let tau = torque(t, state);
    robot.forward_dynamics(array(&state.q), array(&state.qd), array(&tau))
}

/// Advances `state` from time `t` by `dt` under the torques `torque(t, state)`.
pub fn step<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    t: T,
    dt: T,
    state: &mut JointState<T, N>,
    mut torque: impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) {
    match method {
        Integrator::Rk4 => {
            let Phase(q, qd) = rk4(t, dt, Phase(state.q, state.qd), |t, Phase(q, qd)| {
                Phase(qd, acceleration(robot, t, &JointState { q, qd }, &mut torque))
            });
            *state = JointState { q, qd };
        }
        Integrator::SemiImplicitEuler => {
            state.qd += acceleration(robot, t, state, &mut torque) * dt;
            state.q += state.qd * dt;
        }
    }
}

/// Advances the joint positions `q` of a velocity-controlled arm (the joints
/// follow the commanded rate exactly, as under resolved-rate control) from time
/// `t` by `dt` under `q̇ = velocity(t, q)`, by RK4.
pub fn step_kinematic<T: RealField + Copy, const N: usize>(
    t: T,
    dt: T,
    q: &mut SVector<T, N>,
    mut velocity: impl FnMut(T, &SVector<T, N>) -> SVector<T, N>,
) {
    *q = rk4(t, dt, *q, |t, q| velocity(t, &q));
}

/// `steps` [`step`]s of `dt` from time `t0`, calling `observe(t, state)` after each.
pub fn simulate<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    method: Integrator,
    (t0, dt, steps): (T, T, usize),
    state: &mut JointState<T, N>,
    mut torque: impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
    mut observe: impl FnMut(T, &JointState<T, N>),
) {
    let time = |k: usize| t0 + dt * nalgebra::convert::<f64, T>(k as f64);
    for k in 0..steps {
        step(robot, method, time(k), dt, state, &mut torque);
        observe(time(k + 1), state);
    }
}

/// The total energy `½ q̇ᵀ M q̇ − Σ mᵢ gᵀ cᵢ`, conserved by the torque-free dynamics.
pub fn energy<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(robot: &R, state: &JointState<T, N>) -> T {
    robot.kinetic_energy(array(&state.q), array(&state.qd)) + robot.potential_energy(array(&state.q))
}
