//! Velocity-level redundancy resolution: what the IK solvers iterate and what a
//! controller calls at each cycle. Sizes are fixed (`M` task rows, `N` joints);
//! nothing allocates.
//!
//! - damped pseudoinverse `J⁺_λ = Jᵀ (J Jᵀ + λ² I)⁻¹` (`λ = 0`: Moore–Penrose for a
//!   full-row-rank `J`; `λ > 0`: the singularity-robust inverse of Nakamura and
//!   Hanafusa, which minimises `|J q̇ − ẋ|² + λ² |q̇|²`);
//! - null-space motion `q̇ = J⁺ ẋ + (I − J⁺ J) k ∇w` (Liégeois): the secondary
//!   objective `w` climbs without disturbing the task (exactly so for `λ = 0`);
//! - Nakamura's two-task priority `q̇ = J₁⁺ ẋ₁ + (J₂ P₁)⁺ (ẋ₂ − J₂ J₁⁺ ẋ₁)`, `P₁ = I − J₁⁺ J₁`;
//! - Yoshikawa's manipulability `w = √det(J Jᵀ)`, its gradient, and the
//!   manipulability-dependent damping of Nakamura and Hanafusa (1986).

use crate::linalg::{self, Ldlt};
use crate::manipulability::manipulability_of;
use crate::Robot;
use nalgebra::{ComplexField, RealField, SMatrix, SVector};

/// The damped pseudoinverse `J⁺_λ = Jᵀ (J Jᵀ + λ² I)⁻¹`, through the `L D Lᵀ`
/// factor of the `M × M` matrix `J Jᵀ + λ² I`; `None` when that matrix is not
/// positive definite to working precision (a rank-deficient `J` at `λ = 0`, or
/// `λ²` below rounding).
pub fn damped_pseudo_inverse<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, M, N>,
    damping: T,
) -> Option<SMatrix<T, N, M>> {
    // J⁺ = Jᵀ G⁻¹, i.e. (J⁺)ᵀ = G⁻¹ J (G symmetric)
    Some(damped_gram(j, damping)?.solve_columns(j).transpose())
}

/// The damped least-squares step `Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e`: the `Δq` minimising
/// `|J Δq − e|² + λ² |Δq|²`, the same as `J⁺_λ e` at the cost of one right-hand
/// side instead of `N`; `None` when `J Jᵀ + λ² I` is not positive definite.
pub fn damped_least_squares<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, M, N>,
    damping: T,
    e: &SVector<T, M>,
) -> Option<SVector<T, N>> {
    Some(j.tr_mul(&damped_gram(j, damping)?.solve(e)))
}

/// The factor of `G = J Jᵀ + λ² I`; `None` when `G` is not positive definite to working precision.
fn damped_gram<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, M, N>,
    damping: T,
) -> Option<Ldlt<T, M>> {
    Ldlt::new(&(linalg::gram(j) + SMatrix::<T, M, M>::identity() * (damping * damping)))
}

/// The null-space projector `P = I − J⁺ J`: `J P q̇ = 0` for an exact `J⁺`.
pub fn null_space_projector<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, M, N>,
    j_pinv: &SMatrix<T, N, M>,
) -> SMatrix<T, N, N> {
    SMatrix::<T, N, N>::identity() - j_pinv * j
}

/// The resolved rate with a secondary objective: `q̇ = J⁺ ẋ + (I − J⁺ J) k ∇w`
/// for the (damped) pseudoinverse `j_pinv` of `j`, gain `k` and objective gradient `∇w`.
pub fn null_space_motion<T: RealField + Copy, const M: usize, const N: usize>(
    j: &SMatrix<T, M, N>,
    j_pinv: &SMatrix<T, N, M>,
    xd: &SVector<T, M>,
    gradient: &SVector<T, N>,
    gain: T,
) -> SVector<T, N> {
    let secondary = gradient * gain;
    j_pinv * xd + secondary - j_pinv * (j * secondary)
}

