//! `M = Lᵀ D L` (Featherstone, RBDA §6.5: `L` unit lower triangular) and
//! solves with it: `M⁻¹` (symmetric, one triangle computed) and `M⁻¹ b`, in
//! place. Eliminating from the last degree of freedom to the first, the
//! pivots are the articulated-body algorithm's `Dᵢ`; on a tree `Lₖᵢ` vanishes
//! unless `i` is an ancestor of `k`, and at a chain's tip `M_nn` is constant:
//! traced, those zeros and constants fold.

use super::{check, check_pivot, crba};
use crate::model::{Error, Model};
use crate::{Data, Real};
use nalgebra::{DMatrix, DVector};

/// Factors the mass matrix in `data` into `data.ldlt` and `data.ldlt_inv_d`,
/// as [`factor_into`]; an `Err` naming the joint whose pivot `D_k` vanishes
/// next to `M_kk` (a singular `M`).
pub(crate) fn factor<T: Real>(model: &Model, data: &mut Data<T>) -> Result<(), Error> {
    factor_into(&data.mass_matrix, &mut data.ldlt, &mut data.ldlt_inv_d, |k, d, m_kk| check_pivot(model, k, d, m_kk))
}

/// The factors of the symmetric `m` (its lower triangle read) into `f` (`D`
/// on the diagonal, `L` below it) and `D⁻¹` into `inv`, one division per
/// degree of freedom: for `k` from the last, `D_k = M'_kk`,
/// `L_ki = M'_ki D_k⁻¹` and `M'_ij −= L_ki M'_kj` (`j ≤ i < k`), `M'` the
/// matrix as eliminated so far; `pivot(k, D_k, M_kk)` checks each pivot.
pub fn factor_into<T: Real>(
    m: &DMatrix<T>,
    f: &mut DMatrix<T>,
    inv: &mut [T],
    pivot: impl Fn(usize, T, T) -> Result<(), Error>,
) -> Result<(), Error> {
    f.copy_from(m);
    for k in (0..m.nrows()).rev() {
        let d = f[(k, k)];
        pivot(k, d, m[(k, k)])?;
        inv[k] = T::one() / d;
        for i in (0..k).rev() {
            let l = f[(k, i)] * inv[k];
            for j in 0..=i {
                let update = l * f[(k, j)];
                f[(i, j)] -= update;
            }
            f[(k, i)] = l;
        }
    }
    Ok(())
}

/// Overwrites `x` with `(Lᵀ D L)⁻¹ x`: `Lᵀ` from the last row, `D⁻¹`, then `L`.
pub fn solve_in_place<T: Real>(f: &DMatrix<T>, inv_d: &[T], x: &mut [T]) {
    let n = x.len();
    for k in (0..n).rev() {
        for i in 0..k {
            let lx = f[(k, i)] * x[k];
            x[i] -= lx;
        }
    }
    for k in 0..n {
        x[k] *= inv_d[k];
    }
    for k in 0..n {
        for i in 0..k {
            let lx = f[(k, i)] * x[i];
            x[k] -= lx;
        }
    }
}

/// `out = (Lᵀ D L)⁻¹ = W D⁻¹ Wᵀ` with `W = L⁻¹` (unit lower triangular, on a
/// tree `L`'s pattern): `(M⁻¹)ᵢⱼ = Σ_{k ≤ j} Wᵢₖ D⁻¹ₖ Wⱼₖ` for `i ≥ j`, mirrored.
pub fn inverse_in_place<T: Real>(f: &DMatrix<T>, inv_d: &[T], out: &mut DMatrix<T>) {
    let n = inv_d.len();
    // W, built in `out`'s lower triangle column by column: W_kj = −Σ_{j ≤ i < k} L_ki W_ij
    for j in 0..n {
        out[(j, j)] = T::one();
        for k in j + 1..n {
            let mut s = T::zero();
            for i in j..k {
                s -= f[(k, i)] * out[(i, j)];
            }
            out[(k, j)] = s;
        }
    }
    // M⁻¹ into the upper triangle and the diagonal (W's unit diagonal is not read)
    let w = |out: &DMatrix<T>, i: usize, k: usize| if i == k { T::one() } else { out[(i, k)] };
    for j in 0..n {
        for i in j..n {
            let mut s = T::zero();
            for (k, inv_d_k) in inv_d.iter().enumerate().take(j + 1) {
                s += w(out, i, k) * *inv_d_k * w(out, j, k);
            }
            out[(j, i)] = s;
        }
    }
    for j in 0..n {
        for i in j + 1..n {
            out[(i, j)] = out[(j, i)];
        }
    }
}

/// `M(q)⁻¹`; an `Err` naming the joint where `M` is singular.
pub fn mass_matrix_inverse<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>, Error> {
    crba(model, data, q)?;
    factor(model, data)?;
    inverse_in_place(&data.ldlt, &data.ldlt_inv_d, &mut data.minv);
    Ok(&data.minv)
}

/// `M(q)⁻¹ b`, into `data.qdd`; an `Err` naming the joint where `M` is singular.
pub fn solve_mass_matrix<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    b: &[T],
) -> Result<&'d DVector<T>, Error> {
    check(model, "b", b)?;
    crba(model, data, q)?;
    factor(model, data)?;
    data.qdd.as_mut_slice().copy_from_slice(b);
    solve_in_place(&data.ldlt, &data.ldlt_inv_d, data.qdd.as_mut_slice());
    Ok(&data.qdd)
}
