//! Denavit–Hartenberg tables: built inline or read from TOML.
//!
//! Standard (distal) convention: `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`; joint
//! `i` moves about (along) `z_{i-1}` and link `i` is fixed to frame `{i}`.
//! Modified (proximal, Craig) convention: `A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`,
//! the row of joint `i` holding `a_{i-1}, α_{i-1}`; joint `i` moves about `z_i`.
//! Revolute: `θ_i = q_i + θ_offset`, `d_i = d`; prismatic: `θ_i = θ_offset`,
//! `d_i = q_i + d`. Each link's mass, centre of mass and inertia (about the
//! centre of mass, axes of frame `{i}`) are given in DH frame `{i}`.
//!
//! The TOML format (every key required except `tool`):
//! ```toml
//! name = "puma560"
//! convention = "standard_dh"        # or "modified_dh"
//! gravity = [0.0, 0.0, -9.81]       # base frame {0}
//! tip_frame = "link6"               # "link<n>", or the tool frame's name
//! # tool = { xyz = [0, 0, 0.1], rpy = [0, 0, 0] }  # T_tip = T_n Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)
//!
//! [[joint]]
//! name = "joint1"
//! type = "revolute"                 # or "prismatic"
//! a = 0.0
//! alpha = 1.5707963267948966
//! d = 0.0
//! theta_offset = 0.0
//! qlim = [-2.79, 2.79]
//! mass = 0.0
//! com = [0.0, 0.0, 0.0]
//! inertia = { ixx = 0.0, iyy = 0.35, izz = 0.0, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
//! ```
//! The model has frames `link0` (the base, DH frame `{0}`), `link1`..`link<n>`
//! and, with a tool, the tip frame.

use super::{JointKind, Limits, Model, ModelBuilder, Problem, Snapping};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};

#[cfg(feature = "toml")]
pub(crate) mod toml_format;
#[cfg(feature = "toml")]
pub use toml_format::{load_file, load_str, parse_toml, read_file};

/// Which DH convention a table follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "toml", derive(serde::Deserialize))]
pub enum Convention {
    /// Distal: `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)`.
    #[cfg_attr(feature = "toml", serde(rename = "standard_dh"))]
    Standard,
    /// Proximal (Craig): `A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)`.
    #[cfg_attr(feature = "toml", serde(rename = "modified_dh"))]
    Modified,
}

/// One row of a DH table and the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct DhJoint {
    /// The joint's name (`None`: `joint<i>`, from 1).
    pub name: Option<String>,
    /// `Revolute` or `Prismatic`.
    pub kind: JointKind,
    /// Link length `a`, m (`a_{i-1}` in the modified convention).
    pub a: f64,
    /// Link twist `α`, rad (`α_{i-1}` in the modified convention).
    pub alpha: f64,
    /// Link offset `d`, m (added to `q` for a prismatic joint).
    pub d: f64,
    /// Joint angle offset, rad: `θ = q + θ_offset` (revolute), `θ = θ_offset` (prismatic).
    pub theta_offset: f64,
    /// `[lower, upper]`; a revolute joint without them is continuous.
    pub qlim: Option<[f64; 2]>,
    /// The link's mass, kg.
    pub mass: f64,
    /// Centre of mass in frame `{i}`.
    pub com: [f64; 3],
    /// Inertia about the centre of mass, axes of frame `{i}`.
    pub inertia: Matrix3<f64>,
}

impl DhJoint {
    /// A massless revolute joint with parameters `a, α, d`.
    pub fn revolute(a: f64, alpha: f64, d: f64) -> Self {
        DhJoint {
            name: None,
            kind: JointKind::Revolute,
            a,
            alpha,
            d,
            theta_offset: 0.0,
            qlim: None,
            mass: 0.0,
            com: [0.0; 3],
            inertia: Matrix3::zeros(),
        }
    }

    /// A massless prismatic joint with parameters `a, α, θ_offset`.
    pub fn prismatic(a: f64, alpha: f64, theta_offset: f64) -> Self {
        DhJoint { kind: JointKind::Prismatic, theta_offset, ..Self::revolute(a, alpha, 0.0) }
    }

    /// Names the joint.
    pub fn name(mut self, name: &str) -> Self {
        self.name = Some(name.into());
        self
    }

    /// The joint angle offset `θ_offset`, rad.
    pub fn theta_offset(mut self, offset: f64) -> Self {
        self.theta_offset = offset;
        self
    }

    /// The `d` offset (of `q` for a prismatic joint).
    pub fn d(mut self, d: f64) -> Self {
        self.d = d;
        self
    }

    /// The joint limits `[lower, upper]`, rad (m).
    pub fn limits(mut self, lower: f64, upper: f64) -> Self {
        self.qlim = Some([lower, upper]);
        self
    }

    /// The link's mass, centre of mass and inertia about it, in frame `{i}`.
    pub fn body(mut self, mass: f64, com: [f64; 3], inertia: Matrix3<f64>) -> Self {
        self.mass = mass;
        self.com = com;
        self.inertia = inertia;
        self
    }
}

