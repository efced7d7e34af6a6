//! Analytical derivatives of the floating-base dynamics: `∂τ/∂q`, `∂τ/∂v` of
//! RNEA and `∂a/∂q`, `∂a/∂v`, `∂a/∂τ = M⁻¹` of forward dynamics, with respect to
//! the tangent of the configuration (Pinocchio's convention): column `c` of
//! `∂/∂q` is the derivative along `q ⊕ ε e_c` ([`integrate`](super::integrate)),
//! so the base's columns are a displacement and a rotation in base axes.
//!
//! The fixed-base recursions ([`partials`]) run from the base, which is a root
//! joint with six axes: in the base frame its subspace is the identity, hanging
//! from the world at rest, and `ψ_c = a_g × e_c` with `a_g = [0; −Rᵀ g]`
//! the world's acceleration in base axes: turning the whole robot turns gravity
//! against it, moving it does nothing. The root joints hang from the base,
//! moving at `v₀` and accelerating at `a₀ + a_g`. Then, with the composite
//! terms of the whole robot `Iᶜ₀`, `İᶜ₀`, `hᶜ₀`:
//! - base rows of joint `j`'s columns: `∂Fᶜⱼ/∂qⱼ` and `∂Fᶜⱼ/∂q̇ⱼ` ([`Column`]);
//! - joint `j`'s row in the base's columns: `(Iᶜⱼ Sⱼ)ᵀ ψ_c` and
//!   `(Iᶜⱼ Sⱼ)ᵀ Ṡ_c + (Bᶜⱼᵀ Sⱼ)ᵀ e_c`;
//! - the base's block: `Iᶜ₀ ψ_c` and `Iᶜ₀ Ṡ_c + Bᶜ₀ e_c` (`Bᶜ₀ e_c = İᶜ₀ e_c + e_c ×* hᶜ₀`).
//!
//! Here `Ṡ_c = v₀ × e_c` is the rate of the base's axis `c`, which turns with the
//! base (a one-axis joint's turns with its parent, hence the fixed base's `2 Ṡₖ`:
//! holding the base's acceleration in its own axes leaves one `Ṡ_c`); it does not
//! enter `∂/∂q`, which turns the base's velocity with it.

use super::{crba, gravity_acceleration, placements, write_base, FloatingData, Velocity};
use crate::algorithms::derivatives::{negated_products, partials, Column, Root};
use crate::algorithms::ldlt::{factor_into, inverse_in_place};
use crate::algorithms::AbaDerivatives;
use crate::algorithms::{check_pivot, pivot_vanishes};
use crate::model::{Error, Model, Problem};
use crate::spatial::{Force, Inertia, Motion};
use crate::Real;
use nalgebra::{DMatrix, DVector};

/// `∂τ/∂q` and `∂τ/∂v` (nv × nv) of `τ = RNEA(q, v, a)`, into `data.dtau_dq`,
/// `data.dtau_dv` (`τ` itself into `data.tau`).
pub fn rnea_derivatives<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
    a: &[T],
) -> Result<(&'d DMatrix<T>, &'d DMatrix<T>), Error> {
    let (inertia, _) = placements(model, data, q)?;
    let (v, a) = (Velocity::read(model, "v", v)?, Velocity::read(model, "a", a)?);
    let gravity = gravity_acceleration(model, &data.base);
    let root = Root { velocity: v.base, acceleration: a.base + gravity };
    let (dq, dv) = (&mut data.dtau_dq, &mut data.dtau_dv);
    partials(model, &mut data.joints, Some(v.joints), Some(a.joints), root, |j, c: &Column<T>| {
        let col = 6 + j;
        for r in 0..6 {
            dq[(r, col)] = entry(&c.dforce_dq, r);
            dv[(r, col)] = entry(&c.dforce_dqd, r);
            dq[(col, r)] = gravity.cross(&axis(r)).dot(&c.momentum);
            dv[(col, r)] = axis::<T>(r).dot(&c.bias) + v.base.cross(&axis(r)).dot(&c.momentum);
        }
    });
    let n = model.dof();
    let d = &data.joints;
    data.dtau_dq.view_mut((6, 6), (n, n)).copy_from(&d.dtau_dq);
    data.dtau_dv.view_mut((6, 6), (n, n)).copy_from(&d.dtau_dqd);
    data.tau.rows_mut(6, n).copy_from(&d.tau);
    // the whole robot: the base body and the subtrees of the root joints
    let body = Inertia::from_f64(inertia);
    let momentum = body.mul_motion(&v.base);
    let (mut composite, mut rate, mut h) = (body, body.rate(&v.base), momentum);
    let mut force = body.mul_motion(&root.acceleration) + v.base.cross_force(&momentum);
    for (i, joint) in model.joints.iter().enumerate() {
        if joint.parent.is_none() {
            composite += d.world_composite[i];
            rate += d.world_rate[i];
            h += d.world_momentum[i];
            force += d.world_force[i];
        }
    }
    write_base(&force.lin, &force.ang, data.tau.as_mut_slice());
    for c in 0..6 {
        let turned = composite.mul_motion(&gravity.cross(&axis(c)));
        let e_c = axis(c);
        let dforce_dv = composite.mul_motion(&v.base.cross(&e_c)) + rate.mul_motion(&e_c) + e_c.cross_force(&h);
        for r in 0..6 {
            data.dtau_dq[(r, c)] = entry(&turned, r);
            data.dtau_dv[(r, c)] = entry(&dforce_dv, r);
        }
    }
    Ok((&data.dtau_dq, &data.dtau_dv))
}

