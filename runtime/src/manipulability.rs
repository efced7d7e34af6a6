//! Differential kinematics: Yoshikawa's manipulability, the manipulability
//! ellipsoid and singularity detection, for any [`Robot`] (from `robot.jacobian(q)`).
//!
//! Everything follows from the eigen-decomposition of `J Jᵀ` (nalgebra's
//! `SymmetricEigen`): the ellipsoid `{v = J q̇ : |q̇| ≤ 1} = {v : vᵀ (J Jᵀ)⁻¹ v ≤ 1}`
//! has principal axes the eigenvectors `uᵢ` of `J Jᵀ` and semi-axes the singular
//! values `σᵢ = √λᵢ` of `J`. Taking square roots of eigenvalues, a `σᵢ` near zero
//! carries an absolute error of about `√ε σ₁` (1e-8 σ₁ in `f64`): ample for
//! singularity thresholds of 1e-6 σ₁ and above.

use crate::Robot;
use nalgebra::{
    allocator::Allocator, ArrayStorage, Const, DefaultAllocator, DimDiff, DimSub, RealField, SMatrix, SVector,
    SymmetricEigen, Vector6, U1,
};

/// Which rows of the 6×N Jacobian.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// All six: linear and angular velocity.
    Full,
    /// Rows 0–2: the linear velocity of the tip's origin.
    Linear,
    /// Rows 3–5: the angular velocity.
    Angular,
}

/// The manipulability ellipsoid of an M×N Jacobian block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid<T: RealField, const M: usize> {
    /// Semi-axes: the singular values `σ₁ ≥ … ≥ σ_M` of `J`; those past `N` are 0 (rank).
    pub semi_axes: SVector<T, M>,
    /// Principal axes: column `i` is the unit `uᵢ` of `σᵢ` (left singular vector).
    pub axes: SMatrix<T, M, M>,
}

/// The ellipsoid `vᵀ (J Jᵀ)⁻¹ v ≤ 1` of the block `j`: `J Jᵀ = Σ σᵢ² uᵢ uᵢᵀ`, `σ` descending.
///
/// ```
/// use articulate_runtime::manipulability::ellipsoid;
/// use nalgebra::Matrix2;
/// let e = ellipsoid(&Matrix2::new(0.0f64, 3.0, 0.5, 0.0));
/// assert!((e.semi_axes[0] - 3.0).abs() < 1e-12 && (e.semi_axes[1] - 0.5).abs() < 1e-12);
/// assert!(e.axes[(0, 0)].abs() > 0.999_999); // the long axis is x
/// ```
pub fn ellipsoid<T, const M: usize, const N: usize>(j: &SMatrix<T, M, N>) -> Ellipsoid<T, M>
where
    T: RealField + Copy,
    Const<M>: DimSub<U1>,
    DefaultAllocator: Allocator<DimDiff<Const<M>, U1>>,
{
    let eigen = SymmetricEigen::<T, Const<M>>::new(j * j.transpose());
    let mut order: [usize; M] = core::array::from_fn(|i| i);
    order.sort_unstable_by(|&a, &b| {
        eigen.eigenvalues[b].partial_cmp(&eigen.eigenvalues[a]).unwrap_or(core::cmp::Ordering::Equal)
    });
    // (from arrays: a where-clause on DefaultAllocator hides its impls for Const dimensions)
    let sigma = |i: usize| if i < N { eigen.eigenvalues[order[i]].max(T::zero()).sqrt() } else { T::zero() };
    let semi_axes = SVector::from_array_storage(ArrayStorage([core::array::from_fn(sigma)]));
    let axes = SMatrix::from_array_storage(ArrayStorage(core::array::from_fn(|c| {
        core::array::from_fn(|r| eigen.eigenvectors[(r, order[c])])
    })));
    Ellipsoid { semi_axes, axes }
}

/// Yoshikawa's manipulability of the block `j`: the product of its `min(M, N)`
/// singular values, `w = √det(J Jᵀ)` for `N ≥ M` and `√det(JᵀJ)` for `N < M`
/// (the volume of its velocity ellipsoid in the directions it reaches); NaN
/// for a Jacobian that is not finite. Computed without squaring `J`, as the
/// volume spanned by the rows (`N ≥ M`) or the columns of `J` (modified
/// Gram–Schmidt: `Π |Rᵢᵢ|` of a QR factorisation), so it is accurate to
/// `ε σ₁ᵐ`, and a singular `J` gives a `w` at rounding level.
///
/// ```
/// use articulate_runtime::manipulability::manipulability_of;
/// use nalgebra::{Matrix2, Matrix3x2};
/// assert!((manipulability_of(&Matrix2::new(2.0f64, 1.0, 0.0, 3.0)) - 6.0).abs() < 1e-12);
/// // two joints, three rows: σ₁ σ₂, not the 0 of det(J Jᵀ)
/// assert!((manipulability_of(&Matrix3x2::new(2.0f64, 0.0, 0.0, 3.0, 0.0, 0.0)) - 6.0).abs() < 1e-12);
/// ```
pub fn manipulability_of<T: RealField + Copy, const M: usize, const N: usize>(j: &SMatrix<T, M, N>) -> T {
    if !j.iter().all(|x| x.is_finite()) {
        return T::zero() / T::zero();
    }
    if N >= M {
        volume(&j.transpose())
    } else {
        volume(j)
    }
}

