//! Bad arguments to the IK functions: an `Err`, never a panic or NaN.

use core::fmt;

/// Why an IK call refused its arguments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Error {
    /// An input holds a NaN or an infinity (`what` names it).
    NonFinite {
        /// The input, in words (e.g. "the target").
        what: &'static str,
    },
    /// Joint `joint`'s limits are NaN or have `lower > upper`.
    BadLimits {
        /// The joint's index, from 0, in joint order.
        joint: usize,
    },
    /// Newton–Raphson needs a square Jacobian: task dimension equal to the DoF.
    NotSquare {
        /// The task's dimension (3: a position, 6: a pose).
        task: usize,
        /// The robot's degrees of freedom.
        dof: usize,
    },
    /// An option is out of its range (`what` says which and the range).
    BadOption {
        /// Which option is out of range, and its range.
        what: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { what } => write!(f, "IK: {what} is not finite"),
            Error::BadLimits { joint } => write!(f, "IK: joint {joint} has NaN limits or lower > upper"),
            Error::NotSquare { task, dof } => write!(
                f,
                "IK: Newton-Raphson needs a square Jacobian, but the task has dimension {task} and the robot {dof} DoF \
                 (use damped least squares or the null-space method)"
            ),
            Error::BadOption { what } => write!(f, "IK: bad option: {what}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}