/// A DH table: the inline way to describe a serial robot.
///
/// ```
/// use articulate_model::model::dh::{DhJoint, DhTable};
/// use nalgebra::Matrix3;
/// let rod = |m: f64, l: f64| Matrix3::from_diagonal(&[0.0, m * l * l / 12.0, m * l * l / 12.0].into());
/// let model = DhTable::standard("planar2r")
///     .gravity([0.0, -9.81, 0.0])
///     .joint(DhJoint::revolute(1.0, 0.0, 0.0).body(1.2, [-0.5, 0.0, 0.0], rod(1.2, 1.0)))
///     .joint(DhJoint::revolute(0.8, 0.0, 0.0).body(0.9, [-0.4, 0.0, 0.0], rod(0.9, 0.8)))
///     .build()
///     .unwrap();
/// assert_eq!(model.dof(), 2);
/// assert_eq!(model.tip_frame().name, "link2");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DhTable {
    /// The robot's name.
    pub name: String,
    /// Standard or modified DH.
    pub convention: Convention,
    /// Gravity in the base frame `{0}`, m/s².
    pub gravity: [f64; 3],
    /// The rows, from the base: row `i` is joint `i` and the link it moves.
    pub joints: Vec<DhJoint>,
    /// The tip frame, fixed in frame `{n}`.
    pub tool: Option<Tool>,
    /// The angle-snapping tolerance, rad (default 0: every angle as written;
    /// `robot!` reads with [`SNAP_TOLERANCE`](super::SNAP_TOLERANCE)): `α`,
    /// `θ_offset` and the tool's angles. See [`Snapping`].
    pub snap: f64,
}

/// A tip frame at `Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)` in frame `{n}`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tool {
    /// The frame's name.
    pub name: String,
    /// Its origin in frame `{n}`, m.
    pub xyz: [f64; 3],
    /// Its roll, pitch and yaw, rad.
    pub rpy: [f64; 3],
}

impl DhTable {
    /// An empty standard-DH table, gravity `(0, 0, −9.81)`.
    pub fn standard(name: &str) -> Self {
        DhTable {
            name: name.into(),
            convention: Convention::Standard,
            gravity: [0.0, 0.0, -9.81],
            joints: vec![],
            tool: None,
            snap: 0.0,
        }
    }

    /// An empty modified-DH table, gravity `(0, 0, −9.81)`.
    pub fn modified(name: &str) -> Self {
        DhTable { convention: Convention::Modified, ..Self::standard(name) }
    }

    /// Gravity in the base frame `{0}`, m/s².
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = g;
        self
    }

    /// Appends a row (the next joint, further from the base).
    pub fn joint(mut self, j: DhJoint) -> Self {
        self.joints.push(j);
        self
    }

    /// A tip frame `name` at `Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)` in frame `{n}`.
    pub fn tool(mut self, name: &str, xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        self.tool = Some(Tool { name: name.into(), xyz, rpy });
        self
    }

    /// Reads angles within `tolerance` of a multiple of π/2 as exact (see [`Snapping`]).
    pub fn snap(mut self, tolerance: f64) -> Self {
        self.snap = tolerance;
        self
    }

    /// The model of this table.
    pub fn build(&self) -> Result<Model, Problem> {
        let mut b = ModelBuilder::new(&self.name, "link0", Vector3::from(self.gravity));
        *b.snapping() = Snapping::new(self.snap)?;
        let mut link_in_joint = Transform::identity(); // frame {i-1} in joint frame i-1
        for (i, row) in self.joints.iter().enumerate() {
            let n = i + 1;
            let name = row.name.clone().unwrap_or_else(|| format!("joint{n}"));
            let at = |what: &str, x: f64| {
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(Problem::NonFinite { what: format!("`{what}` of DH row {n} (joint `{name}`)") })
                }
            };
            let (a, alpha, d, offset) =
                (at("a", row.a)?, at("alpha", row.alpha)?, at("d", row.d)?, at("theta_offset", row.theta_offset)?);
            let prismatic = match row.kind {
                JointKind::Prismatic => true,
                JointKind::Revolute | JointKind::Continuous => false,
            };
            let tz = Transform::translation(Vector3::new(0.0, 0.0, d));
            let (placement, link) = match self.convention {
                Convention::Standard => {
                    let rz = link_in_joint.compose(&b.snapping().rotation(&Vector3::z(), offset));
                    let rx = b.snapping().rotation(&Vector3::x(), alpha);
                    let tail = Transform::translation(Vector3::new(a, 0.0, 0.0)).compose(&rx);
                    if prismatic {
                        (rz.compose(&tz), tail)
                    } else {
                        (rz, tz.compose(&tail))
                    }
                }
                Convention::Modified => {
                    let rx = b.snapping().rotation(&Vector3::x(), alpha);
                    let head = rx.compose(&Transform::translation(Vector3::new(a, 0.0, 0.0)));
                    let rz = b.snapping().rotation(&Vector3::z(), offset);
                    (head.compose(&rz).compose(&tz), Transform::identity())
                }
            };
            let limits = match row.qlim {
                Some([lower, upper]) => {
                    at("qlim", lower)?;
                    at("qlim", upper)?;
                    if lower > upper {
                        return Err(Problem::Dh(format!(
                            "DH row {n} (joint `{name}`): qlim [{lower}, {upper}] has lower > upper"
                        )));
                    }
                    Some(Limits { lower, upper, velocity: None, effort: None })
                }
                None => None,
            };
            let kind = match (prismatic, limits) {
                (true, _) => JointKind::Prismatic,
                (false, Some(_)) => JointKind::Revolute,
                (false, None) => JointKind::Continuous,
            };
            let parent = i.checked_sub(1);
            let j = b.add_joint(&name, kind, Vector3::z(), parent, placement, limits)?;
            let link_name = format!("link{n}");
            b.add_body(&link_name, Some(j), &link, row.mass, Vector3::from(row.com), row.inertia)?;
            b.add_frame(&link_name, Some(j), link)?;
            link_in_joint = link;
        }
        if let Some(tool) = &self.tool {
            if self.joints.is_empty() {
                return Err(Problem::NoDof);
            }
            let placement = b.snapping().xyz_rpy(tool.xyz, tool.rpy);
            b.add_frame(&tool.name, Some(self.joints.len() - 1), link_in_joint.compose(&placement))?;
        }
        b.build()
    }
}
