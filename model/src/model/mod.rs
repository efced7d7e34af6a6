//! The robot model: a kinematic tree of moving joints, the bodies they carry,
//! and named frames. Immutable once built; per-call scratch lives in [`crate::Data`].
//!
//! Joints are numbered in depth-first order of the tree, the children of a link
//! in the byte-wise order of their joints' names (Pinocchio's order, see
//! [`urdf`]), and every joint-space vector and matrix follows that order. Joint `i` carries
//! one body whose inertia (the link behind the joint plus everything rigidly
//! attached to it through fixed or locked joints) is expressed in the joint frame.

mod check;
pub mod dh;
mod error;
pub mod poe;
mod regroup;
mod snap;
#[cfg(feature = "urdf")]
pub mod urdf;

pub use check::INERTIA_TOLERANCE;
#[cfg(any(feature = "urdf", feature = "toml"))]
pub(crate) use error::read_text;

/// A description read from TOML text (a DH or a PoE table): parsed, then built.
#[cfg(feature = "toml")]
pub(crate) trait TomlDescription: Sized {
    /// The table in the text.
    fn parse(text: &str) -> Result<Self, Problem>;
    /// Its model.
    fn model(&self) -> Result<Model, Problem>;

    /// The table of the file at `path`.
    fn read_file(path: &std::path::Path) -> Result<Self, Error> {
        Self::parse(&read_text(path)?).map_err(|e| Error::from(e).in_file(path))
    }

    /// The model of the file at `path`.
    fn load_file(path: &std::path::Path) -> Result<Model, Error> {
        Self::read_file(path)?.model().map_err(|e| Error::from(e).in_file(path))
    }

    /// The model of the text.
    fn load_str(text: &str) -> Result<Model, Error> {
        Ok(Self::parse(text)?.model()?)
    }
}
pub use error::{Error, Problem, Warning};
pub use snap::{Snapping, MAX_SNAP_TOLERANCE, SNAP_TOLERANCE};

use crate::spatial::{axis_rotation, vector, Inertia, Transform};
use crate::Real;
use nalgebra::{Matrix3, Vector3};

/// What a joint does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotates about its axis, between limits.
    Revolute,
    /// Rotates about its axis without limits.
    Continuous,
    /// Slides along its axis.
    Prismatic,
}

impl JointKind {
    /// Its name as a URDF `type` (`revolute`, `continuous`, `prismatic`).
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// Rotational (revolute or continuous)?
    pub fn is_rotational(self) -> bool {
        self != JointKind::Prismatic
    }

    /// The joint's motion at position `q` about (along) the unit `axis`:
    /// `(R(axis, q), 0)` or `(1, q axis)`.
    pub fn motion<T: Real>(self, axis: &Vector3<f64>, q: T) -> Transform<T> {
        if self.is_rotational() {
            let (s, c) = q.sin_cos();
            Transform::new(axis_rotation(axis, s, c), Vector3::zeros())
        } else {
            Transform::new(Matrix3::identity(), vector::<T>(axis) * q)
        }
    }
}

/// Joint limits, in rad (m) and rad/s (m/s), N m (N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest position, rad (m).
    pub lower: f64,
    /// Highest position, rad (m).
    pub upper: f64,
    /// Maximum speed, when given.
    pub velocity: Option<f64>,
    /// Maximum effort, when given.
    pub effort: Option<f64>,
}

/// One moving joint and the body it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name, as in the URDF or the DH row.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// The unit axis in the joint frame.
    pub axis: Vector3<f64>,
    /// The moving joint this one hangs from (`None`: the base).
    pub parent: Option<usize>,
    /// The joint frame's pose in the parent joint's frame at `q = 0`.
    pub placement: Transform<f64>,
    /// Position, speed and effort limits (`None`: unlimited).
    pub limits: Option<Limits>,
    /// The inertia the joint moves, in the joint frame.
    pub inertia: Inertia<f64>,
}

/// `k` when `axis` is exactly `±e_k`.
pub(crate) fn coordinate_axis(axis: &Vector3<f64>) -> Option<usize> {
    (0..3).find(|&k| axis[k].abs() == 1.0 && axis.iter().enumerate().all(|(i, x)| i == k || *x == 0.0))
}

