//! The articulated-body algorithm: forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` in O(n).
//!
//! Forward: velocities, bias accelerations `cᵢ = vᵢ × S q̇ᵢ`, `IAᵢ = Iᵢ`,
//! `pAᵢ = vᵢ ×* Iᵢ vᵢ`. Backward: `Uᵢ = IAᵢ Sᵢ`, `Dᵢ = Sᵢᵀ Uᵢ`,
//! `uᵢ = τᵢ − Sᵢᵀ pAᵢ`; the parent receives `Ia = IAᵢ − Uᵢ Uᵢᵀ / Dᵢ` and
//! `pa = pAᵢ + Ia cᵢ + Uᵢ uᵢ / Dᵢ`. Forward: `aᵢ = ˡXᵢ⁻¹ a_λ + cᵢ`,
//! `q̈ᵢ = (uᵢ − Uᵢᵀ aᵢ) / Dᵢ`, `aᵢ += S q̈ᵢ`; the base accelerates at `−g`.

use super::{check, check_pivot, gravity_acceleration, joint_effort, joint_velocity, placements, subspace};
use crate::model::Joint;
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia, Motion};
use crate::{Data, Real};
use nalgebra::{DVector, Matrix6};

/// The trace of the block of `ia` that the joint's axis reads (angular for
/// a rotational joint, linear for a prismatic one): an upper bound of `Sᵀ IA S`.
fn axis_block_trace<T: Real>(joint: &Joint, ia: &Matrix6<T>) -> T {
    let k = if joint.kind.is_rotational() { 0 } else { 3 };
    ia[(k, k)] + ia[(k + 1, k + 1)] + ia[(k + 2, k + 2)]
}

/// Joint accelerations under torques `tau` at `(q, qd)`; an `Err` naming the
/// joint whose articulated inertia about its axis vanishes (a singular `M`).
pub fn aba<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
) -> Result<&'d DVector<T>, Error> {
    placements(model, data, q)?;
    check(model, "qd", qd)?;
    check(model, "tau", tau)?;
    bodies(model, data, qd, None);
    articulate(model, data, tau, None)?;
    accelerations(model, data, gravity_acceleration(model));
    Ok(&data.qdd)
}

/// The first pass (after `placements`): velocities `vᵢ` from the base's `v0`
/// (`None`: at rest), bias accelerations `cᵢ` (in `data.a` for now), `IAᵢ = Iᵢ`, `pAᵢ`.
pub(crate) fn bodies<T: Real>(model: &Model, data: &mut Data<T>, qd: &[T], v0: Option<&Motion<T>>) {
    for (i, joint) in model.joints.iter().enumerate() {
        let vj = joint_velocity(joint, qd[i]);
        let v = match (joint.parent, v0) {
            (Some(p), _) => data.local[i].inv_act_motion(&data.v[p]) + vj,
            (None, Some(v0)) => data.local[i].inv_act_motion(v0) + vj,
            (None, None) => vj,
        };
        let inertia = Inertia::from_f64(&joint.inertia);
        data.v[i] = v;
        data.a[i] = v.cross(&vj); // the bias acceleration cᵢ, for now
        data.articulated[i] = inertia.to_matrix();
        data.bias[i] = v.cross_force(&inertia.mul_motion(&v));
    }
}

/// The backward pass: each joint's `Uᵢ`, `Dᵢ`, `uᵢ`, and its subtree's
/// articulated inertia and bias handed to the parent; the root joints' to
/// `base` (the floating base's `IA₀`, `pA₀`), when given.
pub(crate) fn articulate<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    tau: &[T],
    mut base: Option<(&mut Matrix6<T>, &mut Force<T>)>,
) -> Result<(), Error> {
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        let ia = data.articulated[i];
        let u = Motion::from_vector(&(ia * subspace::<T>(joint).to_vector()));
        let d = joint_effort(joint, &Force { ang: u.ang, lin: u.lin });
        check_pivot(model, i, d, axis_block_trace(joint, &ia))?;
        let torque = tau[i] - joint_effort(joint, &data.bias[i]);
        data.aba_u[i] = u;
        data.aba_d[i] = d;
        data.aba_tau[i] = torque;
        if joint.parent.is_none() && base.is_none() {
            continue;
        }
        let uv = u.to_vector();
        let ia = ia - uv * (uv.transpose() / d);
        let pa = data.bias[i].to_vector() + ia * data.a[i].to_vector() + uv * (torque / d);
        let x = data.local[i].force_matrix();
        let ia = x * ia * x.transpose();
        let pa = data.local[i].act_force(&Force::from_vector(&pa));
        match (joint.parent, base.as_mut()) {
            (Some(p), _) => {
                data.articulated[p] += ia;
                data.bias[p] += pa;
            }
            (None, Some((ia0, pa0))) => {
                **ia0 += ia;
                **pa0 += pa;
            }
            (None, None) => {}
        }
    }
    Ok(())
}

/// The last pass: `aᵢ = ˡXᵢ⁻¹ a_λ + cᵢ`, `q̈ᵢ = (uᵢ − Uᵢᵀ aᵢ) / Dᵢ`, `aᵢ += S q̈ᵢ`,
/// from the base's acceleration `a0`.
pub(crate) fn accelerations<T: Real>(model: &Model, data: &mut Data<T>, a0: Motion<T>) {
    for (i, joint) in model.joints.iter().enumerate() {
        let parent = match joint.parent {
            Some(p) => data.a[p],
            None => a0,
        };
        let a = data.local[i].inv_act_motion(&parent) + data.a[i];
        let u = &data.aba_u[i];
        let qdd = (data.aba_tau[i] - (u.ang.dot(&a.ang) + u.lin.dot(&a.lin))) / data.aba_d[i];
        data.qdd[i] = qdd;
        data.a[i] = a + joint_velocity(joint, qdd);
    }
}

/// A joint whose pivot of `M` vanishes at both of two generic configurations
/// (then `M` is singular almost everywhere: its determinant is an analytic
/// function of `q`), the one farthest from the base; ABA's backward pass
/// without forces, in O(n) memory.
pub(crate) fn singular_everywhere(model: &Model) -> Option<usize> {
    let generic = |a: f64, b: f64| -> Vec<f64> { (0..model.dof()).map(|i| a + b * i as f64).collect() };
    let first = vanishing_pivot(model, &generic(0.31, 0.73))?;
    vanishing_pivot(model, &generic(-1.13, 0.47)).map(|second| first.max(second))
}

/// The joint farthest from the base whose articulated pivot vanishes at `q`.
fn vanishing_pivot(model: &Model, q: &[f64]) -> Option<usize> {
    let mut ia: Vec<Matrix6<f64>> = model.joints.iter().map(|j| j.inertia.to_matrix()).collect();
    let mut found = None;
    for (i, joint) in model.joints.iter().enumerate().rev() {
        let u = ia[i] * subspace::<f64>(joint).to_vector();
        let d = joint_effort(joint, &Force::from_vector(&u));
        let vanishes = check_pivot(model, i, d, axis_block_trace(joint, &ia[i])).is_err();
        found = found.or(vanishes.then_some(i));
        if let Some(p) = joint.parent {
            // a vanished pivot passes its inertia on whole, as if the joint were locked
            let projected = if vanishes { ia[i] } else { ia[i] - u * (u.transpose() / d) };
            let x = joint.transform(q[i]).force_matrix();
            ia[p] += x * projected * x.transpose();
        }
    }
    found
}
