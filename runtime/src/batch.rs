//! Many states per call: the [`Batch`] functions evaluate a slice of states
//! into a preallocated slice of results, allocation-free. A robot compiled
//! with `robot!(.., lanes = 4)` evaluates them [`LANES`] at a time in SIMD
//! lanes ([`Lanes`]); the generic engine ([`GenericRobot`](crate::GenericRobot))
//! one at a time; `Parallel` (feature `rayon`) splits a batch over threads.
//!
//! States are arrays of structures: state `i` is `q[i]`, `qd[i]`, … (each a
//! `[f64; N]`, in joint order), as a caller fills them, and result `i` is
//! `out[i]`, of the one-state function's type. The lane functions gather a
//! group of four states into lanes themselves (a few loads per joint, against
//! the hundreds of operations of each function).

use crate::spatial::Transform;
use nalgebra::{SMatrix, SVector};

/// States per lane-parallel call: the four `f64` lanes of an AVX register.
pub const LANES: usize = 4;

/// A batch whose slices do not hold one entry per state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LengthMismatch {
    /// The slice that differs (`qd`, `out`, …).
    pub what: &'static str,
    /// The number of states (the length of `q`).
    pub states: usize,
    /// Its length.
    pub got: usize,
}

impl core::fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let (what, states, got) = (self.what, self.states, self.got);
        write!(f, "`{what}` holds {got} entries, but `q` holds {states} states: one entry per state")
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LengthMismatch {}

/// Four states at once, state `l` in lane `l`, result `l` stored in
/// `out[l]`: what `robot!(.., lanes = 4)` implements (each method is the
/// type's `*_lanes` function).
pub trait Lanes<const N: usize> {
    /// Pose of the tip frame, per state.
    fn fk_lanes(&self, q: &[[f64; N]; LANES], out: &mut [Transform<f64>; LANES]);
    /// Geometric Jacobian of the tip, per state.
    fn jacobian_lanes(&self, q: &[[f64; N]; LANES], out: &mut [SMatrix<f64, 6, N>; LANES]);
    /// The mass matrix `M(q)`, per state.
    fn mass_matrix_lanes(&self, q: &[[f64; N]; LANES], out: &mut [SMatrix<f64, N, N>; LANES]);
    /// Inverse dynamics `τ = M q̈ + C q̇ + g`, per state.
    fn rnea_lanes(
        &self,
        q: &[[f64; N]; LANES],
        qd: &[[f64; N]; LANES],
        qdd: &[[f64; N]; LANES],
        out: &mut [SVector<f64, N>; LANES],
    );
    /// Gravity torques `g(q)`, per state.
    fn gravity_lanes(&self, q: &[[f64; N]; LANES], out: &mut [SVector<f64, N>; LANES]);
    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`, per state.
    fn forward_dynamics_lanes(
        &self,
        q: &[[f64; N]; LANES],
        qd: &[[f64; N]; LANES],
        tau: &[[f64; N]; LANES],
        out: &mut [SVector<f64, N>; LANES],
    );
}

/// Each function over a slice of states: `out[i]` is the one-state function
/// at state `i`; a [`LengthMismatch`] unless every slice holds one entry per
/// state (then nothing is written).
pub trait Batch<const N: usize> {
    /// Poses of the tip frame.
    fn fk_batch(&self, q: &[[f64; N]], out: &mut [Transform<f64>]) -> Result<(), LengthMismatch>;
    /// Geometric Jacobians of the tip.
    fn jacobian_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, 6, N>]) -> Result<(), LengthMismatch>;
    /// Mass matrices `M(q)`.
    fn mass_matrix_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, N, N>]) -> Result<(), LengthMismatch>;
    /// Inverse dynamics `τ = M q̈ + C q̇ + g`.
    fn rnea_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        qdd: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch>;
    /// Gravity torques `g(q)`.
    fn gravity_batch(&self, q: &[[f64; N]], out: &mut [SVector<f64, N>]) -> Result<(), LengthMismatch>;
    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`.
    fn forward_dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        tau: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch>;
}

/// The arguments of a batch, each named for its error.
type Args<'a, const N: usize, const K: usize> = [(&'static str, &'a [[f64; N]]); K];

