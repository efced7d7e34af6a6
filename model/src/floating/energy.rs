//! Kinetic and potential energy on a floating base.

use super::centroidal::com_in_base;
use super::{placements, total_mass, FloatingData, Velocity};
use crate::algorithms::motions_from;
use crate::model::{Error, Model};
use crate::spatial::{vector, Inertia, Motion};
use crate::Real;

/// `T = ½ (v_bᵀ I_b v_b + Σᵢ vᵢᵀ Iᵢ vᵢ)`, which equals `½ vᵀ M v`.
pub fn kinetic_energy<T: Real>(model: &Model, data: &mut FloatingData<T>, q: &[T], v: &[T]) -> Result<T, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let v = Velocity::read(model, "v", v)?;
    motions_from(model, &mut data.joints, Some(&v.base), Some(v.joints), None, Motion::zero())?;
    let mut twice = v.base.dot(&Inertia::from_f64(inertia).mul_motion(&v.base));
    for (i, joint) in model.joints.iter().enumerate() {
        let vi = &data.joints.v[i];
        twice += vi.dot(&Inertia::from_f64(&joint.inertia).mul_motion(vi));
    }
    Ok(twice * T::from_f64(0.5))
}

/// `V = −m gᵀ c`, with the centre of mass `c` in the world.
pub fn potential_energy<T: Real>(model: &Model, data: &mut FloatingData<T>, q: &[T]) -> Result<T, Error> {
    placements(model, data, q)?;
    let c = com_in_base(model, data)?;
    let c = data.base.act_point(&c);
    Ok(-(vector::<T>(&model.gravity).dot(&c) * T::from_f64(total_mass(model)?)))
}
