//! Open-loop steering of non-holonomic vehicles to a pose.
//!
//! Brockett's condition rules out continuous time-invariant feedback that
//! stabilises a pose of these vehicles (see [`crate::mobile`]), so steering
//! is open-loop: piecewise-constant motion primitives (discontinuous in
//! time), sinusoids in chained form (smooth and time-varying), and the
//! parallel park, a sequence of arcs; [`Manoeuvre::lie_bracket`] moves along a
//! bracket. Closed-loop stabilisation of a pose is in [`super::stabilise`].

use super::{positive, Bicycle, Error, Unicycle};
use crate::affine::{rk4_step, ControlAffine};
use crate::rotation::wrap_angle as wrap;
use core::f64::consts::PI;
use nalgebra::{SVector, Vector2, Vector3};

/// The most steps a simulation here takes (10⁷: 240 MB of unicycle states); a
/// step or step count asking for more is an `Err`, not an allocation that fails.
pub const MAX_STEPS: usize = 10_000_000;

/// The step count `steps` if it is at most [`MAX_STEPS`]; else `Err` naming `name = value`.
fn capped(steps: f64, name: &'static str, value: f64) -> Result<usize, Error> {
    match steps <= MAX_STEPS as f64 {
        true => Ok(steps as usize),
        false => Err(Error::Parameter { name, value, expected: "within MAX_STEPS = 10⁷ steps in all" }),
    }
}

/// An input held constant for a duration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// The input: `(v, ω)` for a unicycle, `(v, u_φ)` for a bicycle.
    pub input: Vector2<f64>,
    /// How long (s), positive.
    pub duration: f64,
}

/// A sequence of constant-input segments, from `t = 0`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Manoeuvre {
    /// The segments in order.
    pub segments: Vec<Segment>,
}

impl Manoeuvre {
    fn push(&mut self, input: Vector2<f64>, duration: f64) {
        if duration > 0.0 {
            self.segments.push(Segment { input, duration });
        }
    }

    /// The Lie bracket as a manoeuvre: the inputs `(1, 0)`, `(0, 1)`, `(−1, 0)`,
    /// `(0, −1)` for `ε` each, flowing along `g₁, g₂, −g₁, −g₂`. The net motion is
    /// `ε² [g₁, g₂](x₀) + O(ε³)`, the bracket with [`crate::affine::lie`]'s sign
    /// (for the unicycle, `(sin θ, −cos θ, 0)`: sideways to the right). `Err`
    /// unless `ε` is finite and positive.
    ///
    /// ```
    /// use articulate_runtime::mobile::{steering::Manoeuvre, Unicycle};
    /// use nalgebra::Vector3;
    /// let end = *Manoeuvre::lie_bracket(0.01)?.simulate(&Unicycle, &Vector3::zeros(), 1e-3)?.last().unwrap();
    /// assert!((end / 1e-4 - Vector3::new(0.0, -1.0, 0.0)).norm() < 0.01); // ε² [g₁, g₂] = ε² (0, −1, 0)
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn lie_bracket(epsilon: f64) -> Result<Self, Error> {
        positive("epsilon", epsilon)?;
        let inputs = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        let segments = inputs.map(|(a, b)| Segment { input: Vector2::new(a, b), duration: epsilon });
        Ok(Manoeuvre { segments: segments.to_vec() })
    }

