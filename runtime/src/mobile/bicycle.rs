//! The kinematic bicycle (Ackermann car) with the steering angle as a state.

use super::{finite, positive, Error, Nonholonomic};
use crate::affine::{rk4_step, ControlAffine};
use nalgebra::{convert, Matrix2x4, Matrix4x2, RealField, Vector2, Vector4};

/// A car of wheelbase `L`, state `(x, y, θ, φ)` of the rear axle's midpoint,
/// `φ` the steering angle of the (virtual, middle) front wheel, inputs
/// `u = (v, u_φ)`:
///
/// `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = v tan φ / L`, `φ̇ = u_φ`,
/// so `g₁ = (cos θ, sin θ, tan φ / L, 0)`, `g₂ = (0, 0, 0, 1)`.
///
/// Steering limit `|φ| ≤ φ_max < π/2`. The vector fields are the smooth model
/// (they ignore the limit); [`Bicycle::step`] enforces it: at the limit the
/// steering stops (`φ̇ = 0` while `|φ| = φ_max` and `u_φ` pushes outwards;
/// inward rates pass) and `φ` is clamped to `±φ_max` after each step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bicycle {
    wheelbase: f64,
    max_steering: f64,
}

impl Bicycle {
    /// A car with wheelbase `L > 0` (m) and steering limit `0 < φ_max < π/2` (rad).
    pub fn new(wheelbase: f64, max_steering: f64) -> Result<Self, Error> {
        positive("wheelbase", wheelbase)?;
        if !(max_steering > 0.0 && max_steering < core::f64::consts::FRAC_PI_2) {
            return Err(Error::Parameter { name: "steering limit", value: max_steering, expected: "in (0, π/2) rad" });
        }
        Ok(Bicycle { wheelbase, max_steering })
    }

    /// The wheelbase `L`.
    pub fn wheelbase(&self) -> f64 {
        self.wheelbase
    }

    /// The steering limit `φ_max`.
    pub fn max_steering(&self) -> f64 {
        self.max_steering
    }

    /// The smallest turning radius `L / tan φ_max` of the rear axle.
    pub fn min_turning_radius(&self) -> f64 {
        self.wheelbase / libm::tan(self.max_steering)
    }

    /// The input with `u_φ` set to zero where it would push `φ` beyond `±φ_max`.
    pub fn limit_steering_rate<T: RealField + Copy>(&self, x: &Vector4<T>, u: &Vector2<T>) -> Vector2<T> {
        let limit: T = convert(self.max_steering);
        let outward = (x[3] >= limit && u[1] > T::zero()) || (x[3] <= -limit && u[1] < T::zero());
        Vector2::new(u[0], if outward { T::zero() } else { u[1] })
    }

    /// One RK4 step of `dt` under the input `u` held constant, with the
    /// steering limit enforced; `Err` if `x` is beyond the limit or not finite.
    pub fn step<T: RealField + Copy>(&self, x: &Vector4<T>, u: &Vector2<T>, dt: T) -> Result<Vector4<T>, Error> {
        finite("bicycle state", x)?;
        let limit: T = convert(self.max_steering);
        if x[3].abs() > limit {
            return Err(Error::Parameter {
                name: "steering angle",
                value: super::to_f64(x[3]),
                expected: "within the steering limit ±φ_max",
            });
        }
        let mut next = rk4_step(self, T::zero(), x, dt, |_, x| self.limit_steering_rate(x, u));
        next[3] = next[3].clamp(-limit, limit);
        Ok(next)
    }
}

impl ControlAffine<4, 2> for Bicycle {
    fn drift<T: RealField + Copy>(&self, _x: &Vector4<T>) -> Vector4<T> {
        Vector4::zeros()
    }

    fn input_matrix<T: RealField + Copy>(&self, x: &Vector4<T>) -> Matrix4x2<T> {
        let (s, c) = x[2].sin_cos();
        let wheelbase: T = convert(self.wheelbase);
        let (zero, one) = (T::zero(), T::one());
        Matrix4x2::new(c, zero, s, zero, x[3].tan() / wheelbase, zero, zero, one)
    }
}

/// Neither wheel slips sideways: the rear axle, `ẋ sin θ − ẏ cos θ = 0`, and
/// the front wheel at `(x + L cos θ, y + L sin θ)`, heading `θ + φ`:
/// `ẋ sin(θ+φ) − ẏ cos(θ+φ) − L cos φ θ̇ = 0`.
impl Nonholonomic<4, 2> for Bicycle {
    fn constraint_matrix<T: RealField + Copy>(&self, x: &Vector4<T>) -> Matrix2x4<T> {
        let (s, c) = x[2].sin_cos();
        let (sf, cf) = (x[2] + x[3]).sin_cos();
        let wheelbase: T = convert(self.wheelbase);
        let zero = T::zero();
        Matrix2x4::new(s, -c, zero, zero, sf, -cf, -wheelbase * x[3].cos(), zero)
    }
}
