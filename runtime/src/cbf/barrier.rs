//! The Lie derivatives of a CLF and of a CBF at the current state, and what a
//! safety controller returns.

use crate::qp::{ActiveSet, DualActiveSet, Qp, Status};
use nalgebra::{RealField, SVector};

/// A control Lyapunov function at the current state: `V`, `L_f V`, `L_g V`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lyapunov<T, const U: usize> {
    /// `V(x)`
    pub v: T,
    /// `L_f V(x) = ∇V f(x)`
    pub lf_v: T,
    /// `L_g V(x) = ∇V g(x)`
    pub lg_v: SVector<T, U>,
}

/// A control barrier function's constraint at the current state:
/// `ḣ + α(h) = L_f h + L_g h u + α(h) ≥ 0`, the safe set being `h ≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Barrier<T, const U: usize> {
    /// `L_f h(x)`
    pub lf_h: T,
    /// `L_g h(x)`
    pub lg_h: SVector<T, U>,
    /// `α(h(x))`, `α` an extended class-K function (often `α h`).
    pub alpha_h: T,
}

impl<T: RealField + Copy, const U: usize> Barrier<T, U> {
    /// `L_f h + L_g h u + α(h)`: non-negative when `u` is safe.
    pub fn margin(&self, u: &SVector<T, U>) -> T {
        self.lf_h + self.lg_h.dot(u) + self.alpha_h
    }
}

/// A safety controller's input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafeInput<T, const U: usize> {
    /// The input to apply: the QP's minimiser when `status` is `Solved`, the
    /// controller's fallback (braking) otherwise.
    pub u: SVector<T, U>,
    /// The QP's status.
    pub status: Status,
    /// The CLF slack `δ` (zero for a pure safety filter).
    pub slack: T,
}

/// More barriers than the controller has rows for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooManyBarriers {
    /// Barriers given.
    pub given: usize,
    /// Rows available.
    pub capacity: usize,
}

impl core::fmt::Display for TooManyBarriers {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} barriers given, the controller has rows for {}", self.given, self.capacity)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for TooManyBarriers {}

/// Writes `−L_g hᵢ u ≤ L_f hᵢ + α(hᵢ)` into rows `first..` of `qp` (the inputs
/// being its first `U` variables); rows beyond the barriers stay `0 ≤ 0`.
pub(crate) fn write_barriers<T: RealField + Copy, const U: usize, const N: usize, const M: usize>(
    qp: &mut Qp<T, N, M>,
    first: usize,
    barriers: &[Barrier<T, U>],
) -> Result<(), TooManyBarriers> {
    let capacity = M - first;
    if barriers.len() > capacity {
        return Err(TooManyBarriers { given: barriers.len(), capacity });
    }
    for (row, barrier) in (first..).zip(barriers) {
        for k in 0..U {
            qp.a[(row, k)] = -barrier.lg_h[k];
        }
        qp.b[row] = barrier.lf_h + barrier.alpha_h;
    }
    Ok(())
}

/// Solves `qp` warm from `warm` (updated), the first `U` variables being the
/// input; the fallback input where the QP is not solved.
pub(crate) fn solve_or_fall_back<T: RealField + Copy, const U: usize, const N: usize, const M: usize>(
    solver: &DualActiveSet<T>,
    qp: &Qp<T, N, M>,
    warm: &mut ActiveSet,
    fallback: &SVector<T, U>,
) -> SafeInput<T, U> {
    let solution = solver.solve(qp, *warm);
    if solution.status == Status::Solved {
        *warm = solution.active;
        let slack = if N > U { solution.x[N - 1] } else { T::zero() };
        SafeInput { u: solution.x.fixed_rows::<U>(0).into_owned(), status: solution.status, slack }
    } else {
        *warm = ActiveSet::EMPTY;
        SafeInput { u: *fallback, status: solution.status, slack: T::zero() }
    }
}
