//! What can be wrong with a robot description, and what is merely suspicious.

use core::fmt;

/// A problem that stops a description from loading.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// The file could not be read.
    Io {
        /// The path as given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// Malformed XML or TOML (the parser's message, with its line).
    Parse(String),
    /// A link named as root, tip or a joint's parent or child is not in the file.
    UnknownLink {
        /// Where it was named: `root`, `tip`, or as the parent or child of a joint (which one).
        role: String,
        /// The link's name as written.
        name: String,
    },
    /// A frame asked for by name does not exist.
    UnknownFrame {
        /// What the frame was asked for as (`tip`).
        role: &'static str,
        /// The frame's name as written.
        name: String,
    },
    /// A joint asked for by name (to lock it) does not exist.
    UnknownJoint {
        /// What the joint was named for (`lock`).
        role: &'static str,
        /// The joint's name as written.
        name: String,
    },
    /// Two links, joints or frames share a name.
    Duplicate {
        /// `link`, `joint` or `frame`.
        what: &'static str,
        /// The shared name.
        name: String,
    },
    /// A link is the child of two joints.
    TwoParents {
        /// The child link's name as in the URDF.
        link: String,
        /// The first joint (in file order) whose child it is.
        first: String,
        /// The second joint whose child it is.
        second: String,
    },
    /// Following parents from a link comes back to it.
    Cycle {
        /// A link on the cycle, as named in the URDF.
        link: String,
    },
    /// The tree has more than one root link.
    SeveralRoots {
        /// The names of the links without a parent joint.
        roots: Vec<String>,
    },
    /// The tip is not below the root.
    TipNotBelowRoot {
        /// The tip link's name.
        tip: String,
        /// The root link's name.
        root: String,
    },
    /// A number is NaN or infinite.
    NonFinite {
        /// Which number, in words (e.g. "the mass of link `x`").
        what: String,
    },
    /// A link has negative mass.
    NegativeMass {
        /// The link's name as in the description.
        link: String,
        /// Its mass as given, kg.
        mass: f64,
    },
    /// A link's inertia tensor is not symmetric positive semi-definite.
    InvalidInertia {
        /// The link's name as in the description.
        link: String,
        /// What is wrong with the tensor (not symmetric, not positive semi-definite).
        reason: String,
    },
    /// A joint axis is zero or not finite.
    BadAxis {
        /// The joint's name as in the description.
        joint: String,
        /// The axis as given, in the joint frame.
        axis: [f64; 3],
    },
    /// A joint's lower limit is above its upper limit.
    BadLimits {
        /// The joint's name as in the URDF.
        joint: String,
        /// The lower limit as given, rad (m).
        lower: f64,
        /// The upper limit as given, rad (m).
        upper: f64,
    },
    /// A joint type the model does not support.
    UnsupportedJoint {
        /// The joint's name as in the URDF.
        joint: String,
        /// Its URDF `type` (`floating`, `planar`, `spherical`).
        kind: String,
    },
    /// The robot has no moving joint.
    NoDof,
    /// A DH table entry is wrong.
    Dh(String),
    /// A product-of-exponentials table entry is wrong.
    Poe(String),
    /// Conflicting or unknown options.
    Option(String),
    /// A joint, body or frame added to a [`ModelBuilder`](super::ModelBuilder)
    /// names a joint index that is not there yet (parents come first).
    BadIndex {
        /// What named it (e.g. "the parent of joint `j`").
        what: String,
        /// The index given.
        index: usize,
        /// How many joints there were.
        joints: usize,
    },
    /// A frame index the model does not have.
    UnknownFrameIndex {
        /// The index given.
        index: usize,
        /// How many frames the model has.
        frames: usize,
    },
    /// Scratch [`Data`](crate::Data) sized for another model.
    DataMismatch,
    /// Scratch [`Data`](crate::Data) without the room for the Christoffel symbols.
    NoChristoffelScratch,
    /// The mass matrix is singular at the state: a pivot vanished.
    SingularMassMatrix {
        /// The joint whose pivot vanished (its subtree moves no inertia about its axis).
        joint: String,
        /// The pivot's value.
        pivot: f64,
    },
    /// A floating-base configuration whose quaternion is not a unit one
    /// (beyond [`QUATERNION_TOLERANCE`](crate::floating::QUATERNION_TOLERANCE)).
    NotUnitQuaternion {
        /// Its norm.
        norm: f64,
    },
    /// A floating-base algorithm asked of a model with a fixed base.
    FixedBase,
    /// The articulated inertia of the whole robot at its floating base is singular (a pivot vanished).
    SingularBase {
        /// The pivot's value.
        pivot: f64,
    },
    /// A point contact whose constraint depends on the others' (a rank-deficient contact Jacobian).
    DependentContact {
        /// The contact's frame.
        frame: String,
        /// The world axis (0, 1, 2: x, y, z) of its dependent row.
        axis: usize,
        /// The pivot of `Jc M⁻¹ Jcᵀ` that vanished.
        pivot: f64,
    },
    /// No contact forces produce the base's wrench (too few contacts, or all on a line).
    UnreachableBaseWrench {
        /// The least-squares residual of the base's rows.
        residual: f64,
    },
    /// No contact forces meet the constraints (friction cones, torque limits).
    InfeasibleContactForces {
        /// What cannot be met.
        reason: &'static str,
    },
    /// A run-time argument of the wrong size.
    Dimension {
        /// Which argument (e.g. `q`, the model's joint list).
        what: &'static str,
        /// The number of entries the robot needs (its degrees of freedom).
        expected: usize,
        /// The number of entries given.
        got: usize,
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::Io { path, message } => write!(f, "cannot read `{path}`: {message}"),
            Problem::Parse(m) => write!(f, "{m}"),
            Problem::UnknownLink { role, name } => write!(f, "unknown link `{name}` ({role})"),
            Problem::UnknownFrame { role, name } => write!(f, "unknown frame `{name}` ({role})"),
            Problem::UnknownJoint { role, name } => write!(f, "unknown joint `{name}` ({role})"),
            Problem::Duplicate { what, name } => write!(f, "two {what}s are called `{name}`"),
            Problem::TwoParents { link, first, second } => {
                write!(f, "link `{link}` has two parents: it is the child of joints `{first}` and `{second}`")
            }
            Problem::Cycle { link } => write!(f, "the links form a cycle through link `{link}`"),
            Problem::SeveralRoots { roots } => {
                write!(f, "the tree has several roots (links without a parent): `{}`", roots.join("`, `"))
            }
            Problem::TipNotBelowRoot { tip, root } => write!(f, "tip link `{tip}` is not below root link `{root}`"),
            Problem::NonFinite { what } => write!(f, "{what} is not a finite number"),
            Problem::NegativeMass { link, mass } => write!(f, "link `{link}` has negative mass {mass}"),
            Problem::InvalidInertia { link, reason } => write!(f, "link `{link}` has an invalid inertia tensor: {reason}"),
            Problem::BadAxis { joint, axis } => {
                write!(f, "joint `{joint}` has axis [{}, {}, {}]: it must be a non-zero finite vector", axis[0], axis[1], axis[2])
            }
            Problem::BadLimits { joint, lower, upper } => {
                write!(f, "joint `{joint}` has limits [{lower}, {upper}]: lower > upper")
            }
            Problem::UnsupportedJoint { joint, kind } => write!(
                f,
                "joint `{joint}` is of type `{kind}`, which is not supported (revolute, continuous, prismatic and fixed are)"
            ),
            Problem::NoDof => write!(f, "the robot has no moving joint (zero degrees of freedom)"),
            Problem::Dh(m) | Problem::Poe(m) => write!(f, "{m}"),
            Problem::Option(m) => write!(f, "{m}"),
            Problem::Dimension { what, expected, got } => write!(f, "{what} has {got} entries, the robot needs {expected}"),
            Problem::BadIndex { what, index, joints } => {
                write!(f, "{what} is joint index {index}, but there are {joints} joints (a parent is added before its children)")
            }
            Problem::UnknownFrameIndex { index, frames } => {
                write!(f, "frame index {index} is out of range: the model has {frames} frames")
            }
            Problem::DataMismatch => write!(f, "the scratch `Data` was made for another model (make it with `Data::new(&model)`)"),
            Problem::NoChristoffelScratch => write!(
                f,
                "the Christoffel symbols need n³ scratch entries, which `Data::new` leaves out (make it with `Data::with_christoffel(&model)`)"
            ),
            Problem::NotUnitQuaternion { norm } => write!(
                f,
                "the base orientation's quaternion (q[3..7], x y z w) has norm {norm}: it must be a unit quaternion"
            ),
            Problem::FixedBase => write!(
                f,
                "the model has a fixed base: load it with a floating base (`UrdfOptions::floating()`) for the floating-base algorithms"
            ),
            Problem::SingularBase { pivot } => write!(
                f,
                "the mass matrix is singular at this state: a pivot of the floating base is {pivot:e} (the robot has no inertia in some direction)"
            ),
            Problem::DependentContact { frame, axis, pivot } => write!(
                f,
                "the contacts are dependent: the {} row of contact `{frame}` is a combination of the others' \
                 (pivot {pivot:e} of Jc M⁻¹ Jcᵀ; the contact Jacobian is rank-deficient)",
                ["x", "y", "z"][*axis]
            ),
            Problem::UnreachableBaseWrench { residual } => write!(
                f,
                "no contact forces produce the base's wrench: the base's rows miss it by {residual:e} \
                 (too few contacts, or all on a line, for the desired acceleration)"
            ),
            Problem::InfeasibleContactForces { reason } => write!(f, "infeasible contact forces: {reason}"),
            Problem::SingularMassMatrix { joint, pivot } => write!(
                f,
                "the mass matrix is singular at this state: the pivot of joint `{joint}` is {pivot:e} (nothing it moves has inertia about its axis)"
            ),
        }
    }
}

