//! The Goldfarb–Idnani dual active-set method for small dense strictly convex QPs.
//!
//! Goldfarb, Idnani, "A numerically stable dual method for solving strictly
//! convex quadratic programs", Math. Programming 27 (1983). The method starts
//! from the unconstrained minimiser `x = −H⁻¹ f` and adds violated constraints
//! one at a time. Every iterate minimises the objective over its active set
//! with multipliers `u ≥ 0` (it is dual feasible); adding constraint `p` moves
//!
//! ```text
//! x ← x + t z,   u_A ← u_A − t r,   u_p ← u_p + t,    z = J₂ d₂,  r = R⁻¹ d₁,  d = Jᵀ n_p
//! ```
//!
//! by the full step `t₂ = −s_p / (zᵀ n_p)` that satisfies `p`, unless an active
//! multiplier reaches zero first (`t₁ = min u_k / r_k` over `r_k > 0`), in which
//! case that constraint is dropped and the step repeated. No step in either
//! space proves the set infeasible. Each add or drop updates the factorisation
//! ([`ActiveFactor`]) by Givens rotations. A warm start enters the previous
//! active set directly, then drops constraints with negative multipliers until
//! the iterate is dual feasible, so an unchanged active set costs no iteration.
//!
//! Constraints are handled internally as `n x ≥ b` (`n = −aᵢ` for a row,
//! `−eⱼ` and `eⱼ` for the bounds) with `H x + f = N_A u`.

use super::factor::ActiveFactor;
use super::{ActiveSet, Qp, Row, Solution, Status};
use nalgebra::{RealField, SVector};

/// The small solver: allocation-free, `no_std`, for `N ≤ 16` variables and
/// `M ≤ 32` rows (any sizes with `M + 2N ≤ 64`).
///
/// `½ (H + Hᵀ)` must be positive definite, numerically: its Cholesky pivots
/// `lᵢᵢ` must satisfy `lᵢᵢ² > dependence² · maxᵢ Hᵢᵢ`; otherwise the status is
/// `InvalidInput`. Cost: `O(N³)` to factorise, `O(N²)` an iteration plus `O(N (M + 2N))`
/// to find the most violated constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualActiveSet<T> {
    /// Limit on constraints added or dropped.
    pub max_iterations: usize,
    /// Relative feasibility tolerance: `n x − b ≥ −tol (‖n‖ (1 + ‖x‖∞) + |b|)` counts as satisfied.
    pub tolerance: T,
    /// A normal with `‖d₂‖ ≤ dependence ‖d‖` is a combination of the active ones.
    pub dependence: T,
}

impl<T: RealField + Copy> Default for DualActiveSet<T> {
    /// 1000 iterations, tolerance `1000 ε`, dependence `0.01 √ε` (`2.2e-13` and `1.5e-10` in `f64`).
    fn default() -> Self {
        let epsilon = T::default_epsilon();
        Self {
            max_iterations: 1000,
            tolerance: epsilon * nalgebra::convert(1e3),
            dependence: epsilon.sqrt() * nalgebra::convert(1e-2),
        }
    }
}

impl<T: RealField + Copy> DualActiveSet<T> {
    /// Solves `qp`, starting from the constraints of `warm` (usually the previous
    /// solution's `active`; [`ActiveSet::EMPTY`] for a cold start).
    pub fn solve<const N: usize, const M: usize>(&self, qp: &Qp<T, N, M>, warm: ActiveSet) -> Solution<T, N, M> {
        const { assert!(N >= 1 && M + 2 * N <= 64, "the small QP solver needs N ≥ 1 and M + 2N ≤ 64") };
        let Some(mut dual) = Dual::new(self, qp) else {
            return Solution::invalid();
        };
        let status = match dual.start(warm).and_then(|()| dual.iterate()) {
            Ok(()) => Status::Solved,
            Err(status) => status,
        };
        dual.solution(status)
    }
}

