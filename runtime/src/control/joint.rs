//! Joint-space controllers: errors `e = q_d − q`, `ė = q̇_d − q̇`.

use super::{array, JointGains, JointReference, JointState};
use crate::Robot;
use nalgebra::{RealField, SVector};

/// PD control `τ = K_p e + K_d ė`. Under gravity it settles where
/// `K_p (q_d − q) = g(q)`: a steady-state error of about `K_p⁻¹ g(q_d)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pd<T: RealField + Copy, const N: usize> {
    /// `K_p`, `K_d`.
    pub gains: JointGains<T, N>,
}

impl<T: RealField + Copy, const N: usize> Pd<T, N> {
    /// The controller with `gains`.
    pub fn new(gains: JointGains<T, N>) -> Self {
        Pd { gains }
    }

    /// `τ = K_p (q_d − q) + K_d (q̇_d − q̇)`.
    pub fn torque(&self, state: &JointState<T, N>, reference: &JointReference<T, N>) -> SVector<T, N> {
        self.gains.apply(&(reference.q - state.q), &(reference.qd - state.qd))
    }
}

/// PD control with gravity compensation, `τ = K_p e + K_d ė + g(q)`: a set
/// point is reached exactly (Lyapunov: `½ q̇ᵀ M q̇ + ½ eᵀ K_p e`, with `K_p`, `K_d` > 0).
///
/// ```
/// use articulate_runtime::control::{JointGains, JointReference, JointState, PdGravity};
/// use articulate_runtime::sim::{step, Integrator};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/planar2r.toml")).unwrap();
/// # let arm = articulate_runtime::GenericRobot::<2>::new(model).unwrap();
/// let control = PdGravity::new(JointGains::new([200.0, 40.0], [40.0, 8.0])?);
/// let goal = JointReference::set_point([0.6, -0.4]);
/// let mut state = JointState::at_rest([0.0, 0.0]);
/// for k in 0..3000 {
///     let tau = control.torque(&arm, &state, &goal);
///     step(&arm, Integrator::Rk4, k as f64 * 1e-3, 1e-3, &mut state, |_, _| tau)?;
/// }
/// assert!((state.q - goal.q).norm() < 1e-4, "{}", state.q - goal.q);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdGravity<T: RealField + Copy, const N: usize> {
    /// `K_p`, `K_d`.
    pub gains: JointGains<T, N>,
}

impl<T: RealField + Copy, const N: usize> PdGravity<T, N> {
    /// The controller with `gains`.
    pub fn new(gains: JointGains<T, N>) -> Self {
        PdGravity { gains }
    }

    /// `τ = K_p (q_d − q) + K_d (q̇_d − q̇) + g(q)`.
    pub fn torque<R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &JointReference<T, N>,
    ) -> SVector<T, N> {
        Pd::new(self.gains).torque(state, reference) + robot.gravity(array(&state.q))
    }
}

/// Computed torque (inverse dynamics) control,
/// `τ = M(q) (q̈_d + K_d ė + K_p e) + C(q, q̇) q̇ + g(q)`, by RNEA: with an exact
/// model the error obeys `ë + K_d ė + K_p e = 0` on every joint.
///
/// ```
/// use articulate_runtime::control::{ComputedTorque, JointGains, JointReference, JointState};
/// use articulate_runtime::sim::{step, Integrator};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/planar2r.toml")).unwrap();
/// # let arm = articulate_runtime::GenericRobot::<2>::new(model).unwrap();
/// let control = ComputedTorque::new(JointGains::from_natural_frequency(10.0, 1.0)?);
/// let goal = JointReference::set_point([0.6, -0.4]);
/// let mut state = JointState::at_rest([0.0, 0.0]);
/// for k in 0..1000 {
///     step(&arm, Integrator::Rk4, k as f64 * 1e-3, 1e-3, &mut state, |_, s| control.torque(&arm, s, &goal))?;
/// }
/// // e(t) = e₀ (1 + ωt) e^{−ωt} at t = 1 s, ω = 10 rad/s
/// let e = (goal.q - state.q).norm();
/// assert!((e - (goal.q.norm() * 11.0 * (-10.0f64).exp())).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComputedTorque<T: RealField + Copy, const N: usize> {
    /// `K_p`, `K_d`.
    pub gains: JointGains<T, N>,
}

impl<T: RealField + Copy, const N: usize> ComputedTorque<T, N> {
    /// The controller with `gains`.
    pub fn new(gains: JointGains<T, N>) -> Self {
        ComputedTorque { gains }
    }

    /// `τ = rnea(q, q̇, q̈_d + K_d (q̇_d − q̇) + K_p (q_d − q))`.
    pub fn torque<R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &JointReference<T, N>,
    ) -> SVector<T, N> {
        let qdd = reference.qdd + self.gains.apply(&(reference.q - state.q), &(reference.qd - state.qd));
        robot.rnea(array(&state.q), array(&state.qd), array(&qdd))
    }
}
