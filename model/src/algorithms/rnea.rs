//! The recursive Newton–Euler algorithm: inverse dynamics
//! `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`.
//!
//! Forward: velocities and accelerations from the base, which accelerates at
//! `−g`; each body's force `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ`. Backward: `τᵢ = Sᵢᵀ fᵢ`,
//! `f_λ += ˡXᵢ* fᵢ`.

use super::{gravity_acceleration, joint_effort, motions, placements};
use crate::model::{Error, Model};
use crate::spatial::Inertia;
use crate::{Data, Real};
use nalgebra::DVector;

/// Joint torques that produce `qdd` at `(q, qd)` under gravity.
pub fn rnea<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<&'d DVector<T>, Error> {
    placements(model, data, q)?;
    motions(model, data, Some(qd), Some(qdd), gravity_acceleration(model))?;
    backward(model, data);
    Ok(&data.tau)
}

/// `g(q)`: the torques that hold the robot still against gravity.
pub fn gravity<'d, T: Real>(model: &Model, data: &'d mut Data<T>, q: &[T]) -> Result<&'d DVector<T>, Error> {
    placements(model, data, q)?;
    motions(model, data, None, None, gravity_acceleration(model))?;
    backward(model, data);
    Ok(&data.tau)
}

/// `C(q, q̇) q̇ + g(q)`: RNEA at `q̈ = 0`.
pub fn nonlinear_effects<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
) -> Result<&'d DVector<T>, Error> {
    placements(model, data, q)?;
    motions(model, data, Some(qd), None, gravity_acceleration(model))?;
    backward(model, data);
    Ok(&data.tau)
}

/// Body forces from the motions in `data`, then torques from the tip to the base.
pub(crate) fn backward<T: Real>(model: &Model, data: &mut Data<T>) {
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = Inertia::from_f64(&joint.inertia);
        let v = &data.v[i];
        data.f[i] = inertia.mul_motion(&data.a[i]) + v.cross_force(&inertia.mul_motion(v));
    }
    for i in (0..model.dof()).rev() {
        let joint = &model.joints[i];
        data.tau[i] = joint_effort(joint, &data.f[i]);
        if let Some(p) = joint.parent {
            let f = data.local[i].act_force(&data.f[i]);
            data.f[p] += f;
        }
    }
}
