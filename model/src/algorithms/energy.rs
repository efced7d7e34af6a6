//! Kinetic and potential energy.

use super::{motions, placements};
use crate::model::{Error, Model};
use crate::spatial::{vector, Inertia, Motion};
use crate::{Data, Real};

/// `T = ½ Σᵢ vᵢᵀ Iᵢ vᵢ`, which equals `½ q̇ᵀ M q̇`.
pub fn kinetic_energy<T: Real>(model: &Model, data: &mut Data<T>, q: &[T], qd: &[T]) -> Result<T, Error> {
    placements(model, data, q)?;
    motions(model, data, Some(qd), None, Motion::zero())?;
    let mut twice = T::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        let v = &data.v[i];
        twice += v.dot(&Inertia::from_f64(&joint.inertia).mul_motion(v));
    }
    Ok(twice * T::from_f64(0.5))
}

/// `V = −Σᵢ gᵀ (⁰Mᵢ hᵢ)`: `−g · Σ mᵢ cᵢ` with the centres of mass in the base frame.
pub fn potential_energy<T: Real>(model: &Model, data: &mut Data<T>, q: &[T]) -> Result<T, Error> {
    placements(model, data, q)?;
    let g = vector::<T>(&model.gravity);
    let mut v = T::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.joint_poses[i];
        let h = x.rot * vector::<T>(&joint.inertia.first_moment) + x.trans * T::from_f64(joint.inertia.mass);
        v -= g.dot(&h);
    }
    Ok(v)
}
