//! Simulation on the forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` of any
//! [`Robot`]: explicit RK4 and semi-implicit (symplectic) Euler steps of the
//! joint state under a torque callback. Nothing allocates.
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

use crate::control::{array, JointState};
use crate::{Real, Robot};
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

/// The state's time derivative `(q̇, q̈)` under the torque `τ(t, x)`.
fn derivative<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    t: T,
    state: &JointState<T, N>,
    torque: &mut impl FnMut(T, &JointState<T, N>) -> SVector<T, N>,
) -> (SVector<T, N>, SVector<T, N>) {
    let tau = torque(t, state);
    (state.qd, robot.forward_dynamics(array(&state.q), array(&state.qd), array(&tau)))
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
            let half: T = nalgebra::convert(0.5);
            let sixth: T = nalgebra::convert(1.0 / 6.0);
            let two: T = nalgebra::convert(2.0);
            let moved = |(dq, dqd): &(SVector<T, N>, SVector<T, N>), h: T| JointState {
                q: state.q + dq * h,
                qd: state.qd + dqd * h,
            };
            let k1 = derivative(robot, t, state, &mut torque);
            let k2 = derivative(robot, t + dt * half, &moved(&k1, dt * half), &mut torque);
            let k3 = derivative(robot, t + dt * half, &moved(&k2, dt * half), &mut torque);
            let k4 = derivative(robot, t + dt, &moved(&k3, dt), &mut torque);
            state.q += (k1.0 + (k2.0 + k3.0) * two + k4.0) * (dt * sixth);
            state.qd += (k1.1 + (k2.1 + k3.1) * two + k4.1) * (dt * sixth);
        }
        Integrator::SemiImplicitEuler => {
            let (_, qdd) = derivative(robot, t, state, &mut torque);
            state.qd += qdd * dt;
            state.q += state.qd * dt;
        }
    }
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
