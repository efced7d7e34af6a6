//! Snapping angles: a loader that snaps reads an angle within a tolerance of
//! a multiple of π/2 (`1.57079632679` for π/2) as that multiple exactly, and
//! an axis component within the tolerance of 0 as 0, so that the structure a
//! description means costs nothing in the generated code: the sines and
//! cosines are exact zeros and ones, and so is everything composed from them.
//!
//! Only angles move. Lengths, masses, centres of mass and inertias are never
//! changed: a CAD export's 1e-13 m offset is the robot the file describes, and
//! on an ill-conditioned mass matrix zeroing it changes the dynamics by far
//! more than rounding does.

use super::Problem;
use crate::spatial::{axis_rotation, Transform};
use core::f64::consts::FRAC_PI_2;
use nalgebra::{Matrix3, Vector3};

/// The tolerance `robot!` snaps angles with by default: 1e-9 rad.
pub const SNAP_TOLERANCE: f64 = 1e-9;

/// The largest snapping tolerance accepted: 1e-6 rad. Snapping turns a frame
/// by up to the tolerance, so beyond it the snapped robot is another robot
/// (1e-6 rad moves a point 1 m away by 1 µm).
pub const MAX_SNAP_TOLERANCE: f64 = 1e-6;

/// π/2 − `FRAC_PI_2`: how far the `f64` nearest π/2 is from it.
const HALF_PI_ROUNDING: f64 = 6.123233995736766e-17;

/// How a loader reads angles, and what it changed: angles closer than
/// `tolerance` to a multiple of π/2 become that multiple, axis components
/// smaller than `tolerance` times the axis' length become 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Snapping {
    /// The tolerance, rad (0: every angle exactly as written).
    pub tolerance: f64,
    /// How many angles and axis components were made exact (0 itself excepted).
    pub snapped: usize,
    /// The largest change made, rad: every rotation of the model is within
    /// this angle (three times it for a roll-pitch-yaw origin) of the file's.
    pub largest: f64,
}

impl Snapping {
    /// Snapping at `tolerance`: an error unless `0 ≤ tolerance ≤ MAX_SNAP_TOLERANCE`.
    pub fn new(tolerance: f64) -> Result<Snapping, Problem> {
        if tolerance.is_nan() || tolerance < 0.0 {
            return Err(Problem::Option(format!("`snap` is a tolerance: it must be ≥ 0, not {tolerance:e}")));
        }
        if tolerance > MAX_SNAP_TOLERANCE {
            return Err(Problem::Option(format!(
                "`snap = {tolerance:e}` is too large: snapping turns frames by up to the tolerance in radians, \
                 so above {MAX_SNAP_TOLERANCE:e} it changes the robot (the default is {SNAP_TOLERANCE:e})"
            )));
        }
        Ok(Snapping { tolerance, snapped: 0, largest: 0.0 })
    }

    fn record(&mut self, change: f64) {
        self.snapped += 1;
        self.largest = self.largest.max(change);
    }

    /// The angle as read: the nearest multiple of π/2 when closer than the
    /// tolerance, as a quarter turn count; else `None`.
    fn quarter_turns(&mut self, angle: f64) -> Option<i64> {
        if self.tolerance == 0.0 || !angle.is_finite() {
            return None;
        }
        let k = (angle / FRAC_PI_2).round();
        let change = (angle - k * FRAC_PI_2).abs();
        (change <= self.tolerance).then(|| {
            // FRAC_PI_2 itself is π/2 − 6.1e-17: the change is at least that
            let change = change + k.abs() * HALF_PI_ROUNDING;
            if change > 0.0 {
                self.record(change);
            }
            k as i64
        })
    }

    /// `(sin θ, cos θ)`, exact when `θ` snaps to a multiple of π/2.
    pub fn sin_cos(&mut self, angle: f64) -> (f64, f64) {
        match self.quarter_turns(angle).map(|k| k.rem_euclid(4)) {
            Some(0) => (0.0, 1.0),
            Some(1) => (1.0, 0.0),
            Some(2) => (0.0, -1.0),
            Some(_) => (-1.0, 0.0),
            None => angle.sin_cos(),
        }
    }

    /// The unit axis along `axis` (non-zero), components smaller than the
    /// tolerance times its length made 0.
    pub fn axis(&mut self, axis: &Vector3<f64>) -> Vector3<f64> {
        let length = axis.norm();
        let mut a = *axis;
        if self.tolerance > 0.0 {
            for x in a.iter_mut() {
                if *x != 0.0 && x.abs() <= self.tolerance * length {
                    self.record(x.abs() / length);
                    *x = 0.0;
                }
            }
        }
        a.normalize()
    }

