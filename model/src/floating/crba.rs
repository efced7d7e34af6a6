//! The mass matrix on a floating base.
//!
//! `M = [[M_bb, M_bj], [M_jb, M_jj]]`: `M_jj` is the fixed-base CRBA's;
//! column `j` of `M_bj` is the momentum `ᵇXⱼ* (Iᶜⱼ Sⱼ)` in the base frame (the
//! base's motion subspace is the identity), and `M_bb` the whole robot's
//! composite inertia `Iᶜ = I_base + Σ_roots ᵇXᵣ* Iᶜᵣ`; base rows and columns
//! in the order `[linear; angular]`.

use super::{read_configuration, FloatingData};
use crate::algorithms::subspace;
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia};
use crate::Real;
use nalgebra::DMatrix;

/// The mass matrix at `q` (nv × nv, symmetric, both triangles filled).
pub fn crba<'d, T: Real>(model: &Model, data: &'d mut FloatingData<T>, q: &[T]) -> Result<&'d DMatrix<T>, Error> {
    let (inertia, joints) = read_configuration(model, data, q)?;
    crate::algorithms::crba(model, &mut data.joints, joints)?;
    let n = model.dof();
    let d = &data.joints;
    data.mass_matrix.view_mut((6, 6), (n, n)).copy_from(&d.mass_matrix);
    let mut composite = Inertia::from_f64(inertia);
    for (i, joint) in model.joints.iter().enumerate() {
        let f = d.joint_poses[i].act_force(&d.composite[i].mul_motion(&subspace(joint)));
        set_base_column(&mut data.mass_matrix, 6 + i, &f);
        if joint.parent.is_none() {
            composite += d.composite[i].transformed(&d.joint_poses[i]);
        }
    }
    let m = composite.to_matrix(); // [angular; linear]
    for r in 0..6 {
        for c in 0..6 {
            data.mass_matrix[(r, c)] = m[((r + 3) % 6, (c + 3) % 6)];
        }
    }
    data.composite = composite;
    Ok(&data.mass_matrix)
}

/// Writes the base rows of column `c` (and of row `c`) of `m`: the force `f` as `[f; n]`.
fn set_base_column<T: Real>(m: &mut DMatrix<T>, c: usize, f: &Force<T>) {
    for k in 0..3 {
        m[(k, c)] = f.lin[k];
        m[(k + 3, c)] = f.ang[k];
        m[(c, k)] = f.lin[k];
        m[(c, k + 3)] = f.ang[k];
    }
}
