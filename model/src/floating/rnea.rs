//! Inverse dynamics on a floating base: `τ = M(q) a + C(q, v) v + g(q)`.
//!
//! The fixed-base RNEA from a base moving at `v_base` and accelerating at
//! `a_base − [0; Rᵀ g]` (gravity as a fictitious acceleration, in base axes);
//! the base's entries are the force that the base body and its root joints'
//! subtrees need: `f_base = I_b a₀ + v₀ ×* I_b v₀ + Σ_roots ᵇXᵣ* fᵣ`.

use super::{gravity_acceleration, placements, write_base, FloatingData, Velocity};
use crate::algorithms::{motions_from, rnea::backward};
use crate::model::{Error, Model};
use crate::spatial::{Inertia, Motion};
use crate::Real;
use nalgebra::DVector;

/// `τ` (nv) that produces the acceleration `a` at `(q, v)` under gravity.
pub fn rnea<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
    a: &[T],
) -> Result<&'d DVector<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let (v, a) = (Velocity::read(model, "v", v)?, Velocity::read(model, "a", a)?);
    let a0 = a.base + gravity_acceleration(model, &data.base);
    inverse_dynamics(model, data, inertia, Some(&v), Some(a.joints), a0)
}

/// `g(q)`: the force on the base and the joint torques that hold the robot
/// still against gravity (nv).
pub fn gravity<'d, T: Real>(model: &Model, data: &'d mut FloatingData<T>, q: &[T]) -> Result<&'d DVector<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let a0 = gravity_acceleration(model, &data.base);
    inverse_dynamics(model, data, inertia, None, None, a0)
}

/// `C(q, v) v + g(q)`: RNEA at `a = 0` (nv).
pub fn nonlinear_effects<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
) -> Result<&'d DVector<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let v = Velocity::read(model, "v", v)?;
    let a0 = gravity_acceleration(model, &data.base);
    inverse_dynamics(model, data, inertia, Some(&v), None, a0)
}

/// RNEA after the placements: velocities `v` (`None`: at rest), joint
/// accelerations `qdd` (`None`: zero), the base accelerating at `a0`.
fn inverse_dynamics<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    inertia: &Inertia<f64>,
    v: Option<&Velocity<T>>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<&'d DVector<T>, Error> {
    let v0 = v.map(|v| &v.base);
    motions_from(model, &mut data.joints, v0, v.map(|v| v.joints), qdd, a0)?;
    backward(model, &mut data.joints);
    let inertia = Inertia::from_f64(inertia);
    let mut f = inertia.mul_motion(&a0);
    if let Some(v0) = v0 {
        f += v0.cross_force(&inertia.mul_motion(v0));
    }
    let d = &data.joints;
    for (i, joint) in model.joints.iter().enumerate() {
        if joint.parent.is_none() {
            f += d.local[i].act_force(&d.f[i]);
        }
    }
    write_base(&f.lin, &f.ang, data.tau.as_mut_slice());
    data.tau.rows_mut(6, model.dof()).copy_from(&d.tau);
    Ok(&data.tau)
}
