//! Forward dynamics with rigid point contacts at chosen frames.
//!
//! Each contact holds its frame's origin still: `Jc q̈ + J̇c v = 0`, with `Jc`
//! the stacked linear rows of the frames' Jacobians (3 per contact, world
//! axes) and `J̇c v` their classical accelerations at `q̈ = 0`. With the
//! contact forces `λ` (world axes, on the robot):
//!
//! ```text
//! [M  Jcᵀ] [ q̈]   [τ − C v − g]
//! [Jc  0 ] [−λ] = [  −J̇c v    ]
//! ```
//!
//! solved by the Schur complement on `M = Lᵀ D L`: `a₀ = M⁻¹ (τ − C v − g)`,
//! `(Jc M⁻¹ Jcᵀ) λ = −(J̇c v + Jc a₀)`, `q̈ = a₀ + M⁻¹ Jcᵀ λ`.

use super::{crba, frame_jacobian, frame_jacobian_dot_times_v, nonlinear_effects, FloatingData};
use crate::algorithms::check_frame;
use crate::algorithms::ldlt::{factor_into, solve_in_place};
use crate::algorithms::pivot_vanishes;
use crate::model::{Error, Model, Problem};
use crate::Real;
use nalgebra::{DMatrix, DVector};

/// A pivot `d` of `Jc M⁻¹ Jcᵀ` with `d ≤ CONTACT_RANK_TOLERANCE · (Jc M⁻¹ Jcᵀ)ⱼⱼ`
/// makes the contacts dependent (the contact Jacobian rank-deficient): an `Err`.
pub const CONTACT_RANK_TOLERANCE: f64 = 1e-10;

/// The contact frames and the scratch of [`contact_dynamics`], sized once.
#[derive(Clone, Debug)]
pub struct ContactData<T: Real> {
    /// The contact frames (model indices).
    pub frames: Vec<usize>,
    /// `Jc`, `3k × nv`: the frames' linear rows, world axes.
    pub jacobian: DMatrix<T>,
    /// `J̇c v`, `3k`.
    pub drift: DVector<T>,
    /// `q̈`, `nv`.
    pub qdd: DVector<T>,
    /// `λ`, `3k`: the force on the robot at each contact, world axes.
    pub forces: DVector<T>,
    mass_ldlt: DMatrix<T>,
    mass_inv_d: Vec<T>,
    /// `M⁻¹ Jcᵀ`, `nv × 3k`.
    minv_jt: DMatrix<T>,
    /// `Jc M⁻¹ Jcᵀ` and its factors.
    schur: DMatrix<T>,
    schur_ldlt: DMatrix<T>,
    schur_inv_d: Vec<T>,
}

impl<T: Real> ContactData<T> {
    /// The scratch for point contacts at `frames` (model frame indices) of
    /// `model`; an `Err` for an index out of range.
    pub fn new(model: &Model, frames: &[usize]) -> Result<Self, Error> {
        for &f in frames {
            check_frame(model, f)?;
        }
        let (nv, c) = (model.dof() + 6, 3 * frames.len());
        Ok(ContactData {
            frames: frames.to_vec(),
            jacobian: DMatrix::zeros(c, nv),
            drift: DVector::zeros(c),
            qdd: DVector::zeros(nv),
            forces: DVector::zeros(c),
            mass_ldlt: DMatrix::zeros(nv, nv),
            mass_inv_d: vec![T::zero(); nv],
            minv_jt: DMatrix::zeros(nv, c),
            schur: DMatrix::zeros(c, c),
            schur_ldlt: DMatrix::zeros(c, c),
            schur_inv_d: vec![T::zero(); c],
        })
    }
}