/// The `R`-volume spanned by the columns of `a`: `Π ‖aᵢ − Σ_{k<i} (uₖ·aᵢ) uₖ‖`
/// (modified Gram–Schmidt).
fn volume<T: RealField + Copy, const K: usize, const R: usize>(a: &SMatrix<T, K, R>) -> T {
    let mut a = *a;
    let mut w = T::one();
    for i in 0..R {
        let norm = a.column(i).norm();
        if norm == T::zero() {
            return T::zero();
        }
        w *= norm;
        let u = a.column(i) / norm;
        for k in i + 1..R {
            let c = u.dot(&a.column(k));
            a.column_mut(k).axpy(-c, &u, T::one());
        }
    }
    w
}

/// The singular values of the chosen block of `J(q)`, descending, in the first
/// `rank = min(rows, N)` entries of the result (the rest 0), and `rank`.
fn block_singular_values<R, const N: usize>(robot: &R, q: &[R::Scalar; N], block: Block) -> (Vector6<R::Scalar>, usize)
where
    R: Robot<N>,
    R::Scalar: RealField + Copy,
{
    let j = robot.jacobian(q);
    let mut sigma = Vector6::zeros();
    match block {
        Block::Full => sigma.copy_from(&ellipsoid(&j).semi_axes),
        Block::Linear => {
            sigma.fixed_rows_mut::<3>(0).copy_from(&ellipsoid(&j.fixed_rows::<3>(0).into_owned()).semi_axes)
        }
        Block::Angular => {
            sigma.fixed_rows_mut::<3>(0).copy_from(&ellipsoid(&j.fixed_rows::<3>(3).into_owned()).semi_axes)
        }
    }
    let rows = if block == Block::Full { 6 } else { 3 };
    (sigma, rows.min(N))
}

/// Yoshikawa's manipulability `w(q)` of a block of the robot's Jacobian
/// ([`manipulability_of`]: `√det(J Jᵀ)`, the product of the singular values
/// when the robot has fewer joints than rows).
///
/// ```
/// use articulate_runtime::manipulability::{manipulability, Block};
/// use articulate_runtime::{model::dh::{DhJoint, DhTable}, GenericRobot};
/// let model = DhTable::standard("2r")
///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.8, 0.0, 0.0))
///     .build()?;
/// let robot = GenericRobot::<2>::new(model)?;
/// let w = manipulability(&robot, &[0.3, 1.0], Block::Linear);
/// assert!((w - 1.0 * 0.8 * 1.0f64.sin()).abs() < 1e-12); // l₁ l₂ |sin q₂|
/// # Ok::<(), articulate_runtime::Error>(())
/// ```
pub fn manipulability<R, const N: usize>(robot: &R, q: &[R::Scalar; N], block: Block) -> R::Scalar
where
    R: Robot<N>,
    R::Scalar: RealField + Copy,
{
    let j = robot.jacobian(q);
    match block {
        Block::Full => manipulability_of(&j),
        Block::Linear => manipulability_of(&j.fixed_rows::<3>(0).into_owned()),
        Block::Angular => manipulability_of(&j.fixed_rows::<3>(3).into_owned()),
    }
}

/// The smallest singular value `σ_min(q)` of a block of `J(q)` among the `min(rows, N)`
/// not zero by rank: the distance of `J` to the nearest rank-deficient matrix.
///
/// ```
/// use articulate_runtime::manipulability::{smallest_singular_value, Block};
/// use articulate_runtime::{model::dh::{DhJoint, DhTable}, GenericRobot};
/// let model = DhTable::standard("2r")
///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.8, 0.0, 0.0))
///     .build()?;
/// let robot = GenericRobot::<2>::new(model)?;
/// assert!(smallest_singular_value(&robot, &[0.3, 0.0], Block::Linear) < 1e-7); // stretched
/// # Ok::<(), articulate_runtime::Error>(())
/// ```
pub fn smallest_singular_value<R, const N: usize>(robot: &R, q: &[R::Scalar; N], block: Block) -> R::Scalar
where
    R: Robot<N>,
    R::Scalar: RealField + Copy,
{
    let (sigma, rank) = block_singular_values(robot, q, block);
    sigma[rank - 1]
}

