//! Floating-base states in Pinocchio's layout, their typed views, and the
//! configuration manifold SE(3) × ℝⁿ: `q ⊕ v` and `q₁ ⊖ q₀`.

use super::check_len;
use crate::model::{Error, Model, Problem};
use crate::spatial::{exp, log, Motion, Transform};
use crate::Real;
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector6};

/// How far `|q|²` of the base's quaternion may be from 1: a quaternion
/// printed with 7 significant digits passes, a non-quaternion does not.
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// The length of a configuration `q`: 7 for the base, one per joint.
pub fn nq(model: &Model) -> usize {
    model.dof() + 7
}

/// The length of a velocity `v` (an acceleration, a torque): 6 for the base, one per joint.
pub fn nv(model: &Model) -> usize {
    model.dof() + 6
}

/// A configuration `q = [p; (x, y, z, w); q_joints]`, read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configuration<'q, T: Real> {
    /// The base's pose in the world.
    pub base: Transform<T>,
    /// The joint positions, in joint order.
    pub joints: &'q [T],
}

impl<'q, T: Real> Configuration<'q, T> {
    /// Reads `q`; the quaternion is normalised: `R = 1 + s ([w k]× + [k]×²)`
    /// with `k = (x, y, z)` and `s = 2 / |q|²`. An `Err` when `q` is not
    /// `nq` long or the quaternion is farther than [`QUATERNION_TOLERANCE`] from a unit one.
    pub fn read(model: &Model, q: &'q [T]) -> Result<Self, Error> {
        check_len("q", nq(model), q)?;
        let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
        let norm2 = x * x + y * y + z * z + w * w;
        if let Some(n2) = norm2.value() {
            if n2.is_nan() || (n2 - 1.0).abs() > QUATERNION_TOLERANCE {
                return Err(Problem::NotUnitQuaternion { norm: n2.sqrt() }.into());
            }
        }
        let s = T::from_f64(2.0) / norm2;
        let (sx, sy, sz) = (s * x, s * y, s * z);
        let (xx, yy, zz) = (sx * x, sy * y, sz * z);
        let (xy, xz, yz) = (sx * y, sx * z, sy * z);
        let (wx, wy, wz) = (sx * w, sy * w, sz * w);
        let one = T::one();
        #[rustfmt::skip]
        let rot = Matrix3::new(
            one - (yy + zz), xy - wz, xz + wy,
            xy + wz, one - (xx + zz), yz - wx,
            xz - wy, yz + wx, one - (xx + yy),
        );
        Ok(Configuration { base: Transform::new(rot, Vector3::new(q[0], q[1], q[2])), joints: &q[7..] })
    }
}

impl Configuration<'_, f64> {
    /// As `q`, in Pinocchio's layout (the rotation through a unit quaternion).
    pub fn to_vector(&self) -> Vec<f64> {
        let base = self.base.to_isometry();
        let r = base.rotation.quaternion();
        let p = base.translation.vector;
        [&[p.x, p.y, p.z, r.i, r.j, r.k, r.w], self.joints].concat()
    }
}

/// A velocity `v = [v_base; ω_base; q̇_joints]` (or its rate), read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Velocity<'v, T: Real> {
    /// The base's twist `[ω; v]` in base axes (the velocity of its origin).
    pub base: Motion<T>,
    /// The joint rates, in joint order.
    pub joints: &'v [T],
}

impl<'v, T: Real> Velocity<'v, T> {
    /// Reads `v`, which `what` names in an `Err` when it is not `nv` long.
    pub fn read(model: &Model, what: &'static str, v: &'v [T]) -> Result<Self, Error> {
        check_len(what, nv(model), v)?;
        let base = Motion { lin: Vector3::new(v[0], v[1], v[2]), ang: Vector3::new(v[3], v[4], v[5]) };
        Ok(Velocity { base, joints: &v[6..] })
    }
}

impl Velocity<'_, f64> {
    /// As `v`, in Pinocchio's layout.
    pub fn to_vector(&self) -> Vec<f64> {
        let (l, a) = (&self.base.lin, &self.base.ang);
        [&[l.x, l.y, l.z, a.x, a.y, a.z], self.joints].concat()
    }
}

/// `q ⊕ v` into `out`: the base moves by the twist, `M' = M e^[v]` (`v` in
/// base axes), the joints by `q' = q + v`. For a step, pass `v dt`.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), Error> {
    let config = Configuration::read(model, q)?;
    let v = Velocity::read(model, "v", v)?;
    check_len("the result", nq(model), out)?;
    let step = exp(&v.base.to_vector());
    let p = config.base.act_point(&step.trans);
    // the quaternion times the step's: continuous in the step, of the sign of q's
    let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
        * UnitQuaternion::from_scaled_axis(v.base.ang);
    let r = r.quaternion();
    out[..7].copy_from_slice(&[p.x, p.y, p.z, r.i, r.j, r.k, r.w]);
    for ((o, q), v) in out[7..].iter_mut().zip(config.joints).zip(v.joints) {
        *o = q + v;
    }
    Ok(())
}

/// `q₁ ⊖ q₀` into `out`: the `v` with `q₀ ⊕ v = q₁`, the base's part
/// `log(M₀⁻¹ M₁)` (in `q₀`'s base axes, a rotation of at most π).
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) -> Result<(), Error> {
    let (c0, c1) = (Configuration::read(model, q0)?, Configuration::read(model, q1)?);
    check_len("the result", nv(model), out)?;
    let twist: Vector6<f64> = log(&c0.base.inverse().compose(&c1.base));
    out[..6].copy_from_slice(&[twist[3], twist[4], twist[5], twist[0], twist[1], twist[2]]);
    for ((o, a), b) in out[6..].iter_mut().zip(c0.joints).zip(c1.joints) {
        *o = b - a;
    }
    Ok(())
}
