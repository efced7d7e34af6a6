//! Trajectory planning in flat space: a C² cubic spline `p(t)` through
//! waypoints, clamped to the boundary poses and speeds.

use super::{unicycle_from_flat, Direction, FlatPoint, UnicycleReference};
use crate::mobile::{finite, Error};
use nalgebra::{DMatrix, Vector2, Vector3};

/// A pose `(x, y, θ)` with the speed `v` there (non-zero; negative when reversing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPose {
    /// `(x, y, θ)`.
    pub pose: Vector3<f64>,
    /// `v`; the flat output's velocity there is `v (cos θ, sin θ)`.
    pub speed: f64,
}

impl BoundaryPose {
    fn velocity(&self) -> Vector2<f64> {
        Vector2::new(self.pose[2].cos(), self.pose[2].sin()) * self.speed
    }
}

/// A flat trajectory of the unicycle: on each interval `[tᵢ, tᵢ₊₁]` the cubic
/// Hermite polynomial of the points `pᵢ` and slopes `mᵢ`; the end slopes are
/// the boundary velocities `v (cos θ, sin θ)` and the interior slopes make
/// `p̈` continuous (the clamped spline's tridiagonal system
/// `hᵢ mᵢ₋₁ + 2 (hᵢ₋₁ + hᵢ) mᵢ + hᵢ₋₁ mᵢ₊₁ = 3 (hᵢ Δᵢ₋₁ + hᵢ₋₁ Δᵢ)`,
/// `hᵢ = tᵢ₊₁ − tᵢ`, `Δᵢ = (pᵢ₊₁ − pᵢ) / hᵢ`).
///
/// ```
/// use articulate_runtime::mobile::flatness::{BoundaryPose, FlatTrajectory};
/// use nalgebra::{Vector2, Vector3};
/// let start = BoundaryPose { pose: Vector3::new(0.0, 0.0, 0.0), speed: 1.0 };
/// let goal = BoundaryPose { pose: Vector3::new(4.0, 2.0, 0.0), speed: 1.0 };
/// let path = FlatTrajectory::plan(&start, &[Vector2::new(2.0, 1.5)], &goal, &[0.0, 3.0, 6.0])?;
/// let end = path.reference(6.0)?;
/// assert!((end.pose - goal.pose).norm() < 1e-12 && (end.speed - 1.0).abs() < 1e-12);
/// # Ok::<(), articulate_runtime::mobile::Error>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct FlatTrajectory {
    times: Vec<f64>,
    points: Vec<Vector2<f64>>,
    slopes: Vec<Vector2<f64>>,
    direction: Direction,
}

impl FlatTrajectory {
    /// The spline from `start` through `waypoints` to `goal`, at `times`
    /// (one per point, strictly increasing). The speeds must be non-zero and of
    /// one sign: reversing needs a stop, where the heading is not flat.
    pub fn plan(
        start: &BoundaryPose,
        waypoints: &[Vector2<f64>],
        goal: &BoundaryPose,
        times: &[f64],
    ) -> Result<Self, Error> {
        check_boundaries(start, goal)?;
        waypoints.iter().try_for_each(|p| finite("waypoint", p))?;
        check_times(times, waypoints.len() + 2)?;
        let points: Vec<_> =
            core::iter::once(start.pose.xy()).chain(waypoints.iter().copied()).chain([goal.pose.xy()]).collect();
        let slopes = clamped_slopes(times, &points, start.velocity(), goal.velocity())?;
        let direction = if start.speed > 0.0 { Direction::Forward } else { Direction::Reverse };
        Ok(FlatTrajectory { times: times.to_vec(), points, slopes, direction })
    }

    /// The first time.
    pub fn start_time(&self) -> f64 {
        self.times[0]
    }

