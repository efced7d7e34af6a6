//! Product-of-exponentials descriptions (Lynch & Park, *Modern Robotics* §4.1):
//! the tip's home pose `M` and each joint's screw axis `Sᵢ = (ωᵢ, vᵢ)` at the
//! home pose (`q = 0`), in the space frame or in the body (tip) frame, so that
//! `T(q) = e^[S₁]q₁ ⋯ e^[Sₙ]qₙ M = M e^[B₁]q₁ ⋯ e^[Bₙ]qₙ`.
//!
//! A revolute joint's screw has a unit `ω` and `v = −ω × r` for a point `r` on
//! its axis (pitch `ω·v = 0`); a prismatic joint's has `ω = 0` and a unit `v`.
//! The table becomes the same [`Model`] as URDF and DH: joint `i`'s frame is
//! parallel to the space frame at home, its origin the point of the axis
//! nearest the space origin (`ω × v`; a prismatic joint keeps its parent's),
//! a frame named after the joint on it; the tip frame is `M`. Each link's mass, centre of
//! mass and inertia about it are given at the home pose in the space frame.
//!
//! The TOML format (`qlim` optional for continuous joints):
//! ```toml
//! name = "arm"
//! gravity = [0.0, 0.0, -9.81]
//! frame = "space"                   # the screws' frame: "space" or "body"
//! tip_frame = "tool"
//! M = [[1.0, 0.0, 0.0, 0.8], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.3], [0.0, 0.0, 0.0, 1.0]]
//!
//! [[joint]]
//! name = "shoulder"
//! type = "revolute"                 # or "continuous", "prismatic"
//! screw = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]   # (ω, v)
//! qlim = [-3.0, 3.0]
//! mass = 2.0
//! com = [0.2, 0.0, 0.3]             # space frame, home pose
//! inertia = { ixx = 0.01, iyy = 0.02, izz = 0.02, ixy = 0.0, ixz = 0.0, iyz = 0.0 }
//! ```
//! [`PoeTable::from_model`] goes the other way, for any chain: what
//! `articulate poe FILE` prints.

use super::{JointKind, Limits, Model, ModelBuilder, Problem, Snapping};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Matrix4, Vector3};

/// How far from exact a unit axis, a zero pitch or a rigid `M` may be: 1e-9.
pub const POE_TOLERANCE: f64 = 1e-9;

/// The frame the screw axes are given in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "toml", derive(serde::Deserialize))]
#[cfg_attr(feature = "toml", serde(rename_all = "lowercase"))]
pub enum ScrewFrame {
    /// The space (base) frame: `T = e^[S₁]q₁ ⋯ e^[Sₙ]qₙ M`.
    Space,
    /// The body (tip) frame at home: `T = M e^[B₁]q₁ ⋯ e^[Bₙ]qₙ`.
    Body,
}

/// One joint: its screw axis at home and the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct PoeJoint {
    /// The joint's name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// `(ω, v)` at the home pose, in the table's frame.
    pub screw: [f64; 6],
    /// `[lower, upper]`; required for revolute and prismatic joints.
    pub qlim: Option<[f64; 2]>,
    /// The link's mass, kg.
    pub mass: f64,
    /// Its centre of mass at home, space frame.
    pub com: [f64; 3],
    /// Its inertia about the centre of mass, space axes at home.
    pub inertia: Matrix3<f64>,
}

/// A product-of-exponentials description.
#[derive(Clone, Debug, PartialEq)]
pub struct PoeTable {
    /// The robot's name.
    pub name: String,
    /// Gravity in the space frame, m/s².
    pub gravity: [f64; 3],
    /// The screws' frame.
    pub frame: ScrewFrame,
    /// The tip frame's name.
    pub tip_frame: String,
    /// `M`: the tip's pose at home in the space frame.
    pub home: Matrix4<f64>,
    /// The joints, from the base.
    pub joints: Vec<PoeJoint>,
    /// The snapping tolerance of the axes (0: as written; see [`Snapping`]).
    pub snap: f64,
}

fn poe(message: String) -> Problem {
    Problem::Poe(message)
}

