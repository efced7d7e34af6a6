//! What can go wrong when building gains, trajectories or running a controller.

use core::fmt;
use nalgebra::RealField;

/// A bad parameter (named, with its index and value) or a numerical failure.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// `name[index]` is `value`, which breaks `requirement`.
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// Its entry, for a vector parameter.
        index: Option<usize>,
        /// The offending value.
        value: f64,
        /// What it must be, e.g. "finite and ≥ 0".
        requirement: &'static str,
    },
    /// The mass matrix is not positive definite (a model with massless moving links?).
    SingularMassMatrix,
    /// The task's Jacobian (of two tasks in priority, the primary's) has lost
    /// rank to working precision: a singular configuration for it.
    SingularTask,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter { name, index: Some(i), value, requirement } => {
                write!(f, "{name}[{i}] is {value}: it must be {requirement}")
            }
            Error::Parameter { name, index: None, value, requirement } => {
                write!(f, "{name} is {value}: it must be {requirement}")
            }
            Error::SingularMassMatrix => write!(f, "the mass matrix is not positive definite"),
            Error::SingularTask => write!(f, "the task's Jacobian is rank deficient"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

/// What a parameter must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Rule {
    Finite,
    NonNegative,
    Positive,
}

impl Rule {
    fn holds(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Rule::Finite => true,
                Rule::NonNegative => x >= 0.0,
                Rule::Positive => x > 0.0,
            }
    }

    fn requirement(self) -> &'static str {
        match self {
            Rule::Finite => "finite",
            Rule::NonNegative => "finite and ≥ 0",
            Rule::Positive => "finite and > 0",
        }
    }
}

/// `Ok` when every entry of `values` obeys `rule`; else the first that does not.
pub(crate) fn check_each<T: RealField + Copy>(name: &'static str, values: &[T], rule: Rule) -> Result<(), Error> {
    values.iter().enumerate().try_for_each(|(i, &x)| check_value(name, Some(i), x, rule))
}

/// `Ok` when `x` (`name[index]`, or `name` alone) obeys `rule`.
pub(crate) fn check_value<T: RealField + Copy>(
    name: &'static str,
    index: Option<usize>,
    x: T,
    rule: Rule,
) -> Result<(), Error> {
    let value = x.to_subset().unwrap_or(f64::NAN);
    if rule.holds(value) {
        Ok(())
    } else {
        Err(Error::Parameter { name, index, value, requirement: rule.requirement() })
    }
}
