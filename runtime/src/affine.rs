//! Control-affine systems `ẋ = f(x) + Σᵢ gᵢ(x) uᵢ = f(x) + G(x) u`.
//!
//! The drift `f` and the input vector fields `gᵢ` (the columns of `G`) are
//! evaluated at a state over any scalar `T: RealField + Copy`: `f64` and
//! `f32` for simulation and control, and dual numbers for exact derivatives of
//! the fields (the Lie brackets of [`lie`]). Model constants are `f64` and enter
//! through [`nalgebra::convert`].
//!
//! ```
//! use articulate_runtime::affine::{rk4_step, ControlAffine};
//! use articulate_runtime::mobile::Unicycle;
//! use nalgebra::{Vector2, Vector3};
//!
//! // drive at 1 m/s while turning at 1 rad/s for π/2 s: a quarter circle of radius 1
//! let (mut x, dt) = (Vector3::new(0.0, 0.0, 0.0), 1e-3);
//! for k in 0..1571 {
//!     x = rk4_step(&Unicycle, k as f64 * dt, &x, dt, |_, _| Vector2::new(1.0, 1.0));
//! }
//! assert!((x - Vector3::new(1.0, 1.0, core::f64::consts::FRAC_PI_2)).norm() < 1e-3);
//! ```

#[cfg(feature = "lie")]
pub mod lie;

use nalgebra::{RealField, SMatrix, SVector};

/// A control-affine system with `NX` states and `NU` inputs:
/// `ẋ = f(x) + G(x) u`, `f: ℝᴺˣ → ℝᴺˣ`, `G: ℝᴺˣ → ℝᴺˣˣᴺᵘ`.
///
/// Both fields are evaluated at `x` over the caller's scalar, so the same
/// code runs on `f64`, `f32` or dual numbers.
pub trait ControlAffine<const NX: usize, const NU: usize> {
    /// The drift `f(x)` (zero for a driftless system).
    fn drift<T: RealField + Copy>(&self, x: &SVector<T, NX>) -> SVector<T, NX>;

    /// The input matrix `G(x)`, its column `i` the input vector field `gᵢ(x)`.
    fn input_matrix<T: RealField + Copy>(&self, x: &SVector<T, NX>) -> SMatrix<T, NX, NU>;

    /// The velocity `ẋ = f(x) + G(x) u`.
    fn dynamics<T: RealField + Copy>(&self, x: &SVector<T, NX>, u: &SVector<T, NU>) -> SVector<T, NX> {
        self.drift(x) + self.input_matrix(x) * u
    }
}

/// One classical Runge–Kutta (RK4) step of `ẋ = f(x) + G(x) u(t, x)` from
/// time `t` over `dt`; `input` is evaluated at the four RK4 stages (a
/// time-varying open-loop input or a continuous state feedback). A sampled
/// input (zero-order hold) is `|_, _| u`.
pub fn rk4_step<S, T, const NX: usize, const NU: usize>(
    system: &S,
    t: T,
    x: &SVector<T, NX>,
    dt: T,
    mut input: impl FnMut(T, &SVector<T, NX>) -> SVector<T, NU>,
) -> SVector<T, NX>
where
    S: ControlAffine<NX, NU>,
    T: RealField + Copy,
{
    let half = dt / (T::one() + T::one());
    let mut velocity = |t: T, x: &SVector<T, NX>| system.dynamics(x, &input(t, x));
    let k1 = velocity(t, x);
    let k2 = velocity(t + half, &(x + k1 * half));
    let k3 = velocity(t + half, &(x + k2 * half));
    let k4 = velocity(t + dt, &(x + k3 * dt));
    let sixth = dt / nalgebra::convert(6.0);
    x + (k1 + (k2 + k3) * (T::one() + T::one()) + k4) * sixth
}
