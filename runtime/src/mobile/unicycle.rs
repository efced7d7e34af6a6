//! The unicycle: `ẋ = v cos θ`, `ẏ = v sin θ`, `θ̇ = ω`.

use super::Nonholonomic;
use crate::affine::ControlAffine;
use nalgebra::{Matrix1x3, Matrix3x2, RealField, Vector3};

/// The unicycle, state `(x, y, θ)`, inputs `u = (v, ω)`:
/// `g₁ = (cos θ, sin θ, 0)` (drive), `g₂ = (0, 0, 1)` (turn).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Unicycle;

impl ControlAffine<3, 2> for Unicycle {
    fn drift<T: RealField + Copy>(&self, _x: &Vector3<T>) -> Vector3<T> {
        Vector3::zeros()
    }

    fn input_matrix<T: RealField + Copy>(&self, x: &Vector3<T>) -> Matrix3x2<T> {
        let (s, c) = x[2].sin_cos();
        let (zero, one) = (T::zero(), T::one());
        Matrix3x2::new(c, zero, s, zero, zero, one)
    }
}

/// No side slip: `ẋ sin θ − ẏ cos θ = 0`.
impl Nonholonomic<3, 1> for Unicycle {
    fn constraint_matrix<T: RealField + Copy>(&self, x: &Vector3<T>) -> Matrix1x3<T> {
        let (s, c) = x[2].sin_cos();
        Matrix1x3::new(s, -c, T::zero())
    }
}
