//! A disc obstacle for a unicycle `(x, y, θ)`, kept clear through the point
//! `p = (x, y) + l (cos θ, sin θ)` ahead of the axle:
//!
//! ```text
//! hₚ(x) = ‖p − o‖² − (r + l)²
//! ```
//!
//! A barrier on the axle `(x, y)` alone has `L_g h = (·, 0)`: it can brake,
//! never steer, and the unicycle stops in front of the obstacle. Through `p`
//! the turn rate enters `L_g hₚ`. `hₚ ≥ 0` implies `‖(x, y) − o‖ ≥ r`, the
//! axle being `l` behind `p`. With `l = 0` it is the barrier on the axle
//! (`runtime/tests/unicycle_clf_cbf.rs` runs both).

use super::StateFunction;
use nalgebra::{convert, RealField, SVector, Vector2, Vector3};

/// A disc of centre `o` and radius `r` seen from the point `l` ahead of a unicycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscAhead {
    /// `o`
    pub centre: Vector2<f64>,
    /// `r`
    pub radius: f64,
    /// `l`
    pub ahead: f64,
}

impl StateFunction<3> for DiscAhead {
    /// `hₚ = ‖p − o‖² − (r + l)²`
    fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
        let (s, c) = x[2].sin_cos();
        let p = x.xy() + Vector2::new(c, s) * convert::<f64, T>(self.ahead);
        (p - self.centre.map(convert::<f64, T>)).norm_squared() - convert((self.radius + self.ahead).powi(2))
    }
}

impl DiscAhead {
    /// The axle's clearance `‖(x, y) − o‖² − r²` (non-negative outside the disc).
    pub fn clearance(&self, pose: &Vector3<f64>) -> f64 {
        (pose.xy() - self.centre).norm_squared() - self.radius * self.radius
    }
}
