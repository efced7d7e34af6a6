//! Exact Lie derivatives of a scalar function of the state along a
//! control-affine system `ẋ = f(x) + G(x) u`:
//!
//! ```text
//! L_f V(x) = ∇V(x) · f(x),   L_g V(x) = ∇V(x)ᵀ G(x)   (a row, one entry per input)
//! ```
//!
//! The gradient is exact (to rounding): the function, written once over any
//! scalar, is evaluated on forward-mode dual numbers (`num-dual`'s `DualSVec64`)
//! seeded with the `NX` unit directions, one pass for the whole gradient.
//!
//! ```
//! use articulate_runtime::cbf::{LieDerivatives, StateFunction};
//! use articulate_runtime::mobile::Unicycle;
//! use nalgebra::{RealField, SVector, Vector3};
//!
//! /// `V = x² + y² + θ²`
//! struct Squared;
//! impl StateFunction<3> for Squared {
//!     fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
//!         x.norm_squared()
//!     }
//! }
//! let x = Vector3::new(1.0, 2.0, 0.0);
//! let clf = LieDerivatives::of(&Unicycle, &Squared, &x)?.lyapunov();
//! assert_eq!((clf.v, clf.lf_v), (5.0, 0.0));
//! assert_eq!(clf.lg_v, nalgebra::Vector2::new(2.0, 0.0)); // 2 (x cos θ + y sin θ), 2 θ
//! # Ok::<(), articulate_runtime::cbf::NotFinite>(())
//! ```

use super::{Barrier, Lyapunov};
use crate::affine::ControlAffine;
use nalgebra::{RealField, SVector};
use num_dual::DualSVec64;

/// A scalar function of the state, `V(x)` or `h(x)`, written over any scalar
/// so that dual numbers can differentiate it.
pub trait StateFunction<const NX: usize> {
    /// The value at `x`.
    fn value<T: RealField + Copy>(&self, x: &SVector<T, NX>) -> T;
}

/// `V`, `∇V`, `L_f V`, `L_g V` of one function at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LieDerivatives<const NX: usize, const NU: usize> {
    /// `V(x)`
    pub value: f64,
    /// `∇V(x)`
    pub gradient: SVector<f64, NX>,
    /// `L_f V(x) = ∇V · f(x)`
    pub lf: f64,
    /// `L_g V(x) = G(x)ᵀ ∇V`
    pub lg: SVector<f64, NU>,
}

/// A state, or the function's value or gradient there, is not finite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NotFinite;

impl core::fmt::Display for NotFinite {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "the state, or the function's value or gradient there, is not finite")
    }
}

impl std::error::Error for NotFinite {}

