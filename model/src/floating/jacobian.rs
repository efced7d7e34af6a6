//! Frame Jacobians and `J̇ v` on a floating base.
//!
//! Rows: the linear velocity of the frame's origin, then its angular velocity,
//! in world axes (`LOCAL_WORLD_ALIGNED`). With `R` the base's rotation and `p`
//! the frame's origin in the base frame, the base's columns are
//! `[[R, −R [p]×], [0, R]]` (`ṗ = R (v + ω × p)`) and the joints' are the
//! fixed-base Jacobian's, rotated: `[R J_lin; R J_ang]`.

use super::{placements, read_configuration, FloatingData, Velocity};
use crate::algorithms::jacobian::classical_acceleration;
use crate::algorithms::kinematics::pose;
use crate::algorithms::{check_frame, motions_from};
use crate::model::{Error, Model};
use crate::spatial::{skew, Motion};
use crate::Real;
use nalgebra::{Matrix6xX, Vector6};

/// The Jacobian of frame `frame` at `q` (6 × nv).
pub fn frame_jacobian<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
    frame: usize,
) -> Result<&'d Matrix6xX<T>, Error> {
    let (_, joints) = read_configuration(model, data, q)?;
    crate::algorithms::frame_jacobian(model, &mut data.joints, joints, frame)?;
    let r = data.base.rot;
    let p = pose(model, &data.joints, frame).trans;
    let j = &mut data.jacobian;
    j.fixed_view_mut::<6, 6>(0, 0).fill(T::zero());
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&-(r * skew(&p)));
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
    let fixed = &data.joints.jacobian;
    for c in 0..model.dof() {
        let lin = r * fixed.fixed_view::<3, 1>(0, c);
        let ang = r * fixed.fixed_view::<3, 1>(3, c);
        j.fixed_view_mut::<3, 1>(0, 6 + c).copy_from(&lin);
        j.fixed_view_mut::<3, 1>(3, 6 + c).copy_from(&ang);
    }
    Ok(&data.jacobian)
}

/// `J̇(q, v) v` of frame `frame`, rows as in [`frame_jacobian`]: the classical
/// acceleration of the frame at `a = 0` (the base's twist constant in base
/// axes, the joint rates constant) without gravity, `[a_lin + ω × v; ω̇]` in world axes.
pub fn frame_jacobian_dot_times_v<T: Real>(
    model: &Model,
    data: &mut FloatingData<T>,
    q: &[T],
    v: &[T],
    frame: usize,
) -> Result<Vector6<T>, Error> {
    check_frame(model, frame)?;
    placements(model, data, q)?;
    let v = Velocity::read(model, "v", v)?;
    motions_from(model, &mut data.joints, Some(&v.base), Some(v.joints), None, Motion::zero())?;
    let f = &model.frames[frame];
    let rot = data.base.rot;
    Ok(match f.joint {
        Some(j) => {
            let d = &data.joints;
            classical_acceleration(&(rot * d.joint_poses[j].rot), &f.placement, &d.v[j], &d.a[j])
        }
        None => classical_acceleration(&rot, &f.placement, &v.base, &Motion::zero()),
    })
}
