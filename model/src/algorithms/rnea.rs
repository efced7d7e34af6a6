//! The recursive Newton–Euler algorithm: inverse dynamics
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`, in two formulations of one recursion.
//!
//! Forward: each body's motion from the base, which accelerates at `−g`,
//! and its force `fᵢ` (the wrench on it about its joint frame's origin).
//! Backward: `τᵢ = Sᵢᵀ fᵢ`, `f_λ += ˡXᵢ* fᵢ`.
//!
//! - [`Formulation::Spatial`] (Featherstone): spatial velocities and
//!   accelerations, `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ`.
//! - [`Formulation::Classical`] (Luh, Walker & Paul 1980): angular velocity
//!   `ω`, angular acceleration `ω̇` and the classical acceleration `v̇` of each
//!   frame's origin, no linear velocities:
//!   `ωᵢ = Rᵢᵀ ω_λ + a q̇ᵢ`, `ω̇ᵢ = Rᵢᵀ ω̇_λ + (Rᵢᵀ ω_λ) × a q̇ᵢ + a q̈ᵢ` (revolute),
//!   `v̇ᵢ = Rᵢᵀ (v̇_λ + U_λ pᵢ)` (`+ 2 ωᵢ × a q̇ᵢ + a q̈ᵢ` prismatic),
//!   `fᵢ = [Ī ω̇ᵢ + ωᵢ × Ī ωᵢ + h × v̇ᵢ; m v̇ᵢ + Uᵢ h]`, where
//!   `U = ω̇^ + ω^ ω^` gives `U p = ω̇ × p + ω × (ω × p)` from products of
//!   `ω`'s components shared by every point (Khalil & Kleinfinger's
//!   customised Newton–Euler).
//!
//! Both give the same `τ`; the compiler traces both and keeps the cheaper.

use super::{check, gravity_acceleration, joint_effort, motions, placements};
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia};
use crate::{Data, Real};
use nalgebra::{DVector, Matrix3, Vector3};

/// How [`newton_euler`] represents the bodies' motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Spatial velocities and accelerations (Featherstone).
    Spatial,
    /// Angular velocities and classical accelerations of the origins (Luh, Walker & Paul).
    Classical,
}

/// Joint torques that produce `qdd` at `(q, qd)` under gravity.
pub fn rnea<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, Some(qd), Some(qdd))
}

/// `g(q)`: the torques that hold the robot still against gravity.
pub fn gravity<'d, T: Real>(model: &Model, data: &'d mut Data<T>, q: &[T]) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, None, None)
}

/// `C(q, q̇) q̇ + g(q)`: RNEA at `q̈ = 0`.
pub fn nonlinear_effects<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, Some(qd), None)
}

/// RNEA in `formulation`; `None` stands for zero rates or accelerations.
/// Leaves each joint's wrench `fᵢ` in `data.f`, in its frame.
pub fn newton_euler<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    formulation: Formulation,
    q: &[T],
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
) -> Result<&'d DVector<T>, Error> {
    placements(model, data, q)?;
    match formulation {
        Formulation::Spatial => {
            motions(model, data, qd, qdd, gravity_acceleration(model))?;
            backward(model, data);
        }
        Formulation::Classical => {
            classical_forces(model, data, qd, qdd)?;
            transmit(model, data);
        }
    }
    Ok(&data.tau)
}

/// `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ` from the spatial motions in `data`, then the
/// torques from the tip to the base.
pub(crate) fn backward<T: Real>(model: &Model, data: &mut Data<T>) {
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::from_f64(&joint.inertia);
        let v = &data.v[i];
        data.f[i] = inertia.mul_motion(&data.a[i]) + v.cross_force(&inertia.mul_motion(v));
    }
    transmit(model, data);
}

/// The classical recursion's motions (`ω` in `data.v[i].ang`, `ω̇` and `v̇`
/// in `data.a[i]`) and forces.
fn classical_forces<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
) -> Result<(), Error> {
    for (what, x) in [("qd", qd), ("qdd", qdd)] {
        if let Some(x) = x {
            check(model, what, x)?;
        }
    }
    let base_acceleration = gravity_acceleration::<T>(model).lin;
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.local[i];
        let (w_parent, dw_parent, dv_parent) = match joint.parent {
            Some(p) => (data.v[p].ang, data.a[p].ang, data.a[p].lin),
            None => (Vector3::zeros(), Vector3::zeros(), base_acceleration),
        };
        let p = &x.trans;
        let mut dv = x.rot.tr_mul(&(dv_parent + acceleration_tensor(&w_parent, &dw_parent) * p));
        let mut w = x.rot.tr_mul(&w_parent);
        let mut dw = x.rot.tr_mul(&dw_parent);
        let axis = crate::spatial::vector::<T>(&joint.axis);
        if let Some(qd) = qd {
            let s = axis * qd[i];
            if joint.kind.is_rotational() {
                dw += w.cross(&s);
                w += s;
            } else {
                let coriolis = w.cross(&s);
                dv += coriolis + coriolis;
            }
        }
        if let Some(qdd) = qdd {
            let s = axis * qdd[i];
            if joint.kind.is_rotational() {
                dw += s;
            } else {
                dv += s;
            }
        }
        let inertia = Inertia::from_f64(&joint.inertia);
        let h = &inertia.first_moment;
        data.f[i] = Force {
            ang: inertia.rot * dw + w.cross(&(inertia.rot * w)) + h.cross(&dv),
            lin: dv * inertia.mass + acceleration_tensor(&w, &dw) * h,
        };
        data.v[i].ang = w;
        data.a[i].ang = dw;
        data.a[i].lin = dv;
    }
    Ok(())
}

/// `U = ω̇^ + ω^ ω^`, so that `U p = ω̇ × p + ω × (ω × p)` (Khalil &
/// Kleinfinger's customised Newton–Euler): the products of `ω`'s components
/// shared by every point of the body (in traced code, where equal
/// expressions are one, computed once per body).
fn acceleration_tensor<T: Real>(w: &Vector3<T>, dw: &Vector3<T>) -> Matrix3<T> {
    let (x, y, z) = (w.x, w.y, w.z);
    let (xx, yy, zz, xy, xz, yz) = (x * x, y * y, z * z, x * y, x * z, y * z);
    Matrix3::new(-(yy + zz), xy - dw.z, xz + dw.y, xy + dw.z, -(xx + zz), yz - dw.x, xz - dw.y, yz + dw.x, -(xx + yy))
}

/// Torques from the tip to the base: `τᵢ = Sᵢᵀ fᵢ`, `f_λ += ˡXᵢ* fᵢ`.
fn transmit<T: Real>(model: &Model, data: &mut Data<T>) {
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        data.tau[i] = joint_effort(joint, &data.f[i]);
        if let Some(p) = joint.parent {
            let f = data.local[i].act_force(&data.f[i]);
            data.f[p] += f;
        }
    }
}
