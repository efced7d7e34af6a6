//! The runtime of articulate: the robot model, spatial algebra, the generic
//! (interpreted) kinematics and dynamics engine, and what is built on the
//! [`Robot`] trait: rotations, manipulability, inverse kinematics, mobile robots
//! (control-affine systems), QPs and CLF/CBF control.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

pub mod affine;
pub mod cbf;
pub mod control;
pub mod ik;
pub mod linalg;
pub mod manipulability;
pub mod mobile;
pub mod qp;
mod robot;
pub mod rotation;
pub mod scalar;
pub mod sim;
pub mod spatial;
pub mod trajectory;
mod trig;

#[cfg(feature = "std")]
pub mod algorithms;
#[cfg(feature = "std")]
mod data;
#[cfg(feature = "std")]
mod generic;
#[cfg(feature = "std")]
pub mod model;

#[cfg(feature = "std")]
pub use data::Data;
#[cfg(feature = "std")]
pub use generic::GenericRobot;
#[cfg(feature = "std")]
pub use model::{Error, Model};
pub use nalgebra;
pub use robot::Robot;
pub use scalar::Real;
