//! Joint-space trajectories: a cubic or quintic polynomial per joint, from
//! boundary conditions, and rest-to-rest motions timed to respect velocity
//! and acceleration limits.
//!
//! Time scaling (rest to rest, `q̇ = q̈ = 0` at both ends for the quintic,
//! `q̇ = 0` for the cubic): every joint follows `q₀ + Δ s(t/T)` with the same
//! normalised profile `s`, so joint `i` peaks at `|q̇ᵢ| = c_v |Δᵢ| / T` and
//! `|q̈ᵢ| = c_a |Δᵢ| / T²`. The shortest duration within the limits is
//! `T = maxᵢ max(c_v |Δᵢ| / v̄ᵢ, √(c_a |Δᵢ| / āᵢ))`, with `c_v = 15/8`,
//! `c_a = 10/√3` for the quintic `s = 10τ³ − 15τ⁴ + 6τ⁵` and `c_v = 3/2`,
//! `c_a = 6` for the cubic `s = 3τ² − 2τ³`; the binding joint reaches its limit.

use crate::control::error::{check_each, check_value, Rule};
use crate::control::{Error, JointReference, JointState};
use nalgebra::{RealField, SVector};

/// Velocity and acceleration limits `v̄ᵢ`, `āᵢ` (> 0) of each joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits<T: RealField + Copy, const N: usize> {
    velocity: [T; N],
    acceleration: [T; N],
}

impl<T: RealField + Copy, const N: usize> Limits<T, N> {
    /// The limits `v̄ = velocity`, `ā = acceleration`; an error unless all are finite and > 0.
    pub fn new(velocity: [T; N], acceleration: [T; N]) -> Result<Self, Error> {
        check_each("velocity limit", &velocity, Rule::Positive)?;
        check_each("acceleration limit", &acceleration, Rule::Positive)?;
        Ok(Limits { velocity, acceleration })
    }

    /// `v̄`.
    pub fn velocity(&self) -> &[T; N] {
        &self.velocity
    }

    /// `ā`.
    pub fn acceleration(&self) -> &[T; N] {
        &self.acceleration
    }
}

/// `q(t) = Σₖ aₖ tᵏ` (degree ≤ 5) per joint on `[0, T]`; outside, `t` is
/// clamped to the interval (the boundary values are held).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrajectory<T: RealField + Copy, const N: usize> {
    coefficients: [[T; 6]; N],
    duration: T,
}

impl<T: RealField + Copy, const N: usize> JointTrajectory<T, N> {
    /// The cubic through `start` and `end` (positions and velocities) in `duration` (> 0):
    /// `a₂ = (3Δ − (2v₀ + v₁)T)/T²`, `a₃ = (−2Δ + (v₀ + v₁)T)/T³`.
    pub fn cubic(start: &JointState<T, N>, end: &JointState<T, N>, duration: T) -> Result<Self, Error> {
        check_value("duration", None, duration, Rule::Positive)?;
        let (t, t2, t3) = (duration, duration * duration, duration * duration * duration);
        let (two, three) = (nalgebra::convert::<f64, T>(2.0), nalgebra::convert::<f64, T>(3.0));
        let coefficients = core::array::from_fn(|i| {
            let (q0, v0, v1) = (start.q[i], start.qd[i], end.qd[i]);
            let h = end.q[i] - q0;
            let a2 = (h * three - (v0 * two + v1) * t) / t2;
            let a3 = (-h * two + (v0 + v1) * t) / t3;
            [q0, v0, a2, a3, T::zero(), T::zero()]
        });
        Ok(JointTrajectory { coefficients, duration })
    }

    /// The quintic through `start` and `end` (positions, velocities and
    /// accelerations) in `duration` (> 0).
    pub fn quintic(start: &JointReference<T, N>, end: &JointReference<T, N>, duration: T) -> Result<Self, Error> {
        check_value("duration", None, duration, Rule::Positive)?;
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        let t = duration;
        let coefficients = core::array::from_fn(|i| {
            let (q0, v0, a0) = (start.q[i], start.qd[i], start.qdd[i]);
            let (v1, a1) = (end.qd[i], end.qdd[i]);
            let h = end.q[i] - q0;
            let a3 =
                (h * c(20.0) - (v1 * c(8.0) + v0 * c(12.0)) * t - (a0 * c(3.0) - a1) * t * t) / (c(2.0) * t * t * t);
            let a4 = (-h * c(30.0) + (v1 * c(14.0) + v0 * c(16.0)) * t + (a0 * c(3.0) - a1 * c(2.0)) * t * t)
                / (c(2.0) * t * t * t * t);
            let a5 = (h * c(12.0) - (v1 + v0) * c(6.0) * t + (a1 - a0) * t * t) / (c(2.0) * t * t * t * t * t);
            [q0, v0, a0 * c(0.5), a3, a4, a5]
        });
        Ok(JointTrajectory { coefficients, duration })
    }