/// A [`LengthMismatch`] unless every argument and `out` (of `len`) hold as many entries as `q`.
fn check<const N: usize, const K: usize>(args: &Args<N, K>, len: usize) -> Result<(), LengthMismatch> {
    let states = args[0].1.len();
    let lengths = args.iter().map(|(what, a)| (*what, a.len())).chain([("out", len)]);
    match lengths.into_iter().find(|(_, got)| *got != states) {
        Some((what, got)) => Err(LengthMismatch { what, states, got }),
        None => Ok(()),
    }
}

/// `f(states i … i + 3, out[i … i + 3])` in groups of [`LANES`], each whole
/// group stored straight into `out`; the last, partial group padded with
/// copies of its first state, evaluated into a temporary and its states'
/// results copied (the padding's dropped).
fn in_lanes<const N: usize, const K: usize, R: Copy>(
    args: Args<N, K>,
    out: &mut [R],
    f: impl Fn([&[[f64; N]; LANES]; K], &mut [R; LANES]),
) -> Result<(), LengthMismatch> {
    check(&args, out.len())?;
    let start = out.len() / LANES * LANES;
    let (groups, rest) = out.as_chunks_mut::<LANES>();
    for (g, o) in groups.iter_mut().enumerate() {
        f(args.map(|(_, a)| &a.as_chunks::<LANES>().0[g]), o);
    }
    if let Some(&first) = rest.first() {
        let padded = args.map(|(_, a)| core::array::from_fn(|l| a[start + if start + l < a.len() { l } else { 0 }]));
        let mut r = [first; LANES];
        f(core::array::from_fn(|k| &padded[k]), &mut r);
        rest.copy_from_slice(&r[..rest.len()]);
    }
    Ok(())
}

impl<const N: usize, L: Lanes<N>> Batch<N> for L {
    fn fk_batch(&self, q: &[[f64; N]], out: &mut [Transform<f64>]) -> Result<(), LengthMismatch> {
        in_lanes([("q", q)], out, |[q], o| self.fk_lanes(q, o))
    }
    fn jacobian_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, 6, N>]) -> Result<(), LengthMismatch> {
        in_lanes([("q", q)], out, |[q], o| self.jacobian_lanes(q, o))
    }
    fn mass_matrix_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, N, N>]) -> Result<(), LengthMismatch> {
        in_lanes([("q", q)], out, |[q], o| self.mass_matrix_lanes(q, o))
    }
    fn rnea_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        qdd: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch> {
        in_lanes([("q", q), ("qd", qd), ("qdd", qdd)], out, |[q, qd, qdd], o| self.rnea_lanes(q, qd, qdd, o))
    }
    fn gravity_batch(&self, q: &[[f64; N]], out: &mut [SVector<f64, N>]) -> Result<(), LengthMismatch> {
        in_lanes([("q", q)], out, |[q], o| self.gravity_lanes(q, o))
    }
    fn forward_dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        tau: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch> {
        in_lanes([("q", q), ("qd", qd), ("tau", tau)], out, |[q, qd, tau], o| {
            self.forward_dynamics_lanes(q, qd, tau, o)
        })
    }
}

/// `out[i] = f(state i)`, one state at a time.
#[cfg(feature = "std")]
fn each<const N: usize, const K: usize, R>(
    args: Args<N, K>,
    out: &mut [R],
    mut f: impl FnMut([&[f64; N]; K]) -> R,
) -> Result<(), LengthMismatch> {
    check(&args, out.len())?;
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(args.map(|(_, a)| &a[i]));
    }
    Ok(())
}

/// The engine, one state at a time on its scratch.
#[cfg(feature = "std")]
impl<const N: usize> Batch<N> for crate::GenericRobot<N> {
    fn fk_batch(&self, q: &[[f64; N]], out: &mut [Transform<f64>]) -> Result<(), LengthMismatch> {
        each([("q", q)], out, |[q]| crate::Robot::fk(self, q))
    }
    fn jacobian_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, 6, N>]) -> Result<(), LengthMismatch> {
        each([("q", q)], out, |[q]| crate::Robot::jacobian(self, q))
    }
    fn mass_matrix_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, N, N>]) -> Result<(), LengthMismatch> {
        each([("q", q)], out, |[q]| crate::Robot::mass_matrix(self, q))
    }
    fn rnea_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        qdd: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch> {
        each([("q", q), ("qd", qd), ("qdd", qdd)], out, |[q, qd, qdd]| crate::Robot::rnea(self, q, qd, qdd))
    }
    fn gravity_batch(&self, q: &[[f64; N]], out: &mut [SVector<f64, N>]) -> Result<(), LengthMismatch> {
        each([("q", q)], out, |[q]| crate::Robot::gravity(self, q))
    }
    fn forward_dynamics_batch(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        tau: &[[f64; N]],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch> {
        each([("q", q), ("qd", qd), ("tau", tau)], out, |[q, qd, tau]| crate::Robot::forward_dynamics(self, q, qd, tau))
    }
}

