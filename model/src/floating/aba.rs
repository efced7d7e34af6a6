//! Forward dynamics on a floating base: `a = M⁻¹ (τ − C v − g)` in O(n).
//!
//! The fixed-base ABA's passes from a base moving at `v₀`; the root joints
//! hand their articulated inertias and biases to the base body:
//! `IA₀ = I_b + Σ_roots ᵇXᵣ* Iaᵣ ᵇXᵣ*ᵀ`, `pA₀ = v₀ ×* I_b v₀ + Σ_roots ᵇXᵣ* paᵣ`.
//! The base then accelerates at `a₀' = IA₀⁻¹ (f_base − pA₀)` (gravity folded in
//! as `a₀' = a₀ − [0; Rᵀ g]`, `IA₀` by `Lᵀ D L`), and the joints follow.

use super::{gravity_acceleration, placements, read_force, write_base, FloatingData, Velocity};
use crate::algorithms::aba::{accelerations, articulate, bodies};
use crate::algorithms::ldlt::{factor_into, solve_in_place};
use crate::algorithms::pivot_vanishes;
use crate::model::{Error, Model, Problem};
use crate::spatial::{Inertia, Motion};
use crate::Real;
use nalgebra::{DVector, Vector6};

/// The accelerations `a` (nv) under `tau` (nv: the force on the base, then the
/// joint torques) at `(q, v)`; an `Err` naming the joint whose articulated
/// inertia about its axis vanishes (a singular `M`).
pub fn aba<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
) -> Result<&'d DVector<T>, Error> {
    let (inertia, _) = placements(model, data, q)?;
    let v = Velocity::read(model, "v", v)?;
    super::check_len("tau", super::nv(model), tau)?;
    bodies(model, &mut data.joints, v.joints, Some(&v.base));
    let inertia = Inertia::from_f64(inertia);
    let mut ia0 = inertia.to_matrix();
    let mut pa0 = v.base.cross_force(&inertia.mul_motion(&v.base));
    articulate(model, &mut data.joints, &tau[6..], Some((&mut ia0, &mut pa0)))?;
    data.base_articulated.copy_from(&ia0);
    let pivot = |_, d: T, scale| match pivot_vanishes(d, scale) {
        true => Err(Problem::SingularBase { pivot: d.value().unwrap_or(0.0) }.into()),
        false => Ok(()),
    };
    factor_into(&data.base_articulated, &mut data.base_ldlt, &mut data.base_inv_d, pivot)?;
    let mut x: Vector6<T> = (read_force(tau) - pa0).to_vector();
    solve_in_place(&data.base_ldlt, &data.base_inv_d, x.as_mut_slice());
    let a0 = Motion::from_vector(&x);
    accelerations(model, &mut data.joints, a0);
    let g = gravity_acceleration(model, &data.base);
    // the base's acceleration without gravity's share, [linear; angular]
    write_base(&(a0.lin - g.lin), &a0.ang, data.qdd.as_mut_slice());
    data.qdd.rows_mut(6, model.dof()).copy_from(&data.joints.qdd);
    Ok(&data.qdd)
}
