//! The composite-rigid-body algorithm: the joint-space inertia matrix `M(q)`.
//!
//! Backward over the tree: `Iᶜᵢ = Iᵢ + Σ_children ˡXⱼ* Iᶜⱼ`, `Fᵢ = Iᶜᵢ Sᵢ`,
//! `M_ii = Sᵢᵀ Fᵢ`, and `M_ij = Sⱼᵀ (ʲXᵢ* Fᵢ)` for every ancestor `j` of `i`;
//! `Fᵢ` carried to `i`'s root joint is left in `data` (a floating base's column).

use super::{joint_effort, placements, subspace};
use crate::model::{coordinate_axis, Error, Joint, Model};
use crate::spatial::{Inertia, Transform};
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
        data.root_force[i] = f;
        if let Some(p) = joint.parent {
            let ic = to_parent(joint, &data.joint_motions[i], &data.composite[i]);
            data.composite[p] += ic;
        }
    }
    Ok(&data.mass_matrix)
}

/// `ˡXᵢ* Iᶜᵢ`: a composite inertia in the parent joint's frame, through the
/// joint's motion `X_J` and then its fixed placement. A rotation about a
/// coordinate axis (every DH joint, most URDF joints) costs half a general one.
fn to_parent<T: Real>(joint: &Joint, motion: &Transform<T>, inertia: &Inertia<T>) -> Inertia<T> {
    // a coordinate axis exactly (a tilt of 1e-12 still leaves that component
    // at ±1.0 in f64, but not the others at 0)
    let moved = match coordinate_axis(&joint.axis) {
        Some(k) if joint.kind.is_rotational() => {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            inertia.rotated_about(k, motion.rot[(j, i)], motion.rot[(i, i)])
        }
        _ => inertia.transformed(motion),
    };
    moved.transformed(&Transform::from_f64(&joint.placement))
}
