//! IK targets and the task error `e(q)` the solvers drive to zero.
//!
//! The error of a pose target `(R_t, p_t)` at the tip pose `(R(q), p(q))` is
//! `e = [p_t − p(q); log(R_t R(q)ᵀ)]`, the orientation part the SO(3) logarithm as
//! a rotation vector (axis × angle, angle in `[0, π]`) in the base frame, so that
//! `ė = −J(q) q̇` to first order with the Jacobian's rows `[linear; angular]`.
//! The logarithm goes through a unit quaternion (`UnitQuaternion::scaled_axis`:
//! angle `2 atan2(|v|, |w|)`), accurate to rounding at every angle, 0 and π
//! included (error ≤ 2.3e-16 at π − δ for δ = 1, 1e-3, 1e-6, 1e-9, 0);
//! `Rotation3::scaled_axis` (axis from `R − Rᵀ`, angle from the trace) loses
//! digits toward π: errors 1.6e-13, 4.2e-10, 4.7e-7 at δ = 1e-3, 1e-6, 1e-9 and a
//! wrong axis at π itself.

use crate::spatial::Transform;
use crate::Real;
use nalgebra::{Matrix3, RealField, Rotation3, Vector3, Vector6};

/// Where the tip should be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target<T: Real> {
    /// The tip origin at a point of the base frame, any orientation (task dimension 3).
    Position(Vector3<T>),
    /// The tip frame at a pose in the base frame (task dimension 6).
    Pose(Transform<T>),
}

impl<T: Real + RealField> Target<T> {
    /// The task dimension `m`: rows of the error and of the task Jacobian.
    pub fn dimension(&self) -> usize {
        match self {
            Target::Position(_) => 3,
            Target::Pose(_) => 6,
        }
    }

    /// Whether every number of the target is finite.
    pub fn is_finite(&self) -> bool {
        self.numbers().all(|x| x.is_finite())
    }

    /// The target's numbers: the position, then the rotation matrix (column-major).
    pub fn numbers(&self) -> impl Iterator<Item = &T> {
        let (p, r) = match self {
            Target::Position(p) => (p, None),
            Target::Pose(x) => (&x.trans, Some(x.rot.iter())),
        };
        p.iter().chain(r.into_iter().flatten())
    }
}

/// The orientation error `log(R_t Rᵀ)`: the rotation vector taking `r` to `r_target`
/// in the base frame.
pub fn orientation_error<T: RealField + Copy>(r_target: &Matrix3<T>, r: &Matrix3<T>) -> Vector3<T> {
    crate::rotation::log_map(&Rotation3::from_matrix_unchecked(r_target * r.transpose()))
}

/// The pose error `[p_t − p; log(R_t Rᵀ)]` of `x` against `target`, in the base
/// frame (linear then angular, the Jacobian's row order): the position difference
/// and the rotation vector (angle in `[0, π]`) that turns `x` into `target`.
pub fn pose_error<T: Real + RealField>(target: &Transform<T>, x: &Transform<T>) -> Vector6<T> {
    let (p, o) = (target.trans - x.trans, orientation_error(&target.rot, &x.rot));
    Vector6::new(p.x, p.y, p.z, o.x, o.y, o.z)
}

/// The position and orientation residuals `(|p_t − p|, |log(R_t Rᵀ)|)` of `x`
/// against `target` (orientation 0 for a position target).
pub fn residuals<T: Real + RealField>(target: &Target<T>, x: &Transform<T>) -> (T, T) {
    match target {
        Target::Position(p) => ((p - x.trans).norm(), T::zero()),
        Target::Pose(t) => ((t.trans - x.trans).norm(), orientation_error(&t.rot, &x.rot).norm()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use nalgebra::Unit;

    #[test]
    fn the_log_is_exact_up_to_and_at_pi() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        let r = Rotation3::new(Vector3::new(1.0, 2.0, -0.5).normalize() * 0.7);
        for delta in [1.0, 1e-3, 1e-6, 1e-9, 0.0] {
            let angle = PI - delta;
            let target = Rotation3::from_axis_angle(&axis, angle) * r;
            let e = orientation_error(target.matrix(), r.matrix());
            // at exactly π the axis sign is free: ±axis · π are the same rotation
            let expected = axis.into_inner() * angle;
            let err = (e - expected).norm().min((e + expected).norm());
            assert!(err < 1e-13, "angle π − {delta:e}: error {err:e}");
        }
    }

    #[test]
    fn the_log_is_exact_near_zero() {
        let axis = Vector3::new(-0.6, 0.0, 0.8);
        for angle in [1e-3, 1e-8, 1e-12] {
            let target = Rotation3::new(axis * angle);
            let e = orientation_error(target.matrix(), &Matrix3::identity());
            assert!((e - axis * angle).norm() <= 1e-12 * angle, "angle {angle:e}");
        }
    }

    #[test]
    fn pose_error_is_position_then_rotation_vector() {
        let x = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, 0.5, 0.6]);
        let t = Transform::from_xyz_rpy([0.3, 0.2, 0.1], [0.4, 0.5, 0.9]);
        let e = pose_error(&t, &x);
        assert!((e.fixed_rows::<3>(0) - Vector3::new(0.2, 0.0, -0.2)).norm() < 1e-15);
        let back = Rotation3::new(e.fixed_rows::<3>(3).into_owned()).matrix() * x.rot;
        assert!((back - t.rot).norm() < 1e-14);
        let (dp, dr) = residuals(&Target::Pose(t), &x);
        assert!((dp - 0.08f64.sqrt()).abs() < 1e-15 && (dr - e.fixed_rows::<3>(3).norm()).abs() < 1e-15);
    }
}
