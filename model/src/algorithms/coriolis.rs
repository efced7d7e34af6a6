//! The Coriolis matrix `C(q, q̇)` of the Christoffel symbols, with `Ṁ = C + Cᵀ`
//! and `C q̇` the Coriolis and centrifugal torques.
//!
//! Following Echeandia & Wensing (2021), in the base frame:
//! `C = Σᵢ Jᵢᵀ (Iᵢ J̇ᵢ + Bᵢ Jᵢ)` with the body Jacobians `Jᵢ` (columns `Sⱼ`),
//! `J̇ᵢ` (columns `Ṡⱼ = vⱼ × Sⱼ`) and
//! `Bᵢ = ½ ((vᵢ ×*) Iᵢ − Iᵢ (vᵢ ×) + (Iᵢ vᵢ) ×̄)`, where `(f ×̄) m = m ×* f`.
//! Summing over subtrees (`Iᶜ`, `Bᶜ`), for `s` an ancestor of (or equal to) `d`:
//! `C_sd = Sₛᵀ (Iᶜ_d Ṡ_d + Bᶜ_d S_d)` and `C_ds = S_dᵀ (Iᶜ_d Ṡₛ + Bᶜ_d Sₛ)`.

use super::{motions, placements, subspace};
use crate::model::{Error, Model};
use crate::spatial::{skew, Inertia, Motion};
use crate::{Data, Real};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};

/// The Coriolis matrix at `(q, qd)`.
pub fn coriolis_matrix<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
) -> Result<&'d DMatrix<T>, Error> {
    placements(model, data, q)?;
    motions(model, data, Some(qd), None, Motion::zero())?;
    for (i, joint) in model.joints.iter().enumerate() {
        let x = data.joint_poses[i];
        let s = x.act_motion(&subspace(joint));
        let v = x.act_motion(&data.v[i]);
        let inertia = Inertia::from_f64(&joint.inertia).transformed(&x);
        let im = inertia.to_matrix();
        let h = im * v.to_vector();
        let half = T::from_f64(0.5);
        data.world_axis[i] = s;
        data.world_axis_dot[i] = v.cross(&s);
        data.world_inertia[i] = im;
        data.world_coriolis[i] = (force_cross(&v) * im - im * motion_cross(&v) + bar_cross(&h)) * half;
    }
    data.coriolis.fill(T::zero());
    for d in (0..model.dof()).rev() {
        let (ic, bc) = (data.world_inertia[d], data.world_coriolis[d]);
        let sd = data.world_axis[d].to_vector();
        let col = ic * data.world_axis_dot[d].to_vector() + bc * sd;
        let row_i = ic * sd;
        let row_b = bc.transpose() * sd;
        data.coriolis[(d, d)] = sd.dot(&col);
        let mut next = model.joints[d].parent;
        while let Some(s) = next {
            let ss = data.world_axis[s].to_vector();
            data.coriolis[(s, d)] = ss.dot(&col);
            data.coriolis[(d, s)] = row_i.dot(&data.world_axis_dot[s].to_vector()) + row_b.dot(&ss);
            next = model.joints[s].parent;
        }
        if let Some(p) = model.joints[d].parent {
            data.world_inertia[p] += ic;
            data.world_coriolis[p] += bc;
        }
    }
    Ok(&data.coriolis)
}

fn blocks<T: Real>(a: Matrix3<T>, b: Matrix3<T>, c: Matrix3<T>, d: Matrix3<T>) -> Matrix6<T> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&c);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&d);
    m
}

/// `(v ×)`: `[[ω×, 0], [v×, ω×]]`.
fn motion_cross<T: Real>(v: &Motion<T>) -> Matrix6<T> {
    let (w, u) = (skew(&v.ang), skew(&v.lin));
    blocks(w, Matrix3::zeros(), u, w)
}

/// `(v ×*)`: `[[ω×, v×], [0, ω×]]`.
fn force_cross<T: Real>(v: &Motion<T>) -> Matrix6<T> {
    let (w, u) = (skew(&v.ang), skew(&v.lin));
    blocks(w, u, Matrix3::zeros(), w)
}

/// `(f ×̄)` with `(f ×̄) m = m ×* f`: `[[−n×, −f×], [−f×, 0]]` for `f = [n; f]`.
fn bar_cross<T: Real>(f: &Vector6<T>) -> Matrix6<T> {
    let n = skew(&nalgebra::Vector3::new(f[0], f[1], f[2]));
    let l = skew(&nalgebra::Vector3::new(f[3], f[4], f[5]));
    blocks(-n, -l, -l, Matrix3::zeros())
}