impl Joint {
    /// Is its placement's rotation a signed permutation (entries 0 or ±1
    /// exactly, as snapped angles give), so that turning a vector by it
    /// costs no arithmetic?
    pub(crate) fn placement_permutes_axes(&self) -> bool {
        self.placement.rot.iter().all(|x| *x == 0.0 || x.abs() == 1.0)
    }

    /// The pose of the joint frame in its parent joint's frame at position `q`.
    pub fn transform<T: Real>(&self, q: T) -> Transform<T> {
        Transform::from_f64(&self.placement).compose(&self.kind.motion(&self.axis, q))
    }
}

/// A named frame, rigidly attached to a joint (or to the base).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The frame's name (a URDF link's, a DH `link<i>`, or a tool's).
    pub name: String,
    /// The joint it moves with (`None`: fixed to the base).
    pub joint: Option<usize>,
    /// Its pose in that joint's frame (or in the base frame).
    pub placement: Transform<f64>,
}

/// How the base link is held.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// Bolted to the world: the base frame is the world frame, the base link's inertia plays no part.
    Fixed,
    /// A free-flying body (a free-flyer root joint, 6 degrees of freedom): the
    /// algorithms of [`crate::floating`] read the body's inertia (the base link
    /// and everything rigidly attached to it, in the base frame). The fixed-base
    /// algorithms see the same model with its base held at the world's origin.
    Floating(Inertia<f64>),
}

/// A robot model: joints in depth-first order, frames, gravity.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The robot's name (the URDF's `<robot name>`, the DH table's `name`).
    pub name: String,
    /// The moving joints, parents before children (depth first): joint `i` is the `i`-th degree of freedom.
    pub joints: Vec<Joint>,
    /// The named frames; the first is the base frame.
    pub frames: Vec<Frame>,
    /// Gravity in the base frame (floating base: in the world frame), m/s².
    pub gravity: Vector3<f64>,
    /// Fixed or floating.
    pub base: Base,
    /// The frame the tools call the tip (the end effector).
    pub tip: usize,
    /// What the loader noticed but accepted.
    pub warnings: Vec<Warning>,
    /// How the loader read the description's angles, and what snapping changed.
    pub snapping: Snapping,
}

impl Model {
    /// Number of degrees of freedom.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Whether the base flies free ([`Base::Floating`]).
    pub fn is_floating(&self) -> bool {
        matches!(self.base, Base::Floating(_))
    }

    /// The base frame (the first frame, fixed to the world).
    pub fn base_frame(&self) -> &Frame {
        &self.frames[0]
    }

    /// The tip frame.
    pub fn tip_frame(&self) -> &Frame {
        &self.frames[self.tip]
    }

    /// The index of the frame called `name`.
    pub fn frame_id(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// The index of the joint called `name`.
    pub fn joint_id(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Joint names in joint order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// Total mass moved by the joints (the fixed base excluded).
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.inertia.mass).sum()
    }

    /// Is joint `ancestor` on the path from joint `j` to the base (or `j` itself)?
    pub fn supports(&self, ancestor: usize, mut j: usize) -> bool {
        loop {
            if j == ancestor {
                return true;
            }
            match self.joints[j].parent {
                Some(p) => j = p,
                None => return false,
            }
        }
    }

    /// Reads a URDF file (whole tree, or the chain chosen by `options`).
    #[cfg(feature = "urdf")]
    pub fn from_urdf_file(path: impl AsRef<std::path::Path>, options: &urdf::UrdfOptions) -> Result<Model, Error> {
        urdf::load_file(path.as_ref(), options)
    }

    /// Reads a DH table from a TOML file (format: `dh` module docs).
    #[cfg(feature = "toml")]
    pub fn from_dh_file(path: impl AsRef<std::path::Path>) -> Result<Model, Error> {
        dh::load_file(path.as_ref())
    }

    /// Reads a product-of-exponentials table from a TOML file (format: `poe` module docs).
    #[cfg(feature = "toml")]
    pub fn from_poe_file(path: impl AsRef<std::path::Path>) -> Result<Model, Error> {
        poe::load_file(path.as_ref())
    }

