//! The infinite-horizon discrete-time LQR: the stabilising solution `P` of the
//! discrete algebraic Riccati equation (DARE)
//! `P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA`, its gain `K = (R + BᵀPB)⁻¹ BᵀPA`,
//! and the controller `u = u* − K (x − x*)` about an equilibrium `f(x*, u*) = x*`,
//! which minimises `Σ (δxᵀQ δx + δuᵀR δu)` on the linearisation.
//!
//! The DARE is solved by the structure-preserving doubling algorithm (Chu, Fan,
//! Lin and Wang 2004): from `A₀ = A`, `G₀ = B R⁻¹ Bᵀ`, `H₀ = Q`,
//! `Aₖ₊₁ = Aₖ Wₖ⁻¹ Aₖ`, `Gₖ₊₁ = Gₖ + Aₖ Wₖ⁻¹ Gₖ Aₖᵀ`, `Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ Wₖ⁻¹ Aₖ`,
//! `Wₖ = I + Gₖ Hₖ`; `Hₖ → P` quadratically (step `k` covers `2ᵏ` steps of the
//! Riccati recursion), so a slow closed loop (a small `dt`) costs a few more
//! doublings, not thousands of iterations. The result is accepted when its
//! relative residual is below `√ε` ([`Riccati::residual`] reports it).

use super::{to_f64, Dynamics, Error};
use crate::linalg::{solve_general, Ldlt};
use nalgebra::{RealField, SMatrix, SVector};

/// The doublings at most: `2⁶⁴` Riccati steps.
const DOUBLINGS: usize = 64;

/// The solution of the DARE.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Riccati<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// The cost-to-go `δxᵀ P δx`, `P` symmetric positive semi-definite.
    pub p: SMatrix<T, NX, NX>,
    /// The gain `K = (R + BᵀPB)⁻¹ BᵀPA`: `δu = −K δx`.
    pub k: SMatrix<T, NU, NX>,
    /// `‖P − (Q + AᵀPA − AᵀPB K)‖_F / max(‖P‖_F, 1)`.
    pub residual: T,
    /// The doublings run.
    pub iterations: usize,
}

/// The stabilising solution of the DARE of `(A, B, Q, R)`, `Q` symmetric positive
/// semi-definite, `R` symmetric positive definite. `Err` for a non-finite input, an
/// `R` not positive definite, or no solution to `√ε` (`(A, B)` not stabilisable or
/// `(A, Q)` not detectable).
pub fn dare<T: RealField + Copy, const NX: usize, const NU: usize>(
    a: &SMatrix<T, NX, NX>,
    b: &SMatrix<T, NX, NU>,
    q: &SMatrix<T, NX, NX>,
    r: &SMatrix<T, NU, NU>,
) -> Result<Riccati<T, NX, NU>, Error> {
    for (name, m) in [("A", a.as_slice()), ("B", b.as_slice()), ("Q", q.as_slice()), ("R", r.as_slice())] {
        super::check_finite(name, m)?;
    }
    let r_factor = Ldlt::new(r).ok_or(Error::NotPositiveDefinite { what: "R" })?;
    let half: T = nalgebra::convert(0.5);
    let (mut ak, mut hk) = (*a, (q + q.transpose()) * half);
    let mut gk = b * r_factor.solve_columns(&b.transpose());
    let mut iterations = 0;
    while iterations < DOUBLINGS {
        iterations += 1;
        let w = SMatrix::<T, NX, NX>::identity() + gk * hk;
        let (Some(wa), Some(wg)) = (solve_general(&w, &ak), solve_general(&w, &gk)) else { break };
        let h_next = hk + ak.transpose() * hk * wa;
        (gk, ak) = (gk + ak * wg * ak.transpose(), ak * wa);
        gk = (gk + gk.transpose()) * half;
        let change = (h_next - hk).norm();
        hk = (h_next + h_next.transpose()) * half;
        if !change.is_finite() || change <= T::default_epsilon() * hk.norm() {
            break;
        }
    }
    let solution = riccati(a, b, q, r, &hk, iterations);
    match solution {
        Some(s) if s.residual <= T::default_epsilon().sqrt() => Ok(s),
        _ => Err(Error::Riccati { residual: solution.map_or(f64::NAN, |s| to_f64(s.residual)), iterations }),
    }
}

/// The gain of `P` and the DARE's relative residual at it; `None` unless
/// `R + BᵀPB` is positive definite.
fn riccati<T: RealField + Copy, const NX: usize, const NU: usize>(
    a: &SMatrix<T, NX, NX>,
    b: &SMatrix<T, NX, NU>,
    q: &SMatrix<T, NX, NX>,
    r: &SMatrix<T, NU, NU>,
    p: &SMatrix<T, NX, NX>,
    iterations: usize,
) -> Option<Riccati<T, NX, NU>> {
    let (pa, pb) = (p * a, p * b);
    let k = Ldlt::new(&(r + b.transpose() * pb))?.solve_columns(&(pb.transpose() * a));
    let residual = (p - (q + a.transpose() * pa - a.transpose() * pb * k)).norm() / p.norm().max(T::one());
    Some(Riccati { p: *p, k, residual, iterations }).filter(|s| s.residual.is_finite())
}