/// The state of one solve.
struct Dual<'a, T, const N: usize, const M: usize> {
    settings: &'a DualActiveSet<T>,
    qp: &'a Qp<T, N, M>,
    factor: ActiveFactor<T, N>,
    /// Active constraints in the order of `R`'s columns, and their multipliers.
    ids: [usize; N],
    u: SVector<T, N>,
    active: ActiveSet,
    x: SVector<T, N>,
    iterations: usize,
}

impl<'a, T: RealField + Copy, const N: usize, const M: usize> Dual<'a, T, N, M> {
    /// Factorises `H`; `None` for invalid data or an `H` that is not positive definite.
    fn new(settings: &'a DualActiveSet<T>, qp: &'a Qp<T, N, M>) -> Option<Self> {
        if qp.invalid().is_some() {
            return None;
        }
        let h = qp.hessian();
        let l = h.cholesky()?.unpack();
        let largest = h.diagonal().max();
        let smallest_pivot = l.diagonal().min();
        if smallest_pivot * smallest_pivot <= largest * settings.dependence * settings.dependence {
            return None;
        }
        let factor = ActiveFactor::new(&l)?;
        Some(Self {
            settings,
            qp,
            factor,
            ids: [0; N],
            u: SVector::zeros(),
            active: ActiveSet::EMPTY,
            x: SVector::zeros(),
            iterations: 0,
        })
    }

    /// Constraint `id` as `n x ≥ b`, `None` for an absent (infinite) bound.
    fn constraint(&self, id: usize) -> Option<(SVector<T, N>, T)> {
        let unit = |j: usize| SVector::<T, N>::from_fn(|i, _| if i == j { T::one() } else { T::zero() });
        if id < M {
            Some((-self.qp.a.row(id).transpose(), -self.qp.b[id]))
        } else if id < M + N {
            let hi = self.qp.upper[id - M];
            hi.is_finite().then(|| (-unit(id - M), -hi))
        } else {
            let lo = self.qp.lower[id - M - N];
            lo.is_finite().then(|| (unit(id - M - N), lo))
        }
    }

    fn is_equality(&self, id: usize) -> bool {
        id < M && self.qp.rows[id] == Row::Equality
    }

    /// Enters the equalities, then the warm constraints, and drops those with
    /// negative multipliers until the minimiser on the set is dual feasible.
    fn start(&mut self, warm: ActiveSet) -> Result<(), Status> {
        let qp = self.qp;
        let is_equality = |id: usize| id < M && qp.rows[id] == Row::Equality;
        let warm_inequalities = warm.iter().filter(|&id| id < M + 2 * N && !is_equality(id));
        for id in (0..M).filter(|&id| is_equality(id)).chain(warm_inequalities) {
            if let Some((n, _)) = self.constraint(id) {
                let d = self.factor.d(&n);
                if self.independent(&d) {
                    self.push(id, d, T::zero());
                }
            }
        }
        loop {
            let mut b = SVector::<T, N>::zeros();
            for k in 0..self.factor.len() {
                b[k] = self.constraint(self.ids[k]).map_or(T::zero(), |(_, b)| b);
            }
            let (x, u) = self.factor.minimiser(&self.qp.f, &b);
            self.x = x;
            self.u = u;
            let negative = (0..self.factor.len())
                .filter(|&k| !self.is_equality(self.ids[k]) && self.u[k] < T::zero())
                .min_by(|&i, &j| self.u[i].partial_cmp(&self.u[j]).unwrap_or(core::cmp::Ordering::Equal));
            match negative {
                Some(k) => self.drop_at(k),
                None => break,
            }
        }
        // An equality dependent on the others holds only if it is consistent with them.
        let inconsistent = (0..M)
            .filter(|&id| self.is_equality(id) && !self.active.contains(id))
            .any(|id| self.slack(id).is_some_and(|(slack, tolerance, _)| slack.abs() > tolerance));
        if inconsistent {
            Err(Status::Infeasible)
        } else {
            Ok(())
        }
    }

    /// Adds the most violated constraint until none is violated.
    fn iterate(&mut self) -> Result<(), Status> {
        while let Some(p) = self.most_violated() {
            self.enforce(p)?;
        }
        Ok(())
    }

