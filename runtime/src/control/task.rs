//! Task-space controllers on the tip's pose, `[linear; angular]` in the base
//! frame: the pose error, the operational-space dynamics (Khatib) and the
//! controllers built on them.

use super::error::{check_each, check_value, Error, Rule};
use super::{array, ImpedanceGains, JointState, TaskGains};
use crate::ik::redundancy::null_space_projector;
pub use crate::ik::task::pose_error;
use crate::linalg::Ldlt;
use crate::spatial::Transform;
use crate::{Real, Robot};
use nalgebra::{Matrix6, RealField, SMatrix, SVector, Vector6};

/// A desired tip motion at one instant: pose `x_d`, twist `ẋ_d` and its rate
/// `ẍ_d` (`[linear; angular]`, base frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskReference<T: Real + RealField> {
    /// Desired pose `x_d` of the tip in the base frame.
    pub pose: Transform<T>,
    /// Desired twist `ẋ_d = [v; ω]`.
    pub velocity: Vector6<T>,
    /// Desired twist rate `ẍ_d`.
    pub acceleration: Vector6<T>,
}

impl<T: Real + RealField> TaskReference<T> {
    /// Hold `pose`: `ẋ_d = ẍ_d = 0`.
    pub fn set_point(pose: Transform<T>) -> Self {
        TaskReference { pose, velocity: Vector6::zeros(), acceleration: Vector6::zeros() }
    }
}

/// Damped inversion of a symmetric positive semi-definite 6×6 matrix `A`
/// (`Λ⁻¹ = J M⁻¹ Jᵀ`, or `J Jᵀ`) near singularities. With `A = Σ σᵢ vᵢ vᵢᵀ`,
/// `A⁺ = Σ σᵢ / (σᵢ² + λᵢ²) vᵢ vᵢᵀ`, where `λᵢ² = λ_max² (1 − (σᵢ/ε)²)` for
/// `σᵢ < ε` and 0 otherwise: the exact inverse away from singularities,
/// damped continuously below the threshold `ε`, and 0 along directions the
/// robot cannot move in (so `N < 6` joints are fine). A larger `ε` gives smaller
/// torques near a singularity and less accuracy there: operational-space control
/// pushing the PUMA 560 3 cm past its reach peaks at 745 N m with the default
/// `ε = 10⁻³` (reaching the boundary), at 86 N m with `ε = 10⁻²` (stopping 4 mm
/// short), and diverges undamped (`tests/control.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping<T: RealField + Copy> {
    threshold: T,
    max: T,
}

impl<T: RealField + Copy> Damping<T> {
    /// Threshold `ε` (> 0) and largest damping `λ_max` (≥ 0), in the units of `A`'s eigenvalues.
    pub fn new(threshold: T, max: T) -> Result<Self, Error> {
        check_value("threshold", None, threshold, Rule::Positive)?;
        check_value("max", None, max, Rule::NonNegative)?;
        Ok(Damping { threshold, max })
    }

    /// `A⁺` as above, for `A` symmetrised first. Away from singularities the
    /// damping is inactive and `A⁺ = A⁻¹`, by `L D Lᵀ`: when `|A⁻¹|_F < 1/ε`,
    /// every `σᵢ ≥ 1/|A⁻¹|₂ ≥ 1/|A⁻¹|_F > ε`. Otherwise the eigendecomposition.
    pub fn inverse(&self, a: &Matrix6<T>) -> Matrix6<T> {
        let half: T = nalgebra::convert(0.5);
        let a = (a + a.transpose()) * half;
        if let Some(inverse) = Ldlt::new(&a).map(|f| f.inverse()) {
            if inverse.norm() * self.threshold < T::one() {
                return inverse;
            }
        }
        let eigen = a.symmetric_eigen();
        let inverse = eigen.eigenvalues.map(|s| {
            let s = s.max(T::zero());
            let ratio = s / self.threshold;
            let lambda2 = if ratio < T::one() { self.max * self.max * (T::one() - ratio * ratio) } else { T::zero() };
            let denominator = s * s + lambda2;
            if denominator > T::zero() {
                s / denominator
            } else {
                T::zero()
            }
        });
        let v = &eigen.eigenvectors;
        v * Matrix6::from_diagonal(&inverse) * v.transpose()
    }
}

impl<T: RealField + Copy> Default for Damping<T> {
    /// `ε = λ_max = 10⁻³`: for `A = Λ⁻¹`, exact up to task inertias of
    /// 1000 kg (kg m²), and `A⁺` stays below about `1/ε` as `σ → 0`.
    fn default() -> Self {
        Damping { threshold: nalgebra::convert(1e-3), max: nalgebra::convert(1e-3) }
    }
}

