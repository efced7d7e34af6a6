//! The Christoffel symbols of the first kind,
//! `c_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)`, so that
//! `C(q, q̇)_ij = Σ_k c_ijk q̇_k`, from the analytic derivative of the CRBA.
//!
//! In the base frame, with the joint axes `Sᵢ` and the subtrees' composite
//! inertias `Iᶜᵢ`, `M_ab = Sₐᵀ Iᶜ_b S_b` for `a` an ancestor of (or equal to)
//! `b`. Joint `k` turns its subtree: `∂S_b/∂q_k = S_k × S_b` and
//! `∂Iᶜ/∂q_k = S_k ×* Iᶜ − Iᶜ S_k ×` for what it carries. So, with `a ⪯ b`:
//!
//! ```text
//! ∂M_ab/∂q_k = Sₐᵀ (S_k ×* Iᶜ_b S_b)     a ≺ k ⪯ b
//!            = Sₐᵀ İᶜ_k S_b             b ≺ k,   İᶜ_k = S_k ×* Iᶜ_k − Iᶜ_k S_k ×  (Inertia::rate)
//!            = 0                       otherwise (k ⪯ a moves a, b and the subtree rigidly)
//! ```
//!
//! One 6-vector dot product per non-zero derivative, `O(n³)` like the output.

use super::{placements, world_axis_and_half_inertia};
use crate::model::{Error, Model, Problem};
use crate::spatial::Force;
use crate::{Data, Real};
use nalgebra::DMatrix;

/// The Christoffel symbols at `q`: `Γ_k = [c_ijk]_ij` for each joint `k`
/// (`C = Σ_k q̇_k Γ_k`), with `∂M/∂q_k` left in `data.mass_matrix_derivative`.
/// `data` must come from [`Data::with_christoffel`] (the `n³` scratch).
pub fn christoffel<'d, T: Real>(model: &Model, data: &'d mut Data<T>, q: &[T]) -> Result<&'d [DMatrix<T>], Error> {
    placements(model, data, q)?;
    let n = model.dof();
    if data.christoffel.len() != n || data.mass_matrix_derivative.len() != n {
        return Err(Problem::NoChristoffelScratch.into());
    }
    for (i, joint) in model.joints.iter().enumerate() {
        // on ½ I, so that the symbols need no factor ½
        (data.world_axis[i], data.world_composite[i]) = world_axis_and_half_inertia(joint, &data.joint_poses[i]);
    }
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            let composite = data.world_composite[i];
            data.world_composite[p] += composite;
        }
    }
    // ½ ∂M/∂q_k, doubled once the symbols are made
    let (s, inertia, dm) = (&data.world_axis, &data.world_composite, &mut data.mass_matrix_derivative);
    dm.iter_mut().for_each(|d| d.fill(T::zero()));
    let parent = |j: usize| model.joints[j].parent;
    // ∂M_ab/∂q_k = Sₐ · w for a from `first` up to the root
    let mut set = |k: usize, b: usize, first: Option<usize>, w: &Force<T>| {
        let mut a = first;
        while let Some(i) = a {
            let v = s[i].dot(w);
            dm[k][(i, b)] = v;
            dm[k][(b, i)] = v;
            a = parent(i);
        }
    };
    for b in 0..n {
        // a ≺ k ⪯ b: w = S_k ×* Iᶜ_b S_b
        let force = inertia[b].mul_motion(&s[b]);
        let mut k = Some(b);
        while let Some(j) = k {
            set(j, b, parent(j), &s[j].cross_force(&force));
            k = parent(j);
        }
    }
    for k in 0..n {
        // b ≺ k, a ⪯ b: w = (S_k ×* Iᶜ_k − Iᶜ_k S_k ×) S_b, the rate of Iᶜ_k along S_k
        let rate = inertia[k].rate(&s[k]);
        let mut b = parent(k);
        while let Some(j) = b {
            set(k, j, Some(j), &rate.mul_motion(&s[j]));
            b = parent(j);
        }
    }
    let (dm, c) = (&mut data.mass_matrix_derivative, &mut data.christoffel);
    for k in 0..n {
        for j in 0..=k {
            for i in 0..n {
                let v = dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)];
                c[k][(i, j)] = v;
                c[j][(i, k)] = v;
            }
        }
    }
    for x in dm.iter_mut().flat_map(|d| d.iter_mut()) {
        *x += *x;
    }
    Ok(&data.christoffel)
}