    /// The total duration.
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.duration).sum()
    }

    /// The states from `x0` through every segment by RK4, each segment cut into
    /// equal steps no longer than `max_step` (so no step straddles a switch);
    /// the first entry is `x0`, the last the end state. `Err` for a non-finite `x0`
    /// or segment input, a duration or `max_step` not finite and positive, or more
    /// than [`MAX_STEPS`] steps in all.
    pub fn simulate<S, const NX: usize>(
        &self,
        system: &S,
        x0: &SVector<f64, NX>,
        max_step: f64,
    ) -> Result<Vec<SVector<f64, NX>>, Error>
    where
        S: ControlAffine<NX, 2>,
    {
        positive("max step", max_step)?;
        super::finite("start state", x0)?;
        for segment in &self.segments {
            positive("segment duration", segment.duration)?;
            super::finite("segment input", &segment.input)?;
        }
        let steps = |segment: &Segment| (segment.duration / max_step).ceil().max(1.0);
        let total = capped(self.segments.iter().map(steps).sum(), "max step", max_step)?;
        let mut states = Vec::with_capacity(total + 1);
        states.push(*x0);
        for segment in &self.segments {
            let steps = steps(segment) as usize;
            let dt = segment.duration / steps as f64;
            for _ in 0..steps {
                let x = states[states.len() - 1];
                states.push(rk4_step(system, 0.0, &x, dt, |_, _| segment.input));
            }
        }
        Ok(states)
    }
}

/// Rotate on the spot towards the goal, drive straight to it, rotate to the
/// goal heading (each turn the shorter way), at `max_speed` and `max_turn_rate`.
///
/// ```
/// use articulate_runtime::mobile::{steering::rotate_drive_rotate, Unicycle};
/// use nalgebra::Vector3;
/// let (start, goal) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 3.0));
/// let plan = rotate_drive_rotate(&start, &goal, 0.5, 1.0)?;
/// let end = *plan.simulate(&Unicycle, &start, 0.01)?.last().unwrap();
/// assert!((end - goal).norm() < 1e-12);
/// # Ok::<(), articulate_runtime::mobile::Error>(())
/// ```
pub fn rotate_drive_rotate(
    start: &Vector3<f64>,
    goal: &Vector3<f64>,
    max_speed: f64,
    max_turn_rate: f64,
) -> Result<Manoeuvre, Error> {
    super::finite("start pose", start)?;
    super::finite("goal pose", goal)?;
    positive("max speed", max_speed)?;
    positive("max turn rate", max_turn_rate)?;
    let offset = goal.xy() - start.xy();
    let distance = offset.norm();
    let mut plan = Manoeuvre::default();
    let turn = |plan: &mut Manoeuvre, angle: f64| {
        plan.push(Vector2::new(0.0, max_turn_rate * angle.signum()), angle.abs() / max_turn_rate)
    };
    let mut heading = start[2];
    if distance > 0.0 {
        let course = offset[1].atan2(offset[0]);
        turn(&mut plan, wrap(course - heading));
        plan.push(Vector2::new(max_speed, 0.0), distance / max_speed);
        heading = course;
    }
    turn(&mut plan, wrap(goal[2] - heading));
    Ok(plan)
}

/// Chained-form coordinates of a unicycle pose: `z = (θ, x cos θ + y sin θ, x sin θ − y cos θ)`,
/// in which `ż₁ = w₁`, `ż₂ = w₂`, `ż₃ = z₂ w₁` with `ω = w₁`, `v = w₂ + z₃ w₁`.
pub fn to_chained(pose: &Vector3<f64>) -> Vector3<f64> {
    super::chained(pose)
}

/// The pose of chained coordinates `z` (inverse of [`to_chained`]).
pub fn from_chained(z: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = z[0].sin_cos();
    Vector3::new(z[1] * c + z[2] * s, z[1] * s - z[2] * c, z[0])
}

/// Murray–Sastry sinusoidal steering of the unicycle through its chained
/// form, in two phases:
///
/// 1. for `T₁`, constant `w = ((z₁* − z₁)/T₁, (z₂* − z₂)/T₁)` brings `z₁, z₂`
///    to the goal's (`z₃` drifts);
/// 2. for `T₂ = 2π/Ω`, `w₁ = a sin Ωt`, `w₂ = b cos Ωt` returns `z₁, z₂` and
///    moves `z₃` by `π a b / Ω²`, chosen `= z₃* − z₃` with `|a| = |b|`.
///
/// The inputs are open-loop in time: `v = w₂ + z₃(t) w₁` uses the planned
/// `z₃(t)` (closed form). The goal heading is reached as the start heading
/// plus the wrapped difference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinusoidalSteering {
    start: Vector3<f64>,
    drive: Vector2<f64>,
    approach: f64,
    amplitudes: Vector2<f64>,
    frequency: f64,
}

