//! An arm on a unicycle (differential-drive) base, velocity-controlled as one
//! system: inputs `u = (v, ω, q̇₁, …, q̇_N)`, base pose `(x, y, θ)`.
//!
//! The arm's base frame sits at `m` in the mobile base's frame (no rotation),
//! so with `R = Rz(θ)` the tip in the world is
//!
//! ```text
//! p = (x, y, 0) + R (m + p_arm(q))
//! ṗ = v (cos θ, sin θ, 0) + ω ẑ × R (m + p_arm(q)) + R Jᵥ(q) q̇  =  J_wb u
//! ```
//!
//! the whole-body Jacobian `J_wb = [(cos θ, sin θ, 0), ẑ × R (m + p_arm), R Jᵥ]`
//! (3 × (N + 2)), for one QP over base and arm; the tip's orientation `R R_arm(q)`
//! turns at `ω_tip = ω ẑ + R J_ω q̇` ([`MobileManipulator::pose_jacobian`]).
//!
//! [`WholeBodyReach`] drives the tip to a pose with one CLF-CBF QP per tick
//! (Ames et al. 2017) over `(v, ω, q̇, δ)`: the pose CLF relaxed by the slack
//! `δ`, a sphere the tip keeps out of, a disc the base keeps out of and the
//! joint limits, each `ḣ + γ h ≥ 0`.

use crate::cbf::{Barrier, ClfCbfQp, DiscAhead, InvalidParameter, Lyapunov, SafeInput};
use crate::ik::task::pose_error;
use crate::spatial::Transform;
use crate::Robot;
use nalgebra::{ComplexField, Rotation3, SMatrix, SVector, Vector3};

/// An arm `R` with `N` joints mounted at `mount` on a unicycle base; `U = N + 2` inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct MobileManipulator<R, const N: usize, const U: usize> {
    /// The arm.
    pub arm: R,
    /// The arm's base origin `m` in the mobile base's frame.
    pub mount: Vector3<f64>,
}

impl<R: Robot<N, Scalar = f64>, const N: usize, const U: usize> MobileManipulator<R, N, U> {
    /// The arm `arm` with its base frame at `mount` on the mobile base.
    pub fn new(arm: R, mount: Vector3<f64>) -> Self {
        const { assert!(U == N + 2, "the inputs are (v, ω) and the N joint rates") };
        Self { arm, mount }
    }

