//! Barrier certificates for a team of planar single-integrator robots
//! `ṗᵢ = uᵢ` (Wang, Ames, Egerstedt, "Safety barrier certificates for
//! collisions-free multirobot systems", 2017; the Robotarium's
//! `create_single_integrator_barrier_certificate`). One centralised QP over
//! all inputs `u = (u₁, …, u_R)`:
//!
//! ```text
//! minimise    ‖u − u_nom‖²
//! subject to  −2 (pᵢ − pⱼ)ᵀ (uᵢ − uⱼ) ≤ γ hᵢⱼ,   hᵢⱼ = ‖pᵢ − pⱼ‖² − Dₛ²   (every pair i < j)
//!             −v_max ≤ uᵢₖ ≤ v_max
//! ```
//!
//! the pair barrier's `ḣᵢⱼ + γ hᵢⱼ ≥ 0`. The QP has `V = 2R` variables and
//! `M = R (R − 1) / 2` rows, on the small solver while `M + 2V ≤ 64` (up to 8
//! robots). A unicycle team uses it through the point ahead of each axle
//! ([`OffsetPoint`](crate::mobile::flatness::OffsetPoint)): certify the points'
//! velocities, then map them to `(v, ω)`.

use super::SafeInput;
use crate::qp::{ActiveSet, DualActiveSet, Qp, Status};
use nalgebra::{RealField, SMatrix, SVector, Vector2};

/// A parameter that must be finite and positive is not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InvalidParameter {
    /// The parameter's name.
    pub name: &'static str,
}

impl core::fmt::Display for InvalidParameter {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} must be finite and positive", self.name)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for InvalidParameter {}

/// The team's safety filter: `V = 2R` stacked inputs `(u₁ₓ, u₁ᵧ, u₂ₓ, …)`,
/// `M = R (R − 1) / 2` pair barriers.
#[derive(Clone, Debug)]
pub struct BarrierCertificate<T, const V: usize, const M: usize> {
    safety_distance: T,
    gamma: T,
    max_speed: T,
    /// The QP solver and its settings.
    pub solver: DualActiveSet<T>,
    warm: ActiveSet,
}

impl<T: RealField + Copy, const V: usize, const M: usize> BarrierCertificate<T, V, M> {
    /// The number of robots `R = V / 2`.
    pub const ROBOTS: usize = V / 2;

    /// Keeps every pair `Dₛ = safety_distance` apart with the class-K gain `γ`
    /// and per-axis speed bound `v_max`; `Err` unless all three are finite and positive.
    pub fn new(safety_distance: T, gamma: T, max_speed: T) -> Result<Self, InvalidParameter> {
        const {
            assert!(
                V.is_multiple_of(2) && M == V / 2 * (V / 2).saturating_sub(1) / 2,
                "V = 2R inputs and M = R (R − 1) / 2 pairs"
            )
        };
        for (name, value) in [("safety distance", safety_distance), ("gamma", gamma), ("max speed", max_speed)] {
            if !(value.is_finite() && value > T::zero()) {
                return Err(InvalidParameter { name });
            }
        }
        Ok(Self { safety_distance, gamma, max_speed, solver: DualActiveSet::default(), warm: ActiveSet::EMPTY })
    }

    /// Robot `i`'s entries `(2i, 2i + 1)` of a stacked vector; `None` unless `i < R`.
    pub fn robot(stacked: &SVector<T, V>, i: usize) -> Option<Vector2<T>> {
        (i < Self::ROBOTS).then(|| stacked.fixed_rows::<2>(2 * i).into_owned())
    }

    /// `pᵢ − pⱼ` of a pair from [`pairs`] (both in range).
    fn difference(positions: &SVector<T, V>, (i, j): (usize, usize)) -> Vector2<T> {
        positions.fixed_rows::<2>(2 * i) - positions.fixed_rows::<2>(2 * j)
    }

