//! A balance controller for a robot standing on point contacts (a quadruped
//! on its four feet): each tick, one QP on the small solver chooses the
//! contact forces `λ` whose centroidal wrench tracks the desired one,
//!
//! ```text
//! minimise  ½ |G λ − w*|² + ½ ε |λ|²     G λ = [Σ λᵢ; Σ (pᵢ − c) × λᵢ]  (world axes, about the CoM c)
//! w* = [m (c̈* − g); I ω̇*],   c̈* = k_p (c_target − c) − k_d ċ,   ω̇* = k_p,R log(R_target Rᵀ) − k_d,R ω
//! ```
//!
//! inside the friction pyramids and with `|τ| ≤ limits`. The contacts held
//! still fix the motion given the forces: the base's rows of the dynamics and
//! `Jc q̈ + J̇c v = 0` are `NV` equations, `K q̈ = [Jc,baseᵀ λ − (C v + g)_base; −J̇c v]`,
//! so `q̈` and `τ = (M q̈ + C v + g)_joints − Jc,jointsᵀ λ` are affine in `λ`
//! and the torques realise the chosen forces exactly (forward dynamics with
//! contacts returns them). That needs every joint in a stance leg (`C + 6 = NV`:
//! 3 joints per point-foot leg); the posture then follows from the base's.

use crate::contact::{force_rows, ContactRows, FrictionCone};
use crate::model::{Error, Problem};
use crate::qp::{ActiveSet, DualActiveSet, Qp, Status};
use crate::spatial::{skew, Transform};
use crate::FloatingRobot;
use nalgebra::{Matrix3, Quaternion, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3, Vector6};

/// The controller's targets, gains and limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Balance<const N: usize> {
    /// Where the centre of mass should be (world; over the support polygon).
    pub com_target: Vector3<f64>,
    /// The base's orientation to hold (world).
    pub orientation_target: Rotation3<f64>,
    /// `[k_p, k_d]` of the centre of mass (1/s², 1/s).
    pub com_gains: [f64; 2],
    /// `[k_p, k_d]` of the base's orientation (1/s², 1/s).
    pub orientation_gains: [f64; 2],
    /// The friction pyramid at every contact.
    pub cone: FrictionCone,
    /// `|τᵢ| ≤ limitsᵢ`.
    pub limits: [f64; N],
    /// `ε`: the weight of `½ |λ|²`, which spreads the load between the contacts.
    pub regularisation: f64,
}

/// One tick's answer: the joint torques, the contact forces they produce and the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceCommand<const N: usize, const NV: usize, const C: usize> {
    /// The joint torques.
    pub torques: SVector<f64, N>,
    /// The contact forces (world axes), inside the pyramids.
    pub forces: SVector<f64, C>,
    /// The accelerations they give with the contacts held still.
    pub qdd: SVector<f64, NV>,
    /// The QP's active set (the warm start of the next tick).
    pub active: ActiveSet,
}

impl<const N: usize> Balance<N> {
    /// The command at `(q, v)` standing on `contacts` (frame indices of the
    /// robot's), the QP warm-started from `warm`; `M = K k + 2N` rows. An `Err`
    /// when the contacts do not fix the motion or no forces meet the constraints.
    pub fn command<const NQ: usize, const NV: usize, const K: usize, const C: usize, const M: usize>(
        &self,
        robot: &impl FloatingRobot<N, NQ, NV, Scalar = f64>,
        q: &[f64; NQ],
        v: &[f64; NV],
        contacts: &[usize; K],
        warm: ActiveSet,
    ) -> Result<BalanceCommand<N, NV, C>, Error> {
        const { assert!(C + 6 == NV, "every joint in a stance leg: C + 6 = NV") };
        let rows = ContactRows::<NV, C>::new(robot, q, v, &[0.0; NV], contacts)?;
        let m = robot.mass_matrix(q);
        let (motion, offset) = motion_of_forces(&rows, &m)?;
        let m_joints = m.fixed_rows::<N>(6);
        let torque_map: SMatrix<f64, N, C> = m_joints * motion - rows.jacobian.fixed_columns::<N>(6).transpose();
        let torque0: SVector<f64, N> = m_joints * offset + rows.bias.fixed_rows::<N>(6);
        let (g, w): (SMatrix<f64, 6, C>, _) = self.centroidal(robot, q, v, contacts);
        let h = g.transpose() * g + SMatrix::<f64, C, C>::identity() * self.regularisation;
        let mut qp = Qp::<f64, C, M>::new(h, -(g.transpose() * w));
        force_rows((&torque0, &torque_map), &self.cone, &self.limits, &mut qp)?;
        let solution = DualActiveSet::default().solve(&qp, warm);
        if solution.status != Status::Solved {
            let reason = "no forces inside the friction cones within the torque limits balance the robot";
            return Err(Problem::InfeasibleContactForces { reason }.into());
        }
        let forces = solution.x;
        Ok(BalanceCommand {
            torques: torque0 + torque_map * forces,
            forces,
            qdd: offset + motion * forces,
            active: solution.active,
        })
    }

