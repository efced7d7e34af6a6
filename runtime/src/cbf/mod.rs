//! Control Lyapunov and control barrier functions for control-affine systems
//! `ẋ = f(x) + g(x) u`, taking the Lie derivatives `L_f V = ∇V f`, `L_g V = ∇V g`
//! (and the same for a barrier `h`) as numbers: the system model computes them.
//!
//! - [`sontag`]: Sontag's universal formula, a smooth stabilising feedback from a CLF.
//! - [`min_norm`]: the smallest input making `V̇ ≤ −γ V` (closed form).
//! - [`filter_one`] and [`SafetyFilter`]: the input nearest a nominal one that keeps
//!   `ḣ ≥ −α(h)`, in closed form for one barrier and as a QP for several.
//! - [`ClfCbfQp`]: the CLF-CBF QP (relaxed CLF, hard CBFs, input bounds) on the
//!   small solver, with a braking fallback when the hard constraints conflict.
//! - [`LieDerivatives`] (with `std`): `V`, `∇V`, `L_f V`, `L_g V` of a
//!   [`StateFunction`] along a [`ControlAffine`](crate::affine::ControlAffine)
//!   system, exact by dual numbers.
//! - [`DiscAhead`]: a disc obstacle for a unicycle, its barrier in closed form.
//! - [`BarrierCertificate`]: pairwise collision barriers for a team of
//!   single-integrator robots, one centralised QP.
//! - [`ArmAcceleration`] and [`SecondOrderBarrier`]: joint-limit and tip-obstacle
//!   barriers of relative degree two for a torque-controlled arm, as
//!   exponential CBFs affine in the torques.

mod arm;
mod barrier;
mod clf_cbf;
mod disc;
mod filter;
#[cfg(feature = "lie")]
mod lie;
mod min_norm;
mod sontag;
mod team;

pub use arm::{ArmAcceleration, SecondOrderBarrier, SingularMassMatrix};
pub use barrier::{Barrier, Lyapunov, SafeInput, TooManyBarriers};
pub use clf_cbf::ClfCbfQp;
pub use disc::DiscAhead;
pub use filter::{filter_one, SafetyFilter};
#[cfg(feature = "lie")]
pub use lie::{LieDerivatives, NotFinite, StateFunction};
pub use min_norm::min_norm;
pub use sontag::sontag;
pub use team::{BarrierCertificate, InvalidParameter};
