//! URDF files, read with `urdf-rs`.
//!
//! As Pinocchio reads them: the root link is the fixed base; `fixed` joints are
//! rigid, their child links' inertia lumped into the moving parent; `revolute`,
//! `continuous` and `prismatic` joints are degrees of freedom, in depth-first
//! order of the tree, the children of a link in the byte-wise order of their
//! joints' names (urdfdom's, so Pinocchio's, KDL's and MoveIt's joint order);
//! `<mimic>` is ignored (a warning);
//! `floating`, `planar` and `spherical` joints are an error. The root link is
//! bolted to the world, or with [`UrdfOptions::floating`] a free-flying body
//! (Pinocchio's free-flyer root joint: [`Base::Floating`](super::Base::Floating)). Meshes are never read.
//! A revolute joint without a range (no `<limit>`, or lower = upper) is
//! continuous (a warning); a NaN limit or lower > upper is an error.
//! Joints can be locked at a value (they become rigid), and a chain can be
//! chosen by its root and tip links: moving joints off that chain are locked
//! at 0 (a warning) while everything rigidly attached to the chain keeps its mass.

use super::{Error, JointKind, Limits, Model, ModelBuilder, Problem, Snapping, Warning};
use crate::spatial::Transform;
use nalgebra::{Matrix3, Vector3};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Which part of the URDF becomes the model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// The base link (default: the URDF's root link).
    pub root: Option<String>,
    /// The tip link; with it, only the chain root → tip moves (default: the
    /// whole tree, the tip being its last leaf link in depth-first order that
    /// moves with a joint).
    pub tip: Option<String>,
    /// Joints held fixed at a value.
    pub lock: Vec<(String, f64)>,
    /// The angle-snapping tolerance, rad (default 0: every angle as written;
    /// `robot!` reads with [`SNAP_TOLERANCE`](super::SNAP_TOLERANCE)). See [`Snapping`].
    pub snap: f64,
    /// The root link flies free (a free-flyer root joint) instead of being fixed to the world.
    pub floating: bool,
}

impl UrdfOptions {
    /// The chain from link `root` to link `tip`.
    pub fn chain(root: &str, tip: &str) -> Self {
        UrdfOptions { root: Some(root.into()), tip: Some(tip.into()), ..Default::default() }
    }

    /// The whole tree on a free-flying base: the root link's inertia is kept
    /// ([`Base::Floating`](super::Base::Floating)), for the algorithms of [`crate::floating`].
    pub fn floating() -> Self {
        UrdfOptions { floating: true, ..Default::default() }
    }

    /// The chain from the URDF's root link to link `tip`.
    pub fn tip(tip: &str) -> Self {
        UrdfOptions { tip: Some(tip.into()), ..Default::default() }
    }

    /// Reads angles within `tolerance` of a multiple of π/2 as exact (see [`Snapping`]).
    pub fn snap(mut self, tolerance: f64) -> Self {
        self.snap = tolerance;
        self
    }

    /// Also holds joint `joint` fixed at position `q`, rad (m).
    pub fn lock(mut self, joint: &str, q: f64) -> Self {
        self.lock.push((joint.into(), q));
        self
    }
}

/// Reads a URDF file into a model.
pub fn load_file(path: &Path, options: &UrdfOptions) -> Result<Model, Error> {
    let text = super::read_text(path)?;
    load_str(&text, options).map_err(|e| e.in_file(path))
}

/// Reads a URDF text into a model.
pub fn load_str(text: &str, options: &UrdfOptions) -> Result<Model, Error> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| {
        // serde-xml-rs prefixes its own messages (missing field, bad number) with "custom: "
        Problem::Parse(format!("malformed URDF: {}", e.to_string().trim_start_matches("custom: ")))
    })?;
    Ok(Tree::new(&robot)?.model(options)?)
}

