//! An arm on a unicycle (differential-drive) base, velocity-controlled as one
//! system: inputs `u = (v, ω, q̇₁, …, q̇_N)`, base pose `(x, y, θ)`.
//!
//! The arm's base frame sits at `m` in the mobile base's frame (no rotation),
//! so with `R = Rz(θ)` the tip in the world is
//!
//! ```text
//! p = (x, y, 0) + R (m + p_arm(q))
//! ṗ = v (cos θ, sin θ, 0) + ω ẑ × R (m + p_arm(q)) + R Jᵥ(q) q̇  =  J_wb u
//! ```
//!
//! the whole-body Jacobian `J_wb = [(cos θ, sin θ, 0), ẑ × R (m + p_arm), R Jᵥ]`
//! (3 × (N + 2)), for one QP over base and arm.

use crate::Robot;
use nalgebra::{Rotation3, SMatrix, Vector3};

/// An arm `R` with `N` joints mounted at `mount` on a unicycle base; `U = N + 2` inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct MobileManipulator<R, const N: usize, const U: usize> {
    /// The arm.
    pub arm: R,
    /// The arm's base origin `m` in the mobile base's frame.
    pub mount: Vector3<f64>,
}

impl<R: Robot<N, Scalar = f64>, const N: usize, const U: usize> MobileManipulator<R, N, U> {
    /// The arm `arm` with its base frame at `mount` on the mobile base.
    pub fn new(arm: R, mount: Vector3<f64>) -> Self {
        const { assert!(U == N + 2, "the inputs are (v, ω) and the N joint rates") };
        Self { arm, mount }
    }

    /// The arm's tip relative to the base axle, in the world's orientation: `R (m + p_arm(q))`.
    fn reach(&self, heading: f64, q: &[f64; N]) -> Vector3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), heading) * (self.mount + self.arm.fk(q).trans)
    }

    /// The tip in the world, `p = (x, y, 0) + R (m + p_arm(q))`, the base at `pose = (x, y, θ)`.
    pub fn tip(&self, pose: &Vector3<f64>, q: &[f64; N]) -> Vector3<f64> {
        Vector3::new(pose.x, pose.y, 0.0) + self.reach(pose.z, q)
    }

    /// The whole-body Jacobian `J_wb` of the tip, `ṗ = J_wb (v, ω, q̇)`.
    pub fn jacobian(&self, pose: &Vector3<f64>, q: &[f64; N]) -> SMatrix<f64, 3, U> {
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), pose.z);
        let mut j = SMatrix::<f64, 3, U>::zeros();
        j.set_column(0, &(rotation * Vector3::x()));
        j.set_column(1, &Vector3::z().cross(&self.reach(pose.z, q)));
        let arm = rotation * self.arm.jacobian(q).fixed_rows::<3>(0);
        j.fixed_columns_mut::<N>(2).copy_from(&arm);
        j
    }
}
