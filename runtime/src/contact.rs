//! Rigid point contacts on any [`FloatingRobot`]: forward dynamics with the
//! contacts held still, and inverse dynamics with the base unactuated (least
//! squares, or a QP with friction cones and torque limits on the small solver).
//!
//! A contact is one of the robot's frames (by index) whose origin stays put;
//! `Jc` stacks the linear rows of their Jacobians (`C = 3K` rows for `K`
//! contacts), `λ` the forces on the robot at each, world axes. The dynamics:
//!
//! ```text
//! M q̈ + C v + g = Sᵀ τ + Jcᵀ λ,     Jc q̈ + J̇c v = 0,     S = [0 I]   (the base unactuated)
//! ```
//!
//! The ground is flat with its normal along the world's z; nothing allocates.

use crate::model::{Error, Problem};
use crate::qp::{ActiveSet, DualActiveSet, Qp, Row, Status};
use crate::FloatingRobot;
use nalgebra::{SMatrix, SVector, Vector3};

/// `Jc M⁻¹ Jcᵀ`'s Cholesky pivots `lᵢᵢ² ≤ CONTACT_RANK_TOLERANCE · (Jc M⁻¹ Jcᵀ)ᵢᵢ`
/// make the contacts dependent (as the engine's `CONTACT_RANK_TOLERANCE`).
pub use crate::floating::CONTACT_RANK_TOLERANCE;

/// Singular values of `Jc,baseᵀ` below `PSEUDO_INVERSE_TOLERANCE · σ_max` are
/// dropped from its pseudo-inverse; a base wrench the forces then miss by more
/// than `WRENCH_TOLERANCE · max(1, |w|)` is out of the contacts' reach (an `Err`).
pub const PSEUDO_INVERSE_TOLERANCE: f64 = 1e-9;

/// See [`PSEUDO_INVERSE_TOLERANCE`].
pub const WRENCH_TOLERANCE: f64 = 1e-9;

/// The contact rows of a state: `Jc`, `J̇c v` and `b = M q̈ + C v + g` at the
/// desired (or, for forward dynamics, zero) `q̈`.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRows<const NV: usize, const C: usize> {
    /// `Jc` (`C × NV`).
    pub jacobian: SMatrix<f64, C, NV>,
    /// `J̇c v`.
    pub drift: SVector<f64, C>,
    /// `M q̈ + C v + g`.
    pub bias: SVector<f64, NV>,
}

impl<const NV: usize, const C: usize> ContactRows<NV, C> {
    /// The rows of `contacts` (frame indices of the robot's) at `(q, v)` with `q̈ = a`.
    pub fn new<const N: usize, const NQ: usize, const K: usize>(
        robot: &impl FloatingRobot<N, NQ, NV, Scalar = f64>,
        q: &[f64; NQ],
        v: &[f64; NV],
        a: &[f64; NV],
        contacts: &[usize; K],
    ) -> Result<Self, Error> {
        const { assert!(C == 3 * K, "C = 3K: three rows per point contact") };
        let mut rows: Self =
            ContactRows { jacobian: SMatrix::zeros(), drift: SVector::zeros(), bias: robot.rnea(q, v, a) };
        if let Some(&f) = contacts.iter().find(|&&f| f >= robot.frame_count()) {
            return Err(Problem::UnknownFrameIndex { index: f, frames: robot.frame_count() }.into());
        }
        let (mut jacobians, mut drifts) = ([SMatrix::zeros(); K], [SVector::zeros(); K]);
        robot.frame_jacobians(q, contacts, &mut jacobians);
        robot.frame_jacobians_dot_times_v(q, v, contacts, &mut drifts);
        for (k, (j, d)) in jacobians.iter().zip(&drifts).enumerate() {
            rows.jacobian.fixed_rows_mut::<3>(3 * k).copy_from(&j.fixed_rows::<3>(0));
            rows.drift.fixed_rows_mut::<3>(3 * k).copy_from(&d.fixed_rows::<3>(0));
        }
        if !rows.bias.iter().chain(rows.jacobian.iter()).all(|x| x.is_finite()) {
            return Err(
                Problem::NonFinite { what: "the dynamics at this state (a non-unit quaternion?)".into() }.into()
            );
        }
        Ok(rows)
    }

    /// `Jc,baseᵀ` (6 × C): the wrench on the base, `[force; moment about its origin]`
    /// in base axes, of the contact forces.
    fn base_map(&self) -> SMatrix<f64, 6, C> {
        self.jacobian.fixed_columns::<6>(0).transpose()
    }

    /// The joint torques with the forces `λ`: `τ = b_joints − Jc,jointsᵀ λ`.
    pub fn torques<const N: usize>(&self, lambda: &SVector<f64, C>) -> SVector<f64, N> {
        self.joint_bias() - self.joint_map() * lambda
    }

