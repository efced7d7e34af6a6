//! Barriers of relative degree two for a torque-controlled arm: joint limits
//! and a spherical obstacle for the tip, as exponential (higher-order) CBFs.
//!
//! Under `q̈ = M⁻¹ (τ − C q̇ − g) = M⁻¹ τ + q̈₀` a position barrier `h(q)` has
//! `ḣ = ∇h q̇`, free of `τ`, and `ḧ = a + bᵀ τ` affine in the torques. With
//! `ψ₁ = ḣ + α₁ h`, asking `ψ̇₁ + α₂ ψ₁ ≥ 0`,
//!
//! ```text
//! a + bᵀ τ + (α₁ + α₂) ḣ + α₁ α₂ h ≥ 0
//! ```
//!
//! keeps `ψ₁ ≥ 0` and then `h ≥ 0` from any start with `h ≥ 0`, `ψ₁ ≥ 0`
//! (Nguyen and Sreenath, "Exponential control barrier functions", 2016; Xiao
//! and Belta, "High-order control barrier functions", 2019). It is a
//! [`Barrier`] in `τ` for the [`SafetyFilter`](super::SafetyFilter).

use super::Barrier;
use crate::Robot;
use nalgebra::{Cholesky, SMatrix, SVector, Vector3};

/// A barrier `h` of relative degree two: `h`, `ḣ`, and `ḧ = a + bᵀ u`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SecondOrderBarrier<const U: usize> {
    /// `h`
    pub h: f64,
    /// `ḣ`
    pub h_dot: f64,
    /// `a`, the part of `ḧ` free of the input.
    pub drift: f64,
    /// `b`, `ḧ`'s gradient in the input.
    pub gain: SVector<f64, U>,
}

impl<const U: usize> SecondOrderBarrier<U> {
    /// `ψ₁ = ḣ + α₁ h`, which the constraint keeps non-negative.
    pub fn psi(&self, alpha1: f64) -> f64 {
        self.h_dot + alpha1 * self.h
    }

    /// The exponential CBF constraint `a + bᵀ u + (α₁ + α₂) ḣ + α₁ α₂ h ≥ 0`
    /// (`ψ̇₁ + α₂ ψ₁ ≥ 0`) as a [`Barrier`] in `u`.
    pub fn barrier(&self, alpha1: f64, alpha2: f64) -> Barrier<f64, U> {
        Barrier {
            lf_h: self.drift,
            lg_h: self.gain,
            alpha_h: (alpha1 + alpha2) * self.h_dot + alpha1 * alpha2 * self.h,
        }
    }
}

/// The mass matrix is not positive definite at this configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularMassMatrix;

impl core::fmt::Display for SingularMassMatrix {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "the mass matrix is not positive definite")
    }
}

#[cfg(feature = "std")]
impl std::error::Error for SingularMassMatrix {}

/// The arm's state with its accelerations affine in the torques:
/// `q̈ = M⁻¹ τ + q̈₀`, `q̈₀ = −M⁻¹ (C q̇ + g)`, and the tip's `p̈ = Jᵥ q̈ + (J̇ q̇)ᵥ`.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmAcceleration<const N: usize> {
    /// `q`
    pub q: SVector<f64, N>,
    /// `q̇`
    pub qd: SVector<f64, N>,
    /// `M(q)⁻¹`
    pub inverse_mass: SMatrix<f64, N, N>,
    /// `q̈₀ = −M⁻¹ (C q̇ + g)`, the acceleration at zero torque.
    pub free_acceleration: SVector<f64, N>,
    /// The tip position `p`.
    pub tip: Vector3<f64>,
    /// The linear rows `Jᵥ` of the tip Jacobian.
    pub jacobian: SMatrix<f64, 3, N>,
    /// `(J̇ q̇)ᵥ`, the tip's acceleration at `q̈ = 0`.
    pub jacobian_dot_qd: Vector3<f64>,
}

impl<const N: usize> ArmAcceleration<N> {
    /// The terms at `(q, q̇)`; `Err` where `M(q)` is not positive definite.
    pub fn at<R: Robot<N, Scalar = f64>>(robot: &R, q: &[f64; N], qd: &[f64; N]) -> Result<Self, SingularMassMatrix> {
        let inverse_mass = Cholesky::new(robot.mass_matrix(q)).ok_or(SingularMassMatrix)?.inverse();
        Ok(Self {
            q: SVector::from(*q),
            qd: SVector::from(*qd),
            inverse_mass,
            free_acceleration: robot.forward_dynamics(q, qd, &[0.0; N]),
            tip: robot.fk(q).trans,
            jacobian: robot.jacobian(q).fixed_rows::<3>(0).into_owned(),
            jacobian_dot_qd: robot.jacobian_dot_times_qd(q, qd).fixed_rows::<3>(0).into_owned(),
        })
    }

    /// The tip velocity `ṗ = Jᵥ q̇`.
    pub fn tip_velocity(&self) -> Vector3<f64> {
        self.jacobian * self.qd
    }

    /// `h = qₖ − q_min`: `ḣ = q̇ₖ`, `ḧ = q̈₀ₖ + (M⁻¹)ₖ τ`.
    pub fn lower_limit(&self, joint: usize, q_min: f64) -> SecondOrderBarrier<N> {
        SecondOrderBarrier {
            h: self.q[joint] - q_min,
            h_dot: self.qd[joint],
            drift: self.free_acceleration[joint],
            gain: self.inverse_mass.row(joint).transpose(),
        }
    }

    /// `h = q_max − qₖ`: `ḣ = −q̇ₖ`, `ḧ = −q̈₀ₖ − (M⁻¹)ₖ τ`.
    pub fn upper_limit(&self, joint: usize, q_max: f64) -> SecondOrderBarrier<N> {
        let lower = self.lower_limit(joint, q_max);
        SecondOrderBarrier { h: -lower.h, h_dot: -lower.h_dot, drift: -lower.drift, gain: -lower.gain }
    }

    /// The tip outside the sphere of `centre` and `radius`: `h = ‖p − c‖² − r²`,
    /// `ḣ = 2 (p − c)ᵀ ṗ`, `ḧ = 2 ‖ṗ‖² + 2 (p − c)ᵀ (Jᵥ q̈₀ + (J̇ q̇)ᵥ) + 2 (p − c)ᵀ Jᵥ M⁻¹ τ`.
    pub fn tip_outside_sphere(&self, centre: &Vector3<f64>, radius: f64) -> SecondOrderBarrier<N> {
        let (d, v) = (self.tip - centre, self.tip_velocity());
        SecondOrderBarrier {
            h: d.norm_squared() - radius * radius,
            h_dot: 2.0 * d.dot(&v),
            drift: 2.0 * v.norm_squared()
                + 2.0 * d.dot(&(self.jacobian * self.free_acceleration + self.jacobian_dot_qd)),
            gain: (self.jacobian * self.inverse_mass).tr_mul(&d) * 2.0,
        }
    }
}
