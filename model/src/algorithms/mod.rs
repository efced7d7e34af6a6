//! The generic engine: kinematics and dynamics of any [`Model`], over any [`Real`].
//!
//! Each function takes the model, the scratch [`Data`] and the joint state
//! (slices in joint order), writes its result into `data`, and returns a view
//! of it. A state of the wrong size is an `Err`; nothing allocates.

pub(crate) mod aba;
mod christoffel;
mod coriolis;
mod crba;
pub(crate) mod derivatives;
mod energy;
pub(crate) mod jacobian;
pub(crate) mod kinematics;
pub mod ldlt;
pub(crate) mod rnea;

pub use aba::aba;
pub(crate) use aba::singular_everywhere;
pub use christoffel::christoffel;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use derivatives::{aba_derivatives, gravity_derivatives, rnea_derivatives, AbaDerivatives};
pub use energy::{kinetic_energy, potential_energy};
pub use jacobian::{frame_jacobian, frame_jacobian_dot_times_qd};
pub use kinematics::{forward_kinematics, frame_forward_kinematics, frame_pose};
pub use ldlt::{mass_matrix_inverse, solve_mass_matrix};
pub use rnea::{gravity, newton_euler, nonlinear_effects, rnea, Formulation};

use crate::model::{Error, Joint, Model, Problem};
use crate::spatial::{axis_rotation, Force, Inertia, Motion, Transform};
use crate::{Data, Real};
use nalgebra::Matrix3;

/// `Ok` when `x` has one entry per degree of freedom.
pub(crate) fn check<T>(model: &Model, what: &'static str, x: &[T]) -> Result<(), Error> {
    if x.len() == model.dof() {
        Ok(())
    } else {
        Err(Problem::Dimension { what, expected: model.dof(), got: x.len() }.into())
    }
}

/// The relative size below which a pivot of `M` vanishes: `1000 ε` of the scalar.
pub const PIVOT_TOLERANCE: f64 = 1000.0;

/// `Err` naming joint `j` when its pivot `d` of `M` vanishes next to `scale`,
/// an upper bound of what it could be (`M_jj` for `Lᵀ D L`, the trace of the
/// articulated inertia's block that the joint's axis reads for ABA): zero,
/// negative, not finite, or `d ≤ PIVOT_TOLERANCE · ε · scale`. A symbolic
/// pivot vanishes only when it is the constant 0.
pub(crate) fn check_pivot<T: Real>(model: &Model, j: usize, d: T, scale: T) -> Result<(), Error> {
    if pivot_vanishes(d, scale) {
        let pivot = d.value().unwrap_or(0.0);
        return Err(Problem::SingularMassMatrix { joint: model.joints[j].name.clone(), pivot }.into());
    }
    Ok(())
}

/// Does the pivot `d` vanish next to `scale` (as [`check_pivot`] reads it)?
pub(crate) fn pivot_vanishes<T: Real>(d: T, scale: T) -> bool {
    match (d.value(), scale.value()) {
        (Some(d), Some(s)) => !(d.is_finite() && d > PIVOT_TOLERANCE * T::EPSILON * s),
        (Some(d), None) => d == 0.0,
        (None, _) => false,
    }
}

/// The joint's motion subspace `S` (its axis as a unit motion) in its frame.
pub(crate) fn subspace<T: Real>(joint: &Joint) -> Motion<T> {
    let axis = crate::spatial::vector(&joint.axis);
    if joint.kind.is_rotational() {
        Motion { ang: axis, lin: nalgebra::Vector3::zeros() }
    } else {
        Motion { ang: nalgebra::Vector3::zeros(), lin: axis }
    }
}

/// The joint's axis `Sᵢ` and half its body's inertia `½ Iᵢ` in the base frame,
/// for the joint's pose `x` there: the Coriolis matrix and the Christoffel
/// symbols fold their factor ½ into the inertias (exact in binary).
pub(crate) fn world_axis_and_half_inertia<T: Real>(joint: &Joint, x: &Transform<T>) -> (Motion<T>, Inertia<T>) {
    (x.act_motion(&subspace(joint)), Inertia::from_f64(&joint.inertia.halved()).transformed(x))
}