/// The manipulability ellipsoid of the linear velocity, `ṗ = J_v q̇` with `|q̇| ≤ 1`:
/// semi-axes `σᵢ(J_v)` along the columns of `axes`, in the base frame.
///
/// ```
/// use articulate_runtime::manipulability::linear_velocity_ellipsoid;
/// use articulate_runtime::{model::dh::{DhJoint, DhTable}, GenericRobot};
/// let model = DhTable::standard("2r")
///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.8, 0.0, 0.0))
///     .build()?;
/// let robot = GenericRobot::<2>::new(model)?;
/// let e = linear_velocity_ellipsoid(&robot, &[0.0, 1.5]);
/// assert_eq!(e.semi_axes[2], 0.0); // no velocity out of the plane
/// assert!(e.axes[(2, 0)].abs() < 1e-12 && e.axes[(2, 1)].abs() < 1e-12);
/// # Ok::<(), articulate_runtime::Error>(())
/// ```
pub fn linear_velocity_ellipsoid<R, const N: usize>(robot: &R, q: &[R::Scalar; N]) -> Ellipsoid<R::Scalar, 3>
where
    R: Robot<N>,
    R::Scalar: RealField + Copy,
{
    ellipsoid(&robot.jacobian(q).fixed_rows::<3>(0).into_owned())
}

/// When a configuration counts as singular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Threshold<T> {
    /// `σ_min(J) < value` (same units as `J`: m/rad, or 1 for the angular block).
    SmallestSingularValue(T),
    /// `w = √det(J Jᵀ) < value`.
    Manipulability(T),
}

/// Is `q` singular for the block of `J(q)`, by the threshold: `true` unless `σ_min ≥ s`
/// (or `w ≥ w_min`) holds, so a NaN in `q`, `J` or the threshold counts as singular.
///
/// ```
/// use articulate_runtime::manipulability::{is_singular, Block, Threshold};
/// use articulate_runtime::{model::dh::{DhJoint, DhTable}, GenericRobot};
/// let model = DhTable::standard("2r")
///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.8, 0.0, 0.0))
///     .build()?;
/// let robot = GenericRobot::<2>::new(model)?;
/// let near = Threshold::SmallestSingularValue(1e-3);
/// assert!(is_singular(&robot, &[0.2, 1e-4], Block::Linear, near));
/// assert!(!is_singular(&robot, &[0.2, 0.5], Block::Linear, near));
/// # Ok::<(), articulate_runtime::Error>(())
/// ```
pub fn is_singular<R, const N: usize>(
    robot: &R,
    q: &[R::Scalar; N],
    block: Block,
    threshold: Threshold<R::Scalar>,
) -> bool
where
    R: Robot<N>,
    R::Scalar: RealField + Copy,
{
    let (value, threshold) = match threshold {
        Threshold::SmallestSingularValue(s) => (smallest_singular_value(robot, q, block), s),
        Threshold::Manipulability(w) => (manipulability(robot, q, block), w),
    };
    value.partial_cmp(&threshold).is_none_or(|o| o.is_lt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3x2, SMatrix};

    #[test]
    fn singular_values_match_nalgebra_svd() {
        let j = SMatrix::<f64, 6, 7>::from_fn(|r, c| (((r * 7 + c) * (r * 7 + c)) as f64 * 0.37).sin());
        let e = ellipsoid(&j);
        let mut svd = j.svd(true, false).singular_values.as_slice().to_vec();
        svd.sort_by(|a, b| b.partial_cmp(a).unwrap());
        for (a, b) in e.semi_axes.iter().zip(&svd) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let w = (j * j.transpose()).determinant().sqrt();
        assert!((manipulability_of(&j) - w).abs() < 1e-12 * w);
        // the axes are orthonormal and J Jᵀ uᵢ = σᵢ² uᵢ
        assert!((e.axes.transpose() * e.axes - nalgebra::Matrix6::identity()).norm() < 1e-12);
        for i in 0..6 {
            let u = e.axes.column(i);
            assert!((j * j.transpose() * u - u * e.semi_axes[i].powi(2)).norm() < 1e-12);
        }
    }

    #[test]
    fn fewer_joints_than_rows_use_the_nonzero_singular_values() {
        let j = Matrix3x2::new(1.0f64, 0.0, 0.0, 2.0, 0.0, 0.0);
        let e = ellipsoid(&j);
        assert_eq!(e.semi_axes[2], 0.0);
        assert!((manipulability_of(&j) - 2.0).abs() < 1e-12);
    }

    #[test]
    #[cfg(feature = "std")]
    fn nan_counts_as_singular() {
        use crate::model::dh::{DhJoint, DhTable};
        let model = DhTable::standard("2r")
            .joint(DhJoint::revolute(1.0, 0.0, 0.0))
            .joint(DhJoint::revolute(0.8, 0.0, 0.0))
            .build()
            .unwrap();
        let robot = crate::GenericRobot::<2>::new(model).unwrap();
        let (regular, nan) = ([0.2, 0.5], [0.2, f64::NAN]);
        for threshold in [Threshold::SmallestSingularValue(1e-3), Threshold::Manipulability(1e-3)] {
            assert!(!is_singular(&robot, &regular, Block::Linear, threshold));
            assert!(is_singular(&robot, &nan, Block::Linear, threshold));
            assert!(is_singular(&robot, &nan, Block::Full, threshold));
        }
        assert!(is_singular(&robot, &regular, Block::Linear, Threshold::SmallestSingularValue(f64::NAN)));
    }
}
