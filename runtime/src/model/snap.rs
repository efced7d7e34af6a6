//! Snapping near-exact constants to exact ones, so that the structure a
//! description means (an axis along z, a rotation by π/2 written as
//! `1.57079632679`) becomes exact zeros and ones the code generator can fold.

use super::Model;
use crate::spatial::{Inertia, Transform};
use nalgebra::{Matrix3, Vector3};

/// The default tolerance of [`Model::snapped`]: 1e-9.
pub const SNAP_TOLERANCE: f64 = 1e-9;

fn snap_zero(x: f64, tol: f64) -> f64 {
    if x.abs() <= tol {
        0.0
    } else {
        x
    }
}

/// Rotation entries within `tol` of 0 become 0, and a row left with one
/// non-zero entry becomes a signed unit row (entries near 0 mean angles near
/// multiples of π/2; the entries near ±1 are only second-order close).
fn snap_rotation(r: &Matrix3<f64>, tol: f64) -> Matrix3<f64> {
    let mut r = r.map(|x| snap_zero(x, tol));
    for i in 0..3 {
        let mut row = r.row_mut(i);
        if row.iter().filter(|x| **x == 0.0).count() == 2 {
            row.iter_mut().for_each(|x| *x = if *x == 0.0 { 0.0 } else { x.signum() });
        }
    }
    r
}

fn snap_transform(x: &Transform<f64>, tol: f64) -> Transform<f64> {
    Transform { rot: snap_rotation(&x.rot, tol), trans: x.trans.map(|p| snap_zero(p, tol)) }
}

fn snap_inertia(i: &Inertia<f64>, tol: f64) -> Inertia<f64> {
    let scale = i.rot.amax();
    Inertia {
        mass: i.mass,
        first_moment: i.first_moment.map(|h| snap_zero(h, tol * i.mass)),
        rot: Matrix3::from_fn(|r, c| snap_zero(i.rot[(r, c)], tol * scale)),
    }
}

impl Model {
    /// The model with rotation entries and axis components within `tol` of 0
    /// made 0 (and rows and axes so left with one entry made exact units), translations within `tol` m of 0 made 0, inertia
    /// entries below `tol` relative to the tensor's largest entry made 0, and
    /// first-moment entries below `tol · m` made 0. An angle within `tol` of a
    /// multiple of π/2 thus gives exact sines and cosines.
    pub fn snapped(&self, tol: f64) -> Model {
        let mut m = self.clone();
        for j in &mut m.joints {
            j.placement = snap_transform(&j.placement, tol);
            let axis: Vector3<f64> = j.axis.map(|a| snap_zero(a, tol));
            j.axis = axis.normalize();
            j.inertia = snap_inertia(&j.inertia, tol);
        }
        for f in &mut m.frames {
            f.placement = snap_transform(&f.placement, tol);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::approx_constant)] // π/2 as URDFs write it, on purpose
    fn urdf_half_pi_snaps_to_exact_zeros_and_ones() {
        let x = Transform::from_xyz_rpy([0.0, 1e-12, 0.3], [1.57079632679, 0.0, 0.0]);
        let s = snap_transform(&x, SNAP_TOLERANCE);
        assert_eq!(s.rot, Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0));
        let pi = Transform::from_xyz_rpy([0.0; 3], [0.0, std::f64::consts::PI, -std::f64::consts::FRAC_PI_2]);
        assert_eq!(snap_transform(&pi, SNAP_TOLERANCE).rot, Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0));
        assert_eq!(s.trans, Vector3::new(0.0, 0.0, 0.3));
        // 1.5708 is 3.7e-6 away from π/2: not snapped at the default tolerance
        let far = Transform::from_xyz_rpy([0.0; 3], [1.5708, 0.0, 0.0]);
        assert_eq!(snap_transform(&far, SNAP_TOLERANCE), far);
        assert_ne!(snap_transform(&far, 1e-5), far);
    }
}