impl<const NX: usize, const NU: usize> LieDerivatives<NX, NU> {
    /// The Lie derivatives of `function` along `system` at `x`; `Err` for a
    /// non-finite state, value or gradient.
    pub fn of<S, F>(system: &S, function: &F, x: &SVector<f64, NX>) -> Result<Self, NotFinite>
    where
        S: ControlAffine<NX, NU>,
        F: StateFunction<NX>,
    {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(NotFinite);
        }
        let (value, gradient) = num_dual::gradient(|x: SVector<DualSVec64<NX>, NX>| function.value(&x), x);
        if !value.is_finite() || gradient.iter().any(|v| !v.is_finite()) {
            return Err(NotFinite);
        }
        let lf = gradient.dot(&system.drift(x));
        let lg = system.input_matrix(x).tr_mul(&gradient);
        Ok(Self { value, gradient, lf, lg })
    }

    /// As a CLF: `V`, `L_f V`, `L_g V`.
    pub fn lyapunov(&self) -> Lyapunov<f64, NU> {
        Lyapunov { v: self.value, lf_v: self.lf, lg_v: self.lg }
    }

    /// As a CBF with the linear class-K function `α(h) = a h`: the constraint
    /// `L_f h + L_g h u + a h ≥ 0`.
    pub fn barrier(&self, a: f64) -> Barrier<f64, NU> {
        Barrier { lf_h: self.lf, lg_h: self.lg, alpha_h: a * self.value }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mobile::Unicycle;
    use nalgebra::{Matrix2x1, Vector1, Vector2, Vector3};

    struct Squared;
    impl StateFunction<3> for Squared {
        fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
            x.norm_squared()
        }
    }

    /// `h = (x − xo)² + (y − yo)² − r²`
    struct Disc {
        centre: Vector2<f64>,
        radius: f64,
    }
    impl StateFunction<3> for Disc {
        fn value<T: RealField + Copy>(&self, x: &SVector<T, 3>) -> T {
            let centre = self.centre.map(nalgebra::convert::<f64, T>);
            (x.xy() - centre).norm_squared() - nalgebra::convert(self.radius * self.radius)
        }
    }

    const STATES: [[f64; 3]; 3] = [[0.3, -1.2, 0.7], [-4.0, 0.1, -2.5], [1.0, 2.0, 3.0]];

    #[test]
    fn the_unicycle_clf_matches_the_hand_derivatives() {
        for s in STATES {
            let x = Vector3::from(s);
            let d = LieDerivatives::of(&Unicycle, &Squared, &x).unwrap();
            let (sin, cos) = x.z.sin_cos();
            assert_eq!(d.value, x.norm_squared());
            assert!((d.gradient - 2.0 * x).norm() < 1e-15);
            assert_eq!(d.lf, 0.0);
            let lg = Vector2::new(2.0 * (x.x * cos + x.y * sin), 2.0 * x.z);
            assert!((d.lg - lg).norm() < 1e-14, "{} vs {lg}", d.lg);
            assert_eq!(d.lyapunov(), Lyapunov { v: d.value, lf_v: 0.0, lg_v: d.lg });
        }
    }

    #[test]
    fn the_unicycle_disc_barrier_matches_the_hand_derivatives() {
        let disc = Disc { centre: Vector2::new(-2.0, 0.1), radius: 0.6 };
        for s in STATES {
            let x = Vector3::from(s);
            let d = LieDerivatives::<3, 2>::of(&Unicycle, &disc, &x).unwrap();
            let (sin, cos) = x.z.sin_cos();
            let r = x.xy() - disc.centre;
            assert!((d.value - (r.norm_squared() - 0.36)).abs() < 1e-14);
            assert!((d.lg - Vector2::new(2.0 * (r.x * cos + r.y * sin), 0.0)).norm() < 1e-14);
            let b = d.barrier(3.0);
            assert_eq!((b.lf_h, b.alpha_h), (0.0, 3.0 * d.value));
        }
    }

    /// The pendulum `θ̈ = −sin θ + u`: a drift, so `L_f` is not zero.
    struct Pendulum;
    impl ControlAffine<2, 1> for Pendulum {
        fn drift<T: RealField + Copy>(&self, x: &SVector<T, 2>) -> SVector<T, 2> {
            Vector2::new(x[1], -x[0].sin())
        }
        fn input_matrix<T: RealField + Copy>(&self, _x: &SVector<T, 2>) -> nalgebra::SMatrix<T, 2, 1> {
            Matrix2x1::new(T::zero(), T::one())
        }
    }

    /// The pendulum's energy `E = ½ θ̇² + 1 − cos θ`.
    struct Energy;
    impl StateFunction<2> for Energy {
        fn value<T: RealField + Copy>(&self, x: &SVector<T, 2>) -> T {
            x[1] * x[1] * nalgebra::convert(0.5) + T::one() - x[0].cos()
        }
    }

    #[test]
    fn the_energy_is_conserved_by_the_drift() {
        let x = Vector2::new(0.8, -1.3);
        let d = LieDerivatives::of(&Pendulum, &Energy, &x).unwrap();
        // ∇E = (sin θ, θ̇): L_f E = θ̇ sin θ − θ̇ sin θ = 0, L_g E = θ̇
        assert!((d.gradient - Vector2::new(0.8f64.sin(), -1.3)).norm() < 1e-15);
        assert!(d.lf.abs() < 1e-15);
        assert_eq!(d.lg, Vector1::new(-1.3));
        assert_eq!(LieDerivatives::<2, 1>::of(&Pendulum, &Energy, &Vector2::new(f64::NAN, 0.0)), Err(NotFinite));
    }
}