#[cfg(feature = "rayon")]
pub use parallel::Parallel;

#[cfg(feature = "rayon")]
mod parallel {
    use super::*;

    /// A batch split over rayon's threads (`rayon::current_num_threads()`;
    /// inside `ThreadPool::install`, that pool's): one contiguous block of
    /// states per thread, a multiple of [`LANES`] long. The calling thread
    /// evaluates the first block itself while the pool takes the others, each
    /// with a clone of the robot made on the calling thread (a generated
    /// robot's clone is free; a `GenericRobot`'s copies its model and scratch:
    /// once per thread and batch, never per state).
    #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
    pub struct Parallel<R>(pub R);

    impl<R: Clone + Send> Parallel<R> {
        /// `f` on each thread's block of the states and of `out`.
        fn split<const N: usize, const K: usize, T: Send>(
            &self,
            args: Args<N, K>,
            out: &mut [T],
            f: impl Fn(&R, [&[[f64; N]]; K], &mut [T]) -> Result<(), LengthMismatch> + Sync,
        ) -> Result<(), LengthMismatch> {
            check(&args, out.len())?;
            let block = out.len().div_ceil(rayon::current_num_threads()).next_multiple_of(LANES).max(LANES);
            let states = |start: usize, len: usize| args.map(|(_, a)| &a[start..start + len]);
            let (first, rest) = out.split_at_mut(block.min(out.len()));
            let f = &f;
            rayon::in_place_scope(|s| {
                for (b, o) in rest.chunks_mut(block).enumerate() {
                    let robot = self.0.clone();
                    // every block's slices are as long as its `out`: `f` cannot fail there
                    s.spawn(move |_| {
                        let _ = f(&robot, states((b + 1) * block, o.len()), o);
                    });
                }
                f(&self.0, states(0, first.len()), first)
            })
        }
    }

    impl<const N: usize, R: Batch<N> + Clone + Send> Batch<N> for Parallel<R> {
        fn fk_batch(&self, q: &[[f64; N]], out: &mut [Transform<f64>]) -> Result<(), LengthMismatch> {
            self.split([("q", q)], out, |r, [q], o| r.fk_batch(q, o))
        }
        fn jacobian_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, 6, N>]) -> Result<(), LengthMismatch> {
            self.split([("q", q)], out, |r, [q], o| r.jacobian_batch(q, o))
        }
        fn mass_matrix_batch(&self, q: &[[f64; N]], out: &mut [SMatrix<f64, N, N>]) -> Result<(), LengthMismatch> {
            self.split([("q", q)], out, |r, [q], o| r.mass_matrix_batch(q, o))
        }
        fn rnea_batch(
            &self,
            q: &[[f64; N]],
            qd: &[[f64; N]],
            qdd: &[[f64; N]],
            out: &mut [SVector<f64, N>],
        ) -> Result<(), LengthMismatch> {
            self.split([("q", q), ("qd", qd), ("qdd", qdd)], out, |r, [q, qd, qdd], o| r.rnea_batch(q, qd, qdd, o))
        }
        fn gravity_batch(&self, q: &[[f64; N]], out: &mut [SVector<f64, N>]) -> Result<(), LengthMismatch> {
            self.split([("q", q)], out, |r, [q], o| r.gravity_batch(q, o))
        }
        fn forward_dynamics_batch(
            &self,
            q: &[[f64; N]],
            qd: &[[f64; N]],
            tau: &[[f64; N]],
            out: &mut [SVector<f64, N>],
        ) -> Result<(), LengthMismatch> {
            self.split([("q", q), ("qd", qd), ("tau", tau)], out, |r, [q, qd, tau], o| {
                r.forward_dynamics_batch(q, qd, tau, o)
            })
        }
    }
}