/// Forward dynamics `a` ([`aba`](super::aba)) and its derivatives
/// `∂a/∂q = −M⁻¹ ∂τ/∂q`, `∂a/∂v = −M⁻¹ ∂τ/∂v` (RNEA's at that `a`), `∂a/∂τ = M⁻¹`;
/// an `Err` where `M(q)` is singular. `∂τ/∂q`, `∂τ/∂v` stay in `data.dtau_dq`, `data.dtau_dv`.
/// The fixed base's [`AbaDerivatives`], its `q̈` being `a` and its `q̇` being `v`.
pub fn aba_derivatives<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
) -> Result<AbaDerivatives<'d, T>, Error> {
    super::aba(model, data, q, v, tau)?;
    mass_matrix_inverse(model, data, q)?;
    let a = core::mem::replace(&mut data.qdd, DVector::zeros(0));
    let derivatives = rnea_derivatives(model, data, q, v, a.as_slice()).map(|_| ());
    data.qdd = a;
    derivatives?;
    negated_products(&data.minv, [&data.dtau_dq, &data.dtau_dv], [&mut data.da_dq, &mut data.da_dv]);
    Ok(AbaDerivatives { qdd: &data.qdd, dqdd_dq: &data.da_dq, dqdd_dqd: &data.da_dv, minv: &data.minv })
}

/// `M(q)⁻¹` (nv × nv, into `data.minv`) by a dense `Lᵀ D L` of the mass matrix; an
/// `Err` naming the joint (or the base) where `M` is singular.
pub fn mass_matrix_inverse<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>, Error> {
    crba(model, data, q)?;
    let pivot = |j: usize, d: T, m_jj: T| match j {
        0..6 if pivot_vanishes(d, m_jj) => Err(Problem::SingularBase { pivot: d.value().unwrap_or(0.0) }.into()),
        0..6 => Ok(()),
        _ => check_pivot(model, j - 6, d, m_jj),
    };
    factor_into(&data.mass_matrix, &mut data.ldlt, &mut data.ldlt_inv_d, pivot)?;
    inverse_in_place(&data.ldlt, &data.ldlt_inv_d, &mut data.minv);
    Ok(&data.minv)
}

/// The unit motion of `v`'s entry `c` of the base: `[linear; angular]`.
fn axis<T: Real>(c: usize) -> Motion<T> {
    let mut m = Motion::zero();
    match c {
        0..3 => m.lin[c] = T::one(),
        _ => m.ang[c - 3] = T::one(),
    }
    m
}

/// Entry `r` of the force `f` in `τ`'s order `[f; n]`.
fn entry<T: Real>(f: &Force<T>, r: usize) -> T {
    match r {
        0..3 => f.lin[r],
        _ => f.ang[r - 3],
    }
}
