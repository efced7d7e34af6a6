//! The CLF-CBF QP (Ames et al., 2017): stabilise with a relaxed CLF, stay safe
//! with hard CBFs, within input bounds. Variables `z = (u, δ)`:
//!
//! ```text
//! minimise    ½ uᵀ H u + p δ²
//! subject to  L_f V + L_g V u + γ V ≤ δ                (relaxed CLF, row 0)
//!             −(L_f hᵢ + L_g hᵢ u) ≤ α(hᵢ)             (hard CBFs, rows 1..M)
//!             lo ≤ u ≤ hi
//! ```
//!
//! The slack keeps the CLF from ever making the QP infeasible: safety wins
//! over convergence. The hard CBFs can still conflict with each other or with
//! the bounds; the QP's status is then `Infeasible` and the controller returns
//! its `fallback` input (braking).

use super::barrier::{solve_or_fall_back, write_barriers};
use super::{Barrier, Lyapunov, SafeInput, TooManyBarriers};
use crate::qp::{ActiveSet, DualActiveSet, Qp};
use nalgebra::{RealField, SMatrix, SVector};

/// The CLF-CBF QP controller for `U` inputs: `N = U + 1` QP variables `(u, δ)`
/// and `M` rows, the CLF and up to `M − 1` barriers.
#[derive(Clone, Debug)]
pub struct ClfCbfQp<T, const U: usize, const N: usize, const M: usize> {
    /// The input weight `H` (positive definite).
    pub weight: SMatrix<T, U, U>,
    /// The slack penalty `p > 0`.
    pub slack_penalty: T,
    /// The CLF decay rate `γ`: the CLF asks for `V̇ ≤ −γ V`.
    pub gamma: T,
    /// Input bounds (`±∞` for none).
    pub lower: SVector<T, U>,
    /// Input bounds (`±∞` for none).
    pub upper: SVector<T, U>,
    /// The input applied when the QP is infeasible.
    pub fallback: SVector<T, U>,
    /// The QP solver and its settings.
    pub solver: DualActiveSet<T>,
    warm: ActiveSet,
}

impl<T: RealField + Copy, const U: usize, const N: usize, const M: usize> ClfCbfQp<T, U, N, M> {
    /// A controller with weight `H`, slack penalty `p`, decay rate `γ`, bounds and fallback.
    pub fn new(
        weight: SMatrix<T, U, U>,
        slack_penalty: T,
        gamma: T,
        (lower, upper): (SVector<T, U>, SVector<T, U>),
        fallback: SVector<T, U>,
    ) -> Self {
        const { assert!(N == U + 1 && M >= 1, "the CLF-CBF QP has N = U + 1 variables and M ≥ 1 rows") };
        Self {
            weight,
            slack_penalty,
            gamma,
            lower,
            upper,
            fallback,
            solver: DualActiveSet::default(),
            warm: ActiveSet::EMPTY,
        }
    }

    /// The QP at the current state, for the small solver or clarabel.
    pub fn problem(&self, clf: &Lyapunov<T, U>, barriers: &[Barrier<T, U>]) -> Result<Qp<T, N, M>, TooManyBarriers> {
        let mut h = SMatrix::<T, N, N>::zeros();
        h.fixed_view_mut::<U, U>(0, 0).copy_from(&self.weight);
        h[(U, U)] = self.slack_penalty + self.slack_penalty;
        let mut qp = Qp::new(h, SVector::zeros());
        for k in 0..U {
            qp.a[(0, k)] = clf.lg_v[k];
            qp.lower[k] = self.lower[k];
            qp.upper[k] = self.upper[k];
        }
        qp.a[(0, U)] = -T::one();
        qp.b[0] = -clf.lf_v - self.gamma * clf.v;
        write_barriers(&mut qp, 1, barriers)?;
        Ok(qp)
    }

    /// The input at the current state (warm-started from the previous one's active set).
    pub fn control(
        &mut self,
        clf: &Lyapunov<T, U>,
        barriers: &[Barrier<T, U>],
    ) -> Result<SafeInput<T, U>, TooManyBarriers> {
        let qp = self.problem(clf, barriers)?;
        Ok(solve_or_fall_back(&self.solver, &qp, &mut self.warm, &self.fallback))
    }
}