impl SinusoidalSteering {
    /// The plan from `start` to `goal` with phase durations `approach` (`T₁`) and `sinusoid` (`T₂`).
    ///
    /// ```
    /// use articulate_runtime::mobile::steering::SinusoidalSteering;
    /// use nalgebra::Vector3;
    /// let (start, goal) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0)); // one metre sideways
    /// let plan = SinusoidalSteering::new(&start, &goal, 1.0, 4.0)?;
    /// assert!((plan.pose(plan.duration()) - goal).norm() < 1e-12);
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn new(start: &Vector3<f64>, goal: &Vector3<f64>, approach: f64, sinusoid: f64) -> Result<Self, Error> {
        super::finite("start pose", start)?;
        super::finite("goal pose", goal)?;
        positive("approach duration", approach)?;
        positive("sinusoid duration", sinusoid)?;
        let mut target = *goal;
        target[2] = start[2] + wrap(goal[2] - start[2]);
        let (z0, zf) = (to_chained(start), to_chained(&target));
        let drive = Vector2::new(zf[0] - z0[0], zf[1] - z0[1]) / approach;
        let mut plan = SinusoidalSteering {
            start: z0,
            drive,
            approach,
            amplitudes: Vector2::zeros(),
            frequency: 2.0 * PI / sinusoid,
        };
        let shift = zf[2] - plan.chained(approach)[2];
        let amplitude = (shift.abs() * plan.frequency * plan.frequency / PI).sqrt();
        plan.amplitudes = Vector2::new(amplitude, amplitude * shift.signum());
        Ok(plan)
    }

    /// `T₁ + T₂`.
    pub fn duration(&self) -> f64 {
        self.approach + 2.0 * PI / self.frequency
    }

    /// The chained inputs `(w₁, w₂)` at `t` (zero after the end).
    pub fn chained_inputs(&self, t: f64) -> Vector2<f64> {
        if t < self.approach {
            self.drive
        } else if t <= self.duration() {
            self.sinusoid(t)
        } else {
            Vector2::zeros()
        }
    }

    fn sinusoid(&self, t: f64) -> Vector2<f64> {
        let (s, c) = (self.frequency * (t - self.approach)).sin_cos();
        Vector2::new(self.amplitudes[0] * s, self.amplitudes[1] * c)
    }

    /// The planned chained state `z(t)` (closed form; constant after the end):
    /// `zt` at the end of the approach (or at `t` during it), then the sinusoids' effect.
    pub fn chained(&self, t: f64) -> Vector3<f64> {
        let z0 = self.start;
        let tau = t.clamp(0.0, self.approach);
        let (w1, w2) = (self.drive[0], self.drive[1]);
        let zt = Vector3::new(z0[0] + w1 * tau, z0[1] + w2 * tau, z0[2] + w1 * (z0[1] * tau + w2 * tau * tau / 2.0));
        let tau = (t - self.approach).clamp(0.0, 2.0 * PI / self.frequency);
        let (a, b, f) = (self.amplitudes[0], self.amplitudes[1], self.frequency);
        let (s, c) = (f * tau).sin_cos();
        Vector3::new(
            zt[0] + a / f * (1.0 - c),
            zt[1] + b / f * s,
            zt[2] + zt[1] * a / f * (1.0 - c) + a * b / f * (tau / 2.0 - (2.0 * f * tau).sin() / (4.0 * f)),
        )
    }

    /// The planned pose at `t`.
    pub fn pose(&self, t: f64) -> Vector3<f64> {
        from_chained(&self.chained(t))
    }

