//! Forward kinematics: `ᵂM_k = ᵂM_base · ᵇM_k(q)` for every frame.

use super::{placements, FloatingData};
use crate::algorithms::kinematics::pose;
use crate::model::{Error, Model};
use crate::spatial::Transform;
use crate::Real;

/// Poses of every frame in the world at `q`; returns them (indexed like `model.frames`).
pub fn forward_kinematics<'d, T: Real>(
    model: &Model,
    data: &'d mut FloatingData<T>,
    q: &[T],
) -> Result<&'d [Transform<T>], Error> {
    placements(model, data, q)?;
    for k in 0..model.frames.len() {
        data.frame_poses[k] = data.base.compose(&pose(model, &data.joints, k));
    }
    Ok(&data.frame_poses)
}
