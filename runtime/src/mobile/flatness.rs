//! Differential flatness of the unicycle, flatness-based tracking and the
//! look-ahead (offset) point.
//!
//! The position `p = (x, y)` is a flat output: along a flat trajectory with
//! speed `|ṗ| ≠ 0` the state and inputs follow algebraically,
//!
//! `θ = atan2(ẏ, ẋ)`, `v = ±√(ẋ² + ẏ²)`, `ω = (ẋ ÿ − ẏ ẍ) / (ẋ² + ẏ²)`,
//! `v̇ = ±(ẋ ẍ + ẏ ÿ) / √(ẋ² + ẏ²)`
//!
//! (`+` driving forwards, `−` reversing, `θ = atan2(−ẏ, −ẋ)` then). Where the
//! speed vanishes the heading is undefined: [`unicycle_from_flat`] returns
//! [`Error::ZeroSpeed`]. [`FlatTrajectory`] plans `p(t)` through waypoints;
//! [`FlatTracker`] tracks it; [`OffsetPoint`] linearises the unicycle exactly
//! through a point ahead of the axle.

#[cfg(feature = "std")]
mod trajectory;
#[cfg(feature = "std")]
pub use trajectory::{BoundaryPose, FlatTrajectory};

use super::{positive, to_f64, Error};
use crate::affine::ControlAffine;
use nalgebra::{convert, Matrix4x2, RealField, Vector2, Vector3, Vector4};

/// The smallest flat-output speed (m/s) the algebraic maps accept.
pub const MIN_SPEED: f64 = 1e-9;

/// The sense of motion along a flat trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// `v > 0`, heading along `ṗ`.
    Forward,
    /// `v < 0`, heading against `ṗ`.
    Reverse,
}

/// The flat output and its first two time derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatPoint<T: RealField + Copy> {
    /// `p = (x, y)`.
    pub position: Vector2<T>,
    /// `ṗ`.
    pub velocity: Vector2<T>,
    /// `p̈`.
    pub acceleration: Vector2<T>,
}

/// State and inputs of the unicycle along a flat trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnicycleReference<T: RealField + Copy> {
    /// `(x, y, θ)`.
    pub pose: Vector3<T>,
    /// The forward speed `v`.
    pub speed: T,
    /// The turn rate `ω`.
    pub turn_rate: T,
    /// `v̇`, the input of the dynamic extension ([`ExtendedUnicycle`]).
    pub acceleration: T,
}

/// Pose, speed, turn rate and acceleration from the flat output (module equations);
/// `Err` where `|ṗ| < MIN_SPEED`.
///
/// ```
/// use articulate_runtime::mobile::flatness::{unicycle_from_flat, Direction, FlatPoint};
/// use nalgebra::Vector2;
/// // on the unit circle at 1 rad/s: speed 1, turn rate 1, heading tangent
/// let flat = FlatPoint { position: Vector2::new(1.0, 0.0), velocity: Vector2::new(0.0, 1.0),
///                        acceleration: Vector2::new(-1.0, 0.0) };
/// let r = unicycle_from_flat(&flat, Direction::Forward)?;
/// assert!((r.pose[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert_eq!((r.speed, r.turn_rate, r.acceleration), (1.0, 1.0, 0.0));
/// # Ok::<(), articulate_runtime::mobile::Error>(())
/// ```
pub fn unicycle_from_flat<T: RealField + Copy>(
    flat: &FlatPoint<T>,
    direction: Direction,
) -> Result<UnicycleReference<T>, Error> {
    let (d, a) = (flat.velocity, flat.acceleration);
    let speed = d.norm();
    if to_f64(speed).is_nan() || to_f64(speed) < MIN_SPEED {
        return Err(Error::ZeroSpeed { speed: to_f64(speed), threshold: MIN_SPEED });
    }
    let sign: T = convert(if direction == Direction::Forward { 1.0 } else { -1.0 });
    let heading = (d[1] * sign).atan2(d[0] * sign);
    Ok(UnicycleReference {
        pose: Vector3::new(flat.position[0], flat.position[1], heading),
        speed: sign * speed,
        turn_rate: (d[0] * a[1] - d[1] * a[0]) / (speed * speed),
        acceleration: sign * d.dot(&a) / speed,
    })
}

/// The unicycle with the speed as a state (dynamic extension): state
/// `(x, y, θ, v)`, inputs `(a, ω)`, `v̇ = a`. Drift `f = (v cos θ, v sin θ, 0, 0)`,
/// `g₁ = (0, 0, 0, 1)`, `g₂ = (0, 0, 1, 0)`. Its flat output has relative degree
/// two in both inputs, with decoupling matrix `[[cos θ, −v sin θ], [sin θ, v cos θ]]`
/// (invertible for `v ≠ 0`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ExtendedUnicycle;

