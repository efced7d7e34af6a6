//! Per-call scratch of the algorithms, created once per model (Pinocchio's `Data`).

use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Transform};
use crate::Real;
use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX};

/// Everything the algorithms compute, sized for one model: after `Data::new`
/// no algorithm allocates.
#[derive(Clone, Debug)]
pub struct Data<T: Real> {
    /// Pose of each joint frame in its parent's frame, `ˡⁱMᵢ(q)`.
    pub local: Vec<Transform<T>>,
    /// Each joint's own motion `X_J(qᵢ)` (`ˡⁱMᵢ` is the joint's placement times it).
    pub joint_motions: Vec<Transform<T>>,
    /// Pose of each joint frame in the base frame, `⁰Mᵢ(q)`.
    pub joint_poses: Vec<Transform<T>>,
    /// Pose of each frame in the base frame.
    pub frame_poses: Vec<Transform<T>>,
    /// Spatial velocity of each joint frame, in that frame.
    pub v: Vec<Motion<T>>,
    /// Spatial acceleration of each joint frame, in that frame.
    pub a: Vec<Motion<T>>,
    /// Spatial force transmitted by each joint, in its frame.
    pub f: Vec<Force<T>>,
    /// Composite inertia of each subtree, in the joint frame (CRBA).
    pub composite: Vec<Inertia<T>>,
    /// `Iᶜᵢ Sᵢ` carried to the frame of joint `i`'s root joint (CRBA).
    pub(crate) root_force: Vec<Force<T>>,
    /// Articulated-body inertia of each subtree (ABA).
    pub articulated: Vec<Matrix6<T>>,
    /// Articulated bias force of each subtree (ABA).
    pub bias: Vec<Force<T>>,
    /// `IA S`, `Sᵀ IA S` and `τ − Sᵀ pA` of each joint (ABA).
    pub(crate) aba_u: Vec<Motion<T>>,
    pub(crate) aba_d: Vec<T>,
    pub(crate) aba_tau: Vec<T>,
    /// In the base frame: joint axes, their rates, body velocities, and the
    /// rates and momenta of half the bodies' inertias (Coriolis matrix).
    pub(crate) world_axis: Vec<Motion<T>>,
    pub(crate) world_axis_dot: Vec<Motion<T>>,
    pub(crate) world_velocity: Vec<Motion<T>>,
    pub(crate) world_rate: Vec<Inertia<T>>,
    pub(crate) world_momentum: Vec<Force<T>>,
    /// Body accelerations, forces and `ψᵢ = a_λ(i) × Sᵢ + v_λ(i) × Ṡᵢ` in the base frame (derivatives).
    pub(crate) world_acceleration: Vec<Motion<T>>,
    pub(crate) world_force: Vec<Force<T>>,
    pub(crate) world_psi: Vec<Motion<T>>,
    /// Half the composite inertia of each subtree, in the base frame (Coriolis matrix, Christoffel symbols).
    pub(crate) world_composite: Vec<Inertia<T>>,
    /// Joint torques (RNEA, gravity).
    pub tau: DVector<T>,
    /// Joint accelerations (ABA, `M⁻¹` solves).
    pub qdd: DVector<T>,
    /// The joint-space inertia matrix `M(q)` (CRBA).
    pub mass_matrix: DMatrix<T>,
    /// The `Lᵀ D L` factors of `M`: `D` on the diagonal, `L` below (above: `M`'s entries).
    pub ldlt: DMatrix<T>,
    /// `D⁻¹` of the factors.
    pub(crate) ldlt_inv_d: Vec<T>,
    /// `M(q)⁻¹`.
    pub minv: DMatrix<T>,
    /// The Coriolis matrix `C(q, q̇)`.
    pub coriolis: DMatrix<T>,
    /// `∂τ/∂q` of RNEA (or `∂g/∂q`).
    pub dtau_dq: DMatrix<T>,
    /// `∂τ/∂q̇` of RNEA.
    pub dtau_dqd: DMatrix<T>,
    /// `∂q̈/∂q` of forward dynamics.
    pub dqdd_dq: DMatrix<T>,
    /// `∂q̈/∂q̇` of forward dynamics.
    pub dqdd_dqd: DMatrix<T>,
    /// The Jacobian of the last frame asked for: rows linear, then angular.
    pub jacobian: Matrix6xX<T>,
    /// `∂M/∂q_k` for each joint `k` (empty unless made by [`Data::with_christoffel`]).
    pub mass_matrix_derivative: Vec<DMatrix<T>>,
    /// The Christoffel symbols `Γ_k = [c_ijk]_ij` for each joint `k` (empty
    /// unless made by [`Data::with_christoffel`]).
    pub christoffel: Vec<DMatrix<T>>,
}

impl<T: Real> Data<T> {
    /// The scratch for `model`, every buffer sized for its joints and frames.
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Data {
            local: vec![Transform::identity(); n],
            joint_motions: vec![Transform::identity(); n],
            joint_poses: vec![Transform::identity(); n],
            frame_poses: vec![Transform::identity(); model.frames.len()],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            composite: vec![Inertia::zero(); n],
            root_force: vec![Force::zero(); n],
            articulated: vec![Matrix6::zeros(); n],
            bias: vec![Force::zero(); n],
            aba_u: vec![Motion::zero(); n],
            aba_d: vec![T::zero(); n],
            aba_tau: vec![T::zero(); n],
            world_axis: vec![Motion::zero(); n],
            world_axis_dot: vec![Motion::zero(); n],
            world_velocity: vec![Motion::zero(); n],
            world_rate: vec![Inertia::zero(); n],
            world_momentum: vec![Force::zero(); n],
            world_composite: vec![Inertia::zero(); n],
            world_acceleration: vec![Motion::zero(); n],
            world_force: vec![Force::zero(); n],
            world_psi: vec![Motion::zero(); n],
            tau: DVector::zeros(n),
            qdd: DVector::zeros(n),
            mass_matrix: DMatrix::zeros(n, n),
            ldlt: DMatrix::zeros(n, n),
            ldlt_inv_d: vec![T::zero(); n],
            minv: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            dtau_dq: DMatrix::zeros(n, n),
            dtau_dqd: DMatrix::zeros(n, n),
            dqdd_dq: DMatrix::zeros(n, n),
            dqdd_dqd: DMatrix::zeros(n, n),
            jacobian: Matrix6xX::zeros(n),
            mass_matrix_derivative: vec![],
            christoffel: vec![],
        }
    }

    /// The scratch for `model` with room for the Christoffel symbols as well:
    /// `2 n³` more entries (2 MB at 64 joints in `f64`), which [`Data::new`] leaves out.
    pub fn with_christoffel(model: &Model) -> Self {
        let n = model.dof();
        Data {
            mass_matrix_derivative: vec![DMatrix::zeros(n, n); n],
            christoffel: vec![DMatrix::zeros(n, n); n],
            ..Data::new(model)
        }
    }
}

impl Model {
    /// Scratch for the `f64` engine.
    pub fn data(&self) -> Data<f64> {
        Data::new(self)
    }
}
