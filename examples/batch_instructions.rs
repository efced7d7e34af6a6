//! Instructions per state of the Panda's batch paths, counted by callgrind
//! (repeatable where timings on a shared machine are not): each path over the
//! same 4096 states in a function of its own.
//!
//! ```sh
//! RUSTFLAGS="-C target-cpu=native" cargo build --release --example batch_instructions
//! valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.out target/release/examples/batch_instructions
//! callgrind_annotate --inclusive=yes /tmp/cg.out | grep batch_instructions::
//! ```
//! (inclusive instructions of each `batch_instructions::*` function, divided by 4096).

use articulate::robots::Panda;
use articulate::runtime::batch::Batch;
use nalgebra::{SMatrix, SVector};
use std::hint::black_box;

const STATES: usize = 4096;

macro_rules! paths {
    ($($one:ident, $lanes:ident: |$q:ident, $qd:ident, $u:ident, $i:ident| $call:expr, $batch:ident($($arg:ident),*) -> $t:ty;)*) => {
        $(
            #[inline(never)]
            fn $one($q: &[[f64; 7]], $qd: &[[f64; 7]], $u: &[[f64; 7]], out: &mut [$t]) {
                let _ = ($qd, $u);
                for ($i, o) in out.iter_mut().enumerate() {
                    *o = $call;
                }
            }
            #[inline(never)]
            fn $lanes($q: &[[f64; 7]], $qd: &[[f64; 7]], $u: &[[f64; 7]], out: &mut [$t]) {
                let _ = ($q, $qd, $u);
                Panda.$batch($($arg,)* out).unwrap();
            }
        )*
        fn main() {
            let state = |k: usize| -> [f64; 7] { core::array::from_fn(|j| ((k * 7 + j) as f64 * 0.618).sin() * 2.0) };
            let (q, qd, u): (Vec<_>, Vec<_>, Vec<_>) = (0..STATES).map(|k| (state(k), state(k + STATES), state(k + 2 * STATES))).collect();
            $(
                let mut out = vec![<$t>::zeros(); STATES];
                $one(black_box(&q), &qd, &u, &mut out);
                let first = out[STATES - 1];
                $lanes(black_box(&q), &qd, &u, &mut out);
                assert_eq!(first, out[STATES - 1]);
            )*
        }
    };
}

paths! {
    rnea_one_state, rnea_lanes: |q, qd, u, i| Panda::rnea(&q[i], &qd[i], &u[i]), rnea_batch(q, qd, u) -> SVector<f64, 7>;
    mass_matrix_one_state, mass_matrix_lanes: |q, qd, u, i| Panda::mass_matrix(&q[i]), mass_matrix_batch(q) -> SMatrix<f64, 7, 7>;
    forward_dynamics_one_state, forward_dynamics_lanes: |q, qd, u, i| Panda::forward_dynamics(&q[i], &qd[i], &u[i]), forward_dynamics_batch(q, qd, u) -> SVector<f64, 7>;
    jacobian_one_state, jacobian_lanes: |q, qd, u, i| Panda::jacobian(&q[i]), jacobian_batch(q) -> SMatrix<f64, 6, 7>;
}
