//! The differential-drive robot: two wheels of radius `r` on an axle of
//! half-length `b`, a unicycle whose inputs are the wheel speeds.

use super::{positive, Error, Nonholonomic, Unicycle};
use crate::affine::ControlAffine;
use nalgebra::{convert, Matrix1x3, Matrix2, Matrix3x2, RealField, Vector2, Vector3};

/// A differential drive, state `(x, y, θ)` of the axle's midpoint, inputs the
/// wheel speeds `u = (ω_R, ω_L)` (rad/s, right then left):
/// `v = r (ω_R + ω_L) / 2`, `ω = r (ω_R − ω_L) / (2b)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffDrive {
    wheel_radius: f64,
    half_axle: f64,
}

impl DiffDrive {
    /// A drive with wheel radius `r` and half-axle `b` (both positive, m).
    ///
    /// ```
    /// use articulate_runtime::mobile::DiffDrive;
    /// use nalgebra::Vector2;
    /// let robot = DiffDrive::new(0.05, 0.2)?;
    /// let wheels = robot.wheel_speeds(&Vector2::new(0.5, 1.0)); // v = 0.5 m/s, ω = 1 rad/s
    /// assert!((wheels - Vector2::new(14.0, 6.0)).norm() < 1e-12);
    /// assert!((robot.twist(&wheels) - Vector2::new(0.5, 1.0)).norm() < 1e-12);
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn new(wheel_radius: f64, half_axle: f64) -> Result<Self, Error> {
        Ok(DiffDrive {
            wheel_radius: positive("wheel radius", wheel_radius)?,
            half_axle: positive("half axle", half_axle)?,
        })
    }

    /// The wheel radius `r`.
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }

    /// The half-axle `b`.
    pub fn half_axle(&self) -> f64 {
        self.half_axle
    }

    /// `(v, ω) = W (ω_R, ω_L)`, `W = r/2 [[1, 1], [1/b, −1/b]]`.
    fn wheels_to_twist<T: RealField + Copy>(&self) -> Matrix2<T> {
        let half_r: T = convert(self.wheel_radius / 2.0);
        let turn: T = convert(self.wheel_radius / (2.0 * self.half_axle));
        Matrix2::new(half_r, half_r, turn, -turn)
    }

    /// The unicycle inputs `(v, ω)` of wheel speeds `(ω_R, ω_L)`.
    pub fn twist<T: RealField + Copy>(&self, wheels: &Vector2<T>) -> Vector2<T> {
        self.wheels_to_twist() * wheels
    }

    /// The wheel speeds `(ω_R, ω_L) = ((v + b ω) / r, (v − b ω) / r)` of a twist `(v, ω)`.
    pub fn wheel_speeds<T: RealField + Copy>(&self, twist: &Vector2<T>) -> Vector2<T> {
        let (r, b): (T, T) = (convert(self.wheel_radius), convert(self.half_axle));
        Vector2::new((twist[0] + b * twist[1]) / r, (twist[0] - b * twist[1]) / r)
    }
}

impl ControlAffine<3, 2> for DiffDrive {
    fn drift<T: RealField + Copy>(&self, _x: &Vector3<T>) -> Vector3<T> {
        Vector3::zeros()
    }

    /// `G(x) = G_unicycle(x) W`.
    fn input_matrix<T: RealField + Copy>(&self, x: &Vector3<T>) -> Matrix3x2<T> {
        Unicycle.input_matrix(x) * self.wheels_to_twist()
    }
}

/// The unicycle's: no side slip, `ẋ sin θ − ẏ cos θ = 0`.
impl Nonholonomic<3, 1> for DiffDrive {
    fn constraint_matrix<T: RealField + Copy>(&self, x: &Vector3<T>) -> Matrix1x3<T> {
        Unicycle.constraint_matrix(x)
    }
}
