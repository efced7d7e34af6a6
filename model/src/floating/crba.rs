//! The mass matrix on a floating base.
//!
//! `M = [[M_bb, M_bj], [M_jb, M_jj]]`: `M_jj` is the fixed-base CRBA's;
//! column `j` of `M_bj` is the momentum `ᵇXⱼ* (Iᶜⱼ Sⱼ)` in the base frame (the
//! base's motion subspace is the identity), and `M_bb` the whole robot's
//! composite inertia `Iᶜ = I_base + Σ_roots ᵇXᵣ* Iᶜᵣ`; base rows and columns
//! in the order `[linear; angular]`.

use super::{read_configuration, FloatingData};
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia};
use crate::{Data, Real};
use nalgebra::DMatrix;

/// The mass matrix at `q` (nv × nv, symmetric, both triangles filled).
pub fn crba<'d, T: Real>(model: &Model, data: &'d mut FloatingData<T>, q: &[T]) -> Result<&'d DMatrix<T>, Error> {
    // CRBA's `Fᵢ`, carried up to the root joint (M_ij's path), through it to the base
    base_rows(model, data, q, |d, i| d.local[root_of(model, i)].act_force(&d.root_force[i]))?;
    Ok(&data.mass_matrix)
}

/// `M` at `q` and the whole robot's composite inertia into `data.composite`,
/// the base's row of each joint from [`crate::algorithms::crba`]'s results by
/// `column` (the centroidal momentum, which reads only the base's rows, takes
/// `Fᵢ` through the joint's pose: traced, it has no path up the tree to share).
pub(crate) fn base_rows<T: Real>(
    model: &Model,
    data: &mut FloatingData<T>,
    q: &[T],
    column: impl Fn(&Data<T>, usize) -> Force<T>,
) -> Result<(), Error> {
    let (inertia, joints) = read_configuration(model, data, q)?;
    crate::algorithms::crba(model, &mut data.joints, joints)?;
    let (d, n) = (&data.joints, model.dof());
    data.mass_matrix.view_mut((6, 6), (n, n)).copy_from(&d.mass_matrix);
    let mut composite = Inertia::from_f64(inertia);
    for (i, joint) in model.joints.iter().enumerate() {
        set_base_column(&mut data.mass_matrix, 6 + i, &column(d, i));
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
    Ok(())
}

/// The root joint of joint `i`'s branch (its ancestor on the base).
fn root_of(model: &Model, mut i: usize) -> usize {
    while let Some(p) = model.joints[i].parent {
        i = p;
    }
    i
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
