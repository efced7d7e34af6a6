//! What the side-by-side benches share: the random states (the same seed and
//! order of draws in every bench, so every bench times the same inputs) and the
//! timing loop that cycles through them.

use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::Model;
use criterion::{measurement::WallTime, BenchmarkGroup};
use std::hint::black_box;

pub const STATES: usize = 512;

pub struct States<const N: usize> {
    pub q: Vec<[f64; N]>,
    pub qd: Vec<[f64; N]>,
    pub u: Vec<[f64; N]>,
}

pub fn states<const N: usize>(model: &Model) -> States<N> {
    let mut rng = Xorshift64::new(0x9E3779B97F4A7C15);
    let mut draw = |lo: f64, hi: f64| rng.range(lo, hi);
    let v =
        |f: &mut dyn FnMut(usize) -> f64| (0..STATES).map(|_| core::array::from_fn(&mut *f)).collect::<Vec<[f64; N]>>();
    let q = v(&mut |i| {
        let l = model.joints[i].limits.map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| (l.lower, l.upper));
        draw(l.0, l.1)
    });
    let qd = v(&mut |_| draw(-2.0, 2.0));
    let u = v(&mut |_| draw(-2.0, 2.0));
    States { q, qd, u }
}

/// Benchmarks `f` over the states, cycling.
pub fn bench<const N: usize, R>(
    g: &mut BenchmarkGroup<WallTime>,
    id: &str,
    s: &States<N>,
    mut f: impl FnMut(&[f64; N], &[f64; N], &[f64; N]) -> R,
) {
    let mut k = 0;
    g.bench_function(id, |b| {
        // One black_box on the result: returning it to `iter`, which black-boxes it
        // again, would copy a by-value matrix through memory twice (+26 ns for the
        // Panda's 6×7 Jacobian), a cost no caller pays.
        b.iter(|| {
            k = (k + 1) % STATES;
            black_box(f(black_box(&s.q[k]), black_box(&s.qd[k]), black_box(&s.u[k])));
        })
    });
}