/// The tip's operational-space dynamics at a state (Khatib 1987):
/// `Λ ẍ + μ + p = F` for joint torques `τ = Jᵀ F`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskDynamics<T: RealField + Copy, const N: usize> {
    /// The tip Jacobian `J`.
    pub jacobian: SMatrix<T, 6, N>,
    /// `J̇ q̇`.
    pub jacobian_dot_times_qd: Vector6<T>,
    /// The task-space inertia `Λ = (J M⁻¹ Jᵀ)⁻¹`, inverted by [`Damping`].
    pub inertia: Matrix6<T>,
    /// The dynamically consistent generalised inverse `J̄ = M⁻¹ Jᵀ Λ`.
    pub jacobian_bar: SMatrix<T, N, 6>,
    /// Coriolis and centrifugal forces `μ = J̄ᵀ C q̇ − Λ J̇ q̇`.
    pub coriolis: Vector6<T>,
    /// Gravity forces `p = J̄ᵀ g`.
    pub gravity: Vector6<T>,
    /// The null-space projector of torques `N = I − Jᵀ J̄ᵀ`: `N τ₀` causes no
    /// tip acceleration (`J M⁻¹ N = 0` where `Λ` is not damped).
    pub null_space: SMatrix<T, N, N>,
}

impl<T: Real + RealField, const N: usize> TaskDynamics<T, N> {
    /// The dynamics of `robot`'s tip at `state`; an error for a non-finite
    /// state or a mass matrix that is not positive definite.
    pub fn new<R: Robot<N, Scalar = T>>(
        robot: &R,
        state: &JointState<T, N>,
        damping: &Damping<T>,
    ) -> Result<Self, Error> {
        check_each("q", state.q.as_slice(), Rule::Finite)?;
        check_each("qd", state.qd.as_slice(), Rule::Finite)?;
        let (q, qd) = (array(&state.q), array(&state.qd));
        let jacobian = robot.jacobian(q);
        let mass = Ldlt::new(&robot.mass_matrix(q)).ok_or(Error::SingularMassMatrix)?;
        let m_inv_jt = mass.solve_columns(&jacobian.transpose());
        let inertia = damping.inverse(&(jacobian * m_inv_jt));
        let jacobian_bar = m_inv_jt * inertia;
        let jacobian_dot_times_qd = robot.jacobian_dot_times_qd(q, qd);
        let g = robot.gravity(q);
        let coriolis_torque = robot.rnea(q, qd, &[T::zero(); N]) - g;
        Ok(TaskDynamics {
            jacobian,
            jacobian_dot_times_qd,
            inertia,
            jacobian_bar,
            coriolis: jacobian_bar.tr_mul(&coriolis_torque) - inertia * jacobian_dot_times_qd,
            gravity: jacobian_bar.tr_mul(&g),
            null_space: SMatrix::identity() - jacobian.tr_mul(&jacobian_bar.transpose()),
        })
    }

    /// `τ = Jᵀ (Λ a + μ + p) + N τ₀`: the torque that gives the tip the
    /// acceleration `a` (where `Λ` is not damped), plus `τ₀` projected into the null space.
    pub fn torque(&self, acceleration: &Vector6<T>, null_torque: &SVector<T, N>) -> SVector<T, N> {
        self.task_torque(acceleration) + self.null_space * null_torque
    }

    /// `τ = Jᵀ F`, the task force `F = Λ a + μ + p` alone.
    pub fn task_torque(&self, acceleration: &Vector6<T>) -> SVector<T, N> {
        self.jacobian.tr_mul(&(self.inertia * acceleration + self.coriolis + self.gravity))
    }
}

/// The tip's dynamics at `state`, its pose error `e = x_d − x` and twist
/// error `ė = ẋ_d − J q̇`.
type TaskState<T, const N: usize> = (TaskDynamics<T, N>, Vector6<T>, Vector6<T>);

fn task_state<T: Real + RealField, const N: usize, R: Robot<N, Scalar = T>>(
    robot: &R,
    state: &JointState<T, N>,
    reference: &TaskReference<T>,
    damping: &Damping<T>,
) -> Result<TaskState<T, N>, Error> {
    let dynamics = TaskDynamics::new(robot, state, damping)?;
    let e = pose_error(&reference.pose, &robot.fk(array(&state.q)));
    let ed = reference.velocity - dynamics.jacobian * state.qd;
    Ok((dynamics, e, ed))
}

