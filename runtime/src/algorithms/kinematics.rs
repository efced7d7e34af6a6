//! Forward kinematics: `⁰Mᵢ = ⁰M_λ(i) · Mᵢ(qᵢ)` for every joint, then every frame.

use super::placements;
use crate::model::{Error, Model};
use crate::spatial::Transform;
use crate::{Data, Real};

/// Poses of every joint frame and every named frame in the base frame, at `q`;
/// returns the frame poses (indexed like `model.frames`).
pub fn forward_kinematics<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d [Transform<T>], Error> {
    placements(model, data, q)?;
    for k in 0..model.frames.len() {
        data.frame_poses[k] = frame_pose(model, data, k);
    }
    Ok(&data.frame_poses)
}

/// The pose of frame `k` alone in the base frame, at `q` (joint poses updated).
pub fn frame_forward_kinematics<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    q: &[T],
    k: usize,
) -> Result<Transform<T>, Error> {
    placements(model, data, q)?;
    Ok(frame_pose(model, data, k))
}

/// The pose of frame `k` in the base frame, from the joint poses already in `data`.
pub fn frame_pose<T: Real>(model: &Model, data: &Data<T>, k: usize) -> Transform<T> {
    let frame = &model.frames[k];
    let placement = Transform::from_f64(&frame.placement);
    match frame.joint {
        Some(j) => data.joint_poses[j].compose(&placement),
        None => placement,
    }
}
