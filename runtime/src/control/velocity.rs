//! Velocity-level (resolved-rate) control, for arms that take joint-velocity
//! commands: each task asks `J q̇ = ẋ_d + k e`, so that where it is met its
//! error obeys `ė = −k e`. One task: [`ResolvedRate`]; two, by Nakamura's
//! priority scheme ([`ik::redundancy::task_priority`](crate::ik::redundancy::task_priority)):
//! [`TaskPriority`].

use super::error::{check_each, check_value, Error, Rule};
use super::{array, pose_error, TaskReference};
use crate::ik::redundancy::{damped_least_squares, task_priority};
use crate::{Real, Robot};
use nalgebra::{RealField, SMatrix, SVector};

/// One task at one instant: its Jacobian `J` (`M` rows), error `e` and
/// feed-forward rate `ẋ_d`; it asks `J q̇ = ẋ_d + k e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityTask<T: RealField + Copy, const M: usize, const N: usize> {
    /// `J = ∂x/∂q`.
    pub jacobian: SMatrix<T, M, N>,
    /// `e = x_d − x`.
    pub error: SVector<T, M>,
    /// `ẋ_d`.
    pub velocity: SVector<T, M>,
}

impl<T: Real + RealField, const N: usize> VelocityTask<T, 6, N> {
    /// The tip's pose task at `q`: the tip Jacobian, the pose error
    /// `[p_d − p; log(R_d Rᵀ)]` and the reference twist; an error for a non-finite `q`.
    /// Its [`linear`](Self::linear) and [`angular`](Self::angular) rows are the
    /// position and orientation tasks.
    pub fn tip_pose<R: Robot<N, Scalar = T>>(
        robot: &R,
        q: &SVector<T, N>,
        reference: &TaskReference<T>,
    ) -> Result<Self, Error> {
        check_each("q", q.as_slice(), Rule::Finite)?;
        let q = array(q);
        Ok(VelocityTask {
            jacobian: robot.jacobian(q),
            error: pose_error(&reference.pose, &robot.fk(q)),
            velocity: reference.velocity,
        })
    }

    /// The position rows `[0, 3)`.
    pub fn linear(&self) -> VelocityTask<T, 3, N> {
        self.rows(0)
    }

    /// The orientation rows `[3, 6)`. Its error is a rotation vector: toward a
    /// fixed orientation `ė = −k e` holds exactly (`ω = k e` turns about `e`'s
    /// own axis); along a turning reference (`ω_d ≠ 0`) the norm still decays
    /// exactly as `|e₀| e^{−kt}`, while the direction of `e` turns with `ω_d`.
    pub fn angular(&self) -> VelocityTask<T, 3, N> {
        self.rows(3)
    }

    fn rows(&self, first: usize) -> VelocityTask<T, 3, N> {
        VelocityTask {
            jacobian: self.jacobian.fixed_rows::<3>(first).into_owned(),
            error: self.error.fixed_rows::<3>(first).into_owned(),
            velocity: self.velocity.fixed_rows::<3>(first).into_owned(),
        }
    }
}

impl<T: RealField + Copy, const M: usize, const N: usize> VelocityTask<T, M, N> {
    /// The rate the task asks, `v = ẋ_d + k e`, for a finite `J` and `v`; else
    /// an error naming the Jacobian or the rate (`names`).
    fn rate(&self, gain: T, names: [&'static str; 2]) -> Result<SVector<T, M>, Error> {
        check_each(names[0], self.jacobian.as_slice(), Rule::Finite)?;
        let v = self.velocity + self.error * gain;
        check_each(names[1], v.as_slice(), Rule::Finite)?;
        Ok(v)
    }
}

impl<T: RealField + Copy, const N: usize> VelocityTask<T, N, N> {
    /// A joint-space (posture) task on all joints: `J = I`, `e = q_d − q`,
    /// `ẋ_d = q̇_d`.
    pub fn posture(q: &SVector<T, N>, q_desired: &SVector<T, N>, qd_desired: &SVector<T, N>) -> Self {
        VelocityTask { jacobian: SMatrix::identity(), error: q_desired - q, velocity: *qd_desired }
    }
}

/// Resolved-rate control of one task (Whitney 1969), damped:
/// `q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ (ẋ_d + k e)`, the least-norm `q̇` for `λ = 0` (then
/// `ė = −k e` wherever `J` has full row rank), the singularity-robust one for `λ > 0`.
///
/// ```
/// use articulate_runtime::control::{ResolvedRate, TaskReference, VelocityTask};
/// use articulate_runtime::{nalgebra::SVector, spatial::Transform, Robot};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/puma560.toml")).unwrap();
/// # let puma = articulate_runtime::GenericRobot::<6>::new(model).unwrap();
/// let control = ResolvedRate::new(5.0, 0.0)?;
/// let q = SVector::from([0.1, 0.8, 3.0, 0.2, 0.7, -0.1]);
/// let pose = puma.fk(&q.into());
/// let goal = TaskReference::set_point(Transform::new(pose.rot, pose.trans + pose.rot.column(2) * 0.01));
/// let tip = VelocityTask::tip_pose(&puma, &q, &goal)?;
/// let qd = control.joint_velocity(&tip)?;
/// assert!((tip.jacobian * qd - tip.error * 5.0).norm() < 1e-12);
/// # Ok::<(), articulate_runtime::control::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolvedRate<T: RealField + Copy> {
    gain: T,
    damping: T,
}