    /// `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`, a URDF `<origin>`, angles snapped.
    pub fn xyz_rpy(&mut self, xyz: [f64; 3], rpy: [f64; 3]) -> Transform<f64> {
        let (sr, cr) = self.sin_cos(rpy[0]);
        let (sp, cp) = self.sin_cos(rpy[1]);
        let (sy, cy) = self.sin_cos(rpy[2]);
        #[rustfmt::skip]
        let rot = Matrix3::new(
            cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp, cp * sr, cp * cr,
        );
        Transform::new(rot, Vector3::from(xyz))
    }

    /// The rotation by `angle` about the unit `axis`, the angle snapped.
    pub fn rotation(&mut self, axis: &Vector3<f64>, angle: f64) -> Transform<f64> {
        let (s, c) = self.sin_cos(angle);
        Transform::new(axis_rotation(axis, s, c), Vector3::zeros())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Is `r` a rotation to rounding?
    fn orthonormal(r: &Matrix3<f64>) -> bool {
        (r.transpose() * r - Matrix3::identity()).amax() <= 4.0 * f64::EPSILON && r.determinant() > 0.0
    }

    #[test]
    #[allow(clippy::approx_constant)] // π/2 as URDFs write it, on purpose
    fn urdf_half_pi_snaps_to_exact_zeros_and_ones() {
        let mut s = Snapping::new(SNAP_TOLERANCE).unwrap();
        let x = s.xyz_rpy([0.0, 1e-12, 0.3], [1.57079632679, 0.0, 0.0]);
        assert_eq!(x.rot, Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0));
        assert_eq!(x.trans, Vector3::new(0.0, 1e-12, 0.3), "lengths never move");
        assert_eq!(s.snapped, 1, "the π/2 (exact zeros are not counted)");
        assert!((s.largest - (std::f64::consts::FRAC_PI_2 - 1.57079632679)).abs() < 1e-16, "{}", s.largest);
        let pi = s.xyz_rpy([0.0; 3], [0.0, std::f64::consts::PI, -FRAC_PI_2]);
        assert_eq!(pi.rot, Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0));
        // 1.5708 is 3.7e-6 away from π/2: not snapped at the default tolerance
        let far = s.xyz_rpy([0.0; 3], [1.5708, 0.0, 0.0]);
        assert_eq!(far, Snapping::default().xyz_rpy([0.0; 3], [1.5708, 0.0, 0.0]));
        assert_eq!(far, Transform::from_xyz_rpy([0.0; 3], [1.5708, 0.0, 0.0]), "the same as nalgebra's");
    }

    #[test]
    #[allow(clippy::approx_constant)] // π/2 and π to 7 digits, on purpose
    fn snapped_rotations_are_orthonormal() {
        let mut s = Snapping::new(MAX_SNAP_TOLERANCE).unwrap();
        for rpy in [[1.5707963, 0.7, 0.0], [0.3, 3.1415926, 1e-7], [-1.5707968, 1.5707966, 0.2]] {
            let r = s.xyz_rpy([0.0; 3], rpy).rot;
            assert!(orthonormal(&r), "{r}");
            assert!(r.iter().filter(|x| **x == 0.0).count() >= 4, "{r}");
        }
        let r = s.rotation(&s.clone().axis(&Vector3::new(1e-9, 0.0, 2.0)), 1.5707963).rot;
        assert_eq!(r, Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0));
    }

    #[test]
    fn axes_snap_to_units() {
        let mut s = Snapping::new(SNAP_TOLERANCE).unwrap();
        assert_eq!(s.axis(&Vector3::new(1e-12, 0.0, -2.0)), Vector3::new(0.0, 0.0, -1.0));
        let general = Vector3::new(0.6, 0.0, 0.8);
        assert_eq!(s.axis(&general), general);
        assert_eq!((s.snapped, s.largest), (1, 5e-13));
    }

    #[test]
    fn tolerances_out_of_range_are_errors() {
        assert!(Snapping::new(-1e-9).is_err());
        assert!(Snapping::new(f64::NAN).is_err());
        let e = Snapping::new(1e-5).unwrap_err().to_string();
        assert!(e.contains("too large") && e.contains("1e-6"), "{e}");
        assert_eq!(Snapping::new(0.0).unwrap().sin_cos(FRAC_PI_2), FRAC_PI_2.sin_cos(), "0 snaps nothing");
    }
}
