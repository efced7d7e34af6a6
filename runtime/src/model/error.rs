//! What can be wrong with a robot description, and what is merely suspicious.

use core::fmt;

/// A problem that stops a description from loading.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// The file could not be read.
    Io { path: String, message: String },
    /// Malformed XML or TOML (the parser's message, with its line).
    Parse(String),
    /// A link named as root, tip or a joint's parent or child is not in the file.
    UnknownLink { role: String, name: String },
    /// A frame asked for by name does not exist.
    UnknownFrame { role: &'static str, name: String },
    /// A joint asked for by name (to lock it) does not exist.
    UnknownJoint { role: &'static str, name: String },
    /// Two links, joints or frames share a name.
    Duplicate { what: &'static str, name: String },
    /// A link is the child of two joints.
    TwoParents { link: String, first: String, second: String },
    /// Following parents from a link comes back to it.
    Cycle { link: String },
    /// The tree has more than one root link.
    SeveralRoots { roots: Vec<String> },
    /// The tip is not below the root.
    TipNotBelowRoot { tip: String, root: String },
    /// A number is NaN or infinite.
    NonFinite { what: String },
    /// A link has negative mass.
    NegativeMass { link: String, mass: f64 },
    /// A link's inertia tensor is not symmetric positive semi-definite.
    InvalidInertia { link: String, reason: String },
    /// A joint axis is zero or not finite.
    BadAxis { joint: String, axis: [f64; 3] },
    /// A joint's lower limit is above its upper limit.
    BadLimits { joint: String, lower: f64, upper: f64 },
    /// A joint type the model does not support.
    UnsupportedJoint { joint: String, kind: String },
    /// The robot has no moving joint.
    NoDof,
    /// A DH table entry is wrong.
    Dh(String),
    /// Conflicting or unknown options.
    Option(String),
    /// A run-time argument of the wrong size.
    Dimension { what: &'static str, expected: usize, got: usize },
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
            Problem::Dh(m) => write!(f, "{m}"),
            Problem::Option(m) => write!(f, "{m}"),
            Problem::Dimension { what, expected, got } => write!(f, "{what} has {got} entries, the robot needs {expected}"),
        }
    }
}

/// A problem and the file it was found in.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    pub file: Option<String>,
    pub problem: Problem,
}

impl Error {
    pub fn new(problem: Problem) -> Self {
        Error { file: None, problem }
    }

    /// The same problem, found in `path`.
    pub fn in_file(mut self, path: &std::path::Path) -> Self {
        self.file = Some(path.display().to_string());
        self
    }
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
    TriangleInequality { link: String, moments: [f64; 3] },
    /// A revolute joint without limits, treated as continuous.
    NoLimits { joint: String },
    /// A `<mimic>` tag, ignored: the joint is an independent degree of freedom.
    MimicIgnored { joint: String, mimics: String },
    /// A moving joint off the chain from root to tip, locked at 0.
    OffChain { joint: String },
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
            Warning::OffChain { joint } => {
                write!(
                    f,
                    "joint `{joint}` is off the chain from root to tip: locked at 0 (lock it to choose the value)"
                )
            }
        }
    }
}