/// `S q̇`: the joint's velocity for rate `qd`.
pub(crate) fn joint_velocity<T: Real>(joint: &Joint, qd: T) -> Motion<T> {
    let s = subspace::<T>(joint);
    Motion { ang: s.ang * qd, lin: s.lin * qd }
}

/// `Sᵀ f`: the part of a force the joint transmits (a torque or a force).
pub(crate) fn joint_effort<T: Real>(joint: &Joint, f: &Force<T>) -> T {
    let a = &joint.axis;
    let g = if joint.kind.is_rotational() { &f.ang } else { &f.lin };
    T::combination(&[(a.x, g.x), (a.y, g.y), (a.z, g.z)], 0.0)
}

/// `Ok` when `k` is one of the model's frames.
pub(crate) fn check_frame(model: &Model, k: usize) -> Result<(), Error> {
    if k < model.frames.len() {
        Ok(())
    } else {
        Err(Problem::UnknownFrameIndex { index: k, frames: model.frames.len() }.into())
    }
}

/// `Ok` when `data` is sized for `model` (made by `Data::new(model)`).
pub(crate) fn check_data<T: Real>(model: &Model, data: &Data<T>) -> Result<(), Error> {
    let n = model.dof();
    if data.joint_poses.len() == n && data.frame_poses.len() == model.frames.len() && data.mass_matrix.nrows() == n {
        Ok(())
    } else {
        Err(Problem::DataMismatch.into())
    }
}

/// Joint placements and poses (`ˡⁱMᵢ`, `⁰Mᵢ`) at `q` (traced, the rotation ending a
/// run of parallel joints by the summed angle: [`summed_rotation`]).
pub(crate) fn placements<T: Real>(model: &Model, data: &mut Data<T>, q: &[T]) -> Result<(), Error> {
    check(model, "q", q)?;
    check_data(model, data)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let motion = joint.kind.motion(&joint.axis, q[i]);
        let local = Transform::from_f64(&joint.placement).compose(&motion);
        let mut pose = match joint.parent {
            Some(p) => data.joint_poses[p].compose(&local),
            None => local,
        };
        if T::SYMBOLIC {
            if let Some(rot) = summed_rotation(model, data, q, i) {
                pose.rot = rot;
            }
        }
        data.joint_poses[i] = pose;
        data.local[i] = local;
        data.joint_motions[i] = motion;
    }
    Ok(())
}

/// Joint `j`'s parent, if both turn and `j`'s axis is the parent's or its
/// opposite (`true`: the same direction): `Rⱼ aⱼ = ± a_λ(j)` exactly, the
/// placement's rotation `Rⱼ` (after snapping).
fn parallel_parent(model: &Model, j: usize) -> Option<(usize, bool)> {
    let joint = &model.joints[j];
    let p = joint.parent?;
    let parent = &model.joints[p];
    if !joint.kind.is_rotational() || !parent.kind.is_rotational() {
        return None;
    }
    let axis = joint.placement.rot * joint.axis;
    match () {
        _ if axis == parent.axis => Some((p, true)),
        _ if axis == -parent.axis => Some((p, false)),
        _ => None,
    }
}

