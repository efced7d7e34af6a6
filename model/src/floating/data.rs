//! Per-call scratch of the floating-base algorithms.

use crate::model::{Error, Model, Problem};
use crate::spatial::{Inertia, Transform};
use crate::{Data, Real};
use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, Vector3, Vector6};

/// Everything the floating-base algorithms compute, sized for one model:
/// after `FloatingData::new` no algorithm allocates.
#[derive(Clone, Debug)]
pub struct FloatingData<T: Real> {
    /// The joints' scratch, every pose and motion in it in the base frame.
    pub joints: Data<T>,
    /// The base's pose in the world (read from `q`).
    pub base: Transform<T>,
    /// Each frame's pose in the world (indexed like `model.frames`).
    pub frame_poses: Vec<Transform<T>>,
    /// `τ` (RNEA, gravity, nonlinear effects), `nv` entries.
    pub tau: DVector<T>,
    /// `q̈` (ABA), `nv` entries.
    pub qdd: DVector<T>,
    /// The mass matrix `M(q)`, `nv × nv`.
    pub mass_matrix: DMatrix<T>,
    /// `∂τ/∂q` of RNEA, `q` in its tangent, `nv × nv`.
    pub dtau_dq: DMatrix<T>,
    /// `∂τ/∂v` of RNEA, `nv × nv`.
    pub dtau_dv: DMatrix<T>,
    /// `∂a/∂q` of forward dynamics, `nv × nv`.
    pub da_dq: DMatrix<T>,
    /// `∂a/∂v` of forward dynamics, `nv × nv`.
    pub da_dv: DMatrix<T>,
    /// `M⁻¹ = ∂a/∂τ`, `nv × nv`.
    pub minv: DMatrix<T>,
    /// The whole robot's inertia in the base frame (CRBA).
    pub composite: Inertia<T>,
    /// The Jacobian of the last frame asked for, `6 × nv`.
    pub jacobian: Matrix6xX<T>,
    /// The centre of mass in the world.
    pub com: Vector3<T>,
    /// The centre of mass's Jacobian, `3 × nv`.
    pub com_jacobian: Matrix3xX<T>,
    /// The centroidal momentum matrix `A_g`, `6 × nv`.
    pub centroidal_matrix: Matrix6xX<T>,
    /// The centroidal momentum `h_g = [linear; angular about the CoM]`, world axes.
    pub centroidal_momentum: Vector6<T>,
    /// Each joint's subtree mass and first moment of mass in the base frame.
    pub(crate) subtree_mass: Vec<T>,
    pub(crate) subtree_moment: Vec<Vector3<T>>,
    /// The articulated inertia at the base (ABA), its factors and `D⁻¹`.
    pub(crate) base_articulated: DMatrix<T>,
    pub(crate) base_ldlt: DMatrix<T>,
    pub(crate) base_inv_d: Vec<T>,
    /// `M = Lᵀ D L` (forward dynamics' derivatives) and `D⁻¹`.
    pub(crate) ldlt: DMatrix<T>,
    pub(crate) ldlt_inv_d: Vec<T>,
}

impl<T: Real> FloatingData<T> {
    /// The scratch for `model`.
    pub fn new(model: &Model) -> Self {
        let (n, nv) = (model.dof(), model.dof() + 6);
        FloatingData {
            joints: Data::new(model),
            base: Transform::identity(),
            frame_poses: vec![Transform::identity(); model.frames.len()],
            tau: DVector::zeros(nv),
            qdd: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            dtau_dq: DMatrix::zeros(nv, nv),
            dtau_dv: DMatrix::zeros(nv, nv),
            da_dq: DMatrix::zeros(nv, nv),
            da_dv: DMatrix::zeros(nv, nv),
            minv: DMatrix::zeros(nv, nv),
            composite: Inertia::zero(),
            jacobian: Matrix6xX::zeros(nv),
            com: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(nv),
            centroidal_matrix: Matrix6xX::zeros(nv),
            centroidal_momentum: Vector6::zeros(),
            subtree_mass: vec![T::zero(); n],
            subtree_moment: vec![Vector3::zeros(); n],
            base_articulated: DMatrix::zeros(6, 6),
            base_ldlt: DMatrix::zeros(6, 6),
            base_inv_d: vec![T::zero(); 6],
            ldlt: DMatrix::zeros(nv, nv),
            ldlt_inv_d: vec![T::zero(); nv],
        }
    }

    /// `Ok` when made for `model` (the joints' scratch is checked by the joints' algorithms).
    pub(crate) fn check(&self, model: &Model) -> Result<(), Error> {
        if self.tau.len() == model.dof() + 6 && self.frame_poses.len() == model.frames.len() {
            Ok(())
        } else {
            Err(Problem::DataMismatch.into())
        }
    }
}
