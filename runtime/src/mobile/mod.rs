//! Wheeled mobile robots: kinematic models as [`ControlAffine`](crate::affine::ControlAffine)
//! systems, their non-holonomic constraints, steering and flatness.
//!
//! The models are driftless, `ẋ = G(x) u`, with fewer inputs than states: the
//! wheels roll without slipping sideways, a Pfaffian constraint `A(x) ẋ = 0`
//! ([`Nonholonomic`]) that is not integrable. They are nonetheless
//! controllable (Chow: the brackets of the input fields span the state space,
//! [`crate::affine::lie`]), but Brockett's condition fails: the image of
//! `(x, u) ↦ G(x) u` near the origin misses the sideways velocities, so **no
//! continuous time-invariant state feedback stabilises a pose**. Hence the
//! steering is open-loop ([`steering`]: piecewise-constant primitives,
//! sinusoids, a parallel park), tracking works on a moving reference
//! ([`flatness`]: the flat output, feedback on a trajectory whose speed does not
//! vanish, or a look-ahead point), and pose stabilisation is discontinuous or
//! time-varying ([`stabilise`]).
//!
//! Poses are `(x, y, θ)` in the world frame, `θ` the heading from the x axis
//! (counter-clockwise); `v` is the forward speed (negative when reversing),
//! `ω = θ̇`.

mod bicycle;
mod diff_drive;
pub mod flatness;
mod manipulator;
pub mod stabilise;
#[cfg(feature = "std")]
pub mod steering;
mod unicycle;

pub use bicycle::Bicycle;
pub use diff_drive::DiffDrive;
pub use manipulator::{MobileManipulator, Reach, Sphere, WholeBodyReach};
pub use unicycle::Unicycle;

use core::fmt;
use nalgebra::{RealField, SMatrix, SVector, Vector3};

/// Pfaffian velocity constraints `A(x) ẋ = 0` with `NC` rows (no side slip).
pub trait Nonholonomic<const NX: usize, const NC: usize> {
    /// The constraint matrix `A(x)`.
    fn constraint_matrix<T: RealField + Copy>(&self, x: &SVector<T, NX>) -> SMatrix<T, NC, NX>;

    /// The residual `A(x) ẋ`: zero for every admissible velocity.
    fn constraint_residual<T: RealField + Copy>(&self, x: &SVector<T, NX>, xdot: &SVector<T, NX>) -> SVector<T, NC> {
        self.constraint_matrix(x) * xdot
    }
}

/// What a mobile-robot function refused.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter or argument outside its domain.
    Parameter {
        /// Its name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The flat output's speed vanishes (below the given threshold): the
    /// heading and turn rate are undefined there.
    ZeroSpeed {
        /// The speed found.
        speed: f64,
        /// The smallest speed accepted.
        threshold: f64,
    },
    /// A request beyond what the vehicle can do in one manoeuvre.
    Unreachable {
        /// What was asked.
        what: &'static str,
        /// The amount asked.
        requested: f64,
        /// The largest amount possible.
        limit: f64,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter { name, value, expected } => write!(f, "{name} is {value}: it must be {expected}"),
            Error::ZeroSpeed { speed, threshold } => write!(
                f,
                "the speed {speed} is below {threshold}: heading and turn rate are undefined where the flat \
                 output stops"
            ),
            Error::Unreachable { what, requested, limit } => {
                write!(f, "{what} of {requested} is beyond the limit {limit}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

/// `Err` unless `value` is finite and positive.
fn positive(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::Parameter { name, value, expected: "finite and positive" })
    }
}

/// `Err` unless every coordinate is finite.
fn finite<T: RealField + Copy, const N: usize>(name: &'static str, x: &SVector<T, N>) -> Result<(), Error> {
    match x.iter().map(|v| to_f64(*v)).find(|v| !v.is_finite()) {
        Some(value) => Err(Error::Parameter { name, value, expected: "finite in every coordinate" }),
        None => Ok(()),
    }
}

/// Chained-form coordinates of a unicycle pose: `z = (θ, x cos θ + y sin θ, x sin θ − y cos θ)`,
/// in which `ż₁ = w₁`, `ż₂ = w₂`, `ż₃ = z₂ w₁` with `ω = w₁`, `v = w₂ + z₃ w₁`.
fn chained<T: RealField + Copy>(pose: &Vector3<T>) -> Vector3<T> {
    let (s, c) = pose[2].sin_cos();
    Vector3::new(pose[2], pose[0] * c + pose[1] * s, pose[0] * s - pose[1] * c)
}

fn to_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests;
