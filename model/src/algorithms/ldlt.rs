//! `M = L D Lᵀ` and solves with it: `M⁻¹` (symmetric, one triangle computed) and `M⁻¹ b`, in place.

use super::{check, check_pivot, crba};
use crate::model::{Error, Model};
use crate::{Data, Real};
use nalgebra::{DMatrix, DVector};

/// Factors the mass matrix in `data` into `data.ldlt` (`D` on the diagonal,
/// unit-lower `L` below it; `D⁻¹` in `data.ldlt_inv_d`):
/// `D_j = M_jj − Σ_k L_jk² D_k`, `L_ij = (M_ij − Σ_k L_ik L_jk D_k) D_j⁻¹`,
/// one division per column; an `Err` naming the joint whose pivot `D_j`
/// vanishes next to `M_jj` (a singular `M`).
pub(crate) fn factor<T: Real>(model: &Model, data: &mut Data<T>) -> Result<(), Error> {
    let n = data.mass_matrix.nrows();
    let (m, f, inv) = (&data.mass_matrix, &mut data.ldlt, &mut data.ldlt_inv_d);
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= f[(j, k)] * f[(j, k)] * f[(k, k)];
        }
        check_pivot(model, j, d, m[(j, j)])?;
        f[(j, j)] = d;
        inv[j] = T::one() / d;
        for i in j + 1..n {
            let mut l = m[(i, j)];
            for k in 0..j {
                l -= f[(i, k)] * f[(j, k)] * f[(k, k)];
            }
            f[(i, j)] = l * inv[j];
        }
    }
    Ok(())
}

/// Overwrites `x` with `(L D Lᵀ)⁻¹ x`.
pub(crate) fn solve_in_place<T: Real>(f: &DMatrix<T>, inv_d: &[T], x: &mut [T]) {
    let n = x.len();
    for i in 0..n {
        for k in 0..i {
            let lx = f[(i, k)] * x[k];
            x[i] -= lx;
        }
    }
    for i in 0..n {
        x[i] *= inv_d[i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let lx = f[(k, i)] * x[k];
            x[i] -= lx;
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

/// `out = (L D Lᵀ)⁻¹`, symmetric: column `j` below the diagonal only (`L⁻¹ eⱼ`
/// vanishes above row `j`, and `Lᵀ`'s back substitution for the rows from `j`
/// down reads only them), mirrored: a third of `n` full solves.
pub(crate) fn inverse_in_place<T: Real>(f: &DMatrix<T>, inv_d: &[T], out: &mut DMatrix<T>) {
    let n = inv_d.len();
    for j in 0..n {
        let mut col = out.column_mut(j);
        let x = col.as_mut_slice();
        x[j] = T::one();
        for i in j + 1..n {
            let mut s = -(f[(i, j)]);
            for k in j + 1..i {
                s -= f[(i, k)] * x[k];
            }
            x[i] = s;
        }
        for i in j..n {
            x[i] *= inv_d[i];
        }
        for i in (j..n).rev() {
            for k in i + 1..n {
                let lx = f[(k, i)] * x[k];
                x[i] -= lx;
            }
        }
    }
    for j in 0..n {
        for i in 0..j {
            out[(i, j)] = out[(j, i)];
        }
    }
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
