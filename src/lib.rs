//! articulate: a robot-model compiler for Rust.
//!
//! [`robot!`] compiles a URDF or a Denavit–Hartenberg table into straight-line
//! kinematics and dynamics for that robot alone; [`runtime`] holds the
//! `Robot` trait, the generic engine for models loaded at run time, and what is
//! built on them (IK, controllers, simulation, mobile robots, QP and CBF
//! control); [`robots`] the bundled robots (feature `robots`).
//!
//! ```
//! articulate::robot!(Puma560, dh = "robots/descriptions/puma560.toml");
//!
//! use articulate::runtime::Robot;
//! let q = [0.0, 0.5, -0.3, 0.0, 0.4, 0.0];
//! let tau = Puma560::gravity(&q);                 // the torques that hold it still
//! let qdd = Puma560.forward_dynamics(&q, &[0.0; 6], &tau.into());
//! assert!(qdd.norm() < 1e-9);
//! ```
//!
//! Features (the default is what `robot!` and the runtime's core need):
//! `urdf`, `toml` (models read from files at run time), `clarabel` (the
//! clarabel QP backend), `lie` (exact Lie derivatives by dual numbers),
//! `robots` (the bundled robots, compiled and as models), `lanes`
//! (`robot!(.., lanes = 4)`: four states per call in SIMD lanes), `rayon`
//! (batches over threads, `runtime::batch::Parallel`), `full` (all).
//!
//! Guides, in `docs/` of the repository: the model and its formats
//! (`model.md`), floating-base robots (`floating-base.md`), the compiler (`compiler.md`), manipulators (`manipulators.md`),
//! mobile robots (`mobile.md`), safe control (`safe-control.md`), benchmarks
//! (`benchmarks.md`), conventions (`conventions.md`), the crates
//! (`architecture.md`). Their code blocks, and the README's, run as this
//! crate's doctests.
#![warn(missing_docs)]

/// The README's and the guides' code blocks, run as doctests.
#[cfg(doctest)]
mod guides {
    #[doc = include_str!("../README.md")]
    struct Readme;
    #[doc = include_str!("../docs/model.md")]
    struct Model;
    #[doc = include_str!("../docs/floating-base.md")]
    struct FloatingBase;
    #[doc = include_str!("../docs/compiler.md")]
    struct Compiler;
    #[doc = include_str!("../docs/manipulators.md")]
    struct Manipulators;
    #[doc = include_str!("../docs/mobile.md")]
    struct Mobile;
    #[doc = include_str!("../docs/safe-control.md")]
    struct SafeControl;
    #[doc = include_str!("../docs/optimal-control.md")]
    struct OptimalControl;
    #[doc = include_str!("../docs/benchmarks.md")]
    struct Benchmarks;
    #[doc = include_str!("../docs/conventions.md")]
    struct Conventions;
    #[doc = include_str!("../docs/architecture.md")]
    struct Architecture;
}

pub use articulate_macros::robot;
pub use articulate_robots as robots;
pub use articulate_runtime as runtime;