    /// `b_joints`.
    fn joint_bias<const N: usize>(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.bias[6 + i])
    }

    /// `Jc,jointsᵀ` (N × C).
    fn joint_map<const N: usize>(&self) -> SMatrix<f64, N, C> {
        SMatrix::from_fn(|i, c| self.jacobian[(c, 6 + i)])
    }
}

/// Forward dynamics with the contacts held still: `(q̈, λ)` of
/// `[M Jcᵀ; Jc 0] [q̈; −λ] = [τ − C v − g; −J̇c v]`, by the Schur complement
/// `(Jc M⁻¹ Jcᵀ) λ = −(J̇c v + Jc M⁻¹ (τ − C v − g))`; an `Err` if `M` is not
/// positive definite or the contacts are dependent ([`CONTACT_RANK_TOLERANCE`]).
pub fn contact_dynamics<const N: usize, const NQ: usize, const NV: usize, const K: usize, const C: usize>(
    robot: &impl FloatingRobot<N, NQ, NV, Scalar = f64>,
    q: &[f64; NQ],
    v: &[f64; NV],
    tau: &[f64; NV],
    contacts: &[usize; K],
) -> Result<(SVector<f64, NV>, SVector<f64, C>), Error> {
    let rows = ContactRows::<NV, C>::new(robot, q, v, &[0.0; NV], contacts)?;
    let m = robot.mass_matrix(q).cholesky().ok_or(Problem::SingularBase { pivot: 0.0 })?;
    let a0 = m.solve(&(SVector::from(*tau) - rows.bias));
    let minv_jt = m.solve(&rows.jacobian.transpose());
    let schur = rows.jacobian * minv_jt;
    let factor = schur.cholesky();
    let l = factor.as_ref().map(|f| f.l_dirty().diagonal());
    for r in 0..C {
        if !l.is_some_and(|l| l[r] * l[r] > CONTACT_RANK_TOLERANCE * schur[(r, r)]) {
            let frame = robot.frame_name(contacts[r / 3]).unwrap_or("?").to_string();
            return Err(Problem::DependentContact { frame, axis: r % 3, pivot: l.map_or(0.0, |l| l[r] * l[r]) }.into());
        }
    }
    let lambda = factor.expect("checked above").solve(&-(rows.drift + rows.jacobian * a0));
    Ok((a0 + minv_jt * lambda, lambda))
}

/// The linearised friction cone at every contact: a pyramid of `facets`
/// faces inscribed in `|f_t| ≤ μ f_z`, `dᵢ · f_t ≤ μ cos(π/k) f_z` with
/// `dᵢ = (cos 2πi/k, sin 2πi/k)`; for `k ≥ 3` it implies `f_z ≥ 0` (no foot pulls).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionCone {
    /// The friction coefficient `μ`.
    pub mu: f64,
    /// The pyramid's faces `k` (at least 3).
    pub facets: usize,
}

impl FrictionCone {
    /// Facet `i`'s row `a` of `a · f ≤ 0`.
    fn facet(&self, i: usize) -> Vector3<f64> {
        let k = self.facets as f64;
        let (s, c) = (2.0 * core::f64::consts::PI * i as f64 / k).sin_cos();
        Vector3::new(c, s, -self.mu * (core::f64::consts::PI / k).cos())
    }

    /// Does `f` lie inside the pyramid, to `slack` (newtons)?
    pub fn contains(&self, f: &Vector3<f64>, slack: f64) -> bool {
        (0..self.facets).all(|i| self.facet(i).dot(f) <= slack)
    }
}

/// The least-squares inverse dynamics with contacts: the joint torques and the
/// minimum-norm forces `λ = (Jc,baseᵀ)⁺ b_base` that produce the base's
/// wrench (the first 6 rows of `M q̈ + C v + g = Sᵀτ + Jcᵀλ`); an `Err` when no
/// forces at the contacts produce it ([`WRENCH_TOLERANCE`]).
pub fn contact_inverse_dynamics<const NV: usize, const C: usize, const N: usize>(
    rows: &ContactRows<NV, C>,
) -> Result<(SVector<f64, N>, SVector<f64, C>), Error> {
    let (lambda, _) = minimum_norm(rows)?;
    Ok((rows.torques(&lambda), lambda))
}