/// `M` as a rigid transform: an error unless its last row is `(0, 0, 0, 1)`
/// and its rotation orthonormal with determinant 1, to [`POE_TOLERANCE`].
fn rigid(m: &Matrix4<f64>) -> Result<Transform<f64>, Problem> {
    super::check::finite(|| "`M`".into(), m.as_slice())?;
    let rot: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let last = (m.row(3) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0)).amax();
    let orthonormal = (rot.transpose() * rot - Matrix3::identity()).amax();
    if last > POE_TOLERANCE || orthonormal > POE_TOLERANCE || rot.determinant() < 0.0 {
        return Err(poe(format!(
            "`M` is not a rigid transform: its last row is off (0, 0, 0, 1) by {last:e}, \
             RᵀR off the identity by {orthonormal:e}, det R = {}",
            rot.determinant()
        )));
    }
    Ok(Transform::new(rot, m.fixed_view::<3, 1>(0, 3).into_owned()))
}

impl PoeTable {
    /// Reads axis components within `tolerance` of 0 as 0 (see [`Snapping`]).
    pub fn snap(mut self, tolerance: f64) -> Self {
        self.snap = tolerance;
        self
    }

    /// The space-frame screw of joint `j`: `S = Ad_M B` for a body-frame table.
    fn space_screw(&self, j: &PoeJoint, home: &Transform<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let (w, v) =
            (Vector3::new(j.screw[0], j.screw[1], j.screw[2]), Vector3::new(j.screw[3], j.screw[4], j.screw[5]));
        match self.frame {
            ScrewFrame::Space => (w, v),
            ScrewFrame::Body => {
                let w = home.rot * w;
                (w, home.rot * v + home.trans.cross(&w))
            }
        }
    }