    /// `G` (6 × C) and the desired centroidal wrench `w*`, world axes, about the CoM.
    fn centroidal<const NQ: usize, const NV: usize, const K: usize, const C: usize>(
        &self,
        robot: &impl FloatingRobot<N, NQ, NV, Scalar = f64>,
        q: &[f64; NQ],
        v: &[f64; NV],
        contacts: &[usize; K],
    ) -> (SMatrix<f64, 6, C>, Vector6<f64>) {
        let c = robot.center_of_mass(q);
        let mut g = SMatrix::<f64, 6, C>::zeros();
        let mut feet = [Transform::identity(); K];
        robot.frame_poses(q, contacts, &mut feet);
        for (k, foot) in feet.iter().enumerate() {
            g.fixed_view_mut::<3, 3>(0, 3 * k).copy_from(&Matrix3::identity());
            g.fixed_view_mut::<3, 3>(3, 3 * k).copy_from(&skew(&(foot.trans - c)));
        }
        let rotation = base_rotation(q);
        let a_g = robot.centroidal_momentum_matrix(q);
        let momentum = a_g * SVector::from(*v);
        let mass = a_g.fixed_view::<3, 3>(0, 0).column(0).norm(); // A_g's linear block is m R
        let weight = rotation * robot.gravity(q).fixed_rows::<3>(0); // −m g, world axes
        let [kp, kd] = self.com_gains;
        let com_acceleration = (self.com_target - c) * kp - momentum.fixed_rows::<3>(0) / mass * kd;
        let locked = a_g.fixed_view::<3, 3>(3, 3) * rotation.transpose(); // L = I ω, ω in the world
        let [kp, kd] = self.orientation_gains;
        let error = (self.orientation_target * Rotation3::from_matrix_unchecked(rotation).inverse()).scaled_axis();
        let moment = locked * error * kp - momentum.fixed_rows::<3>(3) * kd;
        let mut w = Vector6::zeros();
        w.fixed_rows_mut::<3>(0).copy_from(&(com_acceleration * mass + weight));
        w.fixed_rows_mut::<3>(3).copy_from(&moment);
        (g, w)
    }
}

/// `q̈ = Q λ + q̈₀` of `[M_base; Jc] q̈ = [Jc,baseᵀ λ − (C v + g)_base; −J̇c v]`;
/// an `Err` when the contacts do not fix the motion (a leg stretched straight).
fn motion_of_forces<const NV: usize, const C: usize>(
    rows: &ContactRows<NV, C>,
    m: &SMatrix<f64, NV, NV>,
) -> Result<(SMatrix<f64, NV, C>, SVector<f64, NV>), Error> {
    let mut k = SMatrix::<f64, NV, NV>::zeros();
    k.fixed_rows_mut::<6>(0).copy_from(&m.fixed_rows::<6>(0));
    k.fixed_rows_mut::<C>(6).copy_from(&rows.jacobian);
    let mut forces = SMatrix::<f64, NV, C>::zeros();
    forces.fixed_rows_mut::<6>(0).copy_from(&rows.jacobian.fixed_columns::<6>(0).transpose());
    let mut rest = SVector::<f64, NV>::zeros();
    rest.fixed_rows_mut::<6>(0).copy_from(&-rows.bias.fixed_rows::<6>(0));
    rest.fixed_rows_mut::<C>(6).copy_from(&-rows.drift);
    match (solve(k, forces), solve(k, SMatrix::from(rest))) {
        (Some(q), Some(q0)) => Ok((q, q0.column(0).into_owned())),
        _ => Err(Problem::InfeasibleContactForces {
            reason: "the contacts do not fix the joints' motion (a singular leg)",
        }
        .into()),
    }
}

/// `A⁻¹ B` by Gaussian elimination with partial pivoting; `None` when a
/// pivot is below `NV ε max|A|` (`A` singular to working precision).
fn solve<const R: usize, const K: usize>(
    mut a: SMatrix<f64, R, R>,
    mut b: SMatrix<f64, R, K>,
) -> Option<SMatrix<f64, R, K>> {
    let tiny = R as f64 * f64::EPSILON * a.amax();
    for j in 0..R {
        let p = (j..R).max_by(|&x, &y| a[(x, j)].abs().total_cmp(&a[(y, j)].abs()))?;
        let pivot = a[(p, j)].abs();
        if pivot.is_nan() || pivot <= tiny {
            return None;
        }
        a.swap_rows(j, p);
        b.swap_rows(j, p);
        for i in j + 1..R {
            let l = a[(i, j)] / a[(j, j)];
            for c in j..R {
                a[(i, c)] -= l * a[(j, c)];
            }
            for c in 0..K {
                b[(i, c)] -= l * b[(j, c)];
            }
        }
    }
    for j in (0..R).rev() {
        for c in 0..K {
            let mut x = b[(j, c)];
            for k in j + 1..R {
                x -= a[(j, k)] * b[(k, c)];
            }
            b[(j, c)] = x / a[(j, j)];
        }
    }
    Some(b)
}

/// The base's rotation of `q = [p; (x, y, z, w); …]`.
fn base_rotation<const NQ: usize>(q: &[f64; NQ]) -> Matrix3<f64> {
    let quaternion = Quaternion::new(q[6], q[3], q[4], q[5]);
    UnitQuaternion::from_quaternion(quaternion).to_rotation_matrix().into_inner()
}