    /// The slack `n x − b` of constraint `id` and the tolerance it is held to.
    fn slack(&self, id: usize) -> Option<(T, T, T)> {
        let (n, b) = self.constraint(id)?;
        let norm = n.norm();
        let tolerance = self.settings.tolerance * (norm * (T::one() + self.x.amax()) + b.abs());
        Some((n.dot(&self.x) - b, tolerance, norm))
    }

    fn most_violated(&self) -> Option<usize> {
        let mut worst: Option<(usize, T)> = None;
        for id in (0..M + 2 * N).filter(|&id| !self.active.contains(id) && !self.is_equality(id)) {
            let Some((slack, tolerance, norm)) = self.slack(id) else { continue };
            // distance to the constraint's boundary; a zero row violated is the worst of all
            let distance = if norm > T::zero() { -slack / norm } else { T::max_value().unwrap_or(-slack) };
            if -slack > tolerance && worst.is_none_or(|(_, d)| distance > d) {
                worst = Some((id, distance));
            }
        }
        worst.map(|(id, _)| id)
    }

    fn independent(&self, d: &SVector<T, N>) -> bool {
        self.factor.independence(d) > self.settings.dependence * d.norm()
    }

    /// Steps until constraint `p` holds with equality and joins the active set.
    fn enforce(&mut self, p: usize) -> Result<(), Status> {
        let (n, b) = self.constraint(p).ok_or(Status::Infeasible)?;
        let mut u_p = T::zero();
        loop {
            self.iterations += 1;
            if self.iterations > self.settings.max_iterations {
                return Err(Status::MaxIterations);
            }
            let d = self.factor.d(&n);
            let z = self.factor.primal_direction(&d);
            let r = self.factor.dual_direction(&d);
            let blocking = self.blocking(&r);
            let full = self.independent(&d).then(|| ((b - n.dot(&self.x)) / z.dot(&n)).max(T::zero()));
            let (t, drop) = match (full, blocking) {
                (None, None) => return Err(Status::Infeasible),
                (Some(t2), Some((t1, k))) if t1 < t2 => (t1, Some(k)),
                (Some(t2), _) => (t2, None),
                (None, Some((t1, k))) => (t1, Some(k)),
            };
            if full.is_some() {
                self.x.axpy(t, &z, T::one());
            }
            for k in 0..self.factor.len() {
                self.u[k] -= t * r[k];
            }
            u_p += t;
            match drop {
                Some(k) => self.drop_at(k),
                None => {
                    self.push(p, d, u_p);
                    return Ok(());
                }
            }
        }
    }

    /// The partial step `t₁ = min u_k / r_k` over active inequalities with `r_k > 0`, and its position.
    fn blocking(&self, r: &SVector<T, N>) -> Option<(T, usize)> {
        let mut block: Option<(T, usize)> = None;
        for k in (0..self.factor.len()).filter(|&k| !self.is_equality(self.ids[k]) && r[k] > T::zero()) {
            let t = self.u[k] / r[k];
            if block.is_none_or(|(best, _)| t < best) {
                block = Some((t, k));
            }
        }
        block
    }

    fn push(&mut self, id: usize, d: SVector<T, N>, u: T) {
        let q = self.factor.len();
        self.factor.add(d);
        self.ids[q] = id;
        self.u[q] = u;
        self.active.insert(id);
    }

    fn drop_at(&mut self, k: usize) {
        let q = self.factor.len();
        self.active.remove(self.ids[k]);
        self.factor.remove(k);
        for i in k..q - 1 {
            self.ids[i] = self.ids[i + 1];
            self.u[i] = self.u[i + 1];
        }
        self.u[q - 1] = T::zero();
    }