    /// The model of this table.
    pub fn build(&self) -> Result<Model, Problem> {
        let home = rigid(&self.home)?;
        let mut b = ModelBuilder::new(&self.name, "base", Vector3::from(self.gravity));
        *b.snapping() = Snapping::new(self.snap)?;
        let mut origin = Vector3::zeros(); // the previous joint frame's origin
        for (i, j) in self.joints.iter().enumerate() {
            super::check::finite(|| format!("the screw of joint `{}`", j.name), &j.screw)?;
            let (w, v) = self.space_screw(j, &home);
            let axis = match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    if (w.norm() - 1.0).abs() > POE_TOLERANCE {
                        return Err(poe(format!(
                            "joint `{}`: a revolute screw needs a unit ω, not |ω| = {} (ω = [{}, {}, {}])",
                            j.name,
                            w.norm(),
                            w.x,
                            w.y,
                            w.z
                        )));
                    }
                    if w.dot(&v).abs() > POE_TOLERANCE {
                        return Err(poe(format!(
                            "joint `{}`: the screw has pitch ω·v = {:e}: helical joints are not supported",
                            j.name,
                            w.dot(&v)
                        )));
                    }
                    let at = w.cross(&v);
                    let placement = Transform::translation(at - origin);
                    origin = at;
                    (w, placement)
                }
                JointKind::Prismatic => {
                    if w.norm() > POE_TOLERANCE || (v.norm() - 1.0).abs() > POE_TOLERANCE {
                        return Err(poe(format!(
                            "joint `{}`: a prismatic screw needs ω = 0 and a unit v, not |ω| = {}, |v| = {}",
                            j.name,
                            w.norm(),
                            v.norm()
                        )));
                    }
                    (v, Transform::identity())
                }
            };
            let (axis, placement) = axis;
            let limits = self.limits(j)?;
            let id = b.add_joint(&j.name, j.kind, axis, i.checked_sub(1), placement, limits)?;
            let com = Vector3::from(j.com) - origin;
            b.add_body(&j.name, Some(id), &Transform::identity(), j.mass, com, j.inertia)?;
            b.add_frame(&j.name, Some(id), Transform::identity())?;
        }
        if self.joints.is_empty() {
            return Err(Problem::NoDof);
        }
        let tip = Transform::new(home.rot, home.trans - origin);
        b.add_frame(&self.tip_frame, Some(self.joints.len() - 1), tip)?;
        b.set_tip(&self.tip_frame)?;
        b.build()
    }

    /// The joint's limits: required unless it is continuous.
    fn limits(&self, j: &PoeJoint) -> Result<Option<Limits>, Problem> {
        match (j.kind, j.qlim) {
            (JointKind::Continuous, None) => Ok(None),
            (JointKind::Continuous, Some(_)) => {
                Err(poe(format!("joint `{}`: a continuous joint has no `qlim`", j.name)))
            }
            (_, None) => Err(poe(format!("joint `{}`: `qlim` is required (or make it continuous)", j.name))),
            (_, Some([lower, upper])) => {
                super::check::finite(|| format!("the limits of joint `{}`", j.name), &[lower, upper])?;
                if lower > upper {
                    return Err(Problem::BadLimits { joint: j.name.clone(), lower, upper });
                }
                Ok(Some(Limits { lower, upper, velocity: None, effort: None }))
            }
        }
    }

    /// The space-frame PoE description of `model` at its home pose (`q = 0`):
    /// `M` the tip's pose, each joint's screw `(ω, −ω × p)` from its world
    /// axis `ω` and origin `p` (prismatic: `(0, ω)`), each body's mass, centre
    /// of mass and inertia about it in the space frame. An error unless every
    /// joint is on the chain from the base to the tip (a URDF tree: choose the
    /// chain with `tip`).
    pub fn from_model(model: &Model) -> Result<PoeTable, Problem> {
        let poses = home_poses(model);
        let tip = model.tip_frame();
        let chain: Vec<usize> = std::iter::successors(tip.joint, |&j| model.joints[j].parent).collect();
        // the tip's ancestors are distinct: they are all the joints when there are as many
        let off_chain = || (0..model.dof()).find(|j| !chain.contains(j));
        if let Some(off) = if chain.len() == model.dof() { None } else { off_chain() } {
            return Err(poe(format!(
                "joint `{}` is not on the chain from the base to the tip `{}`: a PoE description is a chain \
                 (choose one with `tip`)",
                model.joints[off].name, tip.name
            )));
        }
        let joints = model
            .joints
            .iter()
            .zip(&poses)
            .map(|(j, x)| {
                let w = x.rot * j.axis;
                let screw = match j.kind {
                    JointKind::Prismatic => [0.0, 0.0, 0.0, w.x, w.y, w.z],
                    _ => {
                        let v = -w.cross(&x.trans);
                        [w.x, w.y, w.z, v.x, v.y, v.z]
                    }
                };
                let i = &j.inertia;
                let (com, inertia) = if i.mass > 0.0 {
                    (x.act_point(&i.com()), x.rot * i.inertia_com() * x.rot.transpose())
                } else {
                    (x.trans, x.rot * i.rot * x.rot.transpose())
                };
                PoeJoint {
                    name: j.name.clone(),
                    kind: j.kind,
                    screw,
                    qlim: j.limits.map(|l| [l.lower, l.upper]),
                    mass: i.mass,
                    com: com.into(),
                    inertia: (inertia + inertia.transpose()) * 0.5,
                }
            })
            .collect();
        let tip_pose = match tip.joint {
            Some(j) => poses[j].compose(&tip.placement),
            None => tip.placement,
        };
        Ok(PoeTable {
            name: model.name.clone(),
            gravity: model.gravity.into(),
            frame: ScrewFrame::Space,
            tip_frame: tip.name.clone(),
            home: tip_pose.to_homogeneous(),
            joints,
            snap: 0.0,
        })
    }

    /// The table in the TOML format of the module docs, every number to full precision.
    pub fn to_toml(&self) -> String {
        use std::fmt::Write;
        let list = |x: &[f64]| x.iter().map(|v| format!("{:?}", v + 0.0)).collect::<Vec<_>>().join(", ");
        let rows: Vec<String> =
            (0..4).map(|r| format!("[{}]", list(self.home.row(r).transpose().as_slice()))).collect();
        let frame = match self.frame {
            ScrewFrame::Space => "space",
            ScrewFrame::Body => "body",
        };
        let mut s = format!(
            "# {} as a product of exponentials: T(q) = e^[S1]q1 ... e^[Sn]qn M (articulate poe)\n\
             name = {:?}\ngravity = [{}]\nframe = \"{frame}\"\ntip_frame = {:?}\nM = [{}]\n",
            self.name,
            self.name,
            list(&self.gravity),
            self.tip_frame,
            rows.join(", ")
        );
        for j in &self.joints {
            let i = &j.inertia;
            let _ = write!(
                s,
                "\n[[joint]]\nname = {:?}\ntype = \"{}\"\nscrew = [{}]\n",
                j.name,
                j.kind.name(),
                list(&j.screw)
            );
            if let Some(q) = j.qlim {
                let _ = writeln!(s, "qlim = [{}]", list(&q));
            }
            let _ = write!(
                s,
                "mass = {:?}\ncom = [{}]\ninertia = {{ ixx = {:?}, iyy = {:?}, izz = {:?}, ixy = {:?}, ixz = {:?}, iyz = {:?} }}\n",
                j.mass,
                list(&j.com),
                i[(0, 0)] + 0.0,
                i[(1, 1)] + 0.0,
                i[(2, 2)] + 0.0,
                i[(0, 1)] + 0.0,
                i[(0, 2)] + 0.0,
                i[(1, 2)] + 0.0
            );
        }
        s
    }
}