impl<T: RealField + Copy> ResolvedRate<T> {
    /// Gain `k` (≥ 0, 1/s) and damping `λ` (≥ 0).
    pub fn new(gain: T, damping: T) -> Result<Self, Error> {
        check_value("gain", None, gain, Rule::NonNegative)?;
        check_value("damping", None, damping, Rule::NonNegative)?;
        Ok(ResolvedRate { gain, damping })
    }

    /// The joint velocity `q̇` above; an error for a non-finite task entry, or
    /// where `J Jᵀ + λ² I` is not numerically positive definite (`λ = 0` and `J`
    /// rank deficient to working precision).
    pub fn joint_velocity<const M: usize, const N: usize>(
        &self,
        task: &VelocityTask<T, M, N>,
    ) -> Result<SVector<T, N>, Error> {
        let v = task.rate(self.gain, ["task.jacobian", "task.velocity + k task.error"])?;
        damped_least_squares(&task.jacobian, self.damping, &v).ok_or(Error::SingularTask)
    }
}

/// Two tasks in strict priority at the velocity level (Nakamura 1987):
/// `q̇ = J₁⁺ v₁ + (J₂ P₁)⁺_λ (v₂ − J₂ J₁⁺ v₁)`, `vᵢ = ẋᵢ,d + kᵢ eᵢ`, `P₁ = I − J₁⁺ J₁`.
/// The primary is met exactly, so its error obeys `ė₁ = −k₁ e₁` wherever `J₁`
/// has full row rank; the secondary is met in least squares within the
/// primary's null space (exactly, `ė₂ = −k₂ e₂`, when `J₂ P₁` has full row rank,
/// to a relative `λ²/σ²`). A secondary that cannot be met settles where
/// `(J₂ P₁)ᵀ e₂ = 0`: as close as the primary allows. The primary's inverse is
/// exact, so `q̇` grows as `1/σ_min(J₁)` near the primary's singularities: keep
/// them out of the workspace (see [`manipulability`](crate::manipulability)),
/// or make the singular directions the secondary's.
///
/// ```
/// use articulate_runtime::control::{TaskPriority, TaskReference, VelocityTask};
/// use articulate_runtime::{nalgebra::SVector, spatial::Transform, Robot};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/puma560.toml")).unwrap();
/// # let puma = articulate_runtime::GenericRobot::<6>::new(model).unwrap();
/// let control = TaskPriority::new(5.0, 2.0, 1e-4)?;
/// let q = SVector::from([0.1, 0.8, 3.0, 0.2, 0.7, -0.1]);
/// let pose = puma.fk(&q.into());
/// let goal = TaskReference::set_point(Transform::new(pose.rot, pose.trans + pose.rot.column(2) * 0.01));
/// let tip = VelocityTask::tip_pose(&puma, &q, &goal)?;
/// // position first, orientation second
/// let qd = control.joint_velocity(&tip.linear(), &tip.angular())?;
/// assert!((tip.linear().jacobian * qd - tip.linear().error * 5.0).norm() < 1e-12);
/// # Ok::<(), articulate_runtime::control::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskPriority<T: RealField + Copy> {
    primary_gain: T,
    secondary_gain: T,
    damping: T,
}

impl<T: RealField + Copy> TaskPriority<T> {
    /// Gains `k₁`, `k₂` (≥ 0, in 1/s) and the damping `λ` (> 0) of the
    /// secondary's inverse, which keeps it bounded where the secondary cannot be met.
    pub fn new(primary_gain: T, secondary_gain: T, damping: T) -> Result<Self, Error> {
        check_value("primary_gain", None, primary_gain, Rule::NonNegative)?;
        check_value("secondary_gain", None, secondary_gain, Rule::NonNegative)?;
        check_value("damping", None, damping, Rule::Positive)?;
        Ok(TaskPriority { primary_gain, secondary_gain, damping })
    }

    /// The joint velocity `q̇` above; an error for a non-finite task entry, or
    /// where `J₁ J₁ᵀ` is not numerically positive definite (`J₁` has lost rank
    /// to working precision; close to that, `q̇` is large but returned).
    pub fn joint_velocity<const M1: usize, const M2: usize, const N: usize>(
        &self,
        primary: &VelocityTask<T, M1, N>,
        secondary: &VelocityTask<T, M2, N>,
    ) -> Result<SVector<T, N>, Error> {
        let v1 = primary.rate(self.primary_gain, ["primary.jacobian", "primary.velocity + k₁ primary.error"])?;
        let v2 =
            secondary.rate(self.secondary_gain, ["secondary.jacobian", "secondary.velocity + k₂ secondary.error"])?;
        task_priority(&primary.jacobian, &v1, &secondary.jacobian, &v2, self.damping).ok_or(Error::SingularTask)
    }
}