/// Operational-space control (Khatib): `τ = Jᵀ (Λ a + μ + p) + N τ₀` with
/// `a = ẍ_d + K_d ė + K_p e`; the pose error obeys `ë + K_d ė + K_p e = 0`
/// away from singularities, whatever the null-space torque `τ₀`.
///
/// ```
/// use articulate_runtime::control::{Damping, JointState, OperationalSpace, TaskGains, TaskReference};
/// use articulate_runtime::{nalgebra::SVector, spatial::Transform, Robot};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/puma560.toml")).unwrap();
/// # let puma = articulate_runtime::GenericRobot::<6>::new(model).unwrap();
/// let control = OperationalSpace::new(TaskGains::from_natural_frequency(20.0, 1.0)?, Damping::default());
/// let state = JointState::at_rest([0.0, 0.8, -0.6, 0.0, 0.5, 0.0]);
/// let pose = puma.fk(&[0.0, 0.8, -0.6, 0.0, 0.5, 0.0]);
/// let goal = TaskReference::set_point(Transform::new(pose.rot, pose.trans + pose.rot.column(2) * 0.01));
/// let tau = control.torque(&puma, &state, &goal, &SVector::zeros())?;
/// assert!(tau.iter().all(|t| t.is_finite()));
/// # Ok::<(), articulate_runtime::control::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperationalSpace<T: RealField + Copy> {
    /// `K_p`, `K_d` on the pose error.
    pub gains: TaskGains<T>,
    /// How `Λ` (and `J⁺`) are inverted near singularities.
    pub damping: Damping<T>,
}

impl<T: Real + RealField> OperationalSpace<T> {
    /// The controller with `gains` and `damping`.
    pub fn new(gains: TaskGains<T>, damping: Damping<T>) -> Self {
        OperationalSpace { gains, damping }
    }

    /// `τ = Jᵀ (Λ (ẍ_d + K_d ė + K_p e) + μ + p) + N τ₀`.
    pub fn torque<const N: usize, R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &TaskReference<T>,
        null_torque: &SVector<T, N>,
    ) -> Result<SVector<T, N>, Error> {
        let (dynamics, e, ed) = task_state(robot, state, reference, &self.damping)?;
        Ok(dynamics.torque(&(reference.acceleration + self.gains.apply(&e, &ed)), null_torque))
    }
}

/// Jacobian-transpose control: `τ = Jᵀ (K_p e + K_d ė) + g(q) + N τ₀`, a
/// spring-damper at the tip (regulation: `e → 0` for constant `x_d`); the
/// null-space torque `τ₀` causes no tip acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JacobianTranspose<T: RealField + Copy> {
    /// `K_p`, `K_d` on the pose error.
    pub gains: TaskGains<T>,
    /// For the projector `N` (which needs `Λ`).
    pub damping: Damping<T>,
}

impl<T: Real + RealField> JacobianTranspose<T> {
    /// The controller with `gains` and `damping`.
    pub fn new(gains: TaskGains<T>, damping: Damping<T>) -> Self {
        JacobianTranspose { gains, damping }
    }

    /// `τ = Jᵀ (K_p e + K_d ė) + g(q) + N τ₀`.
    pub fn torque<const N: usize, R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &TaskReference<T>,
        null_torque: &SVector<T, N>,
    ) -> Result<SVector<T, N>, Error> {
        let (dynamics, e, ed) = task_state(robot, state, reference, &self.damping)?;
        let spring = dynamics.jacobian.tr_mul(&self.gains.apply(&e, &ed));
        Ok(spring + robot.gravity(array(&state.q)) + dynamics.null_space * null_torque)
    }
}

/// Jacobian-pseudoinverse (resolved-acceleration) control:
/// `q̈ = J⁺ (ẍ_d + K_d ė + K_p e − J̇ q̇)`, `τ = M q̈ + C q̇ + g + N τ₀` (by RNEA),
/// with `J⁺ = Jᵀ (J Jᵀ)⁺` inverted by [`Damping`]. Where `J` has full row
/// rank the error obeys `ë + K_d ė + K_p e = 0`, as under
/// [`OperationalSpace`]; `q̈` is the least-norm joint acceleration rather
/// than the least-kinetic-energy one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JacobianPseudoinverse<T: RealField + Copy> {
    /// `K_p`, `K_d` on the pose error.
    pub gains: TaskGains<T>,
    /// How `Λ` (and `J⁺`) are inverted near singularities.
    pub damping: Damping<T>,
}

