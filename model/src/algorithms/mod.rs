//! The generic engine: kinematics and dynamics of any [`Model`], over any [`Real`].
//!
//! Each function takes the model, the scratch [`Data`] and the joint state
//! (slices in joint order), writes its result into `data`, and returns a view
//! of it. A state of the wrong size is an `Err`; nothing allocates.

pub(crate) mod aba;
mod christoffel;
mod coriolis;
mod crba;
pub(crate) mod derivatives;
mod energy;
pub(crate) mod jacobian;
pub(crate) mod kinematics;
pub(crate) mod ldlt;
pub(crate) mod rnea;

pub use aba::aba;
pub(crate) use aba::singular_everywhere;
pub use christoffel::christoffel;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use derivatives::{aba_derivatives, gravity_derivatives, rnea_derivatives, AbaDerivatives};
pub use energy::{kinetic_energy, potential_energy};
pub use jacobian::{frame_jacobian, frame_jacobian_dot_times_qd};
pub use kinematics::{forward_kinematics, frame_forward_kinematics, frame_pose};
pub use ldlt::{mass_matrix_inverse, solve_mass_matrix};
pub use rnea::{gravity, newton_euler, nonlinear_effects, rnea, Formulation};

use crate::model::{Error, Joint, Model, Problem};
use crate::spatial::{Force, Inertia, Motion, Transform};
use crate::{Data, Real};

/// `Ok` when `x` has one entry per degree of freedom.
pub(crate) fn check<T>(model: &Model, what: &'static str, x: &[T]) -> Result<(), Error> {
    if x.len() == model.dof() {
        Ok(())
    } else {
        Err(Problem::Dimension { what, expected: model.dof(), got: x.len() }.into())
    }
}

/// The relative size below which a pivot of `M` vanishes: `1000 ε` of the scalar.
pub const PIVOT_TOLERANCE: f64 = 1000.0;

/// `Err` naming joint `j` when its pivot `d` of `M` vanishes next to `scale`,
/// an upper bound of what it could be (`M_jj` for `L D Lᵀ`, the trace of the
/// articulated inertia's block that the joint's axis reads for ABA): zero,
/// negative, not finite, or `d ≤ PIVOT_TOLERANCE · ε · scale`. A symbolic
/// pivot vanishes only when it is the constant 0.
pub(crate) fn check_pivot<T: Real>(model: &Model, j: usize, d: T, scale: T) -> Result<(), Error> {
    if pivot_vanishes(d, scale) {
        let pivot = d.value().unwrap_or(0.0);
        return Err(Problem::SingularMassMatrix { joint: model.joints[j].name.clone(), pivot }.into());
    }
    Ok(())
}

/// Does the pivot `d` vanish next to `scale` (as [`check_pivot`] reads it)?
pub(crate) fn pivot_vanishes<T: Real>(d: T, scale: T) -> bool {
    match (d.value(), scale.value()) {
        (Some(d), Some(s)) => !(d.is_finite() && d > PIVOT_TOLERANCE * T::EPSILON * s),
        (Some(d), None) => d == 0.0,
        (None, _) => false,
    }
}

/// The joint's motion subspace `S` (its axis as a unit motion) in its frame.
pub(crate) fn subspace<T: Real>(joint: &Joint) -> Motion<T> {
    let axis = crate::spatial::vector(&joint.axis);
    if joint.kind.is_rotational() {
        Motion { ang: axis, lin: nalgebra::Vector3::zeros() }
    } else {
        Motion { ang: nalgebra::Vector3::zeros(), lin: axis }
    }
}

/// The joint's axis `Sᵢ` and half its body's inertia `½ Iᵢ` in the base frame,
/// for the joint's pose `x` there: the Coriolis matrix and the Christoffel
/// symbols fold their factor ½ into the inertias (exact in binary).
pub(crate) fn world_axis_and_half_inertia<T: Real>(joint: &Joint, x: &Transform<T>) -> (Motion<T>, Inertia<T>) {
    (x.act_motion(&subspace(joint)), Inertia::from_f64(&joint.inertia.halved()).transformed(x))
}

