//! Small dense linear algebra at fixed size, written for the compiler to unroll:
//! the `M × M` symmetric positive-definite solves of the IK iteration
//! (`M ≤ 6`), where nalgebra's general `Cholesky` spends most of its time in
//! loop and view bookkeeping (a 6 × 6 factor and solve: 200-220 ns against
//! 75-105 ns here, one timing loop each on the 2-core VM).

use nalgebra::{RealField, SMatrix, SVector};

/// `x = A⁻¹ b` for a symmetric positive-definite `A`, by `A = L D Lᵀ` (`L` unit
/// lower triangular: `Dⱼ = Aⱼⱼ − Σₖ Lⱼₖ² Dₖ`, `Lᵢⱼ = (Aᵢⱼ − Σₖ Lᵢₖ Lⱼₖ Dₖ) / Dⱼ`,
/// no square roots), then `L y = b`, `x = L⁻ᵀ D⁻¹ y`. Reads the lower triangle of
/// `A` only; `None` when a pivot is not above rounding, `Dⱼ ≤ M ε Aⱼⱼ`, or not
/// finite: `A` is not positive definite, or singular to working precision.
pub fn spd_solve<T: RealField + Copy, const M: usize>(
    a: &SMatrix<T, M, M>,
    b: &SVector<T, M>,
) -> Option<SVector<T, M>> {
    // in place: Lᵢⱼ below the diagonal, Dⱼ on it
    let mut f = *a;
    let mut inv_d = [T::zero(); M];
    for j in 0..M {
        let ld: [T; M] = core::array::from_fn(|k| if k < j { f[(j, k)] * f[(k, k)] } else { T::zero() });
        let mut d = f[(j, j)];
        for k in 0..j {
            d -= f[(j, k)] * ld[k];
        }
        let rounding = T::default_epsilon() * nalgebra::convert(M as f64) * f[(j, j)];
        if !(d > rounding && d > T::zero() && (T::one() / d).is_finite()) {
            return None;
        }
        f[(j, j)] = d;
        inv_d[j] = T::one() / d;
        for i in j + 1..M {
            let mut s = f[(i, j)];
            for k in 0..j {
                s -= f[(i, k)] * ld[k];
            }
            f[(i, j)] = s * inv_d[j];
        }
    }
    let mut x = *b;
    for i in 0..M {
        for k in 0..i {
            x[i] = x[i] - f[(i, k)] * x[k];
        }
    }
    for i in (0..M).rev() {
        x[i] *= inv_d[i];
        for k in i + 1..M {
            x[i] = x[i] - f[(k, i)] * x[k];
        }
    }
    Some(x)
}

/// The Gram matrix `J Jᵀ` (symmetric: each entry computed once).
pub fn gram<T: RealField + Copy, const M: usize, const N: usize>(j: &SMatrix<T, M, N>) -> SMatrix<T, M, M> {
    let mut g = SMatrix::<T, M, M>::zeros();
    for r in 0..M {
        for c in 0..=r {
            let mut s = T::zero();
            for k in 0..N {
                s += j[(r, k)] * j[(c, k)];
            }
            g[(r, c)] = s;
            g[(c, r)] = s;
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solves_like_nalgebra_and_refuses_indefinite_matrices() {
        let g = SMatrix::<f64, 6, 7>::from_fn(|i, j| ((3 * i + 5 * j) as f64 * 0.37).sin());
        let a = g * g.transpose() + SMatrix::<f64, 6, 6>::identity() * 1e-3;
        let b = SVector::<f64, 6>::from_fn(|i, _| i as f64 - 2.5);
        let x = spd_solve(&a, &b).unwrap();
        assert!((a * x - b).norm() < 1e-11 * b.norm() * a.norm());
        assert!((x - a.cholesky().unwrap().solve(&b)).norm() < 1e-12 * x.norm());
        assert!((gram(&g) - g * g.transpose()).norm() < 1e-15);
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(spd_solve(&indefinite, &Vector3::new(1.0, 0.0, 0.0)), None);
        assert_eq!(spd_solve(&Matrix3::zeros(), &Vector3::new(1.0, 0.0, 0.0)), None);
        assert_eq!(spd_solve(&(Matrix3::identity() * f64::NAN), &Vector3::new(1.0, 0.0, 0.0)), None);
        assert_eq!(spd_solve(&(Matrix3::identity() * 1e-310), &Vector3::new(1.0, 0.0, 0.0)), None);
        // singular to rounding: a row the sum of two others leaves a pivot of ~1e-16, not 0
        let mut j = SMatrix::<f64, 3, 5>::from_fn(|i, k| ((2 * i + 7 * k) as f64 * 0.61).cos());
        let sum = j.row(0) + j.row(1);
        j.set_row(2, &sum);
        assert_eq!(spd_solve(&gram(&j), &Vector3::new(1.0, 0.0, 0.0)), None);
        assert!(spd_solve(&(gram(&j) + Matrix3::identity() * 1e-10), &Vector3::new(1.0, 0.0, 0.0)).is_some());
    }
}