/// The base-frame rotation of a joint that ends a run of joints turning about
/// parallel axes, from the run's first joint `b` in one rotation by the summed
/// angle: `⁰Rᵢ = ⁰R_λ(b) R_b Rot(a_b, q_b ± … ± qᵢ) R_{b+1} ⋯ Rᵢ` (each `Rₖ` a
/// placement's rotation; `Rₖ Rot(aₖ, θ) = Rot(±a_λ(k), θ) Rₖ` along the run).
/// The product of the joints' rotations in turn is the same rotation; this one
/// is one rotation deep instead of one per joint (the UR5's `q₂ + q₃ + q₄`).
/// Only where `R_b` is a signed permutation (then `⁰R_λ(b) R_b` costs nothing);
/// `None` elsewhere. Traced only ([`Real::SYMBOLIC`]): numbers would pay for
/// the products the graph folds.
fn summed_rotation<T: Real>(model: &Model, data: &Data<T>, q: &[T], i: usize) -> Option<Matrix3<T>> {
    let ((s, c), _, b) = run_angle(model, q, i);
    let first = &model.joints[b];
    if b == i || !first.placement_permutes_axes() {
        return None;
    }
    let mut after = Matrix3::<f64>::identity();
    let mut k = i;
    while k != b {
        after = model.joints[k].placement.rot * after;
        k = model.joints[k].parent?;
    }
    let placed = first.placement.rot.map(T::from_f64);
    let before = match first.parent {
        Some(p) => data.joint_poses[p].rot * placed,
        None => placed,
    };
    Some(before * (axis_rotation(&first.axis, s, c) * after.map(T::from_f64)))
}

/// `(sin θ, cos θ)` of joint `j`'s run angle `θⱼ = θ_λ(j) ± qⱼ` (`q_b` at the
/// run's first joint `b`), the sign of `qⱼ` in it, and `b`: each joint's from
/// its parent's by the addition formulas, so that a run's joints share their
/// prefixes and the sum's sine and cosine need not wait for the sum (the one
/// trigonometric call computes the joints' own).
fn run_angle<T: Real>(model: &Model, q: &[T], j: usize) -> ((T, T), bool, usize) {
    match parallel_parent(model, j) {
        None => (q[j].sin_cos(), true, j),
        Some((p, same)) => {
            let ((sp, cp), positive, b) = run_angle(model, q, p);
            let (sj, cj) = q[j].sin_cos();
            let positive = positive == same;
            let sum =
                if positive { (sp * cj + cp * sj, cp * cj - sp * sj) } else { (sp * cj - cp * sj, cp * cj + sp * sj) };
            (sum, positive, b)
        }
    }
}

/// Velocities and accelerations of every joint frame (after `placements`):
/// `vᵢ = ˡⁱXᵢ⁻¹ v_λ + S q̇ᵢ`, `aᵢ = ˡⁱXᵢ⁻¹ a_λ + S q̈ᵢ + vᵢ × S q̇ᵢ`, from the
/// base acceleration `a₀` (`−g` to include gravity). `None` stands for zero rates.
pub(crate) fn motions<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<(), Error> {
    motions_from(model, data, None, qd, qdd, a0)
}

/// [`motions`] from a base moving at velocity `v0` (`None`: at rest), in the base frame.
pub(crate) fn motions_from<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    v0: Option<&Motion<T>>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<(), Error> {
    if let Some(qd) = qd {
        check(model, "qd", qd)?;
    }
    if let Some(qdd) = qdd {
        check(model, "qdd", qdd)?;
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.local[i];
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (x.inv_act_motion(&data.v[p]), x.inv_act_motion(&data.a[p])),
            None => (v0.map_or_else(Motion::zero, |v0| x.inv_act_motion(v0)), x.inv_act_motion(&a0)),
        };
        let (v, mut a) = match qd {
            Some(qd) => {
                let vj = joint_velocity(joint, qd[i]);
                let v = v_parent + vj;
                (v, a_parent + v.cross(&vj))
            }
            None => (v_parent, a_parent),
        };
        if let Some(qdd) = qdd {
            a = a + joint_velocity(joint, qdd[i]);
        }
        data.v[i] = v;
        data.a[i] = a;
    }
    Ok(())
}

/// The base acceleration that stands for gravity: `a₀ = [0; −g]`.
pub(crate) fn gravity_acceleration<T: Real>(model: &Model) -> Motion<T> {
    Motion { ang: nalgebra::Vector3::zeros(), lin: -crate::spatial::vector::<T>(&model.gravity) }
}