    /// Reads a URDF, or a TOML file (a DH table, or a PoE table: one with an
    /// `M`), by extension. For a table, `tip` chooses the tip among its frames
    /// (`link3`) and `snap` applies; `root` and `lock` are URDF options.
    #[cfg(all(feature = "urdf", feature = "toml"))]
    pub fn from_file(path: impl AsRef<std::path::Path>, options: &urdf::UrdfOptions) -> Result<Model, Error> {
        let path = path.as_ref();
        match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => {
                if options.root.is_some() || !options.lock.is_empty() || options.floating {
                    return Err(Error::new(Problem::Option("root, lock and floating apply to URDF files only".into()))
                        .in_file(path));
                }
                let text = read_text(path)?;
                let in_file = |e: Problem| Error::from(e).in_file(path);
                let built = if poe::is_poe(&text) {
                    poe::parse_toml(&text).map_err(in_file)?.snap(options.snap).build()
                } else {
                    dh::parse_toml(&text).map_err(in_file)?.snap(options.snap).build()
                };
                let mut model = built.map_err(|e| Error::from(e).in_file(path))?;
                if let Some(tip) = &options.tip {
                    model.tip = model.frame_id(tip).ok_or_else(|| {
                        Error::from(Problem::UnknownFrame { role: "tip", name: tip.clone() }).in_file(path)
                    })?;
                }
                Ok(model)
            }
            _ => Self::from_urdf_file(path, options),
        }
    }
}

/// Builds a [`Model`] one joint and frame at a time; `build` validates the whole.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    /// The joints' and frames' names so far (duplicates are errors).
    joint_names: std::collections::HashSet<String>,
    frame_names: std::collections::HashSet<String>,
}

impl ModelBuilder {
    /// A model with its base frame called `base`.
    pub fn new(name: &str, base: &str, gravity: Vector3<f64>) -> Self {
        let frame_names = std::collections::HashSet::from([base.to_string()]);
        let base = Frame { name: base.into(), joint: None, placement: Transform::identity() };
        ModelBuilder {
            model: Model {
                name: name.into(),
                joints: vec![],
                frames: vec![base],
                gravity,
                base: Base::Fixed,
                tip: 0,
                warnings: vec![],
                snapping: Snapping::default(),
            },
            frame_names,
            joint_names: std::collections::HashSet::new(),
        }
    }

    /// Makes the base a free-flying body: from now on [`add_body`](Self::add_body)
    /// adds the bodies given on the base to its inertia instead of ignoring them.
    pub fn floating(&mut self) {
        self.model.base = Base::Floating(Inertia::zero());
    }

    /// How angles are read (the loaders snap through it; `add_joint` snaps axes).
    pub fn snapping(&mut self) -> &mut Snapping {
        &mut self.model.snapping
    }

    /// `Ok` when `joint` is a joint added already; `what` names the reference.
    fn check_joint(&self, what: impl FnOnce() -> String, joint: Option<usize>) -> Result<(), Problem> {
        match joint {
            Some(index) if index >= self.model.joints.len() => {
                Err(Problem::BadIndex { what: what(), index, joints: self.model.joints.len() })
            }
            _ => Ok(()),
        }
    }

    /// Adds a massless joint below `parent` (a joint added before it, or
    /// `None`: the base); returns its index.
    pub fn add_joint(
        &mut self,
        name: &str,
        kind: JointKind,
        axis: Vector3<f64>,
        parent: Option<usize>,
        placement: Transform<f64>,
        limits: Option<Limits>,
    ) -> Result<usize, Problem> {
        check::axis(name, &axis)?;
        check::transform(&format!("the origin of joint `{name}`"), &placement)?;
        self.check_joint(|| format!("the parent of joint `{name}`"), parent)?;
        if !self.joint_names.insert(name.into()) {
            return Err(Problem::Duplicate { what: "joint", name: name.into() });
        }
        let axis = self.model.snapping.axis(&axis);
        self.model.joints.push(Joint {
            name: name.into(),
            kind,
            axis,
            parent,
            placement,
            limits,
            inertia: Inertia::zero(),
        });
        Ok(self.model.joints.len() - 1)
    }