/// Nakamura's two-task priority scheme
/// `q̇ = J₁⁺ ẋ₁ + (J₂ P₁)⁺ (ẋ₂ − J₂ J₁⁺ ẋ₁)`, `P₁ = I − J₁⁺ J₁`:
/// the primary task `J₁ q̇ = ẋ₁` is met exactly (`J₁` of full row rank), the
/// secondary `J₂ q̇ = ẋ₂` in least squares within the primary's null space.
/// `J₁⁺` is exact; `(J₂ P₁)⁺` is damped by `damping` (Nakamura–Hanafusa's
/// singularity-robust inverse): `J₂ P₁` loses rank whenever the secondary cannot be
/// met, so `damping = 0` only serves a full-row-rank `J₂ P₁`, and a small `λ` such as
/// 1e-4 gives the least-squares solution to a relative `λ²/σ²` (`σ` the smallest
/// non-zero singular value of `J₂ P₁`) while keeping rounding noise in its zero
/// singular directions (~1e-16) from being amplified (gain `σ_noise/λ²`). The
/// secondary part is projected by `P₁` once more, so the primary holds to rounding.
/// `None` when `J₁` is rank deficient, or `J₂ P₁` at `damping = 0`.
pub fn task_priority<T: RealField + Copy, const M1: usize, const M2: usize, const N: usize>(
    j1: &SMatrix<T, M1, N>,
    xd1: &SVector<T, M1>,
    j2: &SMatrix<T, M2, N>,
    xd2: &SVector<T, M2>,
    damping: T,
) -> Option<SVector<T, N>> {
    let j1_pinv = damped_pseudo_inverse(j1, T::zero())?;
    let primary = j1_pinv * xd1;
    let p1 = null_space_projector(j1, &j1_pinv);
    let j2p1_pinv = damped_pseudo_inverse(&(j2 * p1), damping)?;
    // (J₂P₁)⁺ = P₁ (J₂P₁)⁺ in exact arithmetic; P₁ applied again removes rounding
    Some(primary + p1 * (j2p1_pinv * (xd2 - j2 * primary)))
}

/// The gradient `∂w/∂q` of the manipulability of the first `M` rows of the tip
/// Jacobian (`M = 3`: position, `M = 6`: pose), by central differences of step `h`
/// (`2N` Jacobians): `∂w/∂qᵢ ≈ (w(q + h eᵢ) − w(q − h eᵢ)) / 2h`.
pub fn manipulability_gradient<T, R, const M: usize, const N: usize>(robot: &R, q: &[T; N], h: T) -> SVector<T, N>
where
    T: RealField + Copy,
    R: Robot<N, Scalar = T>,
{
    let w = |q: &[T; N]| manipulability_of(&robot.jacobian(q).fixed_rows::<M>(0).into_owned());
    SVector::from_fn(|i, _| {
        let (mut plus, mut minus) = (*q, *q);
        plus[i] += h;
        minus[i] -= h;
        (w(&plus) - w(&minus)) / (h + h)
    })
}

/// The damping of Nakamura and Hanafusa: `λ = λ₀ (1 − w/w₀)` below the
/// manipulability threshold `w₀`, 0 above it, so the inverse is exact away from
/// singularities and bounded near them.
pub fn manipulability_damping<T: RealField + Copy>(w: T, threshold: T, max_damping: T) -> T {
    if w < threshold {
        max_damping * (T::one() - w / threshold)
    } else {
        T::zero()
    }
}

