//! The composite-rigid-body algorithm: the joint-space inertia matrix `M(q)`.
//!
//! Backward over the tree: `Iᶜᵢ = Iᵢ + Σ_children ˡXⱼ* Iᶜⱼ`, `Fᵢ = Iᶜᵢ Sᵢ`,
//! `M_ii = Sᵢᵀ Fᵢ`, and `M_ij = Sⱼᵀ (ʲXᵢ* Fᵢ)` for every ancestor `j` of `i`.

use super::{joint_effort, placements, subspace};
use crate::model::{Error, Model};
use crate::spatial::Inertia;
use crate::{Data, Real};
use nalgebra::DMatrix;

/// The mass matrix at `q` (symmetric, both triangles filled).
pub fn crba<'d, T: Real>(model: &Model, data: &'d mut Data<T>, q: &[T]) -> Result<&'d DMatrix<T>, Error> {
    placements(model, data, q)?;
    for (i, joint) in model.joints.iter().enumerate() {
        data.composite[i] = Inertia::from_f64(&joint.inertia);
    }
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        let mut f = data.composite[i].mul_motion(&subspace(joint));
        data.mass_matrix[(i, i)] = joint_effort(joint, &f);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = data.local[j].act_force(&f);
            j = p;
            let m = joint_effort(&model.joints[j], &f);
            data.mass_matrix[(i, j)] = m;
            data.mass_matrix[(j, i)] = m;
        }
        if let Some(p) = joint.parent {
            let ic = data.composite[i].transformed(&data.local[i]);
            data.composite[p] += ic;
        }
    }
    Ok(&data.mass_matrix)
}
