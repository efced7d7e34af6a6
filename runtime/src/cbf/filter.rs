//! The CBF safety filter: the input nearest a nominal one that keeps the safe
//! set `h ≥ 0` forward invariant (Ames et al., "Control barrier function based
//! quadratic programs for safety critical systems", 2017):
//!
//! ```text
//! minimise ½ (u − u_nom)ᵀ H (u − u_nom)   s.t.   L_f hᵢ + L_g hᵢ u + α(hᵢ) ≥ 0,   lo ≤ u ≤ hi
//! ```

use super::barrier::{solve_or_fall_back, write_barriers};
use super::{Barrier, SafeInput, TooManyBarriers};
use crate::qp::{ActiveSet, DualActiveSet, Qp};
use nalgebra::{RealField, SMatrix, SVector};

/// The filter's closed form for one barrier, no bounds and `H = I` (the KKT
/// conditions of the QP solved by hand):
///
/// ```text
/// u = u_nom + max(0, −(L_f h + L_g h u_nom + α(h))) / ‖L_g h‖² · L_g hᵀ
/// ```
///
/// `None` where `L_g h = 0` and `L_f h + α(h) < 0`: no input is safe there.
pub fn filter_one<T: RealField + Copy, const U: usize>(
    u_nom: &SVector<T, U>,
    barrier: &Barrier<T, U>,
) -> Option<SVector<T, U>> {
    let margin = barrier.margin(u_nom);
    if margin >= T::zero() {
        return Some(*u_nom);
    }
    let b2 = barrier.lg_h.norm_squared();
    (b2 > T::zero()).then(|| u_nom + barrier.lg_h * (-margin / b2))
}

/// The filter for up to `K` barriers and input bounds, on the small QP solver
/// warm-started from its previous active set.
///
/// Fallback: where the barriers and bounds admit no input, `filter` returns
/// `fallback` with status `Infeasible`. For a kinematic vehicle the fallback
/// is to stop: with `u = 0` a position barrier has `ḣ = 0`, so `h` stays `≥ 0`.
#[derive(Clone, Debug)]
pub struct SafetyFilter<T, const U: usize, const K: usize> {
    /// The metric `H` of `½ (u − u_nom)ᵀ H (u − u_nom)` (positive definite).
    pub weight: SMatrix<T, U, U>,
    /// Input bounds (`±∞` for none).
    pub lower: SVector<T, U>,
    /// Input bounds (`±∞` for none).
    pub upper: SVector<T, U>,
    /// The input applied when the QP is infeasible.
    pub fallback: SVector<T, U>,
    /// The QP solver and its settings.
    pub solver: DualActiveSet<T>,
    warm: ActiveSet,
}

impl<T: RealField + Copy, const U: usize, const K: usize> SafetyFilter<T, U, K> {
    /// A filter with metric `weight`, bounds `lower ≤ u ≤ upper` and `fallback`.
    pub fn new(weight: SMatrix<T, U, U>, lower: SVector<T, U>, upper: SVector<T, U>, fallback: SVector<T, U>) -> Self {
        Self { weight, lower, upper, fallback, solver: DualActiveSet::default(), warm: ActiveSet::EMPTY }
    }

    /// The QP for nominal input `u_nom` and up to `K` barriers.
    pub fn problem(&self, u_nom: &SVector<T, U>, barriers: &[Barrier<T, U>]) -> Result<Qp<T, U, K>, TooManyBarriers> {
        let mut qp = Qp::new(self.weight, -(self.weight * u_nom)).bounds(self.lower, self.upper);
        write_barriers(&mut qp, 0, barriers)?;
        Ok(qp)
    }

    /// The safe input nearest `u_nom`.
    pub fn filter(
        &mut self,
        u_nom: &SVector<T, U>,
        barriers: &[Barrier<T, U>],
    ) -> Result<SafeInput<T, U>, TooManyBarriers> {
        let qp = self.problem(u_nom, barriers)?;
        Ok(solve_or_fall_back(&self.solver, &qp, &mut self.warm, &self.fallback))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::qp::Status;
    use nalgebra::{Matrix2, Vector2};

    fn barrier(lf_h: f64, lg_h: Vector2<f64>, alpha_h: f64) -> Barrier<f64, 2> {
        Barrier { lf_h, lg_h, alpha_h }
    }

    #[test]
    fn the_closed_form_equals_the_qp_for_one_barrier() {
        let infinity = Vector2::repeat(f64::INFINITY);
        let mut filter = SafetyFilter::<f64, 2, 1>::new(Matrix2::identity(), -infinity, infinity, Vector2::zeros());
        let cases = [
            (Vector2::new(1.0, 0.5), barrier(-0.3, Vector2::new(-1.0, 0.2), 0.1)),
            (Vector2::new(-2.0, 1.0), barrier(0.5, Vector2::new(0.4, 0.9), 0.0)),
            (Vector2::new(0.3, -0.7), barrier(2.0, Vector2::new(1.0, 1.0), 1.0)),
        ];
        for (u_nom, b) in cases {
            let closed = filter_one(&u_nom, &b).unwrap();
            let qp = filter.filter(&u_nom, &[b]).unwrap();
            assert_eq!(qp.status, Status::Solved);
            assert!((closed - qp.u).norm() < 1e-12, "{closed} vs {}", qp.u);
            assert!(b.margin(&closed) >= -1e-12);
        }
        assert_eq!(filter_one(&Vector2::new(1.0, 0.0), &barrier(-1.0, Vector2::zeros(), 0.5)), None);
        assert_eq!(
            filter_one(&Vector2::new(1.0, 0.0), &barrier(1.0, Vector2::zeros(), 0.5)),
            Some(Vector2::new(1.0, 0.0))
        );
    }

    #[test]
    fn the_filtered_input_satisfies_every_barrier_or_falls_back() {
        let bound = Vector2::new(1.0, 1.0);
        let brake = Vector2::zeros();
        let mut filter = SafetyFilter::<f64, 2, 3>::new(Matrix2::new(2.0, 0.3, 0.3, 1.0), -bound, bound, brake);
        let barriers = [barrier(-0.5, Vector2::new(1.0, 0.0), 0.2), barrier(0.1, Vector2::new(-0.5, 1.0), 0.0)];
        let safe = filter.filter(&Vector2::new(-1.0, -1.0), &barriers).unwrap();
        assert_eq!(safe.status, Status::Solved);
        for b in &barriers {
            assert!(b.margin(&safe.u) >= -1e-12, "margin {}", b.margin(&safe.u));
        }
        assert!(safe.u.amax() <= 1.0 + 1e-12);
        // a barrier asking for more than the bounds allow: the fallback
        let impossible = [barrier(-5.0, Vector2::new(1.0, 0.0), 0.0)];
        let fallback = filter.filter(&Vector2::zeros(), &impossible).unwrap();
        assert_eq!((fallback.status, fallback.u), (Status::Infeasible, brake));
        let four = [barriers[0]; 4];
        assert_eq!(filter.filter(&Vector2::zeros(), &four), Err(TooManyBarriers { given: 4, capacity: 3 }));
    }
}
