//! The box-constrained QP of control-limited DDP (Tassa, Mansard and Todorov,
//! ICRA 2014, Algorithm 1): `min ½ xᵀH x + gᵀx` over `lower ≤ x ≤ upper` by
//! projected Newton. Each iteration fixes the *clamped* set (at a bound with the
//! gradient pushing outwards), takes the Newton step in the free subspace and
//! searches along its projection onto the box (Armijo).
//!
//! The free block `H_ff` is factored as the whole matrix with the clamped rows and
//! columns replaced by the identity's: a solve with a right-hand side zero on the
//! clamped set is then `H_ff⁻¹` on the free set and zero on the clamped one, at a
//! fixed size.

use super::Bounds;
use crate::linalg::Ldlt;
use nalgebra::{RealField, SMatrix, SVector};

/// The solution `x` and the factor of the free block at it (for the feedback gains).
pub(crate) struct BoxQp<T: RealField + Copy, const M: usize> {
    /// The minimiser.
    pub x: SVector<T, M>,
    /// `H` with the clamped rows and columns of the identity.
    pub free: Ldlt<T, M>,
    /// Whether `xᵢ` is free (not clamped).
    pub is_free: [bool; M],
}

/// Newton iterations at most; each ends at a new clamped set or a smaller value.
const ITERATIONS: usize = 100;
/// A step is accepted when it achieves this fraction of its predicted decrease.
const ARMIJO: f64 = 0.1;
/// The backtracking factor of the line search.
const BACKTRACK: f64 = 0.6;

/// `min ½ xᵀH x + gᵀx` over `bounds`, from `start` (clamped into the box); `None`
/// when the free block of `H` is not positive definite.
pub(crate) fn solve<T: RealField + Copy, const M: usize>(
    h: &SMatrix<T, M, M>,
    g: &SVector<T, M>,
    bounds: &Bounds<T, M>,
    start: &SVector<T, M>,
) -> Option<BoxQp<T, M>> {
    let value = |x: &SVector<T, M>| (h * x * nalgebra::convert::<f64, T>(0.5) + g).dot(x);
    let tolerance: T = T::default_epsilon().sqrt();
    let x = bounds.clamp(start);
    let is_free = free_set(&x, &(h * x + g), bounds);
    let mut qp = BoxQp { x, free: Ldlt::new(&masked(h, &is_free))?, is_free };
    let mut f = value(&x);
    for _ in 0..ITERATIONS {
        let grad = h * qp.x + g;
        let grad_free = on_free(&grad, &qp.is_free);
        if grad_free.norm() <= tolerance * (T::one() + g.norm()) {
            break;
        }
        // the Newton step on the free set, searched along its projection
        let step = -qp.free.solve(&grad_free);
        let slope = step.dot(&grad);
        let mut alpha = T::one();
        let (x, trial) = loop {
            let x = bounds.clamp(&(qp.x + step * alpha));
            let trial = value(&x);
            if trial - f <= nalgebra::convert::<f64, T>(ARMIJO) * alpha * slope || alpha < T::default_epsilon() {
                break (x, trial);
            }
            alpha *= nalgebra::convert(BACKTRACK);
        };
        if trial >= f {
            break;
        }
        let improvement = f - trial;
        (qp.x, f) = (x, trial);
        qp.refactor(h, &free_set(&x, &(h * x + g), bounds))?;
        if improvement <= tolerance * tolerance * (T::one() + f.abs()) {
            break;
        }
    }
    Some(qp)
}

impl<T: RealField + Copy, const M: usize> BoxQp<T, M> {
    /// Factors the free block of `is_free` unless it is the one already factored.
    fn refactor(&mut self, h: &SMatrix<T, M, M>, is_free: &[bool; M]) -> Option<()> {
        if self.is_free != *is_free {
            self.free = Ldlt::new(&masked(h, is_free))?;
            self.is_free = *is_free;
        }
        Some(())
    }
}

