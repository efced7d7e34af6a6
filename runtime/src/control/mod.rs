//! Controllers, written once over [`Robot`](crate::Robot): they run on
//! the generated robots and on [`GenericRobot`](crate::GenericRobot) alike,
//! allocate nothing and need no `std` (fixed-size nalgebra only).
//!
//! Joint space: [`Pd`], [`PdGravity`], [`ComputedTorque`]. Task space (the
//! tip's pose, `[linear; angular]` in the base frame, as the Jacobian):
//! [`OperationalSpace`], [`JacobianTranspose`], [`JacobianPseudoinverse`],
//! [`Impedance`], all with a null-space torque projected by the dynamically
//! consistent projector of [`TaskDynamics`]; [`PseudoinverseTaskForce`], the
//! same task force with the kinematic projector `I − J⁺ J`, which lets the
//! null-space torque accelerate the tip.
//!
//! Velocity level (for arms taking joint-velocity commands): [`ResolvedRate`]
//! and [`TaskPriority`] over [`VelocityTask`]s.
//!
//! Gains are validated once, by their constructors ([`JointGains`],
//! [`TaskGains`], [`ImpedanceGains`], [`Damping`]); a controller then cannot
//! fail, except on a mass matrix that is not positive definite (or, for
//! [`ResolvedRate`] and [`TaskPriority`], a task that loses rank).

pub(crate) mod error;
mod gains;
mod joint;
mod task;
mod velocity;

pub use error::Error;
pub use gains::{ImpedanceGains, JointGains, TaskGains};
pub use joint::{ComputedTorque, Pd, PdGravity};
pub use task::{
    pose_error, Damping, Impedance, JacobianPseudoinverse, JacobianTranspose, OperationalSpace, PseudoinverseTaskForce,
    TaskDynamics, TaskReference,
};
pub use velocity::{ResolvedRate, TaskPriority, VelocityTask};

use nalgebra::{RealField, SVector};

/// The joint state `(q, q̇)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<T: RealField + Copy, const N: usize> {
    /// Joint positions `q`.
    pub q: SVector<T, N>,
    /// Joint velocities `q̇`.
    pub qd: SVector<T, N>,
}

impl<T: RealField + Copy, const N: usize> JointState<T, N> {
    /// The state `(q, q̇)`.
    pub fn new(q: [T; N], qd: [T; N]) -> Self {
        JointState { q: q.into(), qd: qd.into() }
    }

    /// At rest at `q`.
    pub fn at_rest(q: [T; N]) -> Self {
        JointState { q: q.into(), qd: SVector::zeros() }
    }
}

/// A desired joint motion at one instant: `(q_d, q̇_d, q̈_d)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<T: RealField + Copy, const N: usize> {
    /// Desired positions `q_d`.
    pub q: SVector<T, N>,
    /// Desired velocities `q̇_d`.
    pub qd: SVector<T, N>,
    /// Desired accelerations `q̈_d`.
    pub qdd: SVector<T, N>,
}

impl<T: RealField + Copy, const N: usize> JointReference<T, N> {
    /// A set point: `q_d` with `q̇_d = q̈_d = 0`.
    pub fn set_point(q: [T; N]) -> Self {
        JointReference { q: q.into(), qd: SVector::zeros(), qdd: SVector::zeros() }
    }
}

/// The array view of a vector, as the [`Robot`](crate::Robot) methods take it.
#[inline(always)]
pub(crate) fn array<T, const N: usize>(v: &SVector<T, N>) -> &[T; N] {
    &v.data.0[0]
}
