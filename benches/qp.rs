//! The unicycle's CLF-CBF QP (3 variables `(v, ω, δ)`, 2 rows, input bounds) at
//! a few states: the small dual active-set solver, cold and warm, against
//! clarabel with its data updated in place. `cargo bench --bench qp`.
//!
//! Before timing, checks that both give the same input to 1.2e-11 and prints the
//! allocations each makes per solve (a counting global allocator), checking
//! the README's counts.

use articulate::runtime::cbf::{Barrier, ClfCbfQp, Lyapunov};
use articulate::runtime::qp::{ActiveSet, ClarabelQp, ClarabelSettings, DualActiveSet, Qp, Status};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};
use std::hint::black_box;

#[path = "../tests/counting/mod.rs"]
mod counting;
use counting::allocations_of as allocations;

/// The obstacle's centre and radius.
const OBSTACLE: (f64, f64, f64) = (-2.0, 0.1, 0.6);

/// The unicycle `ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω` (driftless: `L_f = 0`) with
/// `V = x² + y² + θ²` (`γ = 1`) and `h = (x − xo)² + (y − yo)² − r²` (`α(h) = 2 h`).
fn qp_at(controller: &ClfCbfQp<f64, 2, 3, 2>, state: Vector3<f64>) -> Qp<f64, 3, 2> {
    let (s, c) = state.z.sin_cos();
    let g = Matrix3x2::new(c, 0.0, s, 0.0, 0.0, 1.0);
    let clf = Lyapunov { v: state.norm_squared(), lf_v: 0.0, lg_v: g.tr_mul(&(state * 2.0)) };
    let (xo, yo, r) = OBSTACLE;
    let (dx, dy) = (state.x - xo, state.y - yo);
    let h = dx * dx + dy * dy - r * r;
    let cbf = Barrier { lf_h: 0.0, lg_h: g.tr_mul(&Vector3::new(2.0 * dx, 2.0 * dy, 0.0)), alpha_h: 2.0 * h };
    controller.problem(&clf, &[cbf]).expect("one barrier, one row")
}

fn qp(c: &mut Criterion) {
    let bounds = (Vector2::new(-1.0, -3.0), Vector2::new(1.0, 3.0));
    let controller =
        ClfCbfQp::<f64, 2, 3, 2>::new(Matrix2::new(1.0, 0.0, 0.0, 0.5), 10.0, 1.0, bounds, Vector2::zeros());
    let states = [
        ("far", Vector3::new(-4.0, 0.3, 0.2)),
        ("near_obstacle", Vector3::new(-2.75, 0.05, 0.0)),
        ("beside_obstacle", Vector3::new(-2.0, -0.75, 0.4)),
        ("near_goal", Vector3::new(-0.2, -0.1, 0.1)),
    ];
    let small = DualActiveSet::default();
    // timed with clarabel's default tolerances; checked against a run at 1e-12
    let first = qp_at(&controller, states[0].1);
    let mut clarabel = ClarabelQp::new(&first, ClarabelQp::<3, 2>::default_settings()).expect("default settings");
    let tight = ClarabelSettings {
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        ..ClarabelQp::<3, 2>::default_settings()
    };
    let mut reference = ClarabelQp::new(&first, tight).expect("valid settings");
    let mut group = c.benchmark_group("unicycle_clf_cbf_qp");
    for (name, state) in states {
        let problem = qp_at(&controller, state);
        let (small_allocations, cold) = allocations(|| small.solve(&problem, ActiveSet::EMPTY));
        let (clarabel_allocations, default) = allocations(|| {
            clarabel.update(&problem);
            clarabel.solve()
        });
        let (rebuild_allocations, _) = allocations(|| {
            ClarabelQp::new(&problem, ClarabelQp::<3, 2>::default_settings()).expect("default settings").solve()
        });
        reference.update(&problem);
        let reference = reference.solve();
        assert_eq!((cold.status, reference.status, default.status), (Status::Solved, Status::Solved, Status::Solved));
        let difference = (cold.x - reference.x).amax();
        eprintln!(
            "{name}: u = ({:.4}, {:.4}), δ = {:.3e}, active {:?}, {} iterations; clarabel differs by {difference:.1e}, \
             {} iterations at 1e-12 ({} at its defaults); allocations per solve: small {small_allocations}, clarabel \
             {clarabel_allocations} (built anew: {rebuild_allocations})",
            cold.x[0],
            cold.x[1],
            cold.x[2],
            cold.active.iter().collect::<Vec<_>>(),
            cold.iterations,
            reference.iterations,
            default.iterations,
        );
        assert!(difference <= 1.2e-11, "{name}: the solvers differ by {difference:e}");
        assert!((1..=3).contains(&cold.iterations), "{name}: {} iterations", cold.iterations);
        let counts = (small_allocations, clarabel_allocations, rebuild_allocations);
        assert!(counts.0 == 0 && (1..=2).contains(&counts.1) && counts.2 == 128, "{name}: allocations {counts:?}");
        group.bench_function(format!("{name}/small_cold"), |b| {
            b.iter(|| small.solve(black_box(&problem), ActiveSet::EMPTY).x)
        });
        group.bench_function(format!("{name}/small_warm"), |b| {
            b.iter(|| small.solve(black_box(&problem), cold.active).x)
        });
        group.bench_function(format!("{name}/clarabel_update_solve"), |b| {
            b.iter(|| {
                clarabel.update(black_box(&problem));
                clarabel.solve().x
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = qp
}
criterion_main!(benches);
