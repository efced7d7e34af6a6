//! Closed-loop pose stabilisation of the unicycle, past Brockett's condition.
//!
//! No continuous time-invariant feedback `u(x)` makes a pose of the unicycle
//! asymptotically stable (see [`crate::mobile`]). Two ways out, both in the
//! goal's frame (`e = R(−θ_g) (p − p_g)`, heading error `φ = θ − θ_g`):
//!
//! - [`Polar`], discontinuous (Aicardi, Casalino, Bicchi and Balestrino 1995):
//!   in the polar coordinates `ρ = ‖e‖`, `β = atan2(−e_y, −e_x)` (the direction
//!   of the goal from the vehicle), `α = β − φ` (that direction seen from the
//!   vehicle), both wrapped to `(−π, π]`,
//!
//!   `v = k_ρ ρ cos α`,   `ω = k_α α + k_ρ (sin α cos α / α) (α + k_θ β)`
//!
//!   makes `V = ½ (ρ² + α² + k_θ β²)` decrease as `V̇ = −k_ρ ρ² cos² α − k_α α² ≤ 0`
//!   (`ρ̇ = −v cos α`, `α̇ = v sin α / ρ − ω`, `β̇ = v sin α / ρ`); `ρ`, `α` and
//!   `β` tend to zero. The law is smooth in `(ρ, α, β)` but not in the pose:
//!   at the goal itself every direction `β` is a different limit (`ω` jumps by
//!   `k_α π/2` between a point just beside the goal and one just behind it),
//!   and `β` and `α` jump across `±π` on the half-line ahead of the goal and
//!   where the vehicle faces away from it.
//! - [`TimeVarying`], smooth and time-varying (after Samson and Pomet): in the
//!   chained form `z = (φ, e_x cos φ + e_y sin φ, e_x sin φ − e_y cos φ)`,
//!   `ż₁ = w₁`, `ż₂ = w₂`, `ż₃ = z₂ w₁` (`ω = w₁`, `v = w₂ + z₃ w₁`),
//!
//!   `w₁ = −k₁ z₁ + k_t z₃ sin Ωt`,   `w₂ = −k₂ w₁ z₃ − k₃ z₂`
//!
//!   makes `W = ½ (k₂ z₃² + z₂²)` decrease as `Ẇ = −k₃ z₂²`; where `z₂ ≡ 0`
//!   stays, `z₃` must be 0 (else `w₁ ≡ 0` asks `k_t z₃ sin Ωt` to be constant),
//!   so by LaSalle's principle for periodic systems `z → 0`. Smooth feedback
//!   converges only polynomially on a driftless system (about `t^{−1/2}` here),
//!   not exponentially.
//!
//! Both give the unicycle's `(v, ω)` ([`Stabiliser::twist`]) and a differential
//! drive's wheel speeds through its twist map ([`Stabiliser::wheel_speeds`]).

use super::{chained, positive, DiffDrive, Error};
use crate::rotation::wrap_angle as wrap;
use nalgebra::{convert, RealField, Vector2, Vector3};

/// A pose-stabilising feedback `u(t, x)` for the unicycle.
pub trait Stabiliser {
    /// The goal pose `(x_g, y_g, θ_g)`.
    fn goal(&self) -> Vector3<f64>;

    /// The unicycle inputs `(v, ω)` at time `t` and `pose`.
    fn twist<T: RealField + Copy>(&self, t: T, pose: &Vector3<T>) -> Vector2<T>;

    /// A differential drive's wheel speeds `(ω_R, ω_L)` for [`Stabiliser::twist`].
    fn wheel_speeds<T: RealField + Copy>(&self, drive: &DiffDrive, t: T, pose: &Vector3<T>) -> Vector2<T> {
        drive.wheel_speeds(&self.twist(t, pose))
    }

    /// The pose in the goal's frame: `(e_x, e_y, θ − θ_g)`, `e = R(−θ_g) (p − p_g)`, the heading not wrapped.
    fn error<T: RealField + Copy>(&self, pose: &Vector3<T>) -> Vector3<T> {
        let goal = self.goal().map(convert::<f64, T>);
        let (s, c) = goal[2].sin_cos();
        let (dx, dy) = (pose[0] - goal[0], pose[1] - goal[1]);
        Vector3::new(c * dx + s * dy, c * dy - s * dx, pose[2] - goal[2])
    }
}

/// The twist scaled by the largest factor in `(0, 1]` that keeps `|v| ≤ limits₀`,
/// `|ω| ≤ limits₁` (both positive): the direction of `(v, ω)` is kept, so for a time-invariant law
/// the paths are too (only time runs slower) and `V̇` keeps its sign.
pub fn saturate<T: RealField + Copy>(twist: &Vector2<T>, limits: &Vector2<T>) -> Vector2<T> {
    let excess = (twist[0].abs() / limits[0]).max(twist[1].abs() / limits[1]);
    if excess > T::one() {
        twist / excess
    } else {
        *twist
    }
}