impl<T: Real + RealField> JacobianPseudoinverse<T> {
    /// The controller with `gains` and `damping`.
    pub fn new(gains: TaskGains<T>, damping: Damping<T>) -> Self {
        JacobianPseudoinverse { gains, damping }
    }

    /// `τ = rnea(q, q̇, J⁺ (ẍ_d + K_d ė + K_p e − J̇ q̇)) + N τ₀`.
    pub fn torque<const N: usize, R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &TaskReference<T>,
        null_torque: &SVector<T, N>,
    ) -> Result<SVector<T, N>, Error> {
        let (dynamics, e, ed) = task_state(robot, state, reference, &self.damping)?;
        let j = &dynamics.jacobian;
        let a = reference.acceleration + self.gains.apply(&e, &ed) - dynamics.jacobian_dot_times_qd;
        let qdd = j.tr_mul(&(self.damping.inverse(&(j * j.transpose())) * a));
        let tau = robot.rnea(array(&state.q), array(&state.qd), array(&qdd));
        Ok(tau + dynamics.null_space * null_torque)
    }
}

/// Pseudoinverse control with a task force, as the textbook writes it:
/// `τ = Jᵀ F + (I − J⁺ J) τ₀`, `F = Λ (ẍ_d + K_d ė + K_p e) + μ + p`, with the
/// kinematic null-space projector `I − J⁺ J`, `J⁺ = Jᵀ (J Jᵀ)⁺` inverted by [`Damping`].
/// With `τ₀ = 0` it is [`OperationalSpace`]. `I − J⁺ J` projects joint
/// velocities onto those that do not move the tip, not torques onto those that
/// do not accelerate it: the tip acceleration from `τ₀` is `J M⁻¹ (I − J⁺ J) τ₀`,
/// zero only where `M ∝ I`. The dynamically consistent `N = I − Jᵀ J̄ᵀ` of
/// [`TaskDynamics`] (the other task-space controllers') has `J M⁻¹ N = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PseudoinverseTaskForce<T: RealField + Copy> {
    /// `K_p`, `K_d` on the pose error.
    pub gains: TaskGains<T>,
    /// How `Λ` and `(J Jᵀ)⁺` are inverted near singularities.
    pub damping: Damping<T>,
}

impl<T: Real + RealField> PseudoinverseTaskForce<T> {
    /// The controller with `gains` and `damping`.
    pub fn new(gains: TaskGains<T>, damping: Damping<T>) -> Self {
        PseudoinverseTaskForce { gains, damping }
    }

    /// `τ = Jᵀ (Λ (ẍ_d + K_d ė + K_p e) + μ + p) + (I − J⁺ J) τ₀`.
    pub fn torque<const N: usize, R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &TaskReference<T>,
        null_torque: &SVector<T, N>,
    ) -> Result<SVector<T, N>, Error> {
        let (dynamics, e, ed) = task_state(robot, state, reference, &self.damping)?;
        let j = &dynamics.jacobian;
        let pseudo_inverse = j.tr_mul(&self.damping.inverse(&(j * j.transpose())));
        let projector = null_space_projector(j, &pseudo_inverse);
        Ok(dynamics.task_torque(&(reference.acceleration + self.gains.apply(&e, &ed))) + projector * null_torque)
    }
}

/// Impedance control with force feedback: the tip behaves as
/// `M_d ë + D_d ė + K_d e = F_ext` with `e = x − x_d` ([`ImpedanceGains`]),
/// `F_ext` the measured external wrench on the tip (`τ_ext = Jᵀ F_ext`):
/// `τ = Jᵀ (Λ a + μ + p − F_ext) + N τ₀`, `a = ẍ_d + M_d⁻¹ (F_ext − D_d ė − K_d e)`.
/// At rest under a constant `F_ext` the tip is deflected by `e = K_d⁻¹ F_ext`.
///
/// ```
/// use articulate_runtime::control::{Damping, Impedance, ImpedanceGains, JointState, TaskReference};
/// use articulate_runtime::{nalgebra::{SVector, Vector6}, Robot};
/// # let model = articulate_runtime::model::dh::load_str(include_str!("../../../robots/descriptions/puma560.toml")).unwrap();
/// # let puma = articulate_runtime::GenericRobot::<6>::new(model).unwrap();
/// let gains = ImpedanceGains::new([2.0; 6], [60.0, 60.0, 60.0, 6.0, 6.0, 6.0], [500.0, 500.0, 500.0, 50.0, 50.0, 50.0])?;
/// let control = Impedance::new(gains, Damping::default());
/// let q = [0.0, 0.8, -0.6, 0.0, 0.5, 0.0];
/// let goal = TaskReference::set_point(puma.fk(&q));
/// let push = Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0);
/// let tau = control.torque(&puma, &JointState::at_rest(q), &goal, &push, &SVector::zeros())?;
/// assert!(tau.iter().all(|t| t.is_finite()));
/// # Ok::<(), articulate_runtime::control::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impedance<T: RealField + Copy> {
    /// The desired `M_d`, `D_d`, `K_d`.
    pub gains: ImpedanceGains<T>,
    /// How `Λ` is inverted near singularities.
    pub damping: Damping<T>,
}

