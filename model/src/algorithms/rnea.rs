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
use crate::model::{coordinate_axis, Error, Model};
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
            let base =
                BaseMotion { w: Vector3::zeros(), dw: Vector3::zeros(), dv: gravity_acceleration::<T>(model).lin };
            classical_forces(model, data, &base, qd, qdd)?;
            transmit(model, data);
        }
    }
    Ok(&data.tau)
}

/// The motion of the base frame that the classical recursion starts from, in
/// its axes: angular velocity `ω₀`, angular acceleration `ω̇₀` and the
/// classical acceleration `v̇₀` of its origin (gravity's `−g` included).
pub(crate) struct BaseMotion<T: Real> {
    /// `ω₀`.
    pub w: Vector3<T>,
    /// `ω̇₀`.
    pub dw: Vector3<T>,
    /// `v̇₀`.
    pub dv: Vector3<T>,
}

impl<T: Real> BaseMotion<T> {
    /// `U₀` ([`acceleration_tensor`]).
    pub(crate) fn tensor(&self) -> Matrix3<T> {
        tensor(&self.w, &self.dw, None)
    }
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
pub(crate) fn classical_forces<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    base: &BaseMotion<T>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
) -> Result<(), Error> {
    for (what, x) in [("qd", qd), ("qdd", qdd)] {
        if let Some(x) = x {
            check(model, what, x)?;
        }
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.local[i];
        let (w_parent, dw_parent, dv_parent, u_parent) = match joint.parent {
            Some(p) => (data.v[p].ang, data.a[p].ang, data.a[p].lin, acceleration_tensor(model, data, p)),
            None => (base.w, base.dw, base.dv, base.tensor()),
        };
        let mut dv = x.rot.tr_mul(&(dv_parent + u_parent * x.trans));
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
        data.v[i].ang = w;
        data.a[i].ang = dw;
        data.a[i].lin = dv;
        let u = acceleration_tensor(model, data, i);
        data.f[i] = classical_force(&joint.inertia, &w, &dw, &dv, &u, |r, w| gyroscopic(model, i, r, w));
    }
    Ok(())
}

/// The wrench about a body's frame origin that gives it the motion `ω`, `ω̇`,
/// `v̇` (`U` its [`acceleration_tensor`]):
/// `[Ī ω̇ + ω × Ī ω + h × v̇; m v̇ + U h]`, `ω × Ī ω` by `gyroscopic`.
pub(crate) fn classical_force<T: Real>(
    body: &Inertia<f64>,
    w: &Vector3<T>,
    dw: &Vector3<T>,
    dv: &Vector3<T>,
    u: &Matrix3<T>,
    gyroscopic: impl Fn(&Matrix3<T>, &Vector3<T>) -> Vector3<T>,
) -> Force<T> {
    let inertia = Inertia::from_f64(body);
    let h = &inertia.first_moment;
    Force { ang: inertia.rot * dw + gyroscopic(&inertia.rot, w) + h.cross(dv), lin: *dv * inertia.mass + u * h }
}

/// Body `i`'s `U = ω̇^ + ω^ ω^` (from `data`), so that
/// `U p = ω̇ × p + ω × (ω × p)` (Khalil & Kleinfinger's customised
/// Newton–Euler): the products of `ω`'s components shared by every point of
/// the body (in traced code, where equal expressions are one, computed once
/// per body). About a revolute joint's coordinate axis `k`, the sum of the
/// other two squares is taken from before the joint's rotation, which keeps
/// it ([`perpendicular_square`]).
fn acceleration_tensor<T: Real>(model: &Model, data: &Data<T>, i: usize) -> Matrix3<T> {
    tensor(&data.v[i].ang, &data.a[i].ang, perpendicular_square(model, data, i))
}

/// `U = ω̇^ + ω^ ω^`; `across = Some((k, s))` gives the sum of the squares of
/// `ω`'s components other than `k`.
fn tensor<T: Real>(w: &Vector3<T>, dw: &Vector3<T>, across: Option<(usize, T)>) -> Matrix3<T> {
    let (x, y, z) = (w.x, w.y, w.z);
    let (xx, yy, zz, xy, xz, yz) = (x * x, y * y, z * z, x * y, x * z, y * z);
    let mut sums = [yy + zz, xx + zz, xx + yy];
    if let Some((k, s)) = across {
        sums[k] = s;
    }
    Matrix3::new(-sums[0], xy - dw.z, xz + dw.y, xy + dw.z, -sums[1], yz - dw.x, xz - dw.y, yz + dw.x, -sums[2])
}

/// `ω × Ī ω`. For a diagonal `Ī = diag(a, b, c)` of a body whose `U` is
/// formed anyway (it has a first moment, or a child away from its origin),
/// from the products of `ω`'s components that `U` shares (those it does not
/// form cost one multiplication each): `((c − b) ω_y ω_z, (a − c) ω_z ω_x, (b − a) ω_x ω_y)`,
/// three multiplications where `Ī ω` and the cross product take up to nine
/// and three additions.
fn gyroscopic<T: Real>(model: &Model, i: usize, inertia: &Matrix3<T>, w: &Vector3<T>) -> Vector3<T> {
    let body = &model.joints[i].inertia;
    let diagonal = (0..3).all(|r| (0..3).all(|c| r == c || body.rot[(r, c)] == 0.0));
    let offset_child = model.joints.iter().any(|j| j.parent == Some(i) && j.placement.trans != Vector3::zeros());
    if !diagonal || (body.first_moment == Vector3::zeros() && !offset_child) {
        return w.cross(&(inertia * w));
    }
    let [a, b, c] = [0, 1, 2].map(|k| inertia[(k, k)]);
    Vector3::new((c - b) * (w.y * w.z), (a - c) * (w.x * w.z), (b - a) * (w.x * w.y))
}

/// `(k, |ω⊥|²)` for a revolute joint about the coordinate axis `k` whose
/// fixed placement is a signed permutation, when `T` traces: `ωᵢ`'s
/// components across the axis are those of `u = R_fixedᵀ ω_λ` turned about
/// it, so `|ω⊥|²` is the sum of two of the parent's squares, shared with its
/// own `U` (the placement's rotation folds).
fn perpendicular_square<T: Real>(model: &Model, data: &Data<T>, i: usize) -> Option<(usize, T)> {
    let joint = &model.joints[i];
    if !T::SYMBOLIC || !joint.kind.is_rotational() || !joint.placement_permutes_axes() {
        return None;
    }
    let k = coordinate_axis(&joint.axis)?;
    let w_parent = data.v[joint.parent?].ang;
    let u = joint.placement.rot.map(T::from_f64).tr_mul(&w_parent);
    let (a, b) = (u[(k + 1) % 3], u[(k + 2) % 3]);
    Some((k, a * a + b * b))
}

/// Torques from the tip to the base: `τᵢ = Sᵢᵀ fᵢ`, `f_λ += ˡXᵢ* fᵢ`.
pub(crate) fn transmit<T: Real>(model: &Model, data: &mut Data<T>) {
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        data.tau[i] = joint_effort(joint, &data.f[i]);
        if let Some(p) = joint.parent {
            let f = data.local[i].act_force(&data.f[i]);
            data.f[p] += f;
        }
    }
}