/// The URDF's links and joints, indexed, checked to form one tree.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    parent_joint: HashMap<&'a str, &'a urdf_rs::Joint>,
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Result<Self, Problem> {
        let mut links = HashMap::new();
        for l in &robot.links {
            if links.insert(l.name.as_str(), l).is_some() {
                return Err(Problem::Duplicate { what: "link", name: l.name.clone() });
            }
        }
        let mut names = HashSet::new();
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for j in &robot.joints {
            if !names.insert(j.name.as_str()) {
                return Err(Problem::Duplicate { what: "joint", name: j.name.clone() });
            }
            for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
                if !links.contains_key(link.as_str()) {
                    return Err(Problem::UnknownLink {
                        role: format!("{role} of joint `{}`", j.name),
                        name: link.clone(),
                    });
                }
            }
            if let Some(first) = parent_joint.insert(j.child.link.as_str(), j) {
                return Err(Problem::TwoParents {
                    link: j.child.link.clone(),
                    first: first.name.clone(),
                    second: j.name.clone(),
                });
            }
            children.entry(j.parent.link.as_str()).or_default().push(j);
        }
        // urdfdom keeps joints in a map sorted by name: Pinocchio, KDL and
        // MoveIt see the children of a link in joint-name order
        for siblings in children.values_mut() {
            siblings.sort_by(|a, b| a.name.cmp(&b.name));
        }
        let tree = Tree { robot, links, parent_joint, children };
        tree.check_acyclic()?;
        let roots: Vec<String> = robot
            .links
            .iter()
            .filter(|l| !tree.parent_joint.contains_key(l.name.as_str()))
            .map(|l| l.name.clone())
            .collect();
        if roots.len() > 1 {
            return Err(Problem::SeveralRoots { roots });
        }
        Ok(tree)
    }

    /// An error naming a link of a loop if following parents from some link
    /// comes back to it. O(links): each walk up stops at a link seen before.
    fn check_acyclic(&self) -> Result<(), Problem> {
        let mut walked: HashMap<&str, usize> = HashMap::new(); // link → the walk that reached it
        for (walk, l) in self.robot.links.iter().enumerate() {
            let mut at = l.name.as_str();
            loop {
                match walked.insert(at, walk) {
                    Some(w) if w == walk => return Err(Problem::Cycle { link: at.into() }),
                    Some(_) => break,
                    None => {}
                }
                match self.parent_joint.get(at) {
                    Some(j) => at = j.parent.link.as_str(),
                    None => break,
                }
            }
        }
        Ok(())
    }

    /// The joints from `link` up to the root (the tree has no loop).
    fn ancestors(&self, link: &str) -> Vec<&'a urdf_rs::Joint> {
        let mut path = vec![];
        let mut at = link;
        while let Some(j) = self.parent_joint.get(at) {
            path.push(*j);
            at = j.parent.link.as_str();
        }
        path
    }

    /// The link without a parent (`Tree::new` made sure there is one unless
    /// there is no link at all).
    fn root(&self) -> Result<&'a str, Problem> {
        match self.robot.links.iter().find(|l| !self.parent_joint.contains_key(l.name.as_str())) {
            Some(l) => Ok(&l.name),
            None => Err(Problem::NoDof),
        }
    }

    fn model(&self, options: &UrdfOptions) -> Result<Model, Problem> {
        let root = match &options.root {
            Some(r) if self.links.contains_key(r.as_str()) => r.as_str(),
            Some(r) => return Err(Problem::UnknownLink { role: "root".into(), name: r.clone() }),
            None => self.root()?,
        };
        let mut locks = HashMap::new();
        for (name, q) in &options.lock {
            if !self.robot.joints.iter().any(|j| &j.name == name) {
                return Err(Problem::UnknownJoint { role: "lock", name: name.clone() });
            }
            if !q.is_finite() {
                return Err(Problem::NonFinite { what: format!("the lock value of joint `{name}`") });
            }
            locks.insert(name.as_str(), *q);
        }
        let chain = match &options.tip {
            Some(tip) => Some(self.chain(root, tip)?),
            None => None,
        };
        let mut walk = Walk {
            tree: self,
            builder: ModelBuilder::new(&self.robot.name, root, Vector3::new(0.0, 0.0, -9.81)),
            locks,
            chain,
            leaf: None,
        };
        *walk.builder.snapping() = Snapping::new(options.snap)?;
        if options.floating {
            walk.builder.floating();
            walk.body(root, None, &Transform::identity())?;
        }
        walk.run(root)?;
        let tip = match &options.tip {
            Some(t) => t.clone(),
            None => walk.leaf.map_or_else(|| root.to_string(), |(name, _)| name),
        };
        let mut b = walk.builder;
        b.set_tip(&tip)?;
        b.build()
    }

    /// The names of the joints on the path from `root` down to `tip`.
    fn chain(&self, root: &str, tip: &str) -> Result<HashSet<&'a str>, Problem> {
        if !self.links.contains_key(tip) {
            return Err(Problem::UnknownLink { role: "tip".into(), name: tip.into() });
        }
        let mut chain = HashSet::new();
        let mut at = tip;
        for j in self.ancestors(tip) {
            if at == root {
                break;
            }
            chain.insert(j.name.as_str());
            at = j.parent.link.as_str();
        }
        if at != root {
            return Err(Problem::TipNotBelowRoot { tip: tip.into(), root: root.into() });
        }
        Ok(chain)
    }
}

