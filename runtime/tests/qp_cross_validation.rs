//! The small dual active-set solver against clarabel on 3000 seeded random QPs
//! of 1 to 8 variables and 0 to 16 rows: feasible, infeasible by construction,
//! and degenerate (duplicate and redundant rows, weakly active constraints,
//! dependent equalities). Same status, the same minimiser (to 3e-9; 1e-4 where
//! strict complementarity fails) and objective (to 1.8e-11), and the small
//! solver's KKT residuals below 3e-12 (seen: 3.0e-10, 2.1e-5, 1.8e-12, 2.9e-13).

use articulate_runtime::ik::random::Xorshift64;
use articulate_runtime::qp::{ActiveSet, ClarabelQp, ClarabelSettings, DualActiveSet, Qp, Row, Solution, Status};
use nalgebra::{SMatrix, SVector};

/// The project's seeded generator, with the draws the problems need.
struct Rng(Xorshift64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.range(lo, hi)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n as u64) as usize
    }
    fn chance(&mut self, p: f64) -> bool {
        self.uniform(0.0, 1.0) < p
    }
    fn vector<const N: usize>(&mut self, scale: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.uniform(-scale, scale))
    }
}

/// How a random problem is made.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// Rows and bounds around a random feasible point, some equalities.
    Feasible,
    /// A known minimiser with some constraints active at zero multiplier, duplicate and scaled rows.
    Degenerate,
    /// A row and its contradiction, or three rows whose positive combination is `0 ≤ −gap`.
    Infeasible,
}

fn hessian<const N: usize>(rng: &mut Rng) -> SMatrix<f64, N, N> {
    let b = SMatrix::<f64, N, N>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
    let scale = SVector::<f64, N>::from_fn(|_, _| 10f64.powf(rng.uniform(-0.5, 0.5)));
    let h = b.transpose() * b + SMatrix::identity() * 0.5;
    SMatrix::from_diagonal(&scale) * h * SMatrix::from_diagonal(&scale)
}

fn feasible<const N: usize, const M: usize>(rng: &mut Rng) -> Qp<f64, N, M> {
    let x0 = rng.vector::<N>(2.0);
    let mut qp = Qp::new(hessian(rng), rng.vector(5.0));
    let equalities = rng.below(N.min(M) + 1).min(N - 1);
    for i in 0..M {
        let a = rng.vector::<N>(1.0);
        if i < equalities {
            qp.set_row(i, Row::Equality, a, a.dot(&x0)).unwrap();
        } else {
            let slack = if rng.chance(0.3) { 0.0 } else { rng.uniform(0.0, 1.0) };
            qp.set_row(i, Row::Inequality, a, a.dot(&x0) + slack).unwrap();
        }
    }
    for j in 0..N {
        if rng.chance(0.4) {
            qp.upper[j] = x0[j] + rng.uniform(0.0, 1.0);
        }
        if rng.chance(0.4) {
            qp.lower[j] = x0[j] - rng.uniform(0.0, 1.0);
        }
    }
    qp
}

/// `x*` with multipliers chosen first, `f = −H x* − Aᵀ λ`: every row active at `x*`
/// or slack; a third of the active ones with `λ = 0`; later rows copy or scale earlier ones.
fn degenerate<const N: usize, const M: usize>(rng: &mut Rng) -> Qp<f64, N, M> {
    let x = rng.vector::<N>(2.0);
    let mut qp = Qp::<f64, N, M>::new(hessian(rng), SVector::zeros());
    let mut lambda = SVector::<f64, M>::zeros();
    for i in 0..M {
        if i > 0 && rng.chance(0.3) {
            let source = rng.below(i);
            let factor = if rng.chance(0.5) { 1.0 } else { rng.uniform(0.5, 3.0) };
            let a: SVector<f64, N> = qp.a.row(source).transpose() * factor;
            let b = qp.b[source] * factor;
            qp.set_row(i, Row::Inequality, a, b).unwrap();
            continue;
        }
        let a = rng.vector::<N>(1.0);
        let active = i < N && rng.chance(0.7);
        let slack = if active { 0.0 } else { rng.uniform(0.1, 1.0) };
        qp.set_row(i, Row::Inequality, a, a.dot(&x) + slack).unwrap();
        if active && rng.chance(0.66) {
            lambda[i] = rng.uniform(0.1, 2.0);
        }
    }
    qp.f = -(qp.hessian() * x) - qp.a.transpose() * lambda;
    qp
}