/// `Err` unless each gain is finite and positive.
fn checked<const N: usize>(named: [(&'static str, f64); N]) -> Result<[f64; N], Error> {
    let mut values = [0.0; N];
    for (value, (name, gain)) in values.iter_mut().zip(named) {
        *value = positive(name, gain)?;
    }
    Ok(values)
}

/// The gains of [`Polar`], each positive: `k_ρ` (1/s), `k_α` (1/s), `k_θ`
/// (dimensionless); and the arrival radius (m, `≥ 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolarGains {
    /// `k_ρ`, the approach rate: `v = k_ρ ρ cos α`.
    pub k_rho: f64,
    /// `k_α`, the rate at which the vehicle turns to face the goal.
    pub k_alpha: f64,
    /// `k_θ`, the weight of the approach direction `β` in `V`.
    pub k_theta: f64,
    /// Within this distance of the goal (`ρ ≤ r`) the vehicle stops and turns on
    /// the spot to the goal's heading (`v = 0`, `β = 0`). `β` is the direction of
    /// `e` rounded to the pose's precision, noise once `ρ` nears `ε ‖p‖`
    /// (`1e-12` m, say): without the radius the heading wanders by `1e-4` rad there.
    pub arrival: f64,
}

impl Default for PolarGains {
    /// `k_ρ = 1`, `k_α = 3`, `k_θ = 2.25`: near the goal `(α, β)` obey
    /// `s² + k_α s + k_ρ² k_θ = 0`, here a double root at `−1.5` (and `ρ` decays at
    /// `k_ρ`); arrival within `1e-9` m.
    fn default() -> Self {
        PolarGains { k_rho: 1.0, k_alpha: 3.0, k_theta: 2.25, arrival: 1e-9 }
    }
}

/// The discontinuous polar-coordinate stabiliser (module equations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polar {
    goal: Vector3<f64>,
    gains: PolarGains,
}

impl Polar {
    /// The stabiliser of `goal`; `Err` for a non-finite goal, a gain not finite and
    /// positive or an arrival radius not finite and `≥ 0`.
    ///
    /// ```
    /// use articulate_runtime::affine::rk4_step;
    /// use articulate_runtime::mobile::stabilise::{Polar, PolarGains, Stabiliser};
    /// use articulate_runtime::mobile::Unicycle;
    /// use nalgebra::Vector3;
    /// let goal = Vector3::new(1.0, 2.0, 0.5);
    /// let law = Polar::new(goal, PolarGains::default())?;
    /// let mut pose = Vector3::new(0.0, 0.0, 3.0); // facing away from the goal
    /// for _ in 0..2000 {
    ///     pose = rk4_step(&Unicycle, 0.0, &pose, 0.01, |t, x| law.twist(t, x));
    /// }
    /// assert!((pose - goal).norm() < 1e-6);
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn new(goal: Vector3<f64>, gains: PolarGains) -> Result<Self, Error> {
        super::finite("goal pose", &goal)?;
        let [k_rho, k_alpha, k_theta] =
            checked([("k_rho", gains.k_rho), ("k_alpha", gains.k_alpha), ("k_theta", gains.k_theta)])?;
        let arrival = gains.arrival;
        if !(arrival.is_finite() && arrival >= 0.0) {
            return Err(Error::Parameter { name: "arrival radius", value: arrival, expected: "finite and ≥ 0" });
        }
        Ok(Polar { goal, gains: PolarGains { k_rho, k_alpha, k_theta, arrival } })
    }

    /// The gains.
    pub fn gains(&self) -> PolarGains {
        self.gains
    }

    /// `(ρ, α, β)` of `pose`; within the arrival radius (at the goal's position
    /// `ρ = 0` among others) `β = 0`, the goal's heading, and `α = −φ`.
    pub fn coordinates<T: RealField + Copy>(&self, pose: &Vector3<T>) -> Vector3<T> {
        let e = self.error(pose);
        let rho = e.xy().norm();
        let beta = if self.arrived(rho) { T::zero() } else { wrap((-e[1]).atan2(-e[0])) };
        Vector3::new(rho, wrap(beta - e[2]), beta)
    }

    fn arrived<T: RealField + Copy>(&self, rho: T) -> bool {
        rho <= convert(self.gains.arrival)
    }

    /// The Lyapunov function `V = ½ (ρ² + α² + k_θ β²)`.
    pub fn lyapunov<T: RealField + Copy>(&self, pose: &Vector3<T>) -> T {
        let c = self.coordinates(pose);
        let k_theta: T = convert(self.gains.k_theta);
        (c[0] * c[0] + c[1] * c[1] + k_theta * c[2] * c[2]) * convert(0.5)
    }
}

impl Stabiliser for Polar {
    fn goal(&self) -> Vector3<f64> {
        self.goal
    }

