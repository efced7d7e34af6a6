//! The quadratic program, one type for every solver:
//!
//! ```text
//! minimise    ½ xᵀ H x + fᵀ x
//! subject to  aᵢ x ≤ bᵢ   (rows of kind Inequality)
//!             aᵢ x = bᵢ   (rows of kind Equality)
//!             lo ≤ x ≤ hi
//! ```
//!
//! The objective only sees the symmetric part of `H`, and so do the solvers:
//! they read `½ (H + Hᵀ)`, which must be positive definite.

use nalgebra::{RealField, SMatrix, SVector};

/// The kind of a constraint row `aᵢ x ≤ bᵢ` or `aᵢ x = bᵢ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Row {
    /// `aᵢ x ≤ bᵢ`
    Inequality,
    /// `aᵢ x = bᵢ`
    Equality,
}

/// A row index past the problem's `M` rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowOutOfRange {
    /// The index asked for.
    pub row: usize,
    /// The problem's number of rows `M`.
    pub rows: usize,
}

impl core::fmt::Display for RowOutOfRange {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "row {} is out of range: the QP's rows are 0..{}", self.row, self.rows)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for RowOutOfRange {}

/// A dense QP in `N` variables with `M` constraint rows and simple bounds.
///
/// Constraints are numbered `0..M` for the rows, `M + j` for the upper bound
/// `xⱼ ≤ hiⱼ` and `M + N + j` for the lower bound `xⱼ ≥ loⱼ` (the numbering of
/// [`ActiveSet`](super::ActiveSet)). A bound of `±∞` is no bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Qp<T, const N: usize, const M: usize> {
    /// Hessian `H` (its symmetric part must be positive definite).
    pub h: SMatrix<T, N, N>,
    /// Linear cost `f`.
    pub f: SVector<T, N>,
    /// Constraint rows `aᵢ`.
    pub a: SMatrix<T, M, N>,
    /// Right-hand sides `bᵢ` (finite).
    pub b: SVector<T, M>,
    /// The kind of each row.
    pub rows: [Row; M],
    /// Lower bounds `lo` (`-∞` for none).
    pub lower: SVector<T, N>,
    /// Upper bounds `hi` (`+∞` for none).
    pub upper: SVector<T, N>,
}

impl<T: RealField + Copy, const N: usize, const M: usize> Qp<T, N, M> {
    /// `min ½ xᵀ H x + fᵀ x` with every row `0 x ≤ 0` (never binding) and no bounds.
    pub fn new(h: SMatrix<T, N, N>, f: SVector<T, N>) -> Self {
        let infinity = T::one() / T::zero();
        Self {
            h,
            f,
            a: SMatrix::zeros(),
            b: SVector::zeros(),
            rows: [Row::Inequality; M],
            lower: SVector::repeat(-infinity),
            upper: SVector::repeat(infinity),
        }
    }

    /// Sets row `i` to `a x ≤ b`; `Err` unless `i < M`.
    pub fn inequality(mut self, i: usize, a: SVector<T, N>, b: T) -> Result<Self, RowOutOfRange> {
        self.set_row(i, Row::Inequality, a, b)?;
        Ok(self)
    }

    /// Sets row `i` to `a x = b`; `Err` unless `i < M`.
    pub fn equality(mut self, i: usize, a: SVector<T, N>, b: T) -> Result<Self, RowOutOfRange> {
        self.set_row(i, Row::Equality, a, b)?;
        Ok(self)
    }

    /// Sets the bounds `lo ≤ x ≤ hi`.
    pub fn bounds(mut self, lower: SVector<T, N>, upper: SVector<T, N>) -> Self {
        self.lower = lower;
        self.upper = upper;
        self
    }

    /// Overwrites row `i` (for the per-tick update of a problem built once);
    /// `Err`, leaving the problem as it was, unless `i < M`.
    pub fn set_row(&mut self, i: usize, kind: Row, a: SVector<T, N>, b: T) -> Result<(), RowOutOfRange> {
        if i >= M {
            return Err(RowOutOfRange { row: i, rows: M });
        }
        self.a.set_row(i, &a.transpose());
        self.b[i] = b;
        self.rows[i] = kind;
        Ok(())
    }

    /// `½ (H + Hᵀ)`, the Hessian the solvers use.
    pub fn hessian(&self) -> SMatrix<T, N, N> {
        (self.h + self.h.transpose()) * nalgebra::convert::<f64, T>(0.5)
    }

    /// `½ xᵀ H x + fᵀ x`.
    pub fn objective(&self, x: &SVector<T, N>) -> T {
        x.dot(&(self.h * x)) * nalgebra::convert::<f64, T>(0.5) + self.f.dot(x)
    }

    /// Why the data cannot be solved, if it cannot: a non-finite entry, a
    /// bound of the wrong infinity, or a NaN bound (positive definiteness is
    /// checked by the solver's factorisation).
    pub fn invalid(&self) -> Option<&'static str> {
        let finite = |v: &[T]| v.iter().all(|x| x.is_finite());
        if !finite(self.h.as_slice()) || !finite(self.f.as_slice()) {
            return Some("H or f has a non-finite entry");
        }
        if !finite(self.a.as_slice()) || !finite(self.b.as_slice()) {
            return Some("a constraint row or right-hand side is not finite");
        }
        let lower_ok = self.lower.iter().all(|&l| l.is_finite() || l < T::zero());
        let upper_ok = self.upper.iter().all(|&u| u.is_finite() || u > T::zero());
        if !lower_ok || !upper_ok {
            return Some("a bound is NaN, a lower bound +∞ or an upper bound -∞");
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn a_row_past_m_is_an_err_and_changes_nothing() {
        let qp = Qp::<f64, 2, 1>::new(Matrix2::identity(), Vector2::zeros());
        let e = qp.clone().inequality(1, Vector2::new(1.0, 0.0), 1.0).unwrap_err();
        assert_eq!(e, RowOutOfRange { row: 1, rows: 1 });
        assert_eq!(e.to_string(), "row 1 is out of range: the QP's rows are 0..1");
        assert_eq!(qp.clone().equality(7, Vector2::new(1.0, 0.0), 1.0), Err(RowOutOfRange { row: 7, rows: 1 }));
        let mut edited = qp.clone();
        assert!(edited.set_row(usize::MAX, Row::Equality, Vector2::new(1.0, 0.0), 1.0).is_err());
        assert_eq!(edited, qp);
        edited.set_row(0, Row::Equality, Vector2::new(1.0, 0.0), 1.0).unwrap();
        assert_eq!((edited.rows, edited.b[0]), ([Row::Equality], 1.0));
    }
}
