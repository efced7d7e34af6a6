//! Quadratic programs for control: a small allocation-free dual active-set
//! solver and, with `std`, the clarabel interior-point backend behind the same
//! problem and solution types.
//!
//! ```text
//! minimise ½ xᵀ H x + fᵀ x   subject to   A x ≤ b (or = b row by row),   lo ≤ x ≤ hi
//! ```
//!
//! ```
//! use articulate_runtime::qp::{ActiveSet, DualActiveSet, Qp, Status};
//! use nalgebra::{Matrix2, Vector2};
//! // the point of x + y ≥ 1 nearest to the origin
//! let qp = Qp::<f64, 2, 1>::new(Matrix2::identity(), Vector2::zeros()).inequality(0, Vector2::new(-1.0, -1.0), -1.0)?;
//! let solution = DualActiveSet::default().solve(&qp, ActiveSet::EMPTY);
//! assert_eq!(solution.status, Status::Solved);
//! assert!((solution.x - Vector2::new(0.5, 0.5)).norm() < 1e-12);
//! assert!((solution.multipliers[0] - 0.5).abs() < 1e-12);
//! // next tick: start from this active set
//! let again = DualActiveSet::default().solve(&qp, solution.active);
//! assert_eq!(again.iterations, 0);
//! # Ok::<(), articulate_runtime::qp::RowOutOfRange>(())
//! ```

mod active_set;
#[cfg(feature = "clarabel")]
mod clarabel;
mod dual;
mod factor;
mod problem;
mod solution;

/// Clarabel's settings, for [`ClarabelQp::new`].
#[cfg(feature = "clarabel")]
pub use ::clarabel::solver::DefaultSettings as ClarabelSettings;
/// Clarabel's error when it rejects its settings.
#[cfg(feature = "clarabel")]
pub use ::clarabel::solver::SolverError as ClarabelError;
pub use active_set::ActiveSet;
#[cfg(feature = "clarabel")]
pub use clarabel::ClarabelQp;
pub use dual::DualActiveSet;
pub use problem::{Qp, Row, RowOutOfRange};
pub use solution::{KktResiduals, Solution, Status};
