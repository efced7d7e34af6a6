//! The clarabel interior-point backend for the same [`Qp`]: built once, its
//! data overwritten each tick.
//!
//! Clarabel solves `min ½ xᵀ P x + qᵀ x` s.t. `A x + s = b`, `s ∈ K`. The rows go
//! in as: equalities (zero cone), then inequality rows, finite upper bounds
//! `xⱼ ≤ hiⱼ` and finite lower bounds `−xⱼ ≤ −loⱼ` (nonnegative cone), with `P`
//! the dense upper triangle of `½ (H + Hᵀ)` and `A` dense in the rows. Clarabel
//! 0.11 updates all four of `P`, `q`, `A`, `b` in place (`update_P`, `update_q`,
//! `update_A`, `update_b`; presolve is disabled because it forbids them), so a
//! tick rebuilds nothing; only a change of structure (a row's kind, a bound
//! becoming finite or infinite) rebuilds the solver.

use super::{ActiveSet, Qp, Row, Solution, Status};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverError, SolverStatus, SupportedConeT};
use nalgebra::SVector;

/// Which constraints the solver was built with: row kinds and finite bounds.
#[derive(Clone, Copy, PartialEq)]
struct Structure<const N: usize, const M: usize> {
    rows: [Row; M],
    upper: [bool; N],
    lower: [bool; N],
}

impl<const N: usize, const M: usize> Structure<N, M> {
    fn of(qp: &Qp<f64, N, M>) -> Self {
        Self {
            rows: qp.rows,
            upper: core::array::from_fn(|j| qp.upper[j].is_finite()),
            lower: core::array::from_fn(|j| qp.lower[j].is_finite()),
        }
    }

    /// Constraint numbers (as in [`ActiveSet`]) in clarabel's row order, and the number of equalities.
    fn order(&self) -> (Vec<usize>, usize) {
        let equalities: Vec<usize> = (0..M).filter(|&i| self.rows[i] == Row::Equality).collect();
        let count = equalities.len();
        let mut order = equalities;
        order.extend((0..M).filter(|&i| self.rows[i] == Row::Inequality));
        order.extend((0..N).filter(|&j| self.upper[j]).map(|j| M + j));
        order.extend((0..N).filter(|&j| self.lower[j]).map(|j| M + N + j));
        (order, count)
    }
}

/// A clarabel solver kept across ticks for problems of one shape.
pub struct ClarabelQp<const N: usize, const M: usize> {
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
    structure: Structure<N, M>,
    order: Vec<usize>,
    data: Qp<f64, N, M>,
    valid: bool,
    p_values: Vec<f64>,
    q_values: Vec<f64>,
    a_values: Vec<f64>,
    b_values: Vec<f64>,
}

impl<const N: usize, const M: usize> ClarabelQp<N, M> {
    /// Clarabel's default settings, quiet.
    pub fn default_settings() -> DefaultSettings<f64> {
        DefaultSettings { verbose: false, ..DefaultSettings::default() }
    }

