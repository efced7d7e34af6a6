//! The interface every robot offers, generated (`robot!`) or interpreted
//! ([`crate::GenericRobot`]): controllers, IK and tests are written once over it.
//!
//! Conventions are those of the engine: joint order of the model, poses in the
//! base frame, the Jacobian's rows linear then angular velocity of the tip's
//! origin in the base frame.

use crate::spatial::Transform;
use crate::Real;
use nalgebra::{SMatrix, SVector};

/// A robot with `N` degrees of freedom.
pub trait Robot<const N: usize> {
    /// The scalar of states and results (`f64` or `f32`).
    type Scalar: Real;

    /// Joint names, in joint order.
    fn joint_names(&self) -> [&str; N];

    /// Pose of the tip frame in the base frame.
    fn fk(&self, q: &[Self::Scalar; N]) -> Transform<Self::Scalar>;

    /// Poses of every frame (in the model's frame order) into `out`, which
    /// holds one entry per frame.
    fn frame_poses(&self, q: &[Self::Scalar; N], out: &mut [Transform<Self::Scalar>]);

    /// Geometric Jacobian of the tip, `v_tip = J q̇`.
    fn jacobian(&self, q: &[Self::Scalar; N]) -> SMatrix<Self::Scalar, 6, N>;

    /// `J̇(q, q̇) q̇` of the tip: its acceleration at `q̈ = 0`.
    fn jacobian_dot_times_qd(&self, q: &[Self::Scalar; N], qd: &[Self::Scalar; N]) -> SVector<Self::Scalar, 6>;

    /// The joint-space inertia matrix `M(q)`.
    fn mass_matrix(&self, q: &[Self::Scalar; N]) -> SMatrix<Self::Scalar, N, N>;

    /// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`.
    fn rnea(&self, q: &[Self::Scalar; N], qd: &[Self::Scalar; N], qdd: &[Self::Scalar; N]) -> SVector<Self::Scalar, N>;

    /// Gravity torques `g(q)`.
    fn gravity(&self, q: &[Self::Scalar; N]) -> SVector<Self::Scalar, N>;

    /// The Coriolis matrix `C(q, q̇)` (Christoffel symbols, `Ṁ = C + Cᵀ`).
    fn coriolis(&self, q: &[Self::Scalar; N], qd: &[Self::Scalar; N]) -> SMatrix<Self::Scalar, N, N>;

    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`.
    fn forward_dynamics(
        &self,
        q: &[Self::Scalar; N],
        qd: &[Self::Scalar; N],
        tau: &[Self::Scalar; N],
    ) -> SVector<Self::Scalar, N>;

    /// Kinetic energy `½ q̇ᵀ M q̇`.
    fn kinetic_energy(&self, q: &[Self::Scalar; N], qd: &[Self::Scalar; N]) -> Self::Scalar;

    /// Potential energy `−Σ mᵢ gᵀ cᵢ`.
    fn potential_energy(&self, q: &[Self::Scalar; N]) -> Self::Scalar;
}
