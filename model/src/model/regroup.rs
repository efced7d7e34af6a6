//! Regrouped inertial parameters (Khalil & Kleinfinger 1987; Gautier 1990):
//! the same joint-space dynamics from fewer non-zero parameters.
//!
//! Part `B` of body `j`'s inertia that a rotation (revolute) or translation
//! (prismatic) of its joint leaves unchanged, and that exerts no effort on the
//! joint (`B Sⱼ = 0`), moves with the joint's parent whatever `qⱼ` is: it can
//! ride on the parent body instead. For a revolute joint of unit axis `a`,
//! `B = (m, (a·h) a, β (1 − a aᵀ))`: all the mass, the first moment along the
//! axis and, for a coordinate axis, the share `β` of the rotational inertia
//! that zeroes one of its other diagonal entries (Khalil's `XXR = XX − YY`).
//! For a prismatic joint, `B = (0, 0, Ī)`: the whole rotational inertia.
//! Moved from the tip to the base, parts that reach a fixed base vanish, and a
//! body on it keeps only what its own joint can feel: `aᵀĪa` (and its first
//! moment across the axis unless gravity is along it) for a revolute joint,
//! its mass for a prismatic one. A floating base body takes them on.
//!
//! The Lagrangian is unchanged (on a fixed base, its potential energy up to a constant), so is
//! every joint-space quantity: `M`, RNEA, `g`, `C`, forward dynamics, the
//! Christoffel symbols, the kinetic energy, equal to rounding. Body-level
//! quantities change: centre of mass, potential energy, the bodies'
//! momenta and forces. The compiler traces the joint-space functions on the
//! regrouped model, where the zeros fold away.

use super::{coordinate_axis, Base, Model};
use crate::spatial::Inertia;
use nalgebra::{Matrix3, Vector3};

impl Model {
    /// The model with its inertial parameters regrouped onto parents (module
    /// docs): the same joint-space dynamics, fewer non-zero parameters.
    pub fn regrouped(&self) -> Model {
        let mut model = self.clone();
        for j in (0..model.dof()).rev() {
            let joint = &self.joints[j];
            let moved = movable_part(joint.kind.is_rotational(), &joint.axis, &model.joints[j].inertia);
            let mut kept = model.joints[j].inertia - moved;
            let moved = moved.transformed(&joint.placement);
            match (joint.parent, &mut model.base) {
                (Some(p), _) => model.joints[p].inertia += moved,
                (None, Base::Floating(base)) => *base += moved,
                (None, Base::Fixed) => {
                    let gravity_along_axis =
                        (joint.placement.rot * joint.axis).cross(&self.gravity) == Vector3::zeros();
                    kept = felt_from_the_base(joint.kind.is_rotational(), &joint.axis, &kept, gravity_along_axis);
                }
            }
            model.joints[j].inertia = kept;
        }
        model
    }
}

/// The part `B` of `inertia` that its joint's motion leaves unchanged and that
/// exerts no effort on it (module docs).
fn movable_part(rotational: bool, axis: &Vector3<f64>, inertia: &Inertia<f64>) -> Inertia<f64> {
    if !rotational {
        return Inertia { mass: 0.0, first_moment: Vector3::zeros(), rot: inertia.rot };
    }
    let beta = match coordinate_axis(axis) {
        Some(k) => inertia.rot[((k + 2) % 3, (k + 2) % 3)],
        None => 0.0,
    };
    Inertia {
        mass: inertia.mass,
        first_moment: axis * axis.dot(&inertia.first_moment),
        rot: (Matrix3::identity() - axis * axis.transpose()) * beta,
    }
}

/// What a body hanging from the fixed base contributes to its joint's
/// dynamics: `aᵀĪa` about the axis (and the first moment, which gravity
/// across the axis pulls) for a revolute joint, the mass for a prismatic one.
fn felt_from_the_base(
    rotational: bool,
    axis: &Vector3<f64>,
    inertia: &Inertia<f64>,
    gravity_along_axis: bool,
) -> Inertia<f64> {
    if rotational {
        let about_axis = axis.dot(&(inertia.rot * axis));
        let first_moment = if gravity_along_axis { Vector3::zeros() } else { inertia.first_moment };
        Inertia { mass: 0.0, first_moment, rot: axis * axis.transpose() * about_axis }
    } else {
        Inertia { mass: inertia.mass, first_moment: Vector3::zeros(), rot: Matrix3::zeros() }
    }
}
