//! articulate: a robot-model compiler for Rust. [`robot!`] compiles a URDF or
//! DH description into straight-line code (FK, Jacobian, dynamics) for that
//! robot; [`runtime`] holds the robot model and the generic engine
//! ([`runtime::algorithms`], checked against Pinocchio) and what is written
//! once over the [`runtime::Robot`] trait for both: rotations, manipulability,
//! closed-form and numerical IK, controllers, simulation and trajectories,
//! mobile robots, QPs and CLF/CBF control; [`robots`] the bundled robots.
//!
//! ```
//! use articulate::runtime::algorithms::{crba, forward_kinematics, rnea};
//! let model = articulate::robots::models::puma560();
//! let mut data = model.data();
//! let q = [0.0, 0.5, -0.3, 0.0, 0.4, 0.0];
//! let tip = forward_kinematics(&model, &mut data, &q)?[model.tip];
//! println!("tip at {}", tip.trans);
//! let m = crba(&model, &mut data, &q)?;
//! assert!(m[(0, 0)] > 0.0);
//! let tau = rnea(&model, &mut data, &q, &[0.0; 6], &[0.0; 6])?;
//! assert_eq!(tau.len(), 6);
//! # Ok::<(), articulate::runtime::Error>(())
//! ```
#![warn(missing_docs)]

#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub use articulate_macros::robot;
pub use articulate_robots as robots;
pub use articulate_runtime as runtime;
