//! The articulated-body algorithm: forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` in O(n).
//!
//! Forward: velocities, bias accelerations `cᵢ = vᵢ × S q̇ᵢ`, `IAᵢ = Iᵢ`,
//! `pAᵢ = vᵢ ×* Iᵢ vᵢ`. Backward: `Uᵢ = IAᵢ Sᵢ`, `Dᵢ = Sᵢᵀ Uᵢ`,
//! `uᵢ = τᵢ − Sᵢᵀ pAᵢ`; the parent receives `Ia = IAᵢ − Uᵢ Uᵢᵀ / Dᵢ` and
//! `pa = pAᵢ + Ia cᵢ + Uᵢ uᵢ / Dᵢ`. Forward: `aᵢ = ˡXᵢ⁻¹ a_λ + cᵢ`,
//! `q̈ᵢ = (uᵢ − Uᵢᵀ aᵢ) / Dᵢ`, `aᵢ += S q̈ᵢ`; the base accelerates at `−g`.

use super::{check, gravity_acceleration, joint_effort, joint_velocity, placements, subspace};
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia, Motion};
use crate::{Data, Real};
use nalgebra::DVector;

/// Joint accelerations under torques `tau` at `(q, qd)`.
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
    for (i, joint) in model.joints.iter().enumerate() {
        let vj = joint_velocity(joint, qd[i]);
        let v = match joint.parent {
            Some(p) => data.local[i].inv_act_motion(&data.v[p]) + vj,
            None => vj,
        };
        let inertia = Inertia::from_f64(&joint.inertia);
        data.v[i] = v;
        data.a[i] = v.cross(&vj); // the bias acceleration cᵢ, for now
        data.articulated[i] = inertia.to_matrix();
        data.bias[i] = v.cross_force(&inertia.mul_motion(&v));
    }
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        let ia = data.articulated[i];
        let u = Motion::from_vector(&(ia * subspace::<T>(joint).to_vector()));
        let d = joint_effort(joint, &Force { ang: u.ang, lin: u.lin });
        let torque = tau[i] - joint_effort(joint, &data.bias[i]);
        data.aba_u[i] = u;
        data.aba_d[i] = d;
        data.aba_tau[i] = torque;
        if let Some(p) = joint.parent {
            let uv = u.to_vector();
            let ia = ia - uv * (uv.transpose() / d);
            let pa = data.bias[i].to_vector() + ia * data.a[i].to_vector() + uv * (torque / d);
            let x = data.local[i].force_matrix();
            data.articulated[p] += x * ia * x.transpose();
            let pa = data.local[i].act_force(&Force::from_vector(&pa));
            data.bias[p] += pa;
        }
    }
    let a0 = gravity_acceleration::<T>(model);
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
    Ok(&data.qdd)
}
