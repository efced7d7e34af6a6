//! The geometric Jacobian of a frame and `J̇ q̇`.
//!
//! Convention (Pinocchio's `LOCAL_WORLD_ALIGNED`): rows 0–2 are the linear
//! velocity of the frame's origin, rows 3–5 its angular velocity, both in the
//! base frame. Column `j` of a revolute joint is `[aⱼ × (p − oⱼ); aⱼ]`, of a
//! prismatic joint `[aⱼ; 0]`, for the joint's world axis `aⱼ` and origin `oⱼ`;
//! joints that do not move the frame give zero columns.

use super::{check_frame, motions, placements};
use crate::model::{Error, Model};
use crate::spatial::{vector, Motion, Transform};
use crate::{Data, Real};
use nalgebra::{Matrix3, Matrix6xX, Vector3, Vector6};

/// The Jacobian of frame `frame` at `q` (6 × dof).
pub fn frame_jacobian<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    frame: usize,
) -> Result<&'d Matrix6xX<T>, Error> {
    check_frame(model, frame)?;
    placements(model, data, q)?;
    let pose = super::kinematics::pose(model, data, frame);
    data.jacobian.fill(T::zero());
    let mut next = model.frames[frame].joint;
    while let Some(j) = next {
        let joint = &model.joints[j];
        let x = &data.joint_poses[j];
        let axis = x.rot * vector::<T>(&joint.axis);
        let (lin, ang) = if joint.kind.is_rotational() {
            (axis.cross(&(pose.trans - x.trans)), axis)
        } else {
            (axis, Vector3::zeros())
        };
        data.jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
        data.jacobian.fixed_view_mut::<3, 1>(3, j).copy_from(&ang);
        next = joint.parent;
    }
    Ok(&data.jacobian)
}

/// `J̇(q, q̇) q̇` of frame `frame`, rows as in [`frame_jacobian`]: the frame's
/// classical acceleration at `q̈ = 0` without gravity,
/// `[a_lin + ω × v; ω̇]` with `(v, ω)` its velocity and `(a_lin, ω̇)` its spatial
/// acceleration at its origin.
pub fn frame_jacobian_dot_times_qd<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    frame: usize,
) -> Result<Vector6<T>, Error> {
    check_frame(model, frame)?;
    placements(model, data, q)?;
    motions(model, data, Some(qd), None, Motion::zero())?;
    let f = &model.frames[frame];
    let Some(j) = f.joint else {
        return Ok(Vector6::zeros());
    };
    Ok(classical_acceleration(&data.joint_poses[j].rot, &f.placement, &data.v[j], &data.a[j]))
}

/// `[R (a_lin + ω × v); R ω̇]`: the classical acceleration of a frame at
/// `placement` in a body moving at `(v, a)` (spatial, in the body's frame),
/// in the axes where the body's rotation is `rot`.
pub(crate) fn classical_acceleration<T: Real>(
    rot: &Matrix3<T>,
    placement: &Transform<f64>,
    v: &Motion<T>,
    a: &Motion<T>,
) -> Vector6<T> {
    let placement = Transform::<T>::from_f64(placement);
    let v = placement.inv_act_motion(v);
    let a = placement.inv_act_motion(a);
    let rot = rot * placement.rot;
    let lin = rot * (a.lin + v.ang.cross(&v.lin));
    let ang = rot * a.ang;
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}
