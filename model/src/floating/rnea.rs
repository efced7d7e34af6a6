//! Inverse dynamics on a floating base: `τ = M(q) a + C(q, v) v + g(q)`.
//!
//! The fixed-base RNEA, in either formulation, from a base moving at `v_base`
//! and accelerating at `a_base − [0; Rᵀ g]` (gravity as a fictitious
//! acceleration, in base axes); the base's entries are the force that the base
//! body and its root joints' subtrees need:
//! `f_base = I_b a₀ + v₀ ×* I_b v₀ + Σ_roots ᵇXᵣ* fᵣ`.

use super::{gravity_acceleration, placements, write_base, FloatingData, Velocity};
use crate::algorithms::rnea::{backward, classical_force, classical_forces, transmit, BaseMotion};
use crate::algorithms::{motions_from, Formulation};
use crate::model::{Error, Model};
use crate::spatial::{Inertia, Motion};
use crate::Real;
use nalgebra::{DVector, Vector3};

/// RNEA in `formulation`; `None` stands for zero velocities or
/// accelerations (nv entries each, base first, as [`rnea`]'s).
pub fn newton_euler<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    formulation: Formulation,
    q: &[T],
    v: Option<&[T]>,
    a: Option<&[T]>,
) -> Result<&'d DVector<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let v = v.map(|v| Velocity::read(model, "v", v)).transpose()?;
    let a = a.map(|a| Velocity::read(model, "a", a)).transpose()?;
    let mut a0 = gravity_acceleration(model, &data.base);
    if let Some(a) = &a {
        a0 = a.base + a0;
    }
    inverse_dynamics(model, data, formulation, inertia, v.as_ref(), a.map(|a| a.joints), a0)
}

/// `τ` (nv) that produces the acceleration `a` at `(q, v)` under gravity.
pub fn rnea<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
    a: &[T],
) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, Some(v), Some(a))
}

/// `g(q)`: the force on the base and the joint torques that hold the robot
/// still against gravity (nv).
pub fn gravity<'d, T: Real>(model: &Model, data: &'d mut FloatingData<T>, q: &[T]) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, None, None)
}

/// `C(q, v) v + g(q)`: RNEA at `a = 0` (nv).
pub fn nonlinear_effects<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
) -> Result<&'d DVector<T>, Error> {
    newton_euler(model, data, Formulation::Spatial, q, Some(v), None)
}

/// RNEA after the placements in `formulation`: velocities `v` (`None`: at
/// rest), joint accelerations `qdd` (`None`: zero), the base accelerating at
/// `a0`. The classical recursion starts from the base's `ω₀`, `ω̇₀` and the
/// classical acceleration of its origin, `v̇₀ = a₀,lin + ω₀ × v₀,lin`: no
/// body's linear velocity is needed.
fn inverse_dynamics<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    formulation: Formulation,
    inertia: &Inertia<f64>,
    v: Option<&Velocity<T>>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<&'d DVector<T>, Error> {
    let v0 = v.map(|v| &v.base);
    let mut f = match formulation {
        Formulation::Spatial => {
            motions_from(model, &mut data.joints, v0, v.map(|v| v.joints), qdd, a0)?;
            backward(model, &mut data.joints);
            let body = Inertia::from_f64(inertia);
            let mut f = body.mul_motion(&a0);
            if let Some(v0) = v0 {
                f += v0.cross_force(&body.mul_motion(v0));
            }
            f
        }
        Formulation::Classical => {
            let base = BaseMotion {
                w: v0.map_or_else(Vector3::zeros, |v0| v0.ang),
                dw: a0.ang,
                dv: v0.map_or(a0.lin, |v0| a0.lin + v0.ang.cross(&v0.lin)),
            };
            classical_forces(model, &mut data.joints, &base, v.map(|v| v.joints), qdd)?;
            transmit(model, &mut data.joints);
            classical_force(inertia, &base.w, &base.dw, &base.dv, &base.tensor(), |r, w| w.cross(&(r * w)))
        }
    };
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
