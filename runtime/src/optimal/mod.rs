//! Optimal control on the discrete-time dynamics `x⁺ = f(x, u)`: the
//! linearisation `A = ∂f/∂x`, `B = ∂f/∂u` of the simulator's steps
//! ([`Discretised`], over any robot with [`Derivatives`](crate::Derivatives)),
//! the infinite-horizon LQR about an equilibrium ([`lqr`]), and iLQR with box
//! limits on `u` over a finite horizon ([`ilqr`]).
//!
//! A robot's state is `x = (q, q̇)`, of size `S = 2N`, and its control the torque
//! `u = τ`, held over the step. Stable Rust cannot write `2 * N` as a const
//! generic argument, so the state's size is a second parameter `S`, checked
//! `S = 2N` at compile time wherever a robot's state is split into `q` and `q̇`.
//! The optimisers only see [`Dynamics`]: any system of state size `NX` and
//! control size `NU`.

mod bounds;
mod box_qp;
mod cost;
#[cfg(feature = "std")]
pub mod ilqr;
mod linearise;
pub mod lqr;

pub use bounds::Bounds;
pub use cost::{QuadraticCost, RunningCost, RunningExpansion, StateCost, TerminalCost, TipPoseCost};
pub use linearise::{joint_state, state, Discretised, Linearisation};

use crate::sim;
use core::fmt;
use nalgebra::{RealField, SMatrix, SVector};

/// Why a linearisation, a Riccati solve or an optimisation failed.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// `name` is `value`, which breaks `requirement`.
    Parameter {
        /// The argument's name.
        name: &'static str,
        /// The offending value (the first one, for a vector or a matrix).
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// A step of the simulation failed (it diverged, or the mass matrix is singular).
    Step(sim::Error),
    /// The linearisation at a state is not finite.
    NonFinite,
    /// `what` is not positive definite.
    NotPositiveDefinite {
        /// The matrix (`R`, `R + BᵀPB`, ...).
        what: &'static str,
    },
    /// The Riccati equation's solution leaves a relative residual `residual` after
    /// `iterations` doublings: `(A, B)` is not stabilisable, or `(A, Q)` not detectable.
    Riccati {
        /// `‖P − (Q + AᵀPA − AᵀPB K)‖ / ‖P‖`.
        residual: f64,
        /// The doublings run.
        iterations: usize,
    },
    /// `(x, u)` is not an equilibrium: `‖f(x, u) − x‖ = drift`.
    NotAnEquilibrium {
        /// `‖f(x, u) − x‖`.
        drift: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter { name, value, requirement } => write!(f, "{name} is {value}: it must be {requirement}"),
            Error::Step(e) => write!(f, "a step of the dynamics failed: {e}"),
            Error::NonFinite => write!(f, "the linearisation is not finite"),
            Error::NotPositiveDefinite { what } => write!(f, "{what} is not positive definite"),
            Error::Riccati { residual, iterations } => write!(
                f,
                "the Riccati equation has no stabilising solution (relative residual {residual} after {iterations} \
                 doublings): is (A, B) stabilisable?"
            ),
            Error::NotAnEquilibrium { drift } => write!(f, "not an equilibrium: ‖f(x, u) − x‖ = {drift}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

impl From<sim::Error> for Error {
    fn from(e: sim::Error) -> Self {
        Error::Step(e)
    }
}

/// A discrete-time system `x⁺ = f(x, u)` with its linearisation.
pub trait Dynamics<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// One step, `x⁺ = f(x, u)`; `Err` when it fails (a simulation that diverges).
    fn step(&self, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, Error>;

    /// `f(x, u)`, `A = ∂f/∂x` and `B = ∂f/∂u` at `(x, u)`.
    fn linearise(&self, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<Linearisation<T, NX, NU>, Error>;

    /// The second derivatives of `pᵀ f(x, u)` at `(x, u)`, what DDP adds to iLQR's
    /// expansion. The default differentiates the exact first derivatives
    /// `(Aᵀp, Bᵀp)` by central differences (`2 (NX + NU)` linearisations, steps
    /// `ε^⅓ (1 + |zⱼ|)`: truncation and rounding both `~ε^⅔ ≈ 4·10⁻¹¹` relative in `f64`);
    /// override it with exact ones when you have them.
    fn curvature(
        &self,
        x: &SVector<T, NX>,
        u: &SVector<T, NU>,
        p: &SVector<T, NX>,
    ) -> Result<Curvature<T, NX, NU>, Error> {
        let half: T = nalgebra::convert(0.5);
        let step = |z: T| T::default_epsilon().cbrt() * (T::one() + z.abs());
        let gradients = |x: &SVector<T, NX>, u: &SVector<T, NU>| {
            self.linearise(x, u).map(|l| (l.a.transpose() * p, l.b.transpose() * p))
        };
        let mut c = Curvature::<T, NX, NU> { xx: SMatrix::zeros(), ux: SMatrix::zeros(), uu: SMatrix::zeros() };
        for j in 0..NX {
            let (mut plus, mut minus, h) = (*x, *x, step(x[j]));
            (plus[j], minus[j]) = (x[j] + h, x[j] - h);
            let ((ax_plus, au_plus), (ax_minus, au_minus)) = (gradients(&plus, u)?, gradients(&minus, u)?);
            let width = plus[j] - minus[j];
            c.xx.set_column(j, &((ax_plus - ax_minus) / width));
            c.ux.set_column(j, &((au_plus - au_minus) / width));
        }
        for j in 0..NU {
            let (mut plus, mut minus, h) = (*u, *u, step(u[j]));
            (plus[j], minus[j]) = (u[j] + h, u[j] - h);
            let ((ax_plus, au_plus), (ax_minus, au_minus)) = (gradients(x, &plus)?, gradients(x, &minus)?);
            let width = plus[j] - minus[j];
            c.uu.set_column(j, &((au_plus - au_minus) / width));
            // ∂(Aᵀp)/∂u is (∂(Bᵀp)/∂x)ᵀ: the two estimates of ux averaged
            let xu = (ax_plus - ax_minus) / width;
            for i in 0..NX {
                c.ux[(j, i)] = (c.ux[(j, i)] + xu[i]) * half;
            }
        }
        c.xx = (c.xx + c.xx.transpose()) * half;
        c.uu = (c.uu + c.uu.transpose()) * half;
        Ok(c)
    }
}

/// The Hessian of `pᵀ f(x, u)` for a covector `p` on the next state: its blocks
/// `∂²/∂x²`, `∂²/∂u∂x` and `∂²/∂u²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curvature<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// `Σᵢ pᵢ ∂²fᵢ/∂x²`.
    pub xx: SMatrix<T, NX, NX>,
    /// `Σᵢ pᵢ ∂²fᵢ/∂u∂x`.
    pub ux: SMatrix<T, NU, NX>,
    /// `Σᵢ pᵢ ∂²fᵢ/∂u²`.
    pub uu: SMatrix<T, NU, NU>,
}

fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// `Err` naming `name` unless every entry of `values` is finite.
fn check_finite<'a, T: RealField + Copy + 'a>(
    name: &'static str,
    values: impl IntoIterator<Item = &'a T>,
) -> Result<(), Error> {
    match values.into_iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::Parameter { name, value: to_f64(*v), requirement: "finite" }),
        None => Ok(()),
    }
}