    /// The arm's tip relative to the base axle, in the world's orientation: `R (m + p_arm(q))`,
    /// for the arm's tip pose `arm_tip`.
    fn reach(&self, heading: f64, arm_tip: &Transform<f64>) -> Vector3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), heading) * (self.mount + arm_tip.trans)
    }

    /// The tip in the world, `p = (x, y, 0) + R (m + p_arm(q))`, the base at `pose = (x, y, θ)`.
    pub fn tip(&self, pose: &Vector3<f64>, q: &[f64; N]) -> Vector3<f64> {
        self.tip_at(pose, &self.arm.fk(q))
    }

    fn tip_at(&self, pose: &Vector3<f64>, arm_tip: &Transform<f64>) -> Vector3<f64> {
        Vector3::new(pose.x, pose.y, 0.0) + self.reach(pose.z, arm_tip)
    }

    /// The whole-body Jacobian `J_wb` of the tip, `ṗ = J_wb (v, ω, q̇)`.
    pub fn jacobian(&self, pose: &Vector3<f64>, q: &[f64; N]) -> SMatrix<f64, 3, U> {
        self.pose_jacobian(pose, q).fixed_rows::<3>(0).into_owned()
    }

    /// The tip's pose in the world: `p` as [`tip`](Self::tip), orientation `Rz(θ) R_arm(q)`.
    pub fn pose(&self, pose: &Vector3<f64>, q: &[f64; N]) -> Transform<f64> {
        self.pose_at(pose, &self.arm.fk(q))
    }

    fn pose_at(&self, pose: &Vector3<f64>, arm_tip: &Transform<f64>) -> Transform<f64> {
        let rotation = *Rotation3::from_axis_angle(&Vector3::z_axis(), pose.z).matrix();
        Transform::new(
            rotation * arm_tip.rot,
            Vector3::new(pose.x, pose.y, 0.0) + rotation * (self.mount + arm_tip.trans),
        )
    }

    /// The whole-body Jacobian of the tip's pose, `[ṗ; ω_tip] = J (v, ω, q̇)`: rows
    /// [`jacobian`](Self::jacobian)'s, then `[0, ẑ, Rz(θ) J_ω]`.
    pub fn pose_jacobian(&self, pose: &Vector3<f64>, q: &[f64; N]) -> SMatrix<f64, 6, U> {
        self.pose_jacobian_at(pose, &Arm::at(&self.arm, q))
    }

    fn pose_jacobian_at(&self, pose: &Vector3<f64>, arm: &Arm<N>) -> SMatrix<f64, 6, U> {
        let rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), pose.z);
        let mut j = SMatrix::<f64, 6, U>::zeros();
        j.fixed_view_mut::<3, 1>(0, 0).copy_from(&(rotation * Vector3::x()));
        j.fixed_view_mut::<3, 1>(0, 1).copy_from(&Vector3::z().cross(&self.reach(pose.z, &arm.tip)));
        j[(5, 1)] = 1.0;
        let r = rotation.matrix();
        j.fixed_view_mut::<3, N>(0, 2).copy_from(&(r * arm.jacobian.fixed_rows::<3>(0)));
        j.fixed_view_mut::<3, N>(3, 2).copy_from(&(r * arm.jacobian.fixed_rows::<3>(3)));
        j
    }

    /// The pose CLF `V = ‖W e‖ = √(‖e_p‖² + w ‖e_o‖²)` of `e = [e_p; e_o] = [p_d − p; log(R_d Rᵀ)]`,
    /// `W = diag(1, 1, 1, √w, √w, √w)` (`w` the orientation weight, m² per rad²):
    /// `L_f V = 0`, `L_g V = −Jᵀ W² e / V` (0 at `e = 0`), exact since
    /// `e_oᵀ ė_o = −e_oᵀ ω_tip` (the SO(3) log's Jacobian fixes `e_o`). The norm,
    /// not its square: `‖L_g V‖` stays away from 0 at the goal, so a slack
    /// penalised by `p δ²` cannot take over there.
    pub fn pose_clf(&self, pose: &Vector3<f64>, q: &[f64; N], target: &Transform<f64>, w: f64) -> Lyapunov<f64, U> {
        self.pose_clf_at(pose, &Arm::at(&self.arm, q), target, w)
    }

    fn pose_clf_at(&self, pose: &Vector3<f64>, arm: &Arm<N>, target: &Transform<f64>, w: f64) -> Lyapunov<f64, U> {
        let root = ComplexField::sqrt(w);
        let mut e = pose_error(target, &self.pose_at(pose, &arm.tip));
        e.fixed_rows_mut::<3>(3).scale_mut(root);
        let mut j = self.pose_jacobian_at(pose, arm);
        j.fixed_rows_mut::<3>(3).scale_mut(root);
        let v = e.norm();
        let lg_v = if v > 0.0 { -j.tr_mul(&e) / v } else { SVector::zeros() };
        Lyapunov { v, lf_v: 0.0, lg_v }
    }

    /// `h = ‖p − c‖² − r²` for the tip outside `sphere`, its barrier `L_g h = 2 (p − c)ᵀ J_wb`, `α(h) = γ h`.
    pub fn tip_barrier(
        &self,
        pose: &Vector3<f64>,
        q: &[f64; N],
        sphere: &Sphere,
        gamma: f64,
    ) -> (f64, Barrier<f64, U>) {
        self.tip_barrier_at(pose, &Arm::at(&self.arm, q), sphere, gamma)
    }

    fn tip_barrier_at(&self, pose: &Vector3<f64>, arm: &Arm<N>, sphere: &Sphere, gamma: f64) -> (f64, Barrier<f64, U>) {
        let d = self.tip_at(pose, &arm.tip) - sphere.centre;
        let h = d.norm_squared() - sphere.radius * sphere.radius;
        let j = self.pose_jacobian_at(pose, arm).fixed_rows::<3>(0).into_owned();
        (h, Barrier { lf_h: 0.0, lg_h: j.tr_mul(&(d * 2.0)), alpha_h: gamma * h })
    }
}

/// The arm's tip pose and Jacobian at one `q`: what every whole-body quantity
/// of a tick reads, evaluated once.
struct Arm<const N: usize> {
    tip: Transform<f64>,
    jacobian: SMatrix<f64, 6, N>,
}

impl<const N: usize> Arm<N> {
    fn at<R: Robot<N, Scalar = f64>>(arm: &R, q: &[f64; N]) -> Self {
        Arm { tip: arm.fk(q), jacobian: arm.jacobian(q) }
    }
}

/// A sphere the tip keeps out of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Its centre `c` in the world.
    pub centre: Vector3<f64>,
    /// Its radius `r`.
    pub radius: f64,
}

