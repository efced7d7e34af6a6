//! Two threads against one on the Panda's batches, measured side by side in
//! one process: for each function, rounds that time one thread (lanes), then
//! `Parallel` called from this thread (it takes one block, rayon's global pool
//! of two the other), then `Parallel` inside `pool.install` (one more thread
//! wake-up a batch), then two threads that each evaluate half the batch the
//! whole round and are joined once (no handoff: what the machine gives).
//! Each figure is the fastest round, microseconds per batch of 4096 states,
//! or of the number given (4 096 000 / STATES batches a round, at least one).
//!
//! ```sh
//! RUSTFLAGS="-C target-cpu=native" cargo run --release --example batch_threads -- [STATES]
//! ```

use articulate::robots::Panda;
use articulate::runtime::batch::{Batch, Parallel};
use nalgebra::{SMatrix, SVector};
use std::hint::black_box;
use std::time::Instant;

const ROUNDS: usize = 15;
/// States a round evaluates in each of the four ways: 1000 batches of 4096.
const PER_ROUND: usize = 4_096_000;

/// Microseconds a batch, the round's mean over `batches`.
fn time(batches: usize, mut batch: impl FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..batches {
        batch();
    }
    t.elapsed().as_secs_f64() / batches as f64 * 1e6
}

/// The four ways over `ROUNDS` rounds for `f(robot, states a..b, out)`.
fn compare<T: Copy + Send>(
    states: usize,
    name: &str,
    zero: T,
    pool: &rayon::ThreadPool,
    f: impl Fn(&dyn Batch<7>, usize, usize, &mut [T]) + Sync,
) {
    let batches = (PER_ROUND / states).max(1);
    let mut out = vec![zero; states];
    let mut best = [f64::INFINITY; 4];
    for _ in 0..ROUNDS {
        let times = [
            time(batches, || f(&Panda, 0, states, black_box(&mut out))),
            time(batches, || f(&Parallel(Panda), 0, states, black_box(&mut out))),
            time(batches, || pool.install(|| f(&Parallel(Panda), 0, states, black_box(&mut out)))),
            {
                let (first, second) = out.split_at_mut(states / 2);
                let t = Instant::now();
                std::thread::scope(|s| {
                    s.spawn(|| (0..batches).for_each(|_| f(&Panda, 0, states / 2, black_box(&mut *first))));
                    (0..batches).for_each(|_| f(&Panda, states / 2, states, black_box(&mut *second)));
                });
                t.elapsed().as_secs_f64() / batches as f64 * 1e6
            },
        ];
        for (b, t) in best.iter_mut().zip(times) {
            *b = b.min(t);
        }
    }
    let [one, direct, install, independent] = best;
    println!(
        "{name:<17} {one:8.1} {direct:8.1} {:5.2}× {install:8.1} {:5.2}× {independent:8.1} {:5.2}×",
        one / direct,
        one / install,
        one / independent
    );
}

fn main() {
    let states: usize = match std::env::args().nth(1).map(|s| s.parse::<usize>()) {
        None => 4096,
        Some(Ok(n)) if n >= 2 => n,
        _ => {
            eprintln!("usage: batch_threads [STATES], STATES a number of states, at least 2");
            std::process::exit(2);
        }
    };
    let state = |k: usize| -> [f64; 7] { core::array::from_fn(|j| ((k * 7 + j) as f64 * 0.618).sin() * 2.0) };
    let (q, qd): (Vec<_>, Vec<_>) = (0..states).map(|k| (state(k), state(k + states))).unzip();
    let u: Vec<_> = (0..states).map(|k| state(k + 2 * states)).collect();
    rayon::ThreadPoolBuilder::new().num_threads(2).build_global().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    println!("{states} states a batch");
    println!("µs per batch      one thread | Parallel from here | in pool.install | two halves, no handoff");
    let v = SVector::<f64, 7>::zeros();
    compare(states, "rnea", v, &pool, |r, a, b, o| r.rnea_batch(&q[a..b], &qd[a..b], &u[a..b], o).unwrap());
    compare(states, "mass_matrix", SMatrix::<f64, 7, 7>::zeros(), &pool, |r, a, b, o| {
        r.mass_matrix_batch(&q[a..b], o).unwrap()
    });
    compare(states, "forward_dynamics", v, &pool, |r, a, b, o| {
        r.forward_dynamics_batch(&q[a..b], &qd[a..b], &u[a..b], o).unwrap()
    });
    compare(states, "jacobian", SMatrix::<f64, 6, 7>::zeros(), &pool, |r, a, b, o| {
        r.jacobian_batch(&q[a..b], o).unwrap()
    });
}