impl<T: Real + RealField> Impedance<T> {
    /// The controller with `gains` and `damping`.
    pub fn new(gains: ImpedanceGains<T>, damping: Damping<T>) -> Self {
        Impedance { gains, damping }
    }

    /// `τ = Jᵀ (Λ a + μ + p − F_ext) + N τ₀`, `a = ẍ_d + M_d⁻¹ (F_ext − D_d ė − K_d e)`.
    pub fn torque<const N: usize, R: Robot<N, Scalar = T>>(
        &self,
        robot: &R,
        state: &JointState<T, N>,
        reference: &TaskReference<T>,
        external_force: &Vector6<T>,
        null_torque: &SVector<T, N>,
    ) -> Result<SVector<T, N>, Error> {
        let (dynamics, e, ed) = task_state(robot, state, reference, &self.damping)?;
        let a = self.gains.acceleration(&reference.acceleration, &-e, &-ed, external_force);
        Ok(dynamics.torque(&a, null_torque) - dynamics.jacobian.tr_mul(external_force))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3, Vector3};

    #[test]
    fn the_pose_error_is_the_position_difference_and_the_rotation_vector() {
        let turn = |axis: Vector3<f64>, angle: f64| *Rotation3::new(axis * angle).matrix();
        let actual = Transform::new(turn(Vector3::new(1.0, 2.0, -1.0).normalize(), 0.4), Vector3::new(0.1, 0.2, 0.3));
        let axis = Vector3::new(0.0, 0.6, 0.8);
        for angle in [0.3, 3.1] {
            let desired = Transform::new(turn(axis, angle) * actual.rot, actual.trans + Vector3::new(0.5, -0.5, 0.25));
            let e = pose_error(&desired, &actual);
            assert!((e.fixed_rows::<3>(0) - Vector3::new(0.5, -0.5, 0.25)).norm() < 1e-15);
            assert!((e.fixed_rows::<3>(3) - axis * angle).norm() < 1e-12, "{angle}: {e:?}");
        }
        assert_eq!(pose_error(&actual, &actual), Vector6::zeros());
    }

    #[test]
    fn damping_inverts_exactly_above_the_threshold_and_boundedly_below() {
        let damping = Damping::new(1e-2, 1e-2).unwrap();
        let v = *Rotation3::new(Vector3::new(0.3, -0.2, 0.5)).matrix();
        let mut basis = Matrix6::zeros();
        basis.fixed_view_mut::<3, 3>(0, 0).copy_from(&v);
        basis.fixed_view_mut::<3, 3>(3, 3).copy_from(&Matrix3::identity());
        let spd = |s: [f64; 6]| basis * Matrix6::from_diagonal(&Vector6::from(s)) * basis.transpose();
        let well = spd([2.0, 0.5, 0.1, 0.05, 3.0, 0.02]);
        assert!((damping.inverse(&well) * well - Matrix6::identity()).norm() < 1e-12);
        // just above ε (σ = 1.2 ε, |A⁻¹|_F > 1/ε): the eigendecomposition, exact too
        let close = spd([2.0, 0.5, 0.1, 0.05, 3.0, 1.2e-2]);
        assert!((damping.inverse(&close) * close - Matrix6::identity()).norm() < 1e-10);
        // rank 4 and one direction below ε: no blow-up, σ / ε² there (λ_max = ε)
        let near = spd([2.0, 0.5, 0.0, 0.0, 3.0, 5e-3]);
        let inverse = damping.inverse(&near);
        let along = |k: usize| (basis.column(k).transpose() * inverse * basis.column(k))[0];
        assert!((along(0) - 0.5).abs() < 1e-12 && along(2).abs() < 1e-12 && along(3).abs() < 1e-12);
        assert!((along(5) - 5e-3 / 1e-4).abs() < 1e-9, "{}", along(5));
    }
}