    /// The quickest rest-to-rest quintic from `q0` to `q1` within `limits` (see the module).
    pub fn quintic_rest_to_rest(q0: [T; N], q1: [T; N], limits: &Limits<T, N>) -> Result<Self, Error> {
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        let (c_v, c_a) = (c(15.0 / 8.0), c(10.0) / c(3.0).sqrt());
        match Self::shortest(&q0, &q1, limits, c_v, c_a)? {
            None => Ok(Self::hold(q0)),
            Some(t) => Self::quintic(&JointReference::set_point(q0), &JointReference::set_point(q1), t),
        }
    }

    /// The quickest rest-to-rest cubic from `q0` to `q1` within `limits` (see the module).
    pub fn cubic_rest_to_rest(q0: [T; N], q1: [T; N], limits: &Limits<T, N>) -> Result<Self, Error> {
        match Self::shortest(&q0, &q1, limits, nalgebra::convert(1.5), nalgebra::convert(6.0))? {
            None => Ok(Self::hold(q0)),
            Some(t) => Self::cubic(&JointState::at_rest(q0), &JointState::at_rest(q1), t),
        }
    }

    /// `maxᵢ max(c_v |Δᵢ| / v̄ᵢ, √(c_a |Δᵢ| / āᵢ))`, `None` for no motion.
    fn shortest(q0: &[T; N], q1: &[T; N], limits: &Limits<T, N>, c_v: T, c_a: T) -> Result<Option<T>, Error> {
        check_each("q0", q0, Rule::Finite)?;
        check_each("q1", q1, Rule::Finite)?;
        let duration = (0..N).fold(T::zero(), |longest, i| {
            let distance = (q1[i] - q0[i]).abs();
            let by_velocity = c_v * distance / limits.velocity[i];
            let by_acceleration = (c_a * distance / limits.acceleration[i]).sqrt();
            longest.max(by_velocity).max(by_acceleration)
        });
        Ok((duration > T::zero()).then_some(duration))
    }

    /// Standing still at `q` (a zero-length motion).
    fn hold(q: [T; N]) -> Self {
        let coefficients = core::array::from_fn(|i| [q[i], T::zero(), T::zero(), T::zero(), T::zero(), T::zero()]);
        JointTrajectory { coefficients, duration: T::zero() }
    }

    /// The duration `T` (0 for a motion of zero length).
    pub fn duration(&self) -> T {
        self.duration
    }

