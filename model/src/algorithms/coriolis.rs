//! The Coriolis matrix `C(q, q̇)` of the Christoffel symbols, with `Ṁ = C + Cᵀ`
//! and `C q̇` the Coriolis and centrifugal torques.
//!
//! Following Echeandia & Wensing (2021), in the base frame:
//! `C = Σᵢ Jᵢᵀ (Iᵢ J̇ᵢ + Bᵢ Jᵢ)` with the body Jacobians `Jᵢ` (columns `Sⱼ`),
//! `J̇ᵢ` (columns `Ṡⱼ = vⱼ × Sⱼ = v_λ(j) × Sⱼ`), all in the base frame, where
//! velocities add: `vⱼ = v_λ(j) + Sⱼ q̇ⱼ`, and
//! `Bᵢ = ½ (İᵢ + (hᵢ ×̄))`, `İᵢ = (vᵢ ×*) Iᵢ − Iᵢ (vᵢ ×)` ([`Inertia::rate`](crate::spatial::Inertia::rate)),
//! `hᵢ = Iᵢ vᵢ` and `(h ×̄) m = m ×* h`. `İ` is symmetric and `(h ×̄)`
//! antisymmetric, so `Bᵢ S = ½ (İᵢ S + S ×* hᵢ)` and `Bᵢᵀ S = ½ (İᵢ S − S ×* hᵢ)`.
//! Summing over subtrees (`Iᶜ`, `İᶜ`, `hᶜ`), for `s` an ancestor of (or equal to) `d`:
//! `C_sd = Sₛᵀ (Iᶜ_d Ṡ_d + Bᶜ_d S_d)` and `C_ds = (Iᶜ_d S_d)ᵀ Ṡₛ + (Bᶜ_dᵀ S_d)ᵀ Sₛ`.
//! The sums run on half the inertias (`½ İ`, `½ h`: the ½ folded into the
//! model's constants, exact in binary), with `Iᶜ = 2 (½ Iᶜ)`.

use super::{check, placements, world_axis_and_half_inertia};
use crate::model::{Error, Model};
use crate::spatial::{Force, Motion};
use crate::{Data, Real};
use nalgebra::DMatrix;

/// The Coriolis matrix at `(q, qd)`.
pub fn coriolis_matrix<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
) -> Result<&'d DMatrix<T>, Error> {
    placements(model, data, q)?;
    check(model, "qd", qd)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let (s, inertia) = world_axis_and_half_inertia(joint, &data.joint_poses[i]);
        let v_parent = joint.parent.map_or(Motion::zero(), |p| data.world_velocity[p]);
        let v = v_parent + Motion { ang: s.ang * qd[i], lin: s.lin * qd[i] };
        data.world_axis[i] = s;
        data.world_axis_dot[i] = v_parent.cross(&s);
        data.world_velocity[i] = v;
        data.world_rate[i] = inertia.rate(&v);
        data.world_momentum[i] = inertia.mul_motion(&v);
        data.world_composite[i] = inertia;
    }
    data.coriolis.fill(T::zero());
    for d in (0..model.dof()).rev() {
        let (inertia, rate, momentum) = (data.world_composite[d], data.world_rate[d], data.world_momentum[d]);
        let (sd, sd_dot) = (data.world_axis[d], data.world_axis_dot[d]);
        let (rate_s, cross) = (rate.mul_motion(&sd), sd.cross_force(&momentum));
        let col = double(&inertia.mul_motion(&sd_dot)) + rate_s + cross;
        let row_i = double(&inertia.mul_motion(&sd));
        let row_b = rate_s - cross;
        data.coriolis[(d, d)] = sd.dot(&col);
        let mut next = model.joints[d].parent;
        while let Some(s) = next {
            let ss = data.world_axis[s];
            data.coriolis[(s, d)] = ss.dot(&col);
            data.coriolis[(d, s)] = data.world_axis_dot[s].dot(&row_i) + ss.dot(&row_b);
            next = model.joints[s].parent;
        }
        if let Some(p) = model.joints[d].parent {
            data.world_composite[p] += inertia;
            data.world_rate[p] += rate;
            data.world_momentum[p] += momentum;
        }
    }
    Ok(&data.coriolis)
}

/// `f + f`.
fn double<T: Real>(f: &Force<T>) -> Force<T> {
    *f + *f
}
