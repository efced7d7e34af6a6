//! Floating-base robots: the model's tree on a free-flying base body
//! (Pinocchio's free-flyer root joint), for legged robots and humanoids.
//!
//! The model is the one the fixed-base engine reads, loaded with a floating
//! base ([`Base::Floating`], `UrdfOptions::floating()`): its joints, frames and
//! gravity, plus the base body's inertia. Everything in the joints' scratch
//! (`FloatingData::joints`, a fixed-base [`Data`](crate::Data)) is in the base
//! frame; the results here are in the world frame.
//!
//! Conventions (Pinocchio's, so states move between tools unchanged), with `n`
//! joints, `nq = n + 7` and `nv = n + 6`:
//! - `q = [p; (x, y, z, w); q_joints]`: the base's origin in the world, its
//!   orientation as a unit quaternion (normalised where it enters; farther than
//!   [`QUATERNION_TOLERANCE`] from a unit one is an `Err`), the joint positions;
//! - `v = [v_base; ω_base; q̇_joints]`: the base origin's linear and angular
//!   velocity, both in **base** axes, then the joint rates (`a`, `q̈`: their rates);
//! - `τ = [f_base; n_base; τ_joints]`: the spatial force on the base (force,
//!   then moment about its origin, in base axes; zero on a robot that is not
//!   pushed), then the joint torques;
//! - Jacobians: rows the linear velocity of the frame's origin, then the
//!   angular velocity, in world axes (`LOCAL_WORLD_ALIGNED`); columns `v`'s entries.
//!
//! [`Configuration`] and [`Velocity`] are the typed views (the base's pose as a
//! [`Transform`], its twist as a [`Motion`]); [`integrate`] and [`difference`]
//! are `q ⊕ v` and `q₁ ⊖ q₀` on SE(3) × ℝⁿ. Each algorithm takes the model,
//! its [`FloatingData`] and the state as slices, and allocates nothing.

mod aba;
mod centroidal;
mod configuration;
mod contact;
mod crba;
mod data;
mod derivatives;
mod energy;
mod jacobian;
mod kinematics;
mod rnea;

pub use crate::algorithms::AbaDerivatives;
pub use aba::aba;
pub use centroidal::{center_of_mass, center_of_mass_jacobian, centroidal_momentum, centroidal_momentum_matrix};
pub use configuration::{difference, integrate, nq, nv, Configuration, Velocity, QUATERNION_TOLERANCE};
pub use contact::{contact_dynamics, ContactData, CONTACT_RANK_TOLERANCE};
pub use crba::crba;
pub use data::FloatingData;
pub use derivatives::{aba_derivatives, mass_matrix_inverse, rnea_derivatives};
pub use energy::{kinetic_energy, potential_energy};
pub use jacobian::{frame_jacobian, frame_jacobian_dot_times_v};
pub use kinematics::forward_kinematics;
pub use rnea::{gravity, newton_euler, nonlinear_effects, rnea};

use crate::model::{Base, Error, Model, Problem};
use crate::spatial::{vector, Force, Inertia, Motion, Transform};
use crate::Real;
use nalgebra::Vector3;

/// The base body's inertia; an `Err` for a fixed-base model.
pub(crate) fn base_inertia(model: &Model) -> Result<&Inertia<f64>, Error> {
    match &model.base {
        Base::Floating(inertia) => Ok(inertia),
        Base::Fixed => Err(Problem::FixedBase.into()),
    }
}

/// The robot's whole mass, the base's included.
pub fn total_mass(model: &Model) -> Result<f64, Error> {
    Ok(base_inertia(model)?.mass + model.total_mass())
}

/// `Ok` when `x` has `expected` entries.
pub(crate) fn check_len<T>(what: &'static str, expected: usize, x: &[T]) -> Result<(), Error> {
    if x.len() == expected {
        Ok(())
    } else {
        Err(Problem::Dimension { what, expected, got: x.len() }.into())
    }
}

/// Reads `q` (the base's pose into `data.base`) and places the joints in the
/// base frame; returns the base body's inertia and the joint positions.
pub(crate) fn placements<'m, 'q, T: Real>(
    model: &'m Model,
    data: &mut FloatingData<T>,
    q: &'q [T],
) -> Result<(&'m Inertia<f64>, &'q [T]), Error> {
    let (inertia, joints) = read_configuration(model, data, q)?;
    crate::algorithms::placements(model, &mut data.joints, joints)?;
    Ok((inertia, joints))
}

/// Reads `q`: the base's pose into `data.base`; returns the base body's inertia
/// and the joint positions (`data` checked to be made for `model`).
pub(crate) fn read_configuration<'m, 'q, T: Real>(
    model: &'m Model,
    data: &mut FloatingData<T>,
    q: &'q [T],
) -> Result<(&'m Inertia<f64>, &'q [T]), Error> {
    let inertia = base_inertia(model)?;
    data.check(model)?;
    let config = Configuration::read(model, q)?;
    data.base = config.base;
    Ok((inertia, config.joints))
}

/// The acceleration that stands for gravity, in base axes: `[0; −Rᵀ g]`.
pub(crate) fn gravity_acceleration<T: Real>(model: &Model, base: &Transform<T>) -> Motion<T> {
    Motion { ang: Vector3::zeros(), lin: -(base.rot.transpose() * vector::<T>(&model.gravity)) }
}

/// `out[0..6] = [lin; ang]`: Pinocchio's order of the base's entries.
pub(crate) fn write_base<T: Real>(lin: &Vector3<T>, ang: &Vector3<T>, out: &mut [T]) {
    out[..3].copy_from_slice(lin.as_slice());
    out[3..6].copy_from_slice(ang.as_slice());
}

/// The force `[n; f]` of the first six entries `[f; n]` of `tau`.
pub(crate) fn read_force<T: Real>(tau: &[T]) -> Force<T> {
    Force { lin: Vector3::new(tau[0], tau[1], tau[2]), ang: Vector3::new(tau[3], tau[4], tau[5]) }
}
