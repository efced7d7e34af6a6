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
//! axle being `l` behind `p`; with `l = 0` it is the barrier on the axle
//! (`runtime/tests/unicycle_clf_cbf.rs` runs both). For `u = (v, ω, …)`, `ṗ = v (cos θ, sin θ) + l ω (−sin θ, cos θ)`:
//!
//! ```text
//! L_f hₚ = 0,   L_g hₚ = 2 (p − o)ᵀ [(cos θ, sin θ), l (−sin θ, cos θ), 0, …]
//! ```

use super::Barrier;
#[cfg(feature = "lie")]
use super::StateFunction;
#[cfg(feature = "lie")]
use nalgebra::{convert, RealField};
use nalgebra::{ComplexField, SVector, Vector2, Vector3};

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

#[cfg(feature = "lie")]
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

    /// `hₚ` and its barrier `ḣₚ + γ hₚ ≥ 0` for a unicycle base at `pose = (x, y, θ)`
    /// whose first two of `U ≥ 2` inputs are `(v, ω)`: `L_g hₚ` as above, `α(hₚ) = γ hₚ`.
    pub fn barrier<const U: usize>(&self, pose: &Vector3<f64>, gamma: f64) -> (f64, Barrier<f64, U>) {
        const { assert!(U >= 2, "the base's inputs (v, ω) come first") };
        let (s, c) = ComplexField::sin_cos(pose.z);
        let d = pose.xy() + Vector2::new(c, s) * self.ahead - self.centre;
        let reach = self.radius + self.ahead;
        let h = d.norm_squared() - reach * reach;
        let mut lg_h = SVector::<f64, U>::zeros();
        lg_h[0] = 2.0 * d.dot(&Vector2::new(c, s));
        lg_h[1] = 2.0 * self.ahead * d.dot(&Vector2::new(-s, c));
        (h, Barrier { lf_h: 0.0, lg_h, alpha_h: gamma * h })
    }
}