fn infeasible<const N: usize, const M: usize>(rng: &mut Rng) -> Qp<f64, N, M> {
    let mut qp = feasible::<N, M>(rng);
    let gap = rng.uniform(0.1, 1.0);
    let a1 = rng.vector::<N>(1.0);
    let b1 = rng.uniform(-1.0, 1.0);
    if M >= 3 && rng.chance(0.5) {
        let a2 = rng.vector::<N>(1.0);
        let b2 = rng.uniform(-1.0, 1.0);
        let rows = [M - 3, M - 2, M - 1];
        qp.set_row(rows[0], Row::Inequality, a1, b1).unwrap();
        qp.set_row(rows[1], Row::Inequality, a2, b2).unwrap();
        qp.set_row(rows[2], Row::Inequality, -(a1 + a2), -(b1 + b2) - gap).unwrap();
    } else if M >= 2 {
        qp.set_row(M - 2, Row::Inequality, a1, b1).unwrap();
        qp.set_row(M - 1, Row::Inequality, -a1, -b1 - gap).unwrap();
    } else {
        let j = rng.below(N);
        qp.lower[j] = rng.uniform(-1.0, 1.0);
        qp.upper[j] = qp.lower[j] - gap;
    }
    qp
}

/// The largest differences seen, over all problems.
#[derive(Default, Debug)]
struct Worst {
    solution: f64,
    /// Where strict complementarity fails (an active constraint at zero
    /// multiplier) an interior point approaches `x*` like `√gap`: clarabel's `x`
    /// is then only good to about 1e-5, the objective still to 1.8e-11.
    solution_weakly_active: f64,
    weakly_active: usize,
    retried: usize,
    objective: f64,
    kkt: f64,
    solved: usize,
    infeasible: usize,
}

/// Tolerances: absolute, on data of order one (the minimiser; the objective
/// relative to `1 + |f*|`; the KKT residuals).
const TOLERANCE: f64 = 3e-9;
const OBJECTIVE_TOLERANCE: f64 = 1.8e-11;
const KKT_TOLERANCE: f64 = 3e-12;
/// Clarabel's accuracy on `x` where strict complementarity fails.
const WEAK_TOLERANCE: f64 = 1e-4;

/// Whether some inequality holds with equality at the minimiser with a multiplier below 1e-6.
fn weakly_active<const N: usize, const M: usize>(qp: &Qp<f64, N, M>, ours: &Solution<f64, N, M>) -> bool {
    let rows = (0..M)
        .filter(|&i| qp.rows[i] == Row::Inequality)
        .any(|i| (qp.a.row(i).dot(&ours.x.transpose()) - qp.b[i]).abs() < 1e-9 && ours.multipliers[i] < 1e-6);
    let bounds = (0..N).any(|j| {
        let at_bound = (ours.x[j] - qp.upper[j]).abs() < 1e-9 || (ours.x[j] - qp.lower[j]).abs() < 1e-9;
        at_bound && ours.bound_multipliers[j].abs() < 1e-6
    });
    rows || bounds
}

