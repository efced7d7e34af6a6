//! Inverse kinematics: joint positions that put the tip at a target.
//!
//! - [`closed_form`]: analytical solvers (planar 2R and 3R, PUMA-type 6R
//!   with a spherical wrist), every solution.
//! - [`numerical`]: iterative solvers (Newton–Raphson, damped least squares,
//!   pseudoinverse with a null-space objective) with random restarts.
//! - [`redundancy`]: the velocity-level pieces a controller can call too:
//!   damped pseudoinverse, null-space projection, the two-task priority scheme,
//!   joint-limit and manipulability objectives.
//! - [`task`]: the targets (position, pose) and the pose error with the SO(3) log.
//! - [`limits`]: joint limits (projection, margins, random draws).
//! - [`random`]: a small seeded generator for restarts and tests.
//! - [`Error`]: bad arguments (non-finite input, inverted limits, bad options).

pub mod closed_form;
mod error;
pub mod limits;
pub mod numerical;
/// The seeded generator of restarts and test targets (from `articulate-model`).
pub mod random {
    pub use articulate_model::random::Xorshift64;
}
pub mod redundancy;
pub mod task;

pub use error::Error;