impl ControlAffine<4, 2> for ExtendedUnicycle {
    fn drift<T: RealField + Copy>(&self, x: &Vector4<T>) -> Vector4<T> {
        let (s, c) = x[2].sin_cos();
        Vector4::new(x[3] * c, x[3] * s, T::zero(), T::zero())
    }

    fn input_matrix<T: RealField + Copy>(&self, _x: &Vector4<T>) -> Matrix4x2<T> {
        let (zero, one) = (T::zero(), T::one());
        Matrix4x2::new(zero, zero, zero, zero, zero, one, one, zero)
    }
}

/// Flatness-based tracking for [`ExtendedUnicycle`]: feedforward `p̈_d` plus
/// PD feedback on the flat output,
///
/// `μ = p̈_d + k_d (ṗ_d − ṗ) + k_p (p_d − p)`, `ṗ = v (cos θ, sin θ)`,
///
/// then the inputs that make `p̈ = μ`:
/// `a = μₓ cos θ + μ_y sin θ`, `ω = (μ_y cos θ − μₓ sin θ) / v`.
/// The error obeys `ë + k_d ė + k_p e = 0`: it decays exponentially
/// (critically damped for `k_d² = 4 k_p`) as long as `v` stays away from zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatTracker {
    kp: f64,
    kd: f64,
    min_speed: f64,
}

impl FlatTracker {
    /// Gains `k_p, k_d > 0`; `min_speed > 0` is the smallest `|v|` at which the
    /// decoupling matrix is inverted.
    pub fn new(kp: f64, kd: f64, min_speed: f64) -> Result<Self, Error> {
        Ok(FlatTracker {
            kp: positive("kp", kp)?,
            kd: positive("kd", kd)?,
            min_speed: positive("min speed", min_speed)?,
        })
    }

    /// The inputs `(a, ω)` at state `(x, y, θ, v)` tracking `reference`;
    /// `Err` where `|v| < min_speed`.
    pub fn control<T: RealField + Copy>(&self, x: &Vector4<T>, reference: &FlatPoint<T>) -> Result<Vector2<T>, Error> {
        let v = x[3];
        if to_f64(v).is_nan() || to_f64(v.abs()) < self.min_speed {
            return Err(Error::ZeroSpeed { speed: to_f64(v), threshold: self.min_speed });
        }
        let (s, c) = x[2].sin_cos();
        let position = Vector2::new(x[0], x[1]);
        let velocity = Vector2::new(c, s) * v;
        let (kp, kd): (T, T) = (convert(self.kp), convert(self.kd));
        let mu = reference.acceleration + (reference.velocity - velocity) * kd + (reference.position - position) * kp;
        Ok(Vector2::new(mu[0] * c + mu[1] * s, (mu[1] * c - mu[0] * s) / v))
    }
}

/// The point `p = (x + d cos θ, y + d sin θ)` a distance `d ≠ 0` ahead of the
/// unicycle's axle. Its velocity `ṗ = [[cos θ, −d sin θ], [sin θ, d cos θ]] (v, ω)`
/// has an invertible map (determinant `d`), so any commanded `ṗ` is followed
/// exactly: `v = ṗₓ cos θ + ṗ_y sin θ`, `ω = (ṗ_y cos θ − ṗₓ sin θ) / d`.
/// The heading is the remaining (zero) dynamics, not controlled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OffsetPoint {
    distance: f64,
}

impl OffsetPoint {
    /// The point `distance` ahead (behind if negative); `Err` for zero or non-finite.
    pub fn new(distance: f64) -> Result<Self, Error> {
        if distance.is_finite() && distance != 0.0 {
            Ok(OffsetPoint { distance })
        } else {
            Err(Error::Parameter { name: "offset distance", value: distance, expected: "finite and non-zero" })
        }
    }

    /// The point's position at `pose`.
    pub fn position<T: RealField + Copy>(&self, pose: &Vector3<T>) -> Vector2<T> {
        let (s, c) = pose[2].sin_cos();
        let d: T = convert(self.distance);
        Vector2::new(pose[0] + d * c, pose[1] + d * s)
    }

    /// The unicycle inputs `(v, ω)` that move the point at `velocity`.
    pub fn inputs<T: RealField + Copy>(&self, pose: &Vector3<T>, velocity: &Vector2<T>) -> Vector2<T> {
        let (s, c) = pose[2].sin_cos();
        let d: T = convert(self.distance);
        Vector2::new(velocity[0] * c + velocity[1] * s, (velocity[1] * c - velocity[0] * s) / d)
    }

    /// Tracking of a point trajectory: the inputs for `ṗ = ṗ_d + k (p_d − p)`, so
    /// the error decays as `e^{−k t}`.
    pub fn track<T: RealField + Copy>(
        &self,
        pose: &Vector3<T>,
        target: &Vector2<T>,
        velocity: &Vector2<T>,
        gain: T,
    ) -> Vector2<T> {
        self.inputs(pose, &(velocity + (target - self.position(pose)) * gain))
    }
}
