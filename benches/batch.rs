//! Batches of states on the Panda, side by side: the one-state generated
//! function called state after state, the lane-parallel functions
//! (`robot!(.., lanes = 4)`) through `Batch`, the same split over two threads
//! (`Parallel`, called from the bench's thread, which takes one block, with
//! rayon's global pool of two taking the other), and the generic engine per state.
//! Criterion reports time per batch and states per second (throughput).
//!
//! `cargo bench --bench batch`; with AVX (one register per f64x4, see
//! docs/benchmarks.md#batches): `RUSTFLAGS="-C target-cpu=native" cargo bench --bench batch`.

use articulate::robots::{models, Panda};
use articulate::runtime::batch::{Batch, Parallel};
use articulate::runtime::spatial::Transform;
use articulate::runtime::GenericRobot;
use criterion::{criterion_group, criterion_main, BenchmarkGroup, Criterion, Throughput};
use nalgebra::{SMatrix, SVector};
use std::hint::black_box;

#[allow(dead_code)] // the one-state timing loop, `common::bench`, is not used here
mod common;

/// States per batch: the 512 random states of the other benches, eight times.
const BATCH: usize = 8 * common::STATES;

struct Inputs {
    q: Vec<[f64; 7]>,
    qd: Vec<[f64; 7]>,
    u: Vec<[f64; 7]>,
}

/// The one-state function, the lanes, and the lanes on two threads, for one function.
fn sides<T: Copy + Send>(
    g: &mut BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    zero: T,
    one: impl Fn(usize) -> T,
    batch: impl Fn(&dyn BatchOf, &mut [T]) + Sync,
) {
    let mut out = vec![zero; BATCH];
    g.bench_function(format!("{name}/one_state"), |b| {
        b.iter(|| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = one(i);
            }
            black_box(&mut out);
        })
    });
    g.bench_function(format!("{name}/lanes"), |b| b.iter(|| batch(&Panda, black_box(&mut out))));
    g.bench_function(format!("{name}/lanes_2_threads"), |b| b.iter(|| batch(&Parallel(Panda), black_box(&mut out))));
    let engine = GenericRobot::<7>::new(models::panda()).unwrap();
    g.bench_function(format!("{name}/engine"), |b| b.iter(|| batch(&engine, black_box(&mut out))));
}

/// A `Batch<7>` as a trait object, so one closure serves every evaluator.
trait BatchOf: Batch<7> {}
impl<B: Batch<7>> BatchOf for B {}

fn all(c: &mut Criterion) {
    let s = common::states::<7>(&models::panda());
    let cycle = |v: &Vec<[f64; 7]>| v.iter().cycle().take(BATCH).copied().collect::<Vec<_>>();
    let x = Inputs { q: cycle(&s.q), qd: cycle(&s.qd), u: cycle(&s.u) };
    // two threads: this one (its block) and a worker, as a caller would run them
    rayon::ThreadPoolBuilder::new().num_threads(2).build_global().unwrap();
    let mut g = c.benchmark_group("batch_panda");
    g.throughput(Throughput::Elements(BATCH as u64));
    let (q, qd, u) = (&x.q, &x.qd, &x.u);
    let v = SVector::<f64, 7>::zeros();
    sides(&mut g, "rnea", v, |i| Panda::rnea(&q[i], &qd[i], &u[i]), |b, o| b.rnea_batch(q, qd, u, o).unwrap());
    sides(
        &mut g,
        "mass_matrix",
        SMatrix::<f64, 7, 7>::zeros(),
        |i| Panda::mass_matrix(&q[i]),
        |b, o| b.mass_matrix_batch(q, o).unwrap(),
    );
    sides(
        &mut g,
        "forward_dynamics",
        v,
        |i| Panda::forward_dynamics(&q[i], &qd[i], &u[i]),
        |b, o| b.forward_dynamics_batch(q, qd, u, o).unwrap(),
    );
    sides(
        &mut g,
        "jacobian",
        SMatrix::<f64, 6, 7>::zeros(),
        |i| Panda::jacobian(&q[i]),
        |b, o| b.jacobian_batch(q, o).unwrap(),
    );
    sides(&mut g, "fk", Transform::identity(), |i| Panda::fk(&q[i]), |b, o| b.fk_batch(q, o).unwrap());
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = all
}
criterion_main!(benches);