/// The transform of a URDF `<origin>`, checked to be finite, its angles
/// read through the builder's snapping; `what` names it.
fn pose(
    b: &mut ModelBuilder,
    what: impl FnOnce() -> String,
    origin: &urdf_rs::Pose,
) -> Result<Transform<f64>, Problem> {
    super::check::finite(what, &[origin.xyz.0, origin.rpy.0].concat())?;
    Ok(b.snapping().xyz_rpy(origin.xyz.0, origin.rpy.0))
}

/// The position limits of a revolute or prismatic joint: `None` unless it has
/// a range (finite, lower < upper); an error if a bound is NaN or lower > upper.
fn position_limits(j: &urdf_rs::Joint) -> Result<Option<Limits>, Problem> {
    let l = &j.limit;
    for (what, x) in [("lower", l.lower), ("upper", l.upper)] {
        if x.is_nan() {
            return Err(Problem::NonFinite { what: format!("the {what} limit of joint `{}`", j.name) });
        }
    }
    if l.lower > l.upper {
        return Err(Problem::BadLimits { joint: j.name.clone(), lower: l.lower, upper: l.upper });
    }
    let limited = l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper;
    let positive = |x: f64| (x.is_finite() && x > 0.0).then_some(x);
    Ok(limited.then(|| Limits {
        lower: l.lower,
        upper: l.upper,
        velocity: positive(l.velocity),
        effort: positive(l.effort),
    }))
}

/// The depth-first walk that builds the model (an explicit stack: a chain
/// thousands of links deep does not grow the call stack).
struct Walk<'t, 'a> {
    tree: &'t Tree<'a>,
    builder: ModelBuilder,
    locks: HashMap<&'a str, f64>,
    chain: Option<HashSet<&'a str>>,
    /// The default tip so far, and whether it moves.
    leaf: Option<(String, bool)>,
}

/// A joint still to visit: the joint, and the frame its parent link is in
/// (the moving joint it rides on, and the link's pose in that joint's frame).
struct Pending<'a> {
    joint: &'a urdf_rs::Joint,
    parent: Option<usize>,
    placement: Transform<f64>,
}