    /// `hᵢⱼ = ‖pᵢ − pⱼ‖² − Dₛ²` for every pair `i < j`, in row order.
    pub fn barriers(&self, positions: &SVector<T, V>) -> SVector<T, M> {
        let mut h = SVector::zeros();
        for (row, pair) in pairs(Self::ROBOTS).enumerate() {
            h[row] = Self::difference(positions, pair).norm_squared() - self.safety_distance * self.safety_distance;
        }
        h
    }

    /// The QP at stacked `positions` for the stacked nominal inputs `u_nom`.
    pub fn problem(&self, positions: &SVector<T, V>, u_nom: &SVector<T, V>) -> Qp<T, V, M> {
        let speed = SVector::repeat(self.max_speed);
        let mut qp = Qp::new(SMatrix::identity(), -u_nom).bounds(-speed, speed);
        let h = self.barriers(positions);
        for (row, (i, j)) in pairs(Self::ROBOTS).enumerate() {
            let d = Self::difference(positions, (i, j)) * (T::one() + T::one());
            for k in 0..2 {
                qp.a[(row, 2 * i + k)] = -d[k];
                qp.a[(row, 2 * j + k)] = d[k];
            }
            qp.b[row] = self.gamma * h[row];
        }
        qp
    }

    /// The certified inputs nearest `u_nom` (warm-started); where the QP is not
    /// solved, every robot stops (`u = 0` keeps every `hᵢⱼ` constant).
    pub fn filter(&mut self, positions: &SVector<T, V>, u_nom: &SVector<T, V>) -> SafeInput<T, V> {
        let solution = self.solver.solve(&self.problem(positions, u_nom), self.warm);
        let solved = solution.status == Status::Solved;
        self.warm = if solved { solution.active } else { ActiveSet::EMPTY };
        let u = if solved { solution.x } else { SVector::zeros() };
        SafeInput { u, status: solution.status, slack: T::zero() }
    }
}

/// The pairs `(i, j)`, `i < j < robots`, in row order.
fn pairs(robots: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..robots).flat_map(move |i| (i + 1..robots).map(move |j| (i, j)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector4;

    #[test]
    fn two_robots_head_on_are_slowed_to_the_barrier() {
        let mut certificate = BarrierCertificate::<f64, 4, 1>::new(0.5, 2.0, 1.0).unwrap();
        // 1 m apart on the x axis, driving at each other at 1 m/s each
        let positions = Vector4::new(0.0, 0.0, 1.0, 0.0);
        let u_nom = Vector4::new(1.0, 0.0, -1.0, 0.0);
        let h = certificate.barriers(&positions)[0];
        assert_eq!(h, 0.75);
        let safe = certificate.filter(&positions, &u_nom);
        assert_eq!(safe.status, Status::Solved);
        // −2 (p₁ − p₂)ᵀ (u₁ − u₂) = 2 (u₁ₓ − u₂ₓ) ≤ γ h = 1.5: each slows to 0.375 m/s
        assert!((safe.u - Vector4::new(0.375, 0.0, -0.375, 0.0)).norm() < 1e-12, "{}", safe.u);
        // driving apart needs no correction, but the speed bound clips
        let apart = certificate.filter(&positions, &Vector4::new(-2.0, 0.5, 0.0, 0.0));
        assert!((apart.u - Vector4::new(-1.0, 0.5, 0.0, 0.0)).norm() < 1e-12, "{}", apart.u);
        assert_eq!(
            BarrierCertificate::<f64, 4, 1>::new(0.5, f64::NAN, 1.0).unwrap_err(),
            InvalidParameter { name: "gamma" }
        );
    }

    #[test]
    fn a_robot_past_the_team_is_none() {
        let stacked = Vector4::new(1.0, 2.0, 3.0, 4.0);
        assert_eq!(BarrierCertificate::<f64, 4, 1>::robot(&stacked, 1), Some(Vector2::new(3.0, 4.0)));
        assert_eq!(BarrierCertificate::<f64, 4, 1>::robot(&stacked, 2), None);
        assert_eq!(BarrierCertificate::<f64, 4, 1>::robot(&stacked, usize::MAX), None);
    }
}