/// Every joint frame's pose at `q = 0`, in the base frame.
fn home_poses(model: &Model) -> Vec<Transform<f64>> {
    let mut poses: Vec<Transform<f64>> = Vec::with_capacity(model.dof());
    for j in &model.joints {
        let pose = match j.parent {
            Some(p) => poses[p].compose(&j.placement),
            None => j.placement,
        };
        poses.push(pose);
    }
    poses
}

#[cfg(feature = "toml")]
mod toml_format {
    use super::{JointKind, PoeJoint, PoeTable, ScrewFrame};
    use crate::model::dh::toml_format::TomlInertia;
    use crate::model::{Error, Model, Problem, TomlDescription};
    use nalgebra::Matrix4;
    use serde::Deserialize;
    use std::path::Path;

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct TomlTable {
        name: String,
        gravity: [f64; 3],
        frame: ScrewFrame,
        tip_frame: String,
        #[serde(rename = "M")]
        home: [[f64; 4]; 4],
        #[serde(default)]
        joint: Vec<TomlJoint>,
    }

    #[derive(Deserialize, Clone, Copy)]
    #[serde(rename_all = "lowercase")]
    enum TomlJointType {
        Revolute,
        Continuous,
        Prismatic,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct TomlJoint {
        name: String,
        #[serde(rename = "type")]
        kind: TomlJointType,
        screw: [f64; 6],
        qlim: Option<[f64; 2]>,
        mass: f64,
        com: [f64; 3],
        inertia: TomlInertia,
    }

    /// Is `text` a PoE table (TOML with a top-level `M`) rather than a DH one?
    pub fn is_poe(text: &str) -> bool {
        toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("M"))
    }

    /// The table in a TOML text.
    pub fn parse_toml(text: &str) -> Result<PoeTable, Problem> {
        let t: TomlTable = toml::from_str(text)
            .map_err(|e| Problem::Parse(format!("invalid PoE table: {}", e.to_string().trim_end())))?;
        let joints = t
            .joint
            .into_iter()
            .map(|j| PoeJoint {
                name: j.name,
                kind: match j.kind {
                    TomlJointType::Revolute => JointKind::Revolute,
                    TomlJointType::Continuous => JointKind::Continuous,
                    TomlJointType::Prismatic => JointKind::Prismatic,
                },
                screw: j.screw,
                qlim: j.qlim,
                mass: j.mass,
                com: j.com,
                inertia: j.inertia.matrix(),
            })
            .collect();
        let home = Matrix4::from_fn(|r, c| t.home[r][c]);
        Ok(PoeTable {
            name: t.name,
            gravity: t.gravity,
            frame: t.frame,
            tip_frame: t.tip_frame,
            home,
            joints,
            snap: 0.0,
        })
    }

    impl TomlDescription for PoeTable {
        fn parse(text: &str) -> Result<Self, Problem> {
            parse_toml(text)
        }
        fn model(&self) -> Result<Model, Problem> {
            self.build()
        }
    }

    /// Reads the table of a PoE TOML file.
    pub fn read_file(path: &Path) -> Result<PoeTable, Error> {
        PoeTable::read_file(path)
    }

    /// Reads a PoE TOML file into a model.
    pub fn load_file(path: &Path) -> Result<Model, Error> {
        PoeTable::load_file(path)
    }

    /// Reads a PoE TOML text into a model.
    pub fn load_str(text: &str) -> Result<Model, Error> {
        PoeTable::load_str(text)
    }
}

#[cfg(feature = "toml")]
pub use toml_format::{is_poe, load_file, load_str, parse_toml, read_file};