    /// `(q, q̇, q̈)` at time `t`, clamped to `[0, T]`.
    pub fn sample(&self, t: T) -> JointReference<T, N> {
        let t = t.max(T::zero()).min(self.duration);
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        let (mut q, mut qd, mut qdd) = (SVector::zeros(), SVector::zeros(), SVector::zeros());
        for (i, a) in self.coefficients.iter().enumerate() {
            q[i] = a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
            qd[i] = a[1] + t * (a[2] * c(2.0) + t * (a[3] * c(3.0) + t * (a[4] * c(4.0) + t * a[5] * c(5.0))));
            qdd[i] = a[2] * c(2.0) + t * (a[3] * c(6.0) + t * (a[4] * c(12.0) + t * a[5] * c(20.0)));
        }
        JointReference { q, qd, qdd }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const START: JointReference<f64, 2> = JointReference {
        q: SVector::<f64, 2>::new(0.3, -1.0),
        qd: SVector::<f64, 2>::new(0.5, 0.0),
        qdd: SVector::<f64, 2>::new(-1.0, 2.0),
    };
    const END: JointReference<f64, 2> = JointReference {
        q: SVector::<f64, 2>::new(1.2, 0.4),
        qd: SVector::<f64, 2>::new(-0.2, 0.7),
        qdd: SVector::<f64, 2>::new(0.3, 0.0),
    };

    fn close(a: &SVector<f64, 2>, b: &SVector<f64, 2>) -> bool {
        (a - b).norm() < 1e-12
    }

    /// `q̇` and `q̈` are the derivatives of `q` (central differences).
    fn derivatives_agree(trajectory: &JointTrajectory<f64, 2>) {
        let h = 1e-5;
        for k in 1..20 {
            let t = trajectory.duration() * k as f64 / 20.0;
            let (before, at, after) = (trajectory.sample(t - h), trajectory.sample(t), trajectory.sample(t + h));
            assert!(((after.q - before.q) / (2.0 * h) - at.qd).norm() < 1e-8, "q̇ at {t}");
            assert!(((after.qd - before.qd) / (2.0 * h) - at.qdd).norm() < 1e-8, "q̈ at {t}");
        }
    }

    #[test]
    fn the_quintic_meets_its_boundary_conditions() {
        let trajectory = JointTrajectory::quintic(&START, &END, 1.7).unwrap();
        let (a, b) = (trajectory.sample(0.0), trajectory.sample(1.7));
        assert!(close(&a.q, &START.q) && close(&a.qd, &START.qd) && close(&a.qdd, &START.qdd), "{a:?}");
        assert!(close(&b.q, &END.q) && close(&b.qd, &END.qd) && close(&b.qdd, &END.qdd), "{b:?}");
        assert_eq!(trajectory.sample(5.0), b, "held after the end");
        derivatives_agree(&trajectory);
    }

    #[test]
    fn the_cubic_meets_its_boundary_conditions() {
        let (start, end) = (JointState { q: START.q, qd: START.qd }, JointState { q: END.q, qd: END.qd });
        let trajectory = JointTrajectory::cubic(&start, &end, 0.8).unwrap();
        let (a, b) = (trajectory.sample(0.0), trajectory.sample(0.8));
        assert!(close(&a.q, &start.q) && close(&a.qd, &start.qd), "{a:?}");
        assert!(close(&b.q, &end.q) && close(&b.qd, &end.qd), "{b:?}");
        derivatives_agree(&trajectory);
    }

    /// The largest `|q̇ᵢ| / v̄ᵢ` and `|q̈ᵢ| / āᵢ` over a fine sampling.
    fn peak_ratios(trajectory: &JointTrajectory<f64, 3>, limits: &Limits<f64, 3>) -> (f64, f64) {
        let samples = 20_000;
        (0..=samples).fold((0.0f64, 0.0f64), |(v, a), k| {
            let r = trajectory.sample(trajectory.duration() * k as f64 / samples as f64);
            let ratio = |x: &SVector<f64, 3>, l: &[f64; 3]| (0..3).map(|i| x[i].abs() / l[i]).fold(0.0, f64::max);
            (v.max(ratio(&r.qd, limits.velocity())), a.max(ratio(&r.qdd, limits.acceleration())))
        })
    }

    #[test]
    fn rest_to_rest_motions_respect_the_limits_and_reach_one() {
        let (q0, q1) = ([0.0, 1.0, -0.5], [1.5, 0.2, 0.5]);
        // velocity-bound (slow joints) and acceleration-bound (slow accelerations) cases
        for limits in [Limits::new([0.5, 2.0, 2.0], [50.0; 3]), Limits::new([10.0; 3], [1.0, 3.0, 3.0])] {
            let limits = limits.unwrap();
            for trajectory in [
                JointTrajectory::quintic_rest_to_rest(q0, q1, &limits).unwrap(),
                JointTrajectory::cubic_rest_to_rest(q0, q1, &limits).unwrap(),
            ] {
                let (end, start) = (trajectory.sample(trajectory.duration()), trajectory.sample(0.0));
                assert!((end.q - SVector::from(q1)).norm() < 1e-12 && end.qd.norm() < 1e-12);
                assert!((start.q - SVector::from(q0)).norm() < 1e-12 && start.qd.norm() < 1e-12);
                let (v, a) = peak_ratios(&trajectory, &limits);
                assert!(v <= 1.0 + 1e-12 && a <= 1.0 + 1e-12, "over the limits: {v} {a}");
                assert!(v.max(a) > 1.0 - 1e-6, "not the shortest: peaks at {v}, {a} of the limits");
            }
        }
    }

    #[test]
    fn a_motion_of_zero_length_holds_still() {
        let limits = Limits::new([1.0; 3], [1.0; 3]).unwrap();
        let trajectory = JointTrajectory::quintic_rest_to_rest([0.2; 3], [0.2; 3], &limits).unwrap();
        assert_eq!(trajectory.duration(), 0.0);
        assert_eq!(trajectory.sample(1.0), JointReference::set_point([0.2; 3]));
    }

    #[test]
    fn bad_arguments_are_errors_with_messages() {
        let message = |e: Error| e.to_string();
        assert_eq!(
            message(JointTrajectory::quintic(&START, &END, 0.0).unwrap_err()),
            "duration is 0: it must be finite and > 0"
        );
        assert_eq!(
            message(Limits::new([1.0, -1.0], [1.0; 2]).unwrap_err()),
            "velocity limit[1] is -1: it must be finite and > 0"
        );
        let limits = Limits::new([1.0; 2], [1.0; 2]).unwrap();
        let nan = JointTrajectory::cubic_rest_to_rest([f64::NAN, 0.0], [0.0; 2], &limits).unwrap_err();
        assert_eq!(message(nan), "q0[0] is NaN: it must be finite");
    }
}