/// A problem and the file it was found in.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// The file the problem was found in (`None`: a text or a builder).
    pub file: Option<String>,
    /// What is wrong.
    pub problem: Problem,
}

impl Error {
    /// The problem, in no file.
    pub fn new(problem: Problem) -> Self {
        Error { file: None, problem }
    }

    /// The same problem, found in `path`.
    pub fn in_file(mut self, path: &std::path::Path) -> Self {
        self.file = Some(path.display().to_string());
        self
    }
}

/// The text of the file at `path` (a problem naming it when it cannot be read).
#[cfg(any(feature = "urdf", feature = "toml"))]
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, Error> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::new(Problem::Io { path: path.display().to_string(), message: e.to_string() }))
}

impl From<Problem> for Error {
    fn from(problem: Problem) -> Self {
        Error::new(problem)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(file) => write!(f, "{file}: {}", self.problem),
            None => write!(f, "{}", self.problem),
        }
    }
}

impl std::error::Error for Error {}

impl std::error::Error for Problem {}

/// Something the loader accepted but the user should know.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// Principal moments that no real body has (`I₁ + I₂ < I₃`).
    TriangleInequality {
        /// The link's name as in the description.
        link: String,
        /// Its principal moments of inertia, ascending, kg·m².
        moments: [f64; 3],
    },
    /// A revolute joint without limits, treated as continuous.
    NoLimits {
        /// The joint's name as in the URDF.
        joint: String,
    },
    /// A `<mimic>` tag, ignored: the joint is an independent degree of freedom.
    MimicIgnored {
        /// The joint carrying the `<mimic>` tag, as named in the URDF.
        joint: String,
        /// The joint it would mimic.
        mimics: String,
    },
    /// A moving joint off the chain from root to tip, locked at 0.
    OffChain {
        /// The joint's name as in the URDF.
        joint: String,
    },
    /// The mass matrix is singular at every state: forward dynamics cannot be computed.
    SingularMassMatrix {
        /// The first joint (in joint order) whose pivot vanishes.
        joint: String,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::TriangleInequality { link, moments: [a, b, c] } => write!(
                f,
                "link `{link}`: principal moments ({a}, {b}, {c}) break the triangle inequality (no real body has them)"
            ),
            Warning::NoLimits { joint } => {
                write!(f, "joint `{joint}` is revolute without limits: treated as continuous")
            }
            Warning::MimicIgnored { joint, mimics } => {
                write!(f, "joint `{joint}`: <mimic joint=\"{mimics}\"> ignored, the joint is an independent degree of freedom")
            }
            Warning::SingularMassMatrix { joint } => write!(
                f,
                "the mass matrix is singular at every state: nothing that joint `{joint}` moves has inertia about its axis \
                 (give its links mass and inertia), so there is no forward dynamics"
            ),
            Warning::OffChain { joint } => {
                write!(
                    f,
                    "joint `{joint}` is off the chain from root to tip: locked at 0 (lock it to choose the value)"
                )
            }
        }
    }
}