/// The free entries: not at a bound that the gradient pushes against.
pub(crate) fn free_set<T: RealField + Copy, const M: usize>(
    x: &SVector<T, M>,
    grad: &SVector<T, M>,
    bounds: &Bounds<T, M>,
) -> [bool; M] {
    core::array::from_fn(|i| {
        !((x[i] <= bounds.lower()[i] && grad[i] > T::zero()) || (x[i] >= bounds.upper()[i] && grad[i] < T::zero()))
    })
}

/// `m` with the rows of the clamped entries zeroed.
pub(crate) fn on_free<T: RealField + Copy, const M: usize, const C: usize>(
    m: &SMatrix<T, M, C>,
    is_free: &[bool; M],
) -> SMatrix<T, M, C> {
    SMatrix::from_fn(|i, j| if is_free[i] { m[(i, j)] } else { T::zero() })
}

/// `H` with the rows and columns of the clamped entries replaced by the identity's.
fn masked<T: RealField + Copy, const M: usize>(h: &SMatrix<T, M, M>, is_free: &[bool; M]) -> SMatrix<T, M, M> {
    SMatrix::from_fn(|i, j| match (is_free[i] && is_free[j], i == j) {
        (true, _) => h[(i, j)],
        (false, true) => T::one(),
        (false, false) => T::zero(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use articulate_model::random::Xorshift64;
    use nalgebra::{Matrix3, Vector3};

    /// The minimum over every face of the box (each entry at its lower bound, its
    /// upper bound, or free; the free ones solved exactly): the exact solution.
    fn brute_force(h: &Matrix3<f64>, g: &Vector3<f64>, bounds: &Bounds<f64, 3>) -> Vector3<f64> {
        let value = |x: &Vector3<f64>| 0.5 * x.dot(&(h * x)) + g.dot(x);
        let mut best = (f64::INFINITY, Vector3::zeros());
        for face in 0..27 {
            let role = [face % 3, face / 3 % 3, face / 9];
            let fixed = Vector3::from_fn(|i, _| match role[i] {
                0 => bounds.lower()[i],
                1 => bounds.upper()[i],
                _ => 0.0,
            });
            let is_free = role.map(|r| r == 2);
            let rhs = on_free(&(-(h * fixed + g)), &is_free);
            let x = fixed + Ldlt::new(&masked(h, &is_free)).unwrap().solve(&rhs);
            if bounds.contains(&x) && value(&x) < best.0 {
                best = (value(&x), x);
            }
        }
        best.1
    }

    #[test]
    fn projected_newton_finds_the_minimum_over_the_box() {
        let mut rng = Xorshift64::new(14);
        let mut clamped = 0;
        for _ in 0..200 {
            let m = Matrix3::from_fn(|_, _| rng.range(-1.0, 1.0));
            let h = m * m.transpose() + Matrix3::identity() * 0.1;
            let g = Vector3::from_fn(|_, _| rng.range(-3.0, 3.0));
            let bounds = Bounds::new([-1.0, -0.5, -2.0], [1.0, 0.5, 0.2]).unwrap();
            let start = Vector3::from_fn(|_, _| rng.range(-1.0, 1.0));
            let qp = solve(&h, &g, &bounds, &start).unwrap();
            let exact = brute_force(&h, &g, &bounds);
            assert!((qp.x - exact).norm() < 1e-7, "{} vs {}", qp.x, exact);
            clamped += qp.is_free.iter().filter(|f| !**f).count();
        }
        assert!(clamped > 100, "{clamped}: the bounds should bind often");
    }

    #[test]
    fn without_binding_bounds_it_is_the_newton_step() {
        let h = Matrix3::new(4.0, 1.0, 0.0, 1.0, 3.0, 0.5, 0.0, 0.5, 2.0);
        let g = Vector3::new(0.3, -0.2, 0.1);
        let qp = solve(&h, &g, &Bounds::symmetric([10.0; 3]).unwrap(), &Vector3::zeros()).unwrap();
        assert!((qp.x + h.lu().solve(&g).unwrap()).norm() < 1e-14 && qp.is_free == [true; 3]);
        // an indefinite free block is None
        let indefinite = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        assert!(solve(&indefinite, &g, &Bounds::symmetric([10.0; 3]).unwrap(), &Vector3::zeros()).is_none());
    }
}
