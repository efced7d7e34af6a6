//! Forward kinematics: `⁰Mᵢ = ⁰M_λ(i) · Mᵢ(qᵢ)` for every joint, then every frame.

use super::{check_data, check_frame, placements};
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
        data.frame_poses[k] = pose(model, data, k);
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
    check_frame(model, k)?;
    placements(model, data, q)?;
    Ok(pose(model, data, k))
}

/// The pose of frame `k` in the base frame, from the joint poses already in
/// `data` (by an algorithm run on `model`).
pub fn frame_pose<T: Real>(model: &Model, data: &Data<T>, k: usize) -> Result<Transform<T>, Error> {
    check_frame(model, k)?;
    check_data(model, data)?;
    Ok(pose(model, data, k))
}

/// `⁰M_k = ⁰M_j · placement` (frame `k` exists, `data` is sized for `model`).
pub(crate) fn pose<T: Real>(model: &Model, data: &Data<T>, k: usize) -> Transform<T> {
    let frame = &model.frames[k];
    let placement = Transform::from_f64(&frame.placement);
    match frame.joint {
        Some(j) => data.joint_poses[j].compose(&placement),
        None => placement,
    }
}