/// The whole-body reaching controller of a [`MobileManipulator`] with `N`
/// joints: `U = N + 2` inputs, `V = U + 1` QP variables `(v, ω, q̇, δ)` and
/// `M = 2N + 3` rows (the CLF; the sphere, the disc, each joint's lower and
/// upper limit):
///
/// ```text
/// minimise    ½ uᵀ H u + p δ²
/// subject to  L_g V u + γ_V V ≤ δ                                   (pose CLF, `pose_clf`)
///             L_g hᵢ u + γ hᵢ ≥ 0                                   (sphere, disc, qₖ − qₖ,min, qₖ,max − qₖ)
///             lo ≤ u ≤ hi
/// ```
///
/// on the small solver (`M + 2V ≤ 64`: up to 9 joints); where it is infeasible
/// the [`ClfCbfQp`]'s fallback (stop: `u = 0` holds every `h`).
#[derive(Clone, Debug)]
pub struct WholeBodyReach<const N: usize, const U: usize, const V: usize, const M: usize> {
    /// The tip's goal pose in the world.
    pub target: Transform<f64>,
    /// The CLF's orientation weight `w` (m² per rad²).
    pub orientation_weight: f64,
    /// What the tip keeps out of.
    pub sphere: Sphere,
    /// What the base keeps out of.
    pub disc: DiscAhead,
    /// Joint limits `[lower, upper]`.
    pub limits: [[f64; 2]; N],
    /// The barriers' class-K gain `γ`: `ḣ ≥ −γ h`.
    pub gamma: f64,
    /// The QP: `H`, `p`, `γ_V`, the input bounds and the fallback.
    pub qp: ClfCbfQp<f64, U, V, M>,
}

/// One tick of [`WholeBodyReach`]: the input and, row by row as in the QP, the
/// CLF's `V` (row 0) and each barrier's `h` (the sphere, the disc, then joint
/// `k`'s lower and upper limit in rows `3 + 2k`, `4 + 2k`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach<const U: usize, const M: usize> {
    /// The QP's input (the fallback where it is not solved) and status.
    pub input: SafeInput<f64, U>,
    /// `V`, then each `h`.
    pub values: [f64; M],
}

impl<const N: usize, const U: usize, const V: usize, const M: usize> WholeBodyReach<N, U, V, M> {
    /// The controller reaching `target` past `sphere` and `disc` within `limits`;
    /// `Err` naming the first of the weight, `γ`, the radii, the disc's `l` and
    /// each joint's range `upper − lower` that is not finite and positive.
    pub fn new(
        target: Transform<f64>,
        orientation_weight: f64,
        (sphere, disc): (Sphere, DiscAhead),
        limits: [[f64; 2]; N],
        gamma: f64,
        qp: ClfCbfQp<f64, U, V, M>,
    ) -> Result<Self, InvalidParameter> {
        const { assert!(U == N + 2 && M == 2 * N + 3, "U = N + 2 inputs, V = U + 1 variables, M = 2N + 3 rows") };
        let scalars = [
            ("orientation weight", orientation_weight),
            ("gamma", gamma),
            ("sphere radius", sphere.radius),
            ("disc radius", disc.radius),
            ("disc look-ahead", disc.ahead),
        ];
        let ranges = limits.iter().map(|[lower, upper]| ("joint range upper − lower", upper - lower));
        if let Some((name, _)) = scalars.into_iter().chain(ranges).find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            return Err(InvalidParameter { name });
        }
        Ok(Self { target, orientation_weight, sphere, disc, limits, gamma, qp })
    }

    /// The input at base pose `pose` and joints `q` (warm-started from the last tick).
    pub fn control<R: Robot<N, Scalar = f64>>(
        &mut self,
        robot: &MobileManipulator<R, N, U>,
        pose: &Vector3<f64>,
        q: &[f64; N],
    ) -> Reach<U, M> {
        const { assert!(U == N + 2 && M == 2 * N + 3, "U = N + 2 inputs, V = U + 1 variables, M = 2N + 3 rows") };
        let arm = Arm::at(&robot.arm, q);
        let clf = robot.pose_clf_at(pose, &arm, &self.target, self.orientation_weight);
        // rows 1.. of the QP; the last entry is left out
        let mut barriers = [Barrier { lf_h: 0.0, lg_h: SVector::zeros(), alpha_h: 0.0 }; M];
        let mut values = [clf.v; M];
        let mut set = |i: usize, (h, barrier): (f64, Barrier<f64, U>)| {
            values[i + 1] = h;
            barriers[i] = barrier;
        };
        set(0, robot.tip_barrier_at(pose, &arm, &self.sphere, self.gamma));
        set(1, self.disc.barrier(pose, self.gamma));
        for (k, [lower, upper]) in self.limits.iter().enumerate() {
            let rate = |sign: f64| SVector::from_fn(|i, _| if i == k + 2 { sign } else { 0.0 });
            let (above, below) = (q[k] - lower, upper - q[k]);
            set(2 + 2 * k, (above, Barrier { lf_h: 0.0, lg_h: rate(1.0), alpha_h: self.gamma * above }));
            set(3 + 2 * k, (below, Barrier { lf_h: 0.0, lg_h: rate(-1.0), alpha_h: self.gamma * below }));
        }
        let input = match self.qp.control(&clf, &barriers[..M - 1]) {
            Ok(input) => input,
            // M − 1 barriers fill the QP's M − 1 barrier rows exactly
            Err(e) => unreachable!("{e}"),
        };
        Reach { input, values }
    }
}