    /// The last time.
    pub fn end_time(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// The sense of motion (the boundary speeds' sign).
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// `p`, `ṗ`, `p̈` at `t`; `Err` outside `[start_time, end_time]`.
    pub fn flat(&self, t: f64) -> Result<FlatPoint<f64>, Error> {
        if !(t >= self.start_time() && t <= self.end_time()) {
            return Err(Error::Parameter { name: "time", value: t, expected: "within the trajectory's time interval" });
        }
        let i = self.times.partition_point(|&ti| ti <= t).clamp(1, self.times.len() - 1) - 1;
        let h = self.times[i + 1] - self.times[i];
        let s = (t - self.times[i]) / h;
        let (p0, p1, m0, m1) = (self.points[i], self.points[i + 1], self.slopes[i] * h, self.slopes[i + 1] * h);
        let (s2, s3) = (s * s, s * s * s);
        Ok(FlatPoint {
            position: p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                + m0 * (s3 - 2.0 * s2 + s)
                + p1 * (3.0 * s2 - 2.0 * s3)
                + m1 * (s3 - s2),
            velocity: (p0 * (6.0 * s2 - 6.0 * s)
                + m0 * (3.0 * s2 - 4.0 * s + 1.0)
                + p1 * (6.0 * s - 6.0 * s2)
                + m1 * (3.0 * s2 - 2.0 * s))
                / h,
            acceleration: (p0 * (12.0 * s - 6.0) + m0 * (6.0 * s - 4.0) + p1 * (6.0 - 12.0 * s) + m1 * (6.0 * s - 2.0))
                / (h * h),
        })
    }

    /// The unicycle's state and inputs at `t` ([`unicycle_from_flat`]).
    pub fn reference(&self, t: f64) -> Result<UnicycleReference<f64>, Error> {
        unicycle_from_flat(&self.flat(t)?, self.direction)
    }
}

fn check_boundaries(start: &BoundaryPose, goal: &BoundaryPose) -> Result<(), Error> {
    finite("start pose", &start.pose)?;
    finite("goal pose", &goal.pose)?;
    if !(start.speed.is_finite() && start.speed != 0.0) {
        return Err(Error::Parameter {
            name: "start speed",
            value: start.speed,
            expected: "finite and non-zero (the heading is not a function of the flat output at rest)",
        });
    }
    if !(goal.speed.is_finite() && goal.speed * start.speed > 0.0) {
        return Err(Error::Parameter {
            name: "goal speed",
            value: goal.speed,
            expected: "finite, non-zero and of the start speed's sign (plan each direction of travel separately)",
        });
    }
    Ok(())
}

fn check_times(times: &[f64], points: usize) -> Result<(), Error> {
    if times.len() != points {
        return Err(Error::Parameter {
            name: "number of times",
            value: times.len() as f64,
            expected: "one per point: the start, each waypoint, the goal",
        });
    }
    match times.windows(2).find(|w| !w[0].is_finite() || !w[1].is_finite() || w[1] <= w[0]) {
        Some(w) => Err(Error::Parameter { name: "time", value: w[1], expected: "finite and strictly increasing" }),
        None => Ok(()),
    }
}

/// The slopes `m₀ … mₙ` of the clamped spline (the interior ones from the
/// tridiagonal system, both coordinates at once).
fn clamped_slopes(
    t: &[f64],
    p: &[Vector2<f64>],
    first: Vector2<f64>,
    last: Vector2<f64>,
) -> Result<Vec<Vector2<f64>>, Error> {
    let n = p.len() - 1;
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<Vector2<f64>> = (0..n).map(|i| (p[i + 1] - p[i]) / h[i]).collect();
    let interior = n - 1;
    if interior == 0 {
        return Ok(vec![first, last]);
    }
    let mut matrix = DMatrix::zeros(interior, interior);
    let mut rhs = DMatrix::zeros(interior, 2);
    for row in 0..interior {
        let i = row + 1;
        let mut b = (delta[i - 1] * h[i] + delta[i] * h[i - 1]) * 3.0;
        matrix[(row, row)] = 2.0 * (h[i - 1] + h[i]);
        if row > 0 {
            matrix[(row, row - 1)] = h[i];
        } else {
            b -= first * h[i];
        }
        if row + 1 < interior {
            matrix[(row, row + 1)] = h[i - 1];
        } else {
            b -= last * h[i - 1];
        }
        rhs.set_row(row, &b.transpose());
    }
    // strictly diagonally dominant, hence invertible
    let solution = matrix.lu().solve(&rhs).ok_or(Error::Parameter {
        name: "time steps",
        value: h.iter().copied().fold(f64::INFINITY, f64::min),
        expected: "large enough for a solvable spline system",
    })?;
    Ok(core::iter::once(first)
        .chain((0..interior).map(|row| Vector2::new(solution[(row, 0)], solution[(row, 1)])))
        .chain([last])
        .collect())
}
