//! The runtime of articulate: the [`Robot`] trait, the generic (interpreted)
//! engine [`GenericRobot`] for any model loaded at run time, their floating-base
//! counterparts [`FloatingRobot`] and [`GenericFloating`] (legged robots, humanoids), and what is built
//! on the trait: rotations, manipulability, inverse kinematics, controllers,
//! simulation, trajectories, mobile robots (control-affine systems), QPs and
//! CLF/CBF control.
//!
//! The model, spatial algebra and algorithms come from `articulate-model` and
//! are re-exported here ([`model`], [`spatial`], [`scalar`], [`algorithms`]),
//! so that one path (`articulate::runtime::...`) serves everything.
//!
//! Features (all default here; opt-in through the `articulate` facade):
//! `std`; `urdf` and `toml` (loaders); `clarabel` (the clarabel QP backend);
//! `lie` (exact Lie derivatives by dual numbers); not default: `lanes` (the
//! SIMD type of `robot!(.., lanes = 4)`'s code), `rayon` (`batch::Parallel`). Guides in `docs/` of the
//! repository: `manipulators.md`, `mobile.md`, `safe-control.md`.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

pub mod affine;
#[cfg(feature = "std")]
pub mod balance;
pub mod batch;
pub mod cbf;
#[cfg(feature = "std")]
pub mod contact;
pub mod control;
mod derivatives;
mod floating_robot;
pub mod ik;
#[cfg(feature = "lanes")]
pub mod lanes;
pub mod linalg;
pub mod manipulability;
pub mod mobile;
pub mod optimal;
pub mod qp;
mod robot;
pub mod rotation;
#[cfg(feature = "std")]
pub mod screw;
pub mod sim;
pub mod trajectory;

#[cfg(feature = "std")]
mod generic;
#[cfg(feature = "std")]
mod generic_floating;

#[cfg(feature = "std")]
pub use articulate_model::{algorithms, floating, model, Data, Error, Model};
pub use articulate_model::{nalgebra, scalar, spatial, Real};
pub use derivatives::{Derivatives, FloatingDerivatives, ForwardDynamicsDerivatives, RneaDerivatives};
pub use floating_robot::{check_lengths, FloatingRobot};
#[cfg(feature = "std")]
pub use generic::GenericRobot;
#[cfg(feature = "std")]
pub use generic_floating::GenericFloating;
pub use robot::Robot;