/// `|v|∞`.
pub(crate) fn max_abs<T: RealField + Copy, const N: usize>(v: &SVector<T, N>) -> T {
    v.iter().fold(T::zero(), |m, x| m.max(ComplexField::abs(*x)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector, SMatrix, Vector3};

    fn sample() -> SMatrix<f64, 3, 5> {
        SMatrix::from_fn(|i, j| ((i * 5 + j) as f64 * 0.7).sin() + if i == j { 1.0 } else { 0.0 })
    }

    fn svd_pinv<const M: usize, const N: usize>(j: &SMatrix<f64, M, N>) -> DMatrix<f64> {
        DMatrix::from_fn(M, N, |r, c| j[(r, c)]).pseudo_inverse(1e-12).unwrap()
    }

    #[test]
    fn pseudo_inverse_matches_svd_and_damping_shrinks_it() {
        let j = sample();
        let p = damped_pseudo_inverse(&j, 0.0).unwrap();
        let reference = svd_pinv(&j);
        assert!((DMatrix::from_fn(5, 3, |r, c| p[(r, c)]) - reference).norm() < 1e-12);
        assert!((j * p - SMatrix::<f64, 3, 3>::identity()).norm() < 1e-12);
        let p_damped = damped_pseudo_inverse(&j, 0.3).unwrap();
        assert!(p_damped.norm() < p.norm());
        // rank deficient at λ = 0: None, not NaN
        let mut singular = j;
        singular.set_row(2, &(j.row(0) * 2.0));
        assert!(damped_pseudo_inverse(&singular, 0.0).is_none());
        assert!(damped_pseudo_inverse(&singular, 1e-3).is_some());
        // the one-right-hand-side step is the pseudoinverse's
        let e = Vector3::new(0.2, -0.7, 0.4);
        assert!((damped_least_squares(&j, 0.3, &e).unwrap() - p_damped * e).norm() < 1e-14);
        assert!(damped_least_squares(&singular, 0.0, &e).is_none());
    }

    #[test]
    fn null_space_motion_leaves_the_task_alone() {
        let j = sample();
        let p = damped_pseudo_inverse(&j, 0.0).unwrap();
        let xd = Vector3::new(0.1, -0.2, 0.3);
        let g = SVector::<f64, 5>::new(1.0, -2.0, 0.5, 0.3, 0.9);
        let qd = null_space_motion(&j, &p, &xd, &g, 0.7);
        assert!((j * qd - xd).norm() < 1e-12);
        let projector = null_space_projector(&j, &p);
        assert!((projector * projector - projector).norm() < 1e-12);
        assert!((qd - p * xd - projector * g * 0.7).norm() < 1e-12);
    }

    #[test]
    fn task_priority_meets_the_primary_and_the_secondary_in_least_squares() {
        // 3 + 4 task rows on 5 joints: the secondary cannot be met
        let j1 = sample();
        let j2 = SMatrix::<f64, 4, 5>::from_fn(|i, j| ((i + 2 * j) as f64).cos() + 0.1 * j as f64);
        let (xd1, xd2) = (Vector3::new(0.3, -0.1, 0.2), SVector::<f64, 4>::new(0.5, 0.1, -0.4, 0.2));
        let qd = task_priority(&j1, &xd1, &j2, &xd2, 1e-4).unwrap();
        assert!((j1 * qd - xd1).norm() < 1e-12, "primary residual {}", (j1 * qd - xd1).norm());
        // direct: q̇ = J₁⁺ẋ₁ + P₁ z with z the least-squares solution of J₂ P₁ z = ẋ₂ − J₂ J₁⁺ ẋ₁ (SVD)
        let d = |m: &dyn Fn(usize, usize) -> f64, r, c| DMatrix::from_fn(r, c, m);
        let j1d = d(&|r, c| j1[(r, c)], 3, 5);
        let j2d = d(&|r, c| j2[(r, c)], 4, 5);
        let j1_pinv = j1d.clone().pseudo_inverse(1e-12).unwrap();
        let p1 = DMatrix::identity(5, 5) - &j1_pinv * &j1d;
        let primary = &j1_pinv * DVector::from_column_slice(xd1.as_slice());
        let rest = DVector::from_column_slice(xd2.as_slice()) - &j2d * &primary;
        let direct = &primary + (&j2d * &p1).pseudo_inverse(1e-10).unwrap() * rest;
        let err = (DVector::from_column_slice(qd.as_slice()) - &direct).norm();
        assert!(err < 1e-6 * direct.norm(), "against the SVD solution: {err:e}");
        // the secondary residual is the least-squares one: no q̇ with J₁ q̇ = ẋ₁ does better
        let residual = |v: &DVector<f64>| (&j2d * v - DVector::from_column_slice(xd2.as_slice())).norm();
        let ours = DVector::from_column_slice(qd.as_slice());
        for k in 0..5 {
            let mut probe = DVector::zeros(5);
            probe[k] = 1e-3;
            assert!(residual(&ours) <= residual(&(&ours + &p1 * probe)) + 1e-12);
        }
    }

    #[test]
    fn manipulability_is_the_product_of_singular_values() {
        let j = sample();
        let s = DMatrix::from_fn(3, 5, |r, c| j[(r, c)]).singular_values();
        assert!((manipulability_of(&j) - s.iter().product::<f64>()).abs() < 1e-12);
        assert_eq!(manipulability_of(&SMatrix::<f64, 3, 5>::zeros()), 0.0);
        let jt = j.transpose(); // five rows, three joints: the same three singular values
        assert!((manipulability_of(&jt) - s.iter().product::<f64>()).abs() < 1e-12);
        assert!(manipulability_of(&SMatrix::<f64, 3, 5>::from_element(f64::NAN)).is_nan());
        assert_eq!(manipulability_damping(0.2, 0.1, 0.05), 0.0);
        assert!((manipulability_damping(0.025, 0.1, 0.05) - 0.0375).abs() < 1e-15);
    }
}