    /// `v = k_ρ ρ cos α` (`0` within the arrival radius), `ω = k_α α + k_ρ (sin α cos α / α) (α + k_θ β)`,
    /// with `sin α / α = 1` at `α = 0`; time-invariant.
    fn twist<T: RealField + Copy>(&self, _t: T, pose: &Vector3<T>) -> Vector2<T> {
        let [rho, alpha, beta] = self.coordinates(pose).into();
        let (k_rho, k_alpha, k_theta): (T, T, T) =
            (convert(self.gains.k_rho), convert(self.gains.k_alpha), convert(self.gains.k_theta));
        let (s, c) = alpha.sin_cos();
        let sinc = if alpha == T::zero() { T::one() } else { s / alpha };
        let v = if self.arrived(rho) { T::zero() } else { k_rho * rho * c };
        Vector2::new(v, k_alpha * alpha + k_rho * sinc * c * (alpha + k_theta * beta))
    }
}

/// The gains of [`TimeVarying`], each positive: `k₁` (1/s), `k₂` (1/rad), `k₃` (1/s),
/// `k_t` (rad/(m s)) and the frequency `Ω` (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeVaryingGains {
    /// `k₁`, the heading's decay rate.
    pub k1: f64,
    /// `k₂`, the weight of `z₃` in `W`.
    pub k2: f64,
    /// `k₃`, the damping of `z₂`.
    pub k3: f64,
    /// `k_t`, the amplitude of the excitation `k_t z₃ sin Ωt`.
    pub k_t: f64,
    /// `Ω`, its frequency.
    pub frequency: f64,
}

impl Default for TimeVaryingGains {
    /// `k₁ = k₂ = k₃ = 1` (then `v = −k₃ z₂`), `k_t = 4`, `Ω = 1`.
    fn default() -> Self {
        TimeVaryingGains { k1: 1.0, k2: 1.0, k3: 1.0, k_t: 4.0, frequency: 1.0 }
    }
}

/// The smooth time-varying stabiliser (module equations). It is continuous in
/// `(t, x, y, θ)` with `θ` real: the heading error `θ − θ_g` is not wrapped
/// (wrapping would jump at `±π`), so the vehicle unwinds every turn it is given;
/// start it within `π` of the goal's heading to turn the shorter way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeVarying {
    goal: Vector3<f64>,
    gains: TimeVaryingGains,
}

impl TimeVarying {
    /// The stabiliser of `goal`; `Err` for a non-finite goal or a gain not finite and positive.
    ///
    /// ```
    /// use articulate_runtime::affine::rk4_step;
    /// use articulate_runtime::mobile::stabilise::{Stabiliser, TimeVarying, TimeVaryingGains};
    /// use articulate_runtime::mobile::Unicycle;
    /// use nalgebra::Vector3;
    /// let law = TimeVarying::new(Vector3::zeros(), TimeVaryingGains::default())?;
    /// let (mut pose, dt) = (Vector3::new(0.0, 1.0, 0.0), 0.01); // one metre sideways
    /// for k in 0..6000 {
    ///     pose = rk4_step(&Unicycle, k as f64 * dt, &pose, dt, |t, x| law.twist(t, x));
    /// }
    /// assert!(pose.xy().norm() < 0.07 && pose.z.abs() < 0.09); // slow: 6.3 cm and 0.08 rad left after 60 s
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn new(goal: Vector3<f64>, gains: TimeVaryingGains) -> Result<Self, Error> {
        super::finite("goal pose", &goal)?;
        let [k1, k2, k3, k_t, frequency] = checked([
            ("k1", gains.k1),
            ("k2", gains.k2),
            ("k3", gains.k3),
            ("k_t", gains.k_t),
            ("frequency", gains.frequency),
        ])?;
        Ok(TimeVarying { goal, gains: TimeVaryingGains { k1, k2, k3, k_t, frequency } })
    }

    /// The gains.
    pub fn gains(&self) -> TimeVaryingGains {
        self.gains
    }

    /// The chained coordinates `z` of `pose` relative to the goal.
    pub fn coordinates<T: RealField + Copy>(&self, pose: &Vector3<T>) -> Vector3<T> {
        chained(&self.error(pose))
    }

    /// `W = ½ (k₂ z₃² + z₂²)`, non-increasing along the closed loop.
    pub fn lyapunov<T: RealField + Copy>(&self, pose: &Vector3<T>) -> T {
        let z = self.coordinates(pose);
        let k2: T = convert(self.gains.k2);
        (k2 * z[2] * z[2] + z[1] * z[1]) * convert(0.5)
    }
}

impl Stabiliser for TimeVarying {
    fn goal(&self) -> Vector3<f64> {
        self.goal
    }

    /// `ω = w₁ = −k₁ z₁ + k_t z₃ sin Ωt`, `v = w₂ + z₃ w₁` with `w₂ = −k₂ w₁ z₃ − k₃ z₂`.
    fn twist<T: RealField + Copy>(&self, t: T, pose: &Vector3<T>) -> Vector2<T> {
        let z = self.coordinates(pose);
        let g = self.gains;
        let (k1, k2, k3, k_t, frequency): (T, T, T, T, T) =
            (convert(g.k1), convert(g.k2), convert(g.k3), convert(g.k_t), convert(g.frequency));
        let w1 = -k1 * z[0] + k_t * z[2] * (frequency * t).sin();
        let w2 = -k2 * w1 * z[2] - k3 * z[1];
        Vector2::new(w2 + z[2] * w1, w1)
    }
}

#[cfg(test)]
mod tests;