/// `S q̇`: the joint's velocity for rate `qd`.
pub(crate) fn joint_velocity<T: Real>(joint: &Joint, qd: T) -> Motion<T> {
    let s = subspace::<T>(joint);
    Motion { ang: s.ang * qd, lin: s.lin * qd }
}

/// `Sᵀ f`: the part of a force the joint transmits (a torque or a force).
pub(crate) fn joint_effort<T: Real>(joint: &Joint, f: &Force<T>) -> T {
    let a = &joint.axis;
    let g = if joint.kind.is_rotational() { &f.ang } else { &f.lin };
    T::combination(&[(a.x, g.x), (a.y, g.y), (a.z, g.z)], 0.0)
}

/// `Ok` when `k` is one of the model's frames.
pub(crate) fn check_frame(model: &Model, k: usize) -> Result<(), Error> {
    if k < model.frames.len() {
        Ok(())
    } else {
        Err(Problem::UnknownFrameIndex { index: k, frames: model.frames.len() }.into())
    }
}

/// `Ok` when `data` is sized for `model` (made by `Data::new(model)`).
pub(crate) fn check_data<T: Real>(model: &Model, data: &Data<T>) -> Result<(), Error> {
    let n = model.dof();
    if data.joint_poses.len() == n && data.frame_poses.len() == model.frames.len() && data.mass_matrix.nrows() == n {
        Ok(())
    } else {
        Err(Problem::DataMismatch.into())
    }
}

/// Joint placements and poses (`ˡⁱMᵢ`, `⁰Mᵢ`) at `q`.
pub(crate) fn placements<T: Real>(model: &Model, data: &mut Data<T>, q: &[T]) -> Result<(), Error> {
    check(model, "q", q)?;
    check_data(model, data)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let motion = joint.kind.motion(&joint.axis, q[i]);
        let local = Transform::from_f64(&joint.placement).compose(&motion);
        data.joint_poses[i] = match joint.parent {
            Some(p) => data.joint_poses[p].compose(&local),
            None => local,
        };
        data.local[i] = local;
        data.joint_motions[i] = motion;
    }
    Ok(())
}

/// Velocities and accelerations of every joint frame (after `placements`):
/// `vᵢ = ˡⁱXᵢ⁻¹ v_λ + S q̇ᵢ`, `aᵢ = ˡⁱXᵢ⁻¹ a_λ + S q̈ᵢ + vᵢ × S q̇ᵢ`, from the
/// base acceleration `a₀` (`−g` to include gravity). `None` stands for zero rates.
pub(crate) fn motions<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<(), Error> {
    motions_from(model, data, None, qd, qdd, a0)
}

/// [`motions`] from a base moving at velocity `v0` (`None`: at rest), in the base frame.
pub(crate) fn motions_from<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    v0: Option<&Motion<T>>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    a0: Motion<T>,
) -> Result<(), Error> {
    if let Some(qd) = qd {
        check(model, "qd", qd)?;
    }
    if let Some(qdd) = qdd {
        check(model, "qdd", qdd)?;
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.local[i];
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (x.inv_act_motion(&data.v[p]), x.inv_act_motion(&data.a[p])),
            None => (v0.map_or_else(Motion::zero, |v0| x.inv_act_motion(v0)), x.inv_act_motion(&a0)),
        };
        let (v, mut a) = match qd {
            Some(qd) => {
                let vj = joint_velocity(joint, qd[i]);
                let v = v_parent + vj;
                (v, a_parent + v.cross(&vj))
            }
            None => (v_parent, a_parent),
        };
        if let Some(qdd) = qdd {
            a = a + joint_velocity(joint, qdd[i]);
        }
        data.v[i] = v;
        data.a[i] = a;
    }
    Ok(())
}

/// The base acceleration that stands for gravity: `a₀ = [0; −g]`.
pub(crate) fn gravity_acceleration<T: Real>(model: &Model) -> Motion<T> {
    Motion { ang: nalgebra::Vector3::zeros(), lin: -crate::spatial::vector::<T>(&model.gravity) }
}
