//! Ready robots: the bundled descriptions (`descriptions/`, with their licence
//! notes) and their models for the generic engine.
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

/// The bundled robots compiled by `robot!`: straight-line code for each.
pub mod generated {
    use articulate_macros::robot;

    robot!(Planar2R, dh = "descriptions/planar2r.toml", runtime = ::articulate_runtime);
    robot!(Planar3R, dh = "descriptions/planar3r.toml", runtime = ::articulate_runtime);
    robot!(Puma560, dh = "descriptions/puma560.toml", runtime = ::articulate_runtime);
    robot!(PandaMdh, dh = "descriptions/panda_mdh.toml", runtime = ::articulate_runtime);
    robot!(Ur5, urdf = "descriptions/ur5.urdf", tip = "tool0", runtime = ::articulate_runtime);
    robot!(Iiwa, urdf = "descriptions/iiwa.urdf", tip = "lbr_iiwa_link_7", runtime = ::articulate_runtime);
    robot!(
        Panda,
        urdf = "descriptions/panda.urdf",
        root = "panda_link0",
        tip = "panda_hand_tcp",
        lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 },
        runtime = ::articulate_runtime
    );
}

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

/// The bundled robots as [`Model`](articulate_runtime::Model)s, as the reference values (Pinocchio) see them.
pub mod models {
    use super::descriptions::*;
    use articulate_runtime::model::{dh, urdf, urdf::UrdfOptions};
    use articulate_runtime::Model;

    fn urdf(text: &str, options: UrdfOptions) -> Model {
        urdf::load_str(text, &options).expect("bundled URDF loads")
    }

    fn dh(text: &str) -> Model {
        dh::load_str(text).expect("bundled DH table loads")
    }

    /// Franka Emika Panda, 7 DoF, fingers locked at 0, tip `panda_hand_tcp`.
    pub fn panda() -> Model {
        let options = UrdfOptions::chain("panda_link0", "panda_hand_tcp")
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0);
        urdf(PANDA_URDF, options)
    }

    /// Universal Robots UR5, 6 DoF, tip `tool0`.
    pub fn ur5() -> Model {
        urdf(UR5_URDF, UrdfOptions::tip("tool0"))
    }

    /// KUKA LBR iiwa 7 (simplified inertias), 7 DoF, tip `lbr_iiwa_link_7`.
    pub fn iiwa() -> Model {
        urdf(IIWA_URDF, UrdfOptions::tip("lbr_iiwa_link_7"))
    }

    /// PUMA 560 in standard DH (Corke's parameters), 6 DoF, tip `link6`.
    pub fn puma560() -> Model {
        dh(PUMA560_TOML)
    }

    /// Planar 2R arm (standard DH), gravity along −y.
    pub fn planar2r() -> Model {
        dh(PLANAR2R_TOML)
    }

    /// Planar 3R arm (standard DH), gravity along −y.
    pub fn planar3r() -> Model {
        dh(PLANAR3R_TOML)
    }

    /// Franka Emika Panda arm in modified DH (no hand), tip `flange`.
    pub fn panda_mdh() -> Model {
        dh(PANDA_MDH_TOML)
    }

    /// Every bundled robot with its name.
    pub fn all() -> Vec<(&'static str, Model)> {
        vec![
            ("panda", panda()),
            ("ur5", ur5()),
            ("iiwa", iiwa()),
            ("puma560", puma560()),
            ("planar2r", planar2r()),
            ("planar3r", planar3r()),
            ("panda_mdh", panda_mdh()),
        ]
    }
}
