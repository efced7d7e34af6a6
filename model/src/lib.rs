//! The robot model of articulate and the algorithms that read it: what the
//! `robot!` compiler needs, and nothing it does not.
//!
//! - [`spatial`]: spatial algebra (Featherstone) on nalgebra types;
//! - [`scalar`]: the [`Real`] trait every algorithm is written over (`f64`,
//!   `f32`, or the compiler's symbolic scalar);
//! - [`model`] (with `std`): the [`Model`], read from URDF (urdf-rs) or DH
//!   tables, validated, angles optionally snapped;
//! - [`algorithms`] (with `std`): forward kinematics, Jacobians, CRBA, RNEA,
//!   ABA, `Lᵀ D L` of `M`, Coriolis, Christoffel symbols, energies, the
//!   derivatives of RNEA, gravity and forward dynamics, over any [`Real`], with their
//!   scratch [`Data`];
//! - [`floating`] (with `std`): the same algorithms on a free-flying base
//!   (legged robots, humanoids), in Pinocchio's conventions.
//!
//! The generic engine (`GenericRobot`) and everything built on the `Robot`
//! trait live in `articulate-runtime`, which re-exports this crate's modules;
//! users write `articulate::runtime::model::...`. Guide: `docs/model.md`.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

pub mod linalg;
pub mod random;
pub mod scalar;
pub mod spatial;
pub mod trig;

#[cfg(feature = "std")]
pub mod algorithms;
#[cfg(feature = "std")]
mod data;
#[cfg(feature = "std")]
pub mod floating;
#[cfg(feature = "std")]
pub mod model;

#[cfg(feature = "std")]
pub use data::Data;
#[cfg(feature = "std")]
pub use model::{Error, Model};
pub use nalgebra;
pub use scalar::Real;