/// `λ₀ = A⁺ b_base` and the projector `P = I − A⁺ A` onto forces that add no
/// base wrench (`A = Jc,baseᵀ`); an `Err` when `A λ₀` misses `b_base`.
fn minimum_norm<const NV: usize, const C: usize>(
    rows: &ContactRows<NV, C>,
) -> Result<(SVector<f64, C>, SMatrix<f64, C, C>), Error> {
    let a = rows.base_map();
    let w: SVector<f64, 6> = rows.bias.fixed_rows::<6>(0).into_owned();
    // A⁺ = Aᵀ (A Aᵀ)⁺, (A Aᵀ)⁺ = V diag(1/σᵢ²) Vᵀ over σᵢ > tolerance · σ_max
    let eigen = (a * a.transpose()).symmetric_eigen();
    let cutoff = PSEUDO_INVERSE_TOLERANCE * PSEUDO_INVERSE_TOLERANCE * eigen.eigenvalues.max();
    let inverse = eigen.eigenvalues.map(|e| if e > cutoff { 1.0 / e } else { 0.0 });
    let pinv = a.transpose() * (eigen.eigenvectors * SMatrix::from_diagonal(&inverse) * eigen.eigenvectors.transpose());
    let lambda = pinv * w;
    let residual = (a * lambda - w).amax();
    if residual.is_nan() || residual > WRENCH_TOLERANCE * w.amax().max(1.0) {
        return Err(Problem::UnreachableBaseWrench { residual }.into());
    }
    Ok((lambda, SMatrix::identity() - pinv * a))
}

/// The rows `G λ ≤ h` of the friction pyramids (`K k` rows, contact by contact)
/// and the torque limits `|τᵢ| ≤ limitsᵢ` with the torques affine in the
/// forces, `τ = τ₀ + T λ` (`2N` rows: upper then lower, joint by joint), into
/// rows `0..K k + 2N` of `qp` for the variable `λ`.
pub(crate) fn force_rows<const C: usize, const N: usize, const M: usize>(
    torque: (&SVector<f64, N>, &SMatrix<f64, N, C>),
    cone: &FrictionCone,
    limits: &[f64; N],
    qp: &mut Qp<f64, C, M>,
) -> Result<(), Error> {
    let (k, expected) = (C / 3, (C / 3) * cone.facets + 2 * N);
    if M != expected {
        return Err(Problem::Dimension { what: "the QP's rows (K facets + 2N)", expected, got: M }.into());
    }
    if cone.facets < 3 || cone.mu.is_nan() || cone.mu <= 0.0 || !limits.iter().all(|l| *l >= 0.0) {
        return Err(Problem::Option(format!(
            "a friction cone needs μ > 0 and 3 facets or more, torque limits ≥ 0: μ = {}, {} facets, limits {limits:?}",
            cone.mu, cone.facets
        ))
        .into());
    }
    let row = |qp: &mut Qp<f64, C, M>, i, a, b| qp.set_row(i, Row::Inequality, a, b).expect("M rows checked");
    for c in 0..k {
        for i in 0..cone.facets {
            let mut a = SVector::<f64, C>::zeros();
            a.fixed_rows_mut::<3>(3 * c).copy_from(&cone.facet(i));
            row(qp, c * cone.facets + i, a, 0.0);
        }
    }
    // τⱼ ≤ limit ⇔ Tⱼ λ ≤ limit − τ₀ⱼ;  τⱼ ≥ −limit ⇔ −Tⱼ λ ≤ limit + τ₀ⱼ
    let (tau0, t) = torque;
    for (j, limit) in limits.iter().enumerate() {
        let tj: SVector<f64, C> = t.row(j).transpose();
        row(qp, k * cone.facets + 2 * j, tj, limit - tau0[j]);
        row(qp, k * cone.facets + 2 * j + 1, -tj, limit + tau0[j]);
    }
    Ok(())
}

/// The QP inverse dynamics with contacts: the forces nearest to the
/// minimum-norm ones, `min ½ |λ|²`, that produce the base's wrench exactly,
/// lie in the friction pyramids and keep `|τ| ≤ limits`; `M` must be `K k + 2N`.
/// Solved on the small solver over `λ = λ₀ + P x` (`λ₀` and `P` of the least
/// squares, `H = I`: the base rows hold for every `x`). An `Err` names why no
/// such forces exist.
pub fn contact_inverse_dynamics_qp<const NV: usize, const C: usize, const N: usize, const M: usize>(
    rows: &ContactRows<NV, C>,
    cone: &FrictionCone,
    limits: &[f64; N],
) -> Result<(SVector<f64, N>, SVector<f64, C>), Error> {
    let (lambda0, p) = minimum_norm(rows)?;
    let mut qp = Qp::<f64, C, M>::new(SMatrix::identity(), SVector::zeros());
    force_rows((&rows.joint_bias(), &-rows.joint_map()), cone, limits, &mut qp)?;
    // G (λ₀ + P x) ≤ h  ⇔  (G P) x ≤ h − G λ₀
    qp.b -= qp.a * lambda0;
    qp.a *= p;
    let solution = DualActiveSet::default().solve(&qp, ActiveSet::EMPTY);
    match solution.status {
        Status::Solved => {
            let lambda = lambda0 + p * solution.x;
            Ok((rows.torques(&lambda), lambda))
        }
        Status::Infeasible => Err(Problem::InfeasibleContactForces {
            reason: "no forces inside the friction cones produce the base's wrench within the torque limits",
        }
        .into()),
        _ => Err(Problem::InfeasibleContactForces { reason: "the QP solver failed (non-finite data?)" }.into()),
    }
}