    fn run_phase(
        &self,
        states: &mut Vec<Vector3<f64>>,
        begin: f64,
        length: f64,
        steps: usize,
        chained_input: impl Fn(f64) -> Vector2<f64>,
    ) {
        let dt = length / steps as f64;
        for k in 0..steps {
            let x = states[states.len() - 1];
            let t = begin + k as f64 * dt;
            states.push(rk4_step(&Unicycle, t, &x, dt, |t, _| self.unicycle_input(t, chained_input(t))));
        }
    }

    /// The unicycle inputs `(v, ω) = (w₂ + z₃(t) w₁, w₁)` at `t`.
    pub fn input(&self, t: f64) -> Vector2<f64> {
        self.unicycle_input(t, self.chained_inputs(t))
    }

    fn unicycle_input(&self, t: f64, w: Vector2<f64>) -> Vector2<f64> {
        Vector2::new(w[1] + self.chained(t)[2] * w[0], w[0])
    }

    /// The unicycle's states by RK4 from the plan's start, `steps` equal steps
    /// in each phase (the inputs jump between phases, so no step straddles the switch);
    /// `Err` for no steps or more than [`MAX_STEPS`] in all.
    pub fn simulate(&self, steps: usize) -> Result<Vec<Vector3<f64>>, Error> {
        if steps == 0 {
            return Err(Error::Parameter { name: "steps", value: 0.0, expected: "at least 1" });
        }
        let total = capped(2.0 * steps as f64, "steps", steps as f64)?;
        let mut states = Vec::with_capacity(total + 1);
        states.push(self.pose(0.0));
        self.run_phase(&mut states, 0.0, self.approach, steps, |_| self.drive);
        self.run_phase(&mut states, self.approach, 2.0 * PI / self.frequency, steps, |t| self.sinusoid(t));
        Ok(states)
    }
}

impl Bicycle {
    /// A parallel park moving the car `offset` metres sideways (positive to its
    /// left) with the same heading and the same position along it: drive
    /// forward `2R sin α`, then reverse along two arcs of radius `R = L / tan φ_max`
    /// and angle `α` with opposite steering, `2R (1 − cos α) = |offset|`. The
    /// steering turns at `steering_rate` while the car stands; it drives at `speed`.
    /// One manoeuvre moves at most `2R` (`α = π/2`): beyond that, `Err`.
    ///
    /// ```
    /// use articulate_runtime::mobile::Bicycle;
    /// use nalgebra::Vector4;
    /// let car = Bicycle::new(2.5, 0.6)?;
    /// let park = car.parallel_park(2.0, 1.0, 0.5)?;
    /// let end = *park.simulate(&car, &Vector4::zeros(), 1e-3)?.last().unwrap();
    /// assert!((end - Vector4::new(0.0, 2.0, 0.0, 0.0)).norm() < 1e-6);
    /// # Ok::<(), articulate_runtime::mobile::Error>(())
    /// ```
    pub fn parallel_park(&self, offset: f64, speed: f64, steering_rate: f64) -> Result<Manoeuvre, Error> {
        positive("speed", speed)?;
        positive("steering rate", steering_rate)?;
        let radius = self.min_turning_radius();
        if !offset.is_finite() || offset.abs() > 2.0 * radius {
            return Err(Error::Unreachable {
                what: "a parallel park sideways",
                requested: offset,
                limit: 2.0 * radius,
            });
        }
        let mut park = Manoeuvre::default();
        if offset == 0.0 {
            return Ok(park);
        }
        let angle = (1.0 - offset.abs() / (2.0 * radius)).acos();
        let steer = self.max_steering() * offset.signum();
        let (arc, turn) = (radius * angle / speed, steer.abs() / steering_rate);
        park.push(Vector2::new(speed, 0.0), 2.0 * radius * angle.sin() / speed);
        park.push(Vector2::new(0.0, steering_rate * steer.signum()), turn);
        park.push(Vector2::new(-speed, 0.0), arc);
        park.push(Vector2::new(0.0, -steering_rate * steer.signum()), 2.0 * turn);
        park.push(Vector2::new(-speed, 0.0), arc);
        park.push(Vector2::new(0.0, steering_rate * steer.signum()), turn);
        Ok(park)
    }
}
