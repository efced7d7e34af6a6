//! The runtime of articulate: the robot model, spatial algebra, and the
//! generic (interpreted) kinematics and dynamics engine.
#![cfg_attr(not(feature = "std"), no_std)]

pub mod scalar;
pub mod spatial;

#[cfg(feature = "std")]
pub mod algorithms;
#[cfg(feature = "std")]
mod data;
#[cfg(feature = "std")]
pub mod model;

#[cfg(feature = "std")]
pub use data::Data;
#[cfg(feature = "std")]
pub use model::{Error, Model};
pub use scalar::Real;
