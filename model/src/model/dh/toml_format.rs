//! DH tables in TOML (the format: the [`dh`](super) module docs), read with the `toml` crate.

use super::{Convention, DhJoint, DhTable, Tool};
use crate::model::{Error, JointKind, Model, Problem, TomlDescription};
use nalgebra::Matrix3;
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlTable {
    name: String,
    convention: Convention,
    gravity: [f64; 3],
    tip_frame: String,
    tool: Option<TomlTool>,
    /// No `[[joint]]` at all is the zero-DoF error, not a missing key.
    #[serde(default)]
    joint: Vec<TomlJoint>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlTool {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum TomlJointType {
    Revolute,
    Prismatic,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlJoint {
    name: String,
    #[serde(rename = "type")]
    kind: TomlJointType,
    a: f64,
    alpha: f64,
    d: f64,
    theta_offset: f64,
    qlim: [f64; 2],
    mass: f64,
    com: [f64; 3],
    inertia: TomlInertia,
}

/// An inertia tensor's six entries (`inertia = { ixx = .., ... }`), shared by the TOML formats.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TomlInertia {
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixy: f64,
    ixz: f64,
    iyz: f64,
}

impl TomlInertia {
    /// The symmetric tensor.
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(self.ixx, self.ixy, self.ixz, self.ixy, self.iyy, self.iyz, self.ixz, self.iyz, self.izz)
    }
}

/// The table in a TOML text.
pub fn parse_toml(text: &str) -> Result<DhTable, Problem> {
    let t: TomlTable =
        toml::from_str(text).map_err(|e| Problem::Parse(format!("invalid DH table: {}", e.to_string().trim_end())))?;
    let n = t.joint.len();
    if n == 0 {
        return Err(Problem::NoDof);
    }
    let last = format!("link{n}");
    let tool = match t.tool {
        Some(tool) => {
            if (0..=n).any(|i| t.tip_frame == format!("link{i}")) {
                return Err(Problem::Dh(format!(
                    "tip_frame `{}` names a DH frame, but a tool is given: name the tool frame",
                    t.tip_frame
                )));
            }
            Some(Tool { name: t.tip_frame, xyz: tool.xyz, rpy: tool.rpy })
        }
        None if t.tip_frame == last => None,
        None => {
            return Err(Problem::Dh(format!(
                "tip_frame `{}` must be `{last}` (DH frame {{{n}}}) when there is no tool",
                t.tip_frame
            )))
        }
    };
    let joints = t
        .joint
        .into_iter()
        .map(|j| DhJoint {
            name: Some(j.name),
            kind: match j.kind {
                TomlJointType::Revolute => JointKind::Revolute,
                TomlJointType::Prismatic => JointKind::Prismatic,
            },
            a: j.a,
            alpha: j.alpha,
            d: j.d,
            theta_offset: j.theta_offset,
            qlim: Some(j.qlim),
            mass: j.mass,
            com: j.com,
            inertia: j.inertia.matrix(),
        })
        .collect();
    Ok(DhTable { name: t.name, convention: t.convention, gravity: t.gravity, joints, tool, snap: 0.0 })
}

impl TomlDescription for DhTable {
    fn parse(text: &str) -> Result<Self, Problem> {
        parse_toml(text)
    }
    fn model(&self) -> Result<Model, Problem> {
        self.build()
    }
}

/// Reads the table of a DH TOML file.
pub fn read_file(path: &Path) -> Result<DhTable, Error> {
    DhTable::read_file(path)
}

/// Reads a DH TOML file into a model.
pub fn load_file(path: &Path) -> Result<Model, Error> {
    DhTable::load_file(path)
}

/// Reads a DH TOML text into a model.
pub fn load_str(text: &str) -> Result<Model, Error> {
    DhTable::load_str(text)
}