impl<'a> Walk<'_, 'a> {
    /// Visits the tree below `root`: every link before its children, siblings
    /// in the order of their joints' names.
    fn run(&mut self, root: &str) -> Result<(), Problem> {
        let mut stack = vec![];
        self.children(root, None, Transform::identity(), &mut stack);
        while let Some(Pending { joint: j, parent, placement }) = stack.pop() {
            let origin = pose(&mut self.builder, || format!("the origin of joint `{}`", j.name), &j.origin)?;
            let at = placement.compose(&origin);
            let kind = match &j.joint_type {
                urdf_rs::JointType::Fixed => {
                    self.link(&j.child.link, parent, at, &mut stack)?;
                    continue;
                }
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                other => {
                    let kind = format!("{other:?}").to_lowercase();
                    return Err(Problem::UnsupportedJoint { joint: j.name.clone(), kind });
                }
            };
            let axis = Vector3::from(j.axis.xyz.0);
            let off_chain = self.chain.as_ref().is_some_and(|c| !c.contains(j.name.as_str()));
            let lock = self.locks.get(j.name.as_str()).copied().or_else(|| off_chain.then_some(0.0));
            if off_chain && !self.locks.contains_key(j.name.as_str()) {
                self.builder.warn(Warning::OffChain { joint: j.name.clone() });
            }
            if let Some(q) = lock {
                super::check::axis(&j.name, &axis)?;
                let axis = self.builder.snapping().axis(&axis);
                let motion = match kind {
                    JointKind::Prismatic => Transform::translation(axis * q),
                    _ => self.builder.snapping().rotation(&axis, q),
                };
                self.link(&j.child.link, parent, at.compose(&motion), &mut stack)?;
                continue;
            }
            if let Some(m) = &j.mimic {
                self.builder.warn(Warning::MimicIgnored { joint: j.name.clone(), mimics: m.joint.clone() });
            }
            let limits = if kind == JointKind::Continuous { None } else { position_limits(j)? };
            let kind = if kind == JointKind::Revolute && limits.is_none() {
                self.builder.warn(Warning::NoLimits { joint: j.name.clone() });
                JointKind::Continuous
            } else {
                kind
            };
            let id = self.builder.add_joint(&j.name, kind, axis, parent, at, limits)?;
            self.link(&j.child.link, Some(id), Transform::identity(), &mut stack)?;
        }
        Ok(())
    }

    /// Adds link `name`, at `placement` in the frame of `joint`, and puts its
    /// child joints on the stack.
    fn link(
        &mut self,
        name: &str,
        joint: Option<usize>,
        placement: Transform<f64>,
        stack: &mut Vec<Pending<'a>>,
    ) -> Result<(), Problem> {
        self.body(name, joint, &placement)?;
        self.builder.add_frame(name, joint, placement)?;
        self.children(name, joint, placement, stack);
        Ok(())
    }

    /// Adds the inertia of link `name`, at `placement` in the frame of `joint`.
    fn body(&mut self, name: &str, joint: Option<usize>, placement: &Transform<f64>) -> Result<(), Problem> {
        let inertial = &self.tree.links[name].inertial;
        let origin = pose(&mut self.builder, || format!("the inertial origin of link `{name}`"), &inertial.origin)?;
        let i = &inertial.inertia;
        let tensor = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let body = placement.compose(&origin);
        self.builder.add_body(name, joint, &body, inertial.mass.value, Vector3::zeros(), tensor)
    }

    /// Puts the child joints of link `name` on the stack, the first by name
    /// on top; a link without children is the default tip so far.
    fn children(&mut self, name: &str, joint: Option<usize>, placement: Transform<f64>, stack: &mut Vec<Pending<'a>>) {
        let children = self.tree.children.get(name).map_or(&[][..], Vec::as_slice);
        if children.is_empty() {
            let moves = joint.is_some();
            if moves || !self.leaf.as_ref().is_some_and(|(_, m)| *m) {
                self.leaf = Some((name.into(), moves));
            }
        }
        stack.extend(children.iter().rev().map(|&j| Pending { joint: j, parent: joint, placement }));
    }
}
