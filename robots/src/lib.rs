//! Ready robots: the bundled descriptions (`descriptions/`, with their licence
//! notes), compiled by `robot!` (feature `compiled`) and as models for the
//! generic engine (feature `models`); both are default features.
//!
//! ```
//! let panda = articulate_robots::models::panda();
//! assert_eq!(panda.dof(), 7);
//! assert_eq!(panda.tip_frame().name, "panda_hand_tcp");
//! ```
//!
//! Missing docs are an error here: a public item that `robot!` generates without
//! a doc comment fails this crate's build (and would warn in a user's crate).
#![deny(missing_docs)]

/// The bundled robots compiled by `robot!`: straight-line code for each, with
/// the derivatives of the dynamics (`derivatives = true`: the `Derivatives` trait;
/// the Panda's also four states at a time: `lanes = 4`, for batches).
#[cfg(feature = "compiled")]
pub mod generated {
    use articulate_macros::robot;

    robot!(Planar2R, dh = "descriptions/planar2r.toml", derivatives = true, runtime = ::articulate_runtime);
    robot!(Planar3R, dh = "descriptions/planar3r.toml", derivatives = true, runtime = ::articulate_runtime);
    robot!(Puma560, dh = "descriptions/puma560.toml", derivatives = true, runtime = ::articulate_runtime);
    robot!(Puma560Notes, dh = "descriptions/puma560_notes.toml", derivatives = true, runtime = ::articulate_runtime);
    robot!(PandaMdh, dh = "descriptions/panda_mdh.toml", derivatives = true, runtime = ::articulate_runtime);
    robot!(Ur5, urdf = "descriptions/ur5.urdf", tip = "tool0", derivatives = true, runtime = ::articulate_runtime);
    robot!(
        Iiwa,
        urdf = "descriptions/iiwa.urdf",
        tip = "lbr_iiwa_link_7",
        derivatives = true,
        runtime = ::articulate_runtime
    );
    robot!(
        Panda,
        urdf = "descriptions/panda.urdf",
        root = "panda_link0",
        tip = "panda_hand_tcp",
        lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 },
        derivatives = true,
        lanes = 4,
        runtime = ::articulate_runtime
    );
}

#[cfg(feature = "compiled")]
pub use generated::*;

/// The description files, embedded.
pub mod descriptions {
    /// `panda.urdf`: Franka Emika Panda, arm and hand (URDF).
    pub const PANDA_URDF: &str = include_str!("../descriptions/panda.urdf");
    /// `ur5.urdf`: Universal Robots UR5 (URDF).
    pub const UR5_URDF: &str = include_str!("../descriptions/ur5.urdf");
    /// `iiwa.urdf`: KUKA LBR iiwa 7, simplified inertias (URDF).
    pub const IIWA_URDF: &str = include_str!("../descriptions/iiwa.urdf");
    /// `puma560.toml`: PUMA 560, standard DH table.
    pub const PUMA560_TOML: &str = include_str!("../descriptions/puma560.toml");
    /// `puma560_notes.toml`: PUMA 560, the course notes' standard DH table.
    pub const PUMA560_NOTES_TOML: &str = include_str!("../descriptions/puma560_notes.toml");
    /// `planar2r.toml`: planar 2R arm, standard DH table.
    pub const PLANAR2R_TOML: &str = include_str!("../descriptions/planar2r.toml");
    /// `planar3r.toml`: planar 3R arm, standard DH table.
    pub const PLANAR3R_TOML: &str = include_str!("../descriptions/planar3r.toml");
    /// `panda_mdh.toml`: Franka Emika Panda arm (no hand), modified DH table.
    pub const PANDA_MDH_TOML: &str = include_str!("../descriptions/panda_mdh.toml");

    /// The folder of the description files, for tools that want paths.
    pub fn dir() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("descriptions")
    }
}

/// The bundled robots as [`Model`](articulate_runtime::Model)s, as the reference values (Pinocchio) see them:
/// every angle as written.
#[cfg(feature = "models")]
pub mod models {
    use super::descriptions::*;
    use articulate_runtime::model::{dh, urdf, urdf::UrdfOptions};
    use articulate_runtime::Model;

    fn urdf(text: &str, options: UrdfOptions, snap: f64) -> Model {
        urdf::load_str(text, &options.snap(snap)).expect("bundled URDF loads")
    }

    fn dh(text: &str, snap: f64) -> Model {
        dh::parse_toml(text).expect("bundled DH table parses").snap(snap).build().expect("bundled DH table loads")
    }

    /// Defines each robot's model, read with angles as written, and in
    /// [`compiled`] as `robot!` reads it (angles snapped at
    /// [`SNAP_TOLERANCE`](articulate_runtime::model::SNAP_TOLERANCE)).
    macro_rules! bundled {
        ($($(#[doc = $doc:literal])* $name:ident($snap:ident) => $load:expr;)*) => {
            $(
                $(#[doc = $doc])*
                pub fn $name() -> Model {
                    let load = |$snap: f64| $load;
                    load(0.0)
                }
            )*

            /// The bundled robots as `robot!` compiles them: the same models with
            /// angles within [`SNAP_TOLERANCE`](articulate_runtime::model::SNAP_TOLERANCE)
            /// of a multiple of π/2 read as exact.
            pub mod compiled {
                use super::*;
                $(
                    $(#[doc = $doc])*
                    pub fn $name() -> Model {
                        let load = |$snap: f64| $load;
                        load(articulate_runtime::model::SNAP_TOLERANCE)
                    }
                )*
            }
        };
    }

    bundled! {
        /// Franka Emika Panda, 7 DoF, fingers locked at 0, tip `panda_hand_tcp`.
        panda(snap) => urdf(
            PANDA_URDF,
            UrdfOptions::chain("panda_link0", "panda_hand_tcp")
                .lock("panda_finger_joint1", 0.0)
                .lock("panda_finger_joint2", 0.0),
            snap,
        );
        /// Universal Robots UR5, 6 DoF, tip `tool0`.
        ur5(snap) => urdf(UR5_URDF, UrdfOptions::tip("tool0"), snap);
        /// KUKA LBR iiwa 7 (simplified inertias), 7 DoF, tip `lbr_iiwa_link_7`.
        iiwa(snap) => urdf(IIWA_URDF, UrdfOptions::tip("lbr_iiwa_link_7"), snap);
        /// PUMA 560 in standard DH (Corke's parameters), 6 DoF, tip `link6`.
        puma560(snap) => dh(PUMA560_TOML, snap);
        /// PUMA 560 in the course notes' standard DH table (Corke's arm, other joint
        /// conventions for joints 3–5, d3 = 0.1502), 6 DoF, tip `link6`.
        puma560_notes(snap) => dh(PUMA560_NOTES_TOML, snap);
        /// Planar 2R arm (standard DH), gravity along −y.
        planar2r(snap) => dh(PLANAR2R_TOML, snap);
        /// Planar 3R arm (standard DH), gravity along −y.
        planar3r(snap) => dh(PLANAR3R_TOML, snap);
        /// Franka Emika Panda arm in modified DH (no hand), tip `flange`.
        panda_mdh(snap) => dh(PANDA_MDH_TOML, snap);
    }

    /// Every bundled robot with its name.
    pub fn all() -> Vec<(&'static str, Model)> {
        vec![
            ("panda", panda()),
            ("ur5", ur5()),
            ("iiwa", iiwa()),
            ("puma560", puma560()),
            ("puma560_notes", puma560_notes()),
            ("planar2r", planar2r()),
            ("planar3r", planar3r()),
            ("panda_mdh", panda_mdh()),
        ]
    }
}