    /// The answer, multipliers mapped back to `λ` (rows) and `μ = μ⁺ − μ⁻` (bounds).
    fn solution(self, status: Status) -> Solution<T, N, M> {
        let mut multipliers = SVector::<T, M>::zeros();
        let mut bound_multipliers = SVector::<T, N>::zeros();
        for k in 0..self.factor.len() {
            let (id, u) = (self.ids[k], self.u[k]);
            if id < M {
                multipliers[id] = u;
            } else if id < M + N {
                bound_multipliers[id - M] += u;
            } else {
                bound_multipliers[id - M - N] -= u;
            }
        }
        Solution {
            status,
            x: self.x,
            objective: self.qp.objective(&self.x),
            multipliers,
            bound_multipliers,
            active: self.active,
            iterations: self.iterations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::qp::RowOutOfRange;
    use nalgebra::{Matrix2, Vector2};

    fn nearest_point_above_line() -> Qp<f64, 2, 1> {
        Qp::new(Matrix2::identity(), Vector2::zeros()).inequality(0, Vector2::new(-1.0, -1.0), -1.0).unwrap()
    }

    #[test]
    fn non_finite_data_and_indefinite_hessians_are_invalid_input() {
        let solver = DualActiveSet::default();
        let mut qp = nearest_point_above_line();
        qp.f[1] = f64::NAN;
        assert_eq!(solver.solve(&qp, ActiveSet::EMPTY).status, Status::InvalidInput);
        let mut qp = nearest_point_above_line();
        qp.h[(1, 1)] = -1.0;
        let solution = solver.solve(&qp, ActiveSet::EMPTY);
        assert_eq!(solution.status, Status::InvalidInput);
        assert!(solution.x.iter().all(|x| x.is_finite()));
        let mut qp = nearest_point_above_line();
        qp.h[(1, 1)] = 1e-30;
        assert_eq!(solver.solve(&qp, ActiveSet::EMPTY).status, Status::InvalidInput);
        let mut qp = nearest_point_above_line();
        qp.lower[0] = f64::INFINITY;
        assert_eq!(solver.solve(&qp, ActiveSet::EMPTY).status, Status::InvalidInput);
    }

    #[test]
    fn contradictory_half_spaces_are_infeasible() -> Result<(), RowOutOfRange> {
        let qp = nearest_point_above_line();
        let qp: Qp<f64, 2, 2> = Qp::new(qp.h, qp.f).inequality(0, Vector2::new(-1.0, -1.0), -1.0)?.inequality(
            1,
            Vector2::new(1.0, 1.0),
            0.5,
        )?;
        let solution = DualActiveSet::default().solve(&qp, ActiveSet::EMPTY);
        assert_eq!(solution.status, Status::Infeasible);
        assert!(solution.x.iter().all(|x| x.is_finite()));
        Ok(())
    }

    #[test]
    fn the_solver_runs_in_f32() {
        let qp = Qp::<f32, 2, 1>::new(Matrix2::identity(), Vector2::zeros())
            .inequality(0, Vector2::new(-1.0, -1.0), -1.0)
            .unwrap();
        let solution = DualActiveSet::default().solve(&qp, ActiveSet::EMPTY);
        assert_eq!(solution.status, Status::Solved);
        assert!((solution.x - Vector2::new(0.5, 0.5)).norm() < 1e-6);
    }

    #[test]
    fn the_iteration_limit_is_a_status() {
        let solver = DualActiveSet { max_iterations: 0, ..DualActiveSet::default() };
        assert_eq!(solver.solve(&nearest_point_above_line(), ActiveSet::EMPTY).status, Status::MaxIterations);
    }

    #[test]
    fn a_warm_start_drops_constraints_with_negative_multipliers() {
        // the bound x₀ ≤ 2 is inactive at the minimiser (0.5, 0.5): started from it, the solver drops it
        let qp = nearest_point_above_line().bounds(Vector2::repeat(f64::NEG_INFINITY), Vector2::new(2.0, 9.0));
        let cold = DualActiveSet::default().solve(&qp, ActiveSet::EMPTY);
        let mut warm_set = ActiveSet::EMPTY;
        warm_set.insert(0);
        warm_set.insert(1); // x₀ ≤ 2: constraint M + 0
        let warm = DualActiveSet::default().solve(&qp, warm_set);
        assert_eq!((cold.status, warm.status), (Status::Solved, Status::Solved));
        assert!((warm.x - Vector2::new(0.5, 0.5)).norm() < 1e-12, "{warm:?}");
        assert_eq!(warm.active, cold.active);
    }
}
