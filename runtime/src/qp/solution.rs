//! What a solver returns: status, minimiser, multipliers, active set.

use super::{ActiveSet, Qp, Row};
use nalgebra::{RealField, SVector};

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// `x` is the minimiser: the KKT conditions hold to the solver's tolerance.
    Solved,
    /// No `x` satisfies the constraints. The small solver's `x` then minimises
    /// the objective over the constraints in `active` only and violates some
    /// other; it is not safe to apply. Callers fall back to an input they know
    /// to be safe (braking) or relax constraints (as the CLF's slack does).
    Infeasible,
    /// The iteration limit was reached; `x` is the last iterate.
    MaxIterations,
    /// Non-finite data, an inconsistent bound, or `H` not positive definite; `x` is zero.
    InvalidInput,
    /// The interior-point backend stopped on a numerical failure (never the small solver).
    NumericalError,
}

/// A solver's answer. Multipliers satisfy the stationarity condition
///
/// ```text
/// H x + f + Aᵀ λ + μ = 0,   λᵢ ≥ 0 on inequality rows,
/// ```
///
/// with `μⱼ = μⱼ⁺ − μⱼ⁻` the multiplier of the upper bound minus that of the lower bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<T, const N: usize, const M: usize> {
    /// How the solve ended.
    pub status: Status,
    /// The minimiser (see [`Status`] for what it is otherwise).
    pub x: SVector<T, N>,
    /// `½ xᵀ H x + fᵀ x`.
    pub objective: T,
    /// `λ`, one per row.
    pub multipliers: SVector<T, M>,
    /// `μ`, one per variable.
    pub bound_multipliers: SVector<T, N>,
    /// The constraints held with equality at `x` (the warm start of the next solve).
    pub active: ActiveSet,
    /// Constraints added or dropped (small solver) or interior-point iterations (clarabel).
    pub iterations: usize,
}

/// The four KKT residuals of a solution, each a maximum over its terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KktResiduals<T> {
    /// `‖H x + f + Aᵀ λ + μ‖∞`
    pub stationarity: T,
    /// Largest violation of a row or bound.
    pub primal: T,
    /// Largest `|λᵢ (aᵢ x − bᵢ)|` and `|μⱼ± (xⱼ − boundⱼ)|`.
    pub complementarity: T,
    /// Largest negative part of an inequality's or bound's multiplier.
    pub dual: T,
}

impl<T: RealField + Copy, const N: usize, const M: usize> Solution<T, N, M> {
    /// The answer for data that cannot be solved.
    pub(crate) fn invalid() -> Self {
        Self {
            status: Status::InvalidInput,
            x: SVector::zeros(),
            objective: T::zero(),
            multipliers: SVector::zeros(),
            bound_multipliers: SVector::zeros(),
            active: ActiveSet::EMPTY,
            iterations: 0,
        }
    }

    /// The KKT residuals of this solution for `qp`.
    pub fn kkt_residuals(&self, qp: &Qp<T, N, M>) -> KktResiduals<T> {
        let x = &self.x;
        let gradient = qp.hessian() * x + qp.f + qp.a.transpose() * self.multipliers + self.bound_multipliers;
        let mut r = KktResiduals {
            stationarity: gradient.amax(),
            primal: T::zero(),
            complementarity: T::zero(),
            dual: T::zero(),
        };
        let row_values = qp.a * x;
        for i in 0..M {
            let gap = row_values[i] - qp.b[i];
            let lambda = self.multipliers[i];
            r.primal = r.primal.max(match qp.rows[i] {
                Row::Inequality => gap,
                Row::Equality => gap.abs(),
            });
            if qp.rows[i] == Row::Inequality {
                r.complementarity = r.complementarity.max((lambda * gap).abs());
                r.dual = r.dual.max(-lambda);
            }
        }
        for j in 0..N {
            let (upper, lower) = (x[j] - qp.upper[j], qp.lower[j] - x[j]);
            r.primal = r.primal.max(upper).max(lower);
            let mu = self.bound_multipliers[j];
            let (mu_upper, mu_lower) = (mu.max(T::zero()), (-mu).max(T::zero()));
            for (m, gap) in [(mu_upper, upper), (mu_lower, lower)] {
                if m > T::zero() {
                    r.complementarity = r.complementarity.max((m * gap).abs());
                }
            }
        }
        r
    }
}