/// The LQR `u = u* − K (x − x*)` about an equilibrium `f(x*, u*) = x*`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<T: RealField + Copy, const NX: usize, const NU: usize> {
    x: SVector<T, NX>,
    u: SVector<T, NU>,
    riccati: Riccati<T, NX, NU>,
}

impl<T: RealField + Copy, const NX: usize, const NU: usize> Lqr<T, NX, NU> {
    /// The LQR of `system` linearised at `(x*, u*)` with the weights `Q`, `R` (see
    /// [`dare`]). `Err` as [`dare`], or unless `(x*, u*)` is an equilibrium to
    /// `√ε (1 + ‖x*‖)`.
    pub fn new(
        system: &impl Dynamics<T, NX, NU>,
        (x, u): (SVector<T, NX>, SVector<T, NU>),
        q: &SMatrix<T, NX, NX>,
        r: &SMatrix<T, NU, NU>,
    ) -> Result<Self, Error> {
        let l = system.linearise(&x, &u)?;
        let drift = (l.next - x).norm();
        if drift.partial_cmp(&(T::default_epsilon().sqrt() * (T::one() + x.norm()))).is_none_or(|o| o.is_gt()) {
            return Err(Error::NotAnEquilibrium { drift: to_f64(drift) });
        }
        Ok(Lqr { x, u, riccati: dare(&l.a, &l.b, q, r)? })
    }

    /// The control `u* − K (x − x*)` at `x`.
    pub fn control(&self, x: &SVector<T, NX>) -> SVector<T, NU> {
        self.u - self.riccati.k * (x - self.x)
    }

    /// The Riccati solution: `P`, `K`, the residual.
    pub fn riccati(&self) -> &Riccati<T, NX, NU> {
        &self.riccati
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Vector2};

    /// The largest `|λ|` of a 2 × 2 matrix, from its trace and determinant.
    fn spectral_radius(m: &Matrix2<f64>) -> f64 {
        let (t, d) = (m.trace(), m.determinant());
        let disc = t * t / 4.0 - d;
        match disc >= 0.0 {
            true => (t / 2.0).abs() + disc.sqrt(),
            false => d.sqrt(),
        }
    }

    /// `p = q + a²p − a²b²p² / (r + b²p)`: `b²p² + (r − qb² − a²r) p − qr = 0`, its positive root.
    #[test]
    fn the_scalar_dare_is_its_closed_form() {
        for (a, b, q, r) in
            [(1.2f64, 0.5f64, 2.0f64, 0.3f64), (0.9, 1.0, 1.0, 1.0), (1.0, 0.01, 1.0, 1e-4), (-3.0, 2.0, 0.5, 7.0)]
        {
            let s = dare(&Matrix1::new(a), &Matrix1::new(b), &Matrix1::new(q), &Matrix1::new(r)).unwrap();
            let c = r - q * b * b - a * a * r;
            let p = (-c + (c * c + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
            assert!((s.p[(0, 0)] - p).abs() < 1e-12 * p, "{a} {b}: {} vs {p}", s.p[(0, 0)]);
            assert!((s.k[(0, 0)] - b * p * a / (r + b * b * p)).abs() < 1e-12 * s.k[(0, 0)].abs());
            assert!((a - b * s.k[(0, 0)]).abs() < 1.0 && s.residual < 1e-14, "{s:?}");
        }
    }

    /// The double integrator `q̈ = u` stepped exactly over `h`: the doubling solution
    /// solves the DARE, stabilises, and equals the Riccati recursion run to its limit.
    #[test]
    fn the_double_integrator_is_stabilised() {
        for h in [0.1, 1e-3] {
            let a = Matrix2::new(1.0, h, 0.0, 1.0);
            let b = Vector2::new(h * h / 2.0, h);
            let (q, r) = (Matrix2::identity() * h, Matrix1::new(0.1 * h));
            let s = dare(&a, &b, &q, &r).unwrap();
            assert!(s.residual < 1e-12 && s.iterations < 40, "{h}: {s:?}");
            assert!(spectral_radius(&(a - b * s.k)) < 1.0 - h / 10.0, "{h}");
            let mut p = q;
            for _ in 0..200_000 {
                let k = (r + b.transpose() * p * b).try_inverse().unwrap() * b.transpose() * p * a;
                p = q + a.transpose() * p * a - a.transpose() * p * b * k;
            }
            assert!((p - s.p).norm() < 1e-9 * p.norm(), "{h}: {p} vs {}", s.p);
        }
    }

    #[test]
    fn an_unstabilisable_pair_or_a_singular_r_is_an_err() {
        // the unstable mode 2 is not reached by u
        let (a, b) = (Matrix2::new(2.0, 0.0, 0.0, 0.5), Vector2::new(0.0, 1.0));
        let e = dare(&a, &b, &Matrix2::identity(), &Matrix1::new(1.0)).unwrap_err();
        assert!(matches!(e, Error::Riccati { .. }), "{e}");
        let e = dare(&a, &Vector2::new(1.0, 1.0), &Matrix2::identity(), &Matrix1::new(0.0)).unwrap_err();
        assert_eq!(e, Error::NotPositiveDefinite { what: "R" });
        let e = dare(&a, &b, &Matrix2::identity(), &Matrix1::new(f64::NAN)).unwrap_err();
        assert!(matches!(e, Error::Parameter { name: "R", .. }), "{e}");
    }
}