/// `(q̈, λ)` at `(q, v)` under `tau` (nv) with the contacts of `contacts` held
/// still; an `Err` if `M` is singular or the contacts are dependent (see
/// [`CONTACT_RANK_TOLERANCE`]: e.g. two at one point, three on one body in a line).
pub fn contact_dynamics<'c, T: Real>(
    model: &Model,
    data: &mut FloatingData<T>,
    contacts: &'c mut ContactData<T>,
    q: &[T],
    v: &[T],
    tau: &[T],
) -> Result<(&'c DVector<T>, &'c DVector<T>), Error> {
    super::check_len("tau", super::nv(model), tau)?;
    check_sizes(model, contacts)?;
    let c = contacts;
    let nle = nonlinear_effects(model, data, q, v)?;
    for (a, (t, n)) in c.qdd.iter_mut().zip(tau.iter().zip(nle.iter())) {
        *a = *t - *n;
    }
    contact_rows(model, data, c, q, v)?;
    factor_mass(model, crba(model, data, q)?, c)?;
    solve_in_place(&c.mass_ldlt, &c.mass_inv_d, c.qdd.as_mut_slice()); // a₀
    for r in 0..c.jacobian.nrows() {
        let mut col = c.minv_jt.column_mut(r);
        for k in 0..col.len() {
            col[k] = c.jacobian[(r, k)];
        }
        solve_in_place(&c.mass_ldlt, &c.mass_inv_d, col.as_mut_slice());
    }
    multiply(&c.jacobian, &c.minv_jt, &mut c.schur);
    factor_schur(model, c)?;
    let rows = c.forces.len();
    for r in 0..rows {
        let mut jr = c.drift[r];
        for k in 0..c.qdd.len() {
            jr += c.jacobian[(r, k)] * c.qdd[k];
        }
        c.forces[rows - 1 - r] = -jr; // in the factors' reversed order
    }
    solve_in_place(&c.schur_ldlt, &c.schur_inv_d, c.forces.as_mut_slice());
    c.forces.as_mut_slice().reverse();
    for k in 0..c.qdd.len() {
        for r in 0..c.forces.len() {
            let d = c.minv_jt[(k, r)] * c.forces[r];
            c.qdd[k] += d;
        }
    }
    Ok((&c.qdd, &c.forces))
}

/// `Ok` when `contacts` was made for `model`.
fn check_sizes<T: Real>(model: &Model, contacts: &ContactData<T>) -> Result<(), Error> {
    if contacts.qdd.len() == model.dof() + 6 && contacts.frames.iter().all(|&f| f < model.frames.len()) {
        Ok(())
    } else {
        Err(Problem::DataMismatch.into())
    }
}

/// Fills `Jc` and `J̇c v` from each frame's Jacobian and `J̇ v`.
fn contact_rows<T: Real>(
    model: &Model,
    data: &mut FloatingData<T>,
    c: &mut ContactData<T>,
    q: &[T],
    v: &[T],
) -> Result<(), Error> {
    for (k, &f) in c.frames.iter().enumerate() {
        let j = frame_jacobian(model, data, q, f)?;
        c.jacobian.rows_mut(3 * k, 3).copy_from(&j.rows(0, 3));
        let jdv = frame_jacobian_dot_times_v(model, data, q, v, f)?;
        c.drift.rows_mut(3 * k, 3).copy_from(&jdv.rows(0, 3));
    }
    Ok(())
}

/// `M = Lᵀ D L` into the contact scratch; an `Err` naming where `M` is singular.
fn factor_mass<T: Real>(model: &Model, m: &DMatrix<T>, c: &mut ContactData<T>) -> Result<(), Error> {
    factor_into(m, &mut c.mass_ldlt, &mut c.mass_inv_d, |j, d, m_jj| match pivot_vanishes(d, m_jj) {
        false => Ok(()),
        true if j < 6 => Err(Problem::SingularBase { pivot: d.value().unwrap_or(0.0) }.into()),
        true => {
            let joint = model.joints[j - 6].name.clone();
            Err(Problem::SingularMassMatrix { joint, pivot: d.value().unwrap_or(0.0) }.into())
        }
    })
}

/// `Jc M⁻¹ Jcᵀ = Lᵀ D L` with its rows and columns in reverse order, so that
/// the elimination (from the last row) meets the contacts in the order given
/// and names the later of dependent contacts; an `Err` naming its row.
fn factor_schur<T: Real>(model: &Model, c: &mut ContactData<T>) -> Result<(), Error> {
    let (frames, n) = (&c.frames, c.schur.nrows());
    for i in 0..n {
        for j in 0..n {
            if (i, j) < (n - 1 - i, n - 1 - j) {
                c.schur.swap((i, j), (n - 1 - i, n - 1 - j));
            }
        }
    }
    factor_into(&c.schur, &mut c.schur_ldlt, &mut c.schur_inv_d, |k, d, s_kk| match (d.value(), s_kk.value()) {
        (Some(d), Some(s)) if d.is_nan() || d <= CONTACT_RANK_TOLERANCE * s => {
            let r = n - 1 - k;
            let frame = model.frames[frames[r / 3]].name.clone();
            Err(Problem::DependentContact { frame, axis: r % 3, pivot: d }.into())
        }
        _ => Ok(()),
    })
}

/// `out = a b`, without allocating.
fn multiply<T: Real>(a: &DMatrix<T>, b: &DMatrix<T>, out: &mut DMatrix<T>) {
    for i in 0..a.nrows() {
        for j in 0..b.ncols() {
            let mut s = T::zero();
            for k in 0..a.ncols() {
                s += a[(i, k)] * b[(k, j)];
            }
            out[(i, j)] = s;
        }
    }
}
