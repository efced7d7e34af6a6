//! Joint limits `[lower, upper]` per joint (the generated robots' `JOINT_LIMITS`;
//! infinite for continuous joints): projection, checks, random draws, and the
//! joint-limit avoidance objective of Liégeois (1977).

use super::random::Xorshift64;
use super::Error;
use nalgebra::{RealField, SVector};

/// `[lower, upper]` of every joint, in joint order.
pub type JointLimits<T, const N: usize> = [[T; 2]; N];

/// `Ok` when every joint has `lower ≤ upper` (infinite bounds allowed, NaN not).
pub fn check<T: RealField + Copy, const N: usize>(limits: &JointLimits<T, N>) -> Result<(), Error> {
    match limits.iter().position(|[lo, hi]| lo.partial_cmp(hi).is_none_or(|o| o.is_gt())) {
        Some(joint) => Err(Error::BadLimits { joint }),
        None => Ok(()),
    }
}

/// The projection of `q` onto the box of the limits: `qᵢ ← min(max(qᵢ, lowerᵢ), upperᵢ)`.
pub fn clamp<T: RealField + Copy, const N: usize>(q: &mut [T; N], limits: &JointLimits<T, N>) {
    for (qi, [lo, hi]) in q.iter_mut().zip(limits) {
        *qi = qi.clamp(*lo, *hi);
    }
}

/// Whether `lowerᵢ ≤ qᵢ ≤ upperᵢ` for every joint.
pub fn contains<T: RealField + Copy, const N: usize>(q: &[T; N], limits: &JointLimits<T, N>) -> bool {
    q.iter().zip(limits).all(|(qi, [lo, hi])| lo <= qi && qi <= hi)
}

/// The window a draw covers for one joint: `[lower, upper]` when both are finite,
/// the `2π` from the finite bound when the other is infinite (or NaN), `[−π, π]` when
/// neither is finite. A revolute joint's pose repeats every `2π`.
fn window<T: RealField + Copy>([lo, hi]: [T; 2]) -> [T; 2] {
    let pi = T::pi();
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) => [lo, hi],
        (true, false) => [lo, lo + pi + pi],
        (false, true) => [hi - pi - pi, hi],
        (false, false) => [-pi, pi],
    }
}

/// A uniform draw within each joint's limits (limits that pass [`check`]); where a
/// bound is infinite, within the `2π` from the finite one, or in `[−π, π]` if neither is.
pub fn random_within<T: RealField + Copy, const N: usize>(rng: &mut Xorshift64, limits: &JointLimits<T, N>) -> [T; N] {
    core::array::from_fn(|i| {
        let [lo, hi] = window(limits[i]).map(|x| x.to_subset().unwrap_or(0.0));
        nalgebra::convert(rng.range(lo, hi))
    })
}

/// An initial guess for a restart: uniform within a window of width at most `2π`
/// inside each joint's limits: the middle `2π` of a finite range
/// (`[c − π, c + π]`, `c` the middle), the first `2π` from a finite bound when the
/// other is infinite, `[−π, π]` when both are. A revolute joint's pose repeats
/// every `2π`, so a wider window adds no new poses, only guesses far out against
/// the limits, where clamped steps are short (UR5, limits ±2π, 1000 random
/// targets from home, up to 50 restarts, default options otherwise: 17.9
/// iterations per target with these windows against 22.0 with the whole ranges).
pub fn random_guess<T: RealField + Copy, const N: usize>(rng: &mut Xorshift64, limits: &JointLimits<T, N>) -> [T; N] {
    let middle_turn: JointLimits<T, N> = core::array::from_fn(|i| match limits[i] {
        [lo, hi] if lo.is_finite() && hi.is_finite() => {
            let middle = (lo + hi) * nalgebra::convert(0.5);
            [lo.max(middle - T::pi()), hi.min(middle + T::pi())]
        }
        unbounded => unbounded, // random_within's windows
    });
    random_within(rng, &middle_turn)
}

/// The limits of a model's joints (infinite where a joint has none).
#[cfg(feature = "std")]
pub fn of_model<const N: usize>(model: &crate::Model) -> Result<JointLimits<f64, N>, crate::Error> {
    if model.dof() != N {
        return Err(crate::model::Problem::Dimension { what: "the joint limits", expected: N, got: model.dof() }.into());
    }
    Ok(core::array::from_fn(|i| {
        model.joints[i].limits.map_or([f64::NEG_INFINITY, f64::INFINITY], |l| [l.lower, l.upper])
    }))
}

