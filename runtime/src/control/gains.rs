//! Controller gains, validated by their constructors: every gain finite and
//! non-negative (an impedance's inertia positive), else an [`Error`] naming it.

use super::error::{check_each, check_value, Error, Rule};
use nalgebra::{RealField, SVector, Vector6};

/// Diagonal joint-space gains: stiffness `K_p` and damping `K_d`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointGains<T: RealField + Copy, const N: usize> {
    kp: SVector<T, N>,
    kd: SVector<T, N>,
}

impl<T: RealField + Copy, const N: usize> JointGains<T, N> {
    /// `K_p = diag(kp)`, `K_d = diag(kd)`.
    pub fn new(kp: [T; N], kd: [T; N]) -> Result<Self, Error> {
        check_each("kp", &kp, Rule::NonNegative)?;
        check_each("kd", &kd, Rule::NonNegative)?;
        Ok(JointGains { kp: kp.into(), kd: kd.into() })
    }

    /// `K_p = ω² I`, `K_d = 2ζω I`: under computed torque each joint's error
    /// obeys `ë + 2ζω ė + ω² e = 0`.
    pub fn from_natural_frequency(omega: T, zeta: T) -> Result<Self, Error> {
        check_value("omega", None, omega, Rule::NonNegative)?;
        check_value("zeta", None, zeta, Rule::NonNegative)?;
        let two: T = nalgebra::convert(2.0);
        Ok(JointGains { kp: SVector::repeat(omega * omega), kd: SVector::repeat(two * zeta * omega) })
    }

    /// The stiffness `K_p` (diagonal).
    pub fn kp(&self) -> &SVector<T, N> {
        &self.kp
    }

    /// The damping `K_d` (diagonal).
    pub fn kd(&self) -> &SVector<T, N> {
        &self.kd
    }

    /// `K_p e + K_d ė`.
    pub(crate) fn apply(&self, e: &SVector<T, N>, ed: &SVector<T, N>) -> SVector<T, N> {
        self.kp.component_mul(e) + self.kd.component_mul(ed)
    }
}

/// Diagonal task-space gains `K_p`, `K_d` on `[linear; angular]` errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGains<T: RealField + Copy> {
    kp: Vector6<T>,
    kd: Vector6<T>,
}

impl<T: RealField + Copy> TaskGains<T> {
    /// `K_p = diag(kp)`, `K_d = diag(kd)`, entries `[x, y, z, rx, ry, rz]`.
    pub fn new(kp: [T; 6], kd: [T; 6]) -> Result<Self, Error> {
        check_each("kp", &kp, Rule::NonNegative)?;
        check_each("kd", &kd, Rule::NonNegative)?;
        Ok(TaskGains { kp: kp.into(), kd: kd.into() })
    }

    /// `K_p = ω² I`, `K_d = 2ζω I`: under operational-space control each
    /// pose-error component obeys `ë + 2ζω ė + ω² e = 0`.
    pub fn from_natural_frequency(omega: T, zeta: T) -> Result<Self, Error> {
        check_value("omega", None, omega, Rule::NonNegative)?;
        check_value("zeta", None, zeta, Rule::NonNegative)?;
        let two: T = nalgebra::convert(2.0);
        Ok(TaskGains { kp: Vector6::repeat(omega * omega), kd: Vector6::repeat(two * zeta * omega) })
    }

    /// The stiffness `K_p` (diagonal).
    pub fn kp(&self) -> &Vector6<T> {
        &self.kp
    }

    /// The damping `K_d` (diagonal).
    pub fn kd(&self) -> &Vector6<T> {
        &self.kd
    }

    /// `K_p e + K_d ė`.
    pub(crate) fn apply(&self, e: &Vector6<T>, ed: &Vector6<T>) -> Vector6<T> {
        self.kp.component_mul(e) + self.kd.component_mul(ed)
    }
}

/// The desired task-space behaviour of [`Impedance`](super::Impedance):
/// `M_d ë + D_d ė + K_d e = F_ext`, diagonal, `e` the pose error `x − x_d`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceGains<T: RealField + Copy> {
    inertia: Vector6<T>,
    damping: Vector6<T>,
    stiffness: Vector6<T>,
}

impl<T: RealField + Copy> ImpedanceGains<T> {
    /// `M_d = diag(inertia)` (> 0), `D_d = diag(damping)`, `K_d = diag(stiffness)` (≥ 0).
    pub fn new(inertia: [T; 6], damping: [T; 6], stiffness: [T; 6]) -> Result<Self, Error> {
        check_each("inertia", &inertia, Rule::Positive)?;
        check_each("damping", &damping, Rule::NonNegative)?;
        check_each("stiffness", &stiffness, Rule::NonNegative)?;
        Ok(ImpedanceGains { inertia: inertia.into(), damping: damping.into(), stiffness: stiffness.into() })
    }

    /// The desired inertia `M_d` (diagonal).
    pub fn inertia(&self) -> &Vector6<T> {
        &self.inertia
    }

    /// The desired damping `D_d` (diagonal).
    pub fn damping(&self) -> &Vector6<T> {
        &self.damping
    }

    /// The desired stiffness `K_d` (diagonal).
    pub fn stiffness(&self) -> &Vector6<T> {
        &self.stiffness
    }

    /// The commanded task acceleration `ẍ_d + M_d⁻¹ (F_ext − D_d ė − K_d e)`,
    /// for `e = x − x_d` and `ė = ẋ − ẋ_d`.
    pub(crate) fn acceleration(
        &self,
        xdd_desired: &Vector6<T>,
        e: &Vector6<T>,
        ed: &Vector6<T>,
        force: &Vector6<T>,
    ) -> Vector6<T> {
        let spring = force - self.damping.component_mul(ed) - self.stiffness.component_mul(e);
        xdd_desired + spring.component_div(&self.inertia)
    }
}