    /// Builds the solver for `qp` (presolve is switched off in `settings`: it
    /// forbids data updates). `Err` for settings clarabel rejects.
    pub fn new(qp: &Qp<f64, N, M>, settings: DefaultSettings<f64>) -> Result<Self, SolverError> {
        const { assert!(M + 2 * N <= 64, "solutions number constraints in an ActiveSet: M + 2N ≤ 64") };
        let settings = DefaultSettings { presolve_enable: false, input_sparse_dropzeros: false, ..settings };
        let structure = Structure::of(qp);
        let (order, equalities) = structure.order();
        let (p, a) = (upper_triangle(qp), constraint_matrix(qp, &order));
        let (q, b) = (qp.f.as_slice().to_vec(), right_hand_side(qp, &order));
        let inequalities = order.len() - equalities;
        let cones: Vec<_> = [
            (equalities, SupportedConeT::ZeroConeT(equalities)),
            (inequalities, SupportedConeT::NonnegativeConeT(inequalities)),
        ]
        .into_iter()
        .filter_map(|(size, cone)| (size > 0).then_some(cone))
        .collect();
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings.clone())?;
        Ok(Self {
            solver,
            settings,
            structure,
            order,
            data: qp.clone(),
            valid: qp_is_valid(qp),
            p_values: p.nzval,
            q_values: q,
            a_values: a.nzval,
            b_values: b,
        })
    }

    /// Overwrites the solver's data with `qp`'s (rebuilding only if its structure changed).
    pub fn update(&mut self, qp: &Qp<f64, N, M>) {
        if Structure::of(qp) != self.structure {
            *self = Self::new(qp, self.settings.clone()).expect("the settings were accepted when it was built");
            return;
        }
        self.valid = qp_is_valid(qp);
        self.data.clone_from(qp);
        if !self.valid {
            return;
        }
        let h = qp.hessian();
        let mut k = 0;
        for j in 0..N {
            for i in 0..=j {
                self.p_values[k] = h[(i, j)];
                k += 1;
            }
        }
        self.q_values.copy_from_slice(qp.f.as_slice());
        let mut k = 0;
        for j in 0..N {
            column_entries(qp, &self.order, j, |_, value| {
                self.a_values[k] = value;
                k += 1;
            });
        }
        for (b, &id) in self.b_values.iter_mut().zip(&self.order) {
            *b = bound_value(qp, id);
        }
        let updated = self.solver.update_P(&self.p_values).and_then(|()| self.solver.update_q(&self.q_values));
        let updated = updated.and_then(|()| self.solver.update_A(&self.a_values));
        updated.and_then(|()| self.solver.update_b(&self.b_values)).expect("presolve is off: updates are allowed");
    }

    /// Solves the current data.
    pub fn solve(&mut self) -> Solution<f64, N, M> {
        if !self.valid {
            return Solution::invalid();
        }
        self.solver.solve();
        let result = &self.solver.solution;
        let status = match result.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Status::Solved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Status::Infeasible,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => Status::MaxIterations,
            _ => Status::NumericalError,
        };
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(&result.x) || !finite(&result.z) {
            return Solution { status, ..Solution::invalid() };
        }
        let x = SVector::<f64, N>::from_column_slice(&result.x);
        let mut solution = Solution {
            status,
            x,
            objective: self.data.objective(&x),
            multipliers: SVector::zeros(),
            bound_multipliers: SVector::zeros(),
            active: ActiveSet::EMPTY,
            iterations: result.iterations as usize,
        };
        for ((&id, &z), &s) in self.order.iter().zip(&result.z).zip(&result.s) {
            if id < M {
                solution.multipliers[id] = z;
            } else if id < M + N {
                solution.bound_multipliers[id - M] += z;
            } else {
                solution.bound_multipliers[id - M - N] -= z;
            }
            // an interior point: the constraint is active where its multiplier outweighs its slack
            if z.abs() > s {
                solution.active.insert(id);
            }
        }
        solution
    }
}

/// Data the solver can take: finite, bounds the right way round, `H` positive definite.
fn qp_is_valid<const N: usize, const M: usize>(qp: &Qp<f64, N, M>) -> bool {
    qp.invalid().is_none() && qp.hessian().cholesky().is_some()
}

/// The upper triangle of `½ (H + Hᵀ)`, every entry stored (the pattern never changes).
fn upper_triangle<const N: usize, const M: usize>(qp: &Qp<f64, N, M>) -> CscMatrix<f64> {
    let h = qp.hessian();
    let (mut colptr, mut rowval, mut nzval) = (vec![0], vec![], vec![]);
    for j in 0..N {
        for i in 0..=j {
            rowval.push(i);
            nzval.push(h[(i, j)]);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(N, N, colptr, rowval, nzval)
}

/// The entries of column `j` of clarabel's `A`: `(row, value)`, rows dense, bounds `±eⱼ`.
fn column_entries<const N: usize, const M: usize>(
    qp: &Qp<f64, N, M>,
    order: &[usize],
    j: usize,
    mut entry: impl FnMut(usize, f64),
) {
    for (row, &id) in order.iter().enumerate() {
        match id {
            id if id < M => entry(row, qp.a[(id, j)]),
            id if id == M + j => entry(row, 1.0),
            id if id == M + N + j => entry(row, -1.0),
            _ => {}
        }
    }
}

fn constraint_matrix<const N: usize, const M: usize>(qp: &Qp<f64, N, M>, order: &[usize]) -> CscMatrix<f64> {
    let (mut colptr, mut rowval, mut nzval) = (vec![0], vec![], vec![]);
    for j in 0..N {
        column_entries(qp, order, j, |row, value| {
            rowval.push(row);
            nzval.push(value);
        });
        colptr.push(rowval.len());
    }
    CscMatrix::new(order.len(), N, colptr, rowval, nzval)
}

/// `b` of constraint `id` in clarabel's form: `bᵢ`, `hiⱼ`, `−loⱼ`.
fn bound_value<const N: usize, const M: usize>(qp: &Qp<f64, N, M>, id: usize) -> f64 {
    if id < M {
        qp.b[id]
    } else if id < M + N {
        qp.upper[id - M]
    } else {
        -qp.lower[id - M - N]
    }
}

fn right_hand_side<const N: usize, const M: usize>(qp: &Qp<f64, N, M>, order: &[usize]) -> Vec<f64> {
    order.iter().map(|&id| bound_value(qp, id)).collect()
}