fn check<const N: usize, const M: usize>(rng: &mut Rng, count: usize, worst: &mut Worst) {
    let settings = ClarabelSettings {
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        tol_ktratio: 1e-10,
        max_iter: 200,
        ..ClarabelQp::<N, M>::default_settings()
    };
    let relaxed = ClarabelSettings { tol_gap_abs: 1e-10, tol_gap_rel: 1e-10, tol_feas: 1e-10, ..settings.clone() };
    let small = DualActiveSet::default();
    let mut backend: Option<ClarabelQp<N, M>> = None;
    let kinds = [Kind::Feasible, Kind::Degenerate, Kind::Infeasible];
    for index in 0..count {
        let kind = kinds[index % 3];
        let qp: Qp<f64, N, M> = match kind {
            Kind::Feasible => feasible(rng),
            Kind::Degenerate => degenerate(rng),
            Kind::Infeasible => infeasible(rng),
        };
        let ours = small.solve(&qp, ActiveSet::EMPTY);
        // one solver for every problem of this shape, its data updated in place
        let clarabel = backend.get_or_insert_with(|| ClarabelQp::new(&qp, settings.clone()).unwrap());
        clarabel.update(&qp);
        let mut theirs = clarabel.solve();
        if theirs.status == Status::NumericalError {
            // 1e-12 is at the edge of what an interior point reaches in f64; 1e-10 is not
            worst.retried += 1;
            theirs = ClarabelQp::new(&qp, relaxed.clone()).unwrap().solve();
        }
        let context = format!("N = {N}, M = {M}, problem {index} ({kind:?}): {qp:?}\nours {ours:?}\ntheirs {theirs:?}");
        assert_eq!(ours.status, theirs.status, "{context}");
        match ours.status {
            Status::Solved => worst.solved += 1,
            Status::Infeasible => {
                worst.infeasible += 1;
                continue;
            }
            _ => unreachable!("{context}"),
        }
        assert_ne!(kind, Kind::Infeasible, "{context}");
        let residuals = ours.kkt_residuals(&qp);
        let kkt = [residuals.stationarity, residuals.primal, residuals.complementarity, residuals.dual];
        let kkt = kkt.into_iter().fold(0.0, f64::max);
        let solution = (ours.x - theirs.x).amax();
        let objective = (ours.objective - theirs.objective).abs() / (1.0 + ours.objective.abs());
        assert!(kkt <= KKT_TOLERANCE, "KKT residuals {residuals:?}\n{context}");
        assert!(objective <= OBJECTIVE_TOLERANCE, "objectives differ by {objective:e}\n{context}");
        if weakly_active(&qp, &ours) {
            assert!(solution <= WEAK_TOLERANCE, "solutions differ by {solution:e}\n{context}");
            worst.weakly_active += 1;
            worst.solution_weakly_active = worst.solution_weakly_active.max(solution);
        } else {
            assert!(solution <= TOLERANCE, "solutions differ by {solution:e}\n{context}");
            worst.solution = worst.solution.max(solution);
        }
        worst.kkt = worst.kkt.max(kkt);
        worst.objective = worst.objective.max(objective);
        // warm started from its own active set, the solver stops at once, on the same point
        let warm = small.solve(&qp, ours.active);
        assert_eq!((warm.status, warm.iterations), (Status::Solved, 0), "{context}");
        assert!((warm.x - ours.x).amax() <= 1e-12, "{context}");
    }
}

macro_rules! sizes {
    ($rng:ident, $worst:ident, $count:expr, $($n:literal: [$($m:literal),*]),*) => {
        $($(check::<$n, $m>(&mut $rng, $count, &mut $worst);)*)*
    };
}

#[test]
fn the_small_solver_agrees_with_clarabel() {
    let mut rng = Rng(Xorshift64::new(20261212));
    let mut worst = Worst::default();
    sizes!(rng, worst, 75,
        1: [0, 1, 2, 4, 16],
        2: [0, 1, 3, 6, 16],
        3: [0, 2, 3, 8, 12],
        4: [1, 2, 5, 9, 16],
        5: [0, 3, 6, 10, 16],
        6: [1, 4, 7, 12, 16],
        7: [2, 5, 8, 13, 16],
        8: [0, 3, 9, 14, 16]
    );
    eprintln!("{worst:?}");
    assert_eq!((worst.solved, worst.infeasible), (2000, 1000));
    assert_eq!((worst.weakly_active, worst.retried), (784, 3), "weakly active problems, clarabel retried");
}

#[test]
fn settings_clarabel_rejects_are_an_error() {
    let qp = Qp::<f64, 1, 0>::new(SMatrix::identity(), SVector::zeros());
    let settings =
        ClarabelSettings { direct_solve_method: "no such method".into(), ..ClarabelQp::<1, 0>::default_settings() };
    assert!(ClarabelQp::new(&qp, settings).is_err());
}