    /// Adds the body `(mass, com, inertia about the com)` given in the frame
    /// `placement` of `joint` to what that joint carries (the base: ignored,
    /// unless it floats).
    /// `link` names it in messages; `joint` is one added already.
    pub fn add_body(
        &mut self,
        link: &str,
        joint: Option<usize>,
        placement: &Transform<f64>,
        mass: f64,
        com: Vector3<f64>,
        inertia: Matrix3<f64>,
    ) -> Result<(), Problem> {
        self.check_joint(|| format!("the joint of link `{link}`"), joint)?;
        check::transform(&format!("the inertial frame of link `{link}`"), placement)?;
        if let Some(w) = check::inertia(link, mass, &com, &inertia)? {
            self.model.warnings.push(w);
        }
        // one parallel-axis step, from the centre of mass in the joint frame:
        // structural zeros stay exact (two steps, through the body frame's
        // origin, would leave their rounding)
        let body = || {
            let rotated = placement.rot * inertia * placement.rot.transpose();
            let symmetric = (rotated + rotated.transpose()) * 0.5;
            Inertia::from_com(mass, placement.act_point(&com), symmetric)
        };
        match (joint, &mut self.model.base) {
            (Some(j), _) => self.model.joints[j].inertia += body(),
            (None, Base::Floating(base)) => *base += body(),
            (None, Base::Fixed) => {}
        }
        Ok(())
    }

    /// Adds a named frame at `placement` in the frame of `joint` (one added already).
    pub fn add_frame(&mut self, name: &str, joint: Option<usize>, placement: Transform<f64>) -> Result<usize, Problem> {
        self.check_joint(|| format!("the joint of frame `{name}`"), joint)?;
        check::transform(&format!("the pose of frame `{name}`"), &placement)?;
        if !self.frame_names.insert(name.into()) {
            return Err(Problem::Duplicate { what: "frame", name: name.into() });
        }
        self.model.frames.push(Frame { name: name.into(), joint, placement });
        Ok(self.model.frames.len() - 1)
    }

    /// Records a warning.
    pub fn warn(&mut self, w: Warning) {
        self.model.warnings.push(w);
    }

    /// Chooses the tip frame by name.
    pub fn set_tip(&mut self, name: &str) -> Result<(), Problem> {
        self.model.tip =
            self.model.frame_id(name).ok_or_else(|| Problem::UnknownFrame { role: "tip", name: name.into() })?;
        Ok(())
    }

    /// Validates and returns the model; a mass matrix singular at every
    /// state is a warning ([`Warning::SingularMassMatrix`]).
    pub fn build(mut self) -> Result<Model, Problem> {
        let m = &mut self.model;
        if m.joints.is_empty() {
            return Err(Problem::NoDof);
        }
        if !m.gravity.iter().all(|g| g.is_finite()) {
            return Err(Problem::NonFinite { what: "gravity".into() });
        }
        if m.tip == 0 {
            m.tip = m.frames.len() - 1;
        }
        if let Some(j) = crate::algorithms::singular_everywhere(m) {
            m.warnings.push(Warning::SingularMassMatrix { joint: m.joints[j].name.clone() });
        }
        Ok(self.model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_without_joints_is_an_error() {
        let b = ModelBuilder::new("empty", "base", Vector3::zeros());
        assert_eq!(b.build().unwrap_err().to_string(), "the robot has no moving joint (zero degrees of freedom)");
    }

    #[test]
    fn lumped_bodies_add_up() {
        let mut b = ModelBuilder::new("r", "base", Vector3::zeros());
        let j = b.add_joint("j", JointKind::Continuous, Vector3::z(), None, Transform::identity(), None).unwrap();
        let offset = Transform::translation(Vector3::new(1.0, 0.0, 0.0));
        b.add_body("a", Some(j), &Transform::identity(), 1.0, Vector3::zeros(), Matrix3::identity() * 0.1).unwrap();
        b.add_body("b", Some(j), &offset, 1.0, Vector3::zeros(), Matrix3::identity() * 0.1).unwrap();
        let m = b.build().unwrap();
        let i = &m.joints[0].inertia;
        assert_eq!(i.mass, 2.0);
        assert!((i.com() - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        // about the common COM: each point mass 0.5 m away adds m d² = 0.25 about y and z
        let expected = Matrix3::from_diagonal(&Vector3::new(0.2, 0.7, 0.7));
        assert!((i.inertia_com() - expected).norm() < 1e-14);
    }
}