/// Liégeois' joint-limit avoidance objective and its gradient:
/// `w(q) = −1/(2N) Σ ((qᵢ − q̄ᵢ) / (upperᵢ − lowerᵢ))²`, `q̄ᵢ` the middle of the range,
/// `∂w/∂qᵢ = −(qᵢ − q̄ᵢ) / (N (upperᵢ − lowerᵢ)²)`. Ascending it moves the joints
/// toward the middle of their ranges; joints with an infinite bound do not count.
pub fn centering<T: RealField + Copy, const N: usize>(q: &[T; N], limits: &JointLimits<T, N>) -> (T, SVector<T, N>) {
    let n: T = nalgebra::convert(N as f64);
    let half: T = nalgebra::convert(0.5);
    let mut w = T::zero();
    let mut gradient = SVector::zeros();
    for i in 0..N {
        let [lo, hi] = limits[i];
        let range = hi - lo;
        if !range.is_finite() || range <= T::zero() {
            continue;
        }
        let offset = (q[i] - (lo + hi) * half) / range;
        w -= offset * offset * half / n;
        gradient[i] = -offset / (n * range);
    }
    (w, gradient)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_projects_onto_the_box() {
        let limits = [[-1.0, 1.0], [0.0, 2.0], [f64::NEG_INFINITY, f64::INFINITY]];
        let mut q = [1.5, -0.3, 10.0];
        clamp(&mut q, &limits);
        assert_eq!(q, [1.0, 0.0, 10.0]);
        assert!(contains(&q, &limits));
        assert_eq!(check(&[[0.0, -1.0]]), Err(Error::BadLimits { joint: 0 }));
        assert_eq!(check(&[[0.0, 1.0], [f64::NAN, 1.0]]), Err(Error::BadLimits { joint: 1 }));
    }

    #[test]
    fn centering_gradient_is_the_derivative() {
        let limits = [[-1.0, 3.0], [-2.0, 0.5], [f64::NEG_INFINITY, f64::INFINITY]];
        let q = [2.5, -1.9, 4.0];
        let (_, g) = centering(&q, &limits);
        for i in 0..3 {
            let (mut qp, mut qm) = (q, q);
            qp[i] += 1e-6;
            qm[i] -= 1e-6;
            let fd = (centering(&qp, &limits).0 - centering(&qm, &limits).0) / 2e-6;
            assert!((g[i] - fd).abs() < 1e-9, "joint {i}: {} vs {fd}", g[i]);
        }
        // toward the middle of each range
        assert!(g[0] < 0.0 && g[1] > 0.0 && g[2] == 0.0);
    }

    #[test]
    fn random_draws_stay_within_limits() {
        let limits = [[-1.0, 1.0], [0.2, 0.3], [f64::NEG_INFINITY, f64::INFINITY]];
        let mut rng = Xorshift64::new(3);
        for _ in 0..1000 {
            let q = random_within(&mut rng, &limits);
            assert!(contains(&q, &limits) && q[2].abs() <= core::f64::consts::PI);
        }
        let inf = f64::INFINITY;
        let pi = core::f64::consts::PI;
        let half_infinite = [[4.0, inf], [-inf, -4.0], [-inf, inf], [inf, -inf]];
        for _ in 0..1000 {
            let q = random_within(&mut rng, &half_infinite);
            assert!((4.0..=4.0 + 2.0 * pi).contains(&q[0]) && (-4.0 - 2.0 * pi..=-4.0).contains(&q[1]), "{q:?}");
            assert!(q[2].abs() <= pi && q[3].abs() <= pi, "{q:?}");
        }
        let wide = [[-7.0, 7.0], [1.0, 9.0], [-inf, 2.0], [4.0, inf], [-inf, inf], [0.2, 0.3]];
        for _ in 0..1000 {
            let q = random_guess(&mut rng, &wide);
            assert!(contains(&q, &wide), "{q:?}");
            assert!(q[0].abs() <= pi && (q[1] - 5.0).abs() <= pi, "{q:?}");
            assert!(q[2] >= 2.0 - 2.0 * pi && q[3] <= 4.0 + 2.0 * pi && q[4].abs() <= pi, "{q:?}");
        }
    }
}
