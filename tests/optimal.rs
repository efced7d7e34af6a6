//! Optimal control over the robots (`runtime::optimal`): the linearisation of
//! the simulator's steps against central differences of those steps and in
//! closed form on a linear system, the LQR about an equilibrium, and the demo of
//! `optimal_control/mod.rs` (drawn by `examples/optimal_control.rs`): the Panda's
//! tip moved to a pose in 1 s. The double pendulum's swing-up is checked in
//! `runtime/tests/swing_up.rs`, whose build is optimised.

#[allow(dead_code)]
#[path = "../runtime/tests/double_pendulum/mod.rs"]
mod double_pendulum;
mod optimal_control;

use articulate::robots::Panda;
use articulate::runtime::control::JointState;
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::model::dh::{DhJoint, DhTable};
use articulate::runtime::model::{JointKind, ModelBuilder};
use articulate::runtime::optimal::lqr::Lqr;
use articulate::runtime::optimal::{state, Bounds, Discretised, Dynamics};
use articulate::runtime::sim::Integrator;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{GenericRobot, Model, Robot};
use double_pendulum::{pendulum, upright_lqr, DT, UPRIGHT, UPRIGHT_STATE};
use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3};
use optimal_control::*;

const METHODS: [Integrator; 2] = [Integrator::SemiImplicitEuler, Integrator::Rk4];

/// A random chain of 4 joints (revolute and prismatic, random axes, placements, inertias).
fn random_chain(rng: &mut Xorshift64) -> Model {
    let mut b = ModelBuilder::new("chain", "base", Vector3::new(0.3, -1.0, -9.81));
    let v = |rng: &mut Xorshift64, r: f64| Vector3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r));
    for i in 0..4 {
        let kind = if rng.uniform() < 0.75 { JointKind::Revolute } else { JointKind::Prismatic };
        let (axis, rpy, xyz) = (v(rng, 1.0).normalize(), v(rng, 3.0), v(rng, 0.5));
        let parent = (i > 0).then(|| i - 1);
        let placement = Transform::from_xyz_rpy(xyz.into(), rpy.into());
        let j = b.add_joint(&format!("j{i}"), kind, axis, parent, placement, None).unwrap();
        let r = Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let (m1, m2) = (rng.range(0.02, 0.3), rng.range(0.02, 0.3));
        let moments = Vector3::new(m1, m2, (m1 - m2).abs() + rng.uniform() * (m1 + m2 - (m1 - m2).abs()));
        let inertia = r.matrix() * Matrix3::from_diagonal(&moments) * r.matrix().transpose();
        b.add_body(&format!("l{i}"), Some(j), &Transform::identity(), rng.range(0.5, 3.0), v(rng, 0.3), inertia)
            .unwrap();
    }
    b.build().unwrap()
}

/// `max |a − b| / max(1, max |b|)`.
fn relative<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// The worst relative error of `A`, `B` against central differences of the step
/// (`x ± ε eⱼ`, `ε = 10⁻⁶`: truncation `ε² ∂³f ≈ 10⁻¹²`, rounding `10⁻¹⁶ |x⁺| / ε ≈ 10⁻¹⁰`),
/// and of `x⁺` against the step itself, over `states`.
fn against_differences<const N: usize, const S: usize>(
    system: &Discretised<'_, GenericRobot<N>, f64>,
    states: impl Iterator<Item = (SVector<f64, S>, SVector<f64, N>)>,
) -> [f64; 3] {
    let eps = 1e-6;
    let mut worst = [0.0f64; 3];
    for (x, u) in states {
        let l = system.linearise(&x, &u).unwrap();
        let step = |x: SVector<f64, S>, u: SVector<f64, N>| system.step(&x, &u).unwrap();
        let a = SMatrix::<f64, S, S>::from_columns(&core::array::from_fn::<_, S, _>(|j| {
            let e = SVector::<f64, S>::from_fn(|i, _| if i == j { eps } else { 0.0 });
            (step(x + e, u) - step(x - e, u)) / (2.0 * eps)
        }));
        let b = SMatrix::<f64, S, N>::from_columns(&core::array::from_fn::<_, N, _>(|j| {
            let e = SVector::<f64, N>::from_fn(|i, _| if i == j { eps } else { 0.0 });
            (step(x, u + e) - step(x, u - e)) / (2.0 * eps)
        }));
        let next = step(x, u);
        let errors = [relative(&l.a, &a), relative(&l.b, &b), (l.next - next).amax() / next.amax().max(1.0)];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    worst
}

/// States about a configuration `q₀ + sin(…)` and torques about gravity's.
fn states<const N: usize, const S: usize>(
    robot: &GenericRobot<N>,
    seeds: core::ops::Range<usize>,
) -> impl Iterator<Item = (SVector<f64, S>, SVector<f64, N>)> + '_ {
    seeds.map(move |seed| {
        let wave = |a: f64, s: f64| SVector::<f64, N>::from_fn(|i, _| (seed as f64 * a + 1.3 * i as f64).sin() * s);
        let (q, qd) = (wave(0.7, 1.2), wave(1.9, 0.8));
        let u = robot.gravity(&q.into()) + wave(2.3, 2.0);
        (state(&JointState { q, qd }), u)
    })
}

#[test]
fn the_linearisation_is_the_derivative_of_the_step_on_the_panda() {
    let panda = panda();
    for method in METHODS {
        for dt in [1e-3, 1e-2] {
            let system = Discretised::new(&panda, method, dt).unwrap();
            let [a, b, next] = against_differences::<7, 14>(&system, states(&panda, 0..10));
            assert!(a < 1e-7 && b < 1e-7 && next < 1e-14, "{method:?}, dt {dt}: A {a:e}, B {b:e}, x⁺ {next:e}");
        }
    }
}

#[test]
fn the_linearisation_is_the_derivative_of_the_step_on_random_chains() {
    let mut rng = Xorshift64::new(14);
    for _ in 0..20 {
        let chain = GenericRobot::<4>::new(random_chain(&mut rng)).unwrap();
        for method in METHODS {
            let system = Discretised::new(&chain, method, 5e-3).unwrap();
            let [a, b, next] = against_differences::<4, 8>(&system, states(&chain, 0..5));
            assert!(a < 1e-7 && b < 1e-7 && next < 1e-14, "{method:?}: A {a:e}, B {b:e}, x⁺ {next:e}");
        }
    }
}

/// The generated Panda's linearisation is the engine's (both integrators).
#[test]
fn the_generated_panda_linearises_as_the_engine() {
    let engine = panda();
    for method in METHODS {
        let (compiled, interpreted) =
            (Discretised::new(&Panda, method, 0.01).unwrap(), Discretised::new(&engine, method, 0.01).unwrap());
        for (x, u) in states::<7, 14>(&engine, 0..10) {
            let (a, b) = (compiled.linearise(&x, &u).unwrap(), interpreted.linearise(&x, &u).unwrap());
            let error = [relative(&a.a, &b.a), relative(&a.b, &b.b), relative(&a.next, &b.next)];
            assert!(error.iter().all(|e| *e < 1e-10), "{method:?}: {error:?}");
        }
    }
}

/// A mass `m` on a prismatic joint without gravity, `q̈ = τ/m`: Euler's step is
/// `A = [1 + 0, h; 0, 1]`, `B = [h²/m; h/m]`, RK4's (exact on it) `B = [h²/2m; h/m]`.
#[test]
fn on_a_linear_system_the_linearisation_is_exact() {
    let (m, h) = (2.5, 0.01);
    let model = DhTable::standard("slider")
        .gravity([0.0; 3])
        .joint(DhJoint::prismatic(0.0, 0.0, 0.0).body(m, [0.0; 3], Matrix3::from_diagonal_element(0.1)))
        .build()
        .unwrap();
    let slider = GenericRobot::<1>::new(model).unwrap();
    let a = SMatrix::<f64, 2, 2>::new(1.0, h, 0.0, 1.0);
    for (method, b) in
        [(Integrator::SemiImplicitEuler, [h * h / m, h / m]), (Integrator::Rk4, [h * h / (2.0 * m), h / m])]
    {
        let system = Discretised::new(&slider, method, h).unwrap();
        for (x, u) in [([0.3, -1.0], 4.0), ([-2.0, 0.5], -1.5)] {
            let l = system.linearise(&x.into(), &SVector::from([u])).unwrap();
            let b = SVector::<f64, 2>::from(b);
            assert!(relative(&l.a, &a) < 1e-15 && relative(&l.b, &b) < 1e-15, "{method:?}: {} {}", l.a, l.b);
            assert!((l.next - (a * SVector::from(x) + b * u)).amax() < 1e-15);
        }
    }
}

#[test]
fn a_bad_step_or_state_is_an_err() {
    let panda = panda();
    assert!(Discretised::new(&panda, Integrator::Rk4, 0.0).is_err());
    assert!(Discretised::new(&panda, Integrator::Rk4, f64::NAN).is_err());
    let system = Discretised::new(&panda, Integrator::Rk4, 0.01).unwrap();
    let mut x = SVector::<f64, 14>::zeros();
    x[3] = f64::NAN;
    assert!(system.linearise(&x, &SVector::zeros()).is_err() && system.step(&x, &SVector::zeros()).is_err());
}

/// The largest `|λ|` of `m`.
fn spectral_radius<const S: usize>(m: &SMatrix<f64, S, S>) -> f64 {
    nalgebra::DMatrix::from_column_slice(S, S, m.as_slice())
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

/// LQR about the Panda's ready pose and the double pendulum's upright: the DARE
/// solved to a residual below 10⁻¹², a stable closed loop `A − BK`.
#[test]
fn the_lqr_stabilises_the_panda_and_the_upright_pendulum() {
    let panda = panda();
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let (q, r) = (SMatrix::<f64, 14, 14>::identity(), SMatrix::<f64, 7, 7>::identity() * 0.01);
    for method in METHODS {
        let system = Discretised::new(&panda, method, 0.01).unwrap();
        let equilibrium = system.equilibrium(&ready);
        let lqr = Lqr::new(&system, equilibrium, &q, &r).unwrap();
        let l = system.linearise(&equilibrium.0, &equilibrium.1).unwrap();
        let radius = spectral_radius(&(l.a - l.b * lqr.riccati().k));
        assert!(lqr.riccati().residual < 1e-12 && radius < 1.0, "{method:?}: {:e}, ρ {radius}", lqr.riccati().residual);
        // off the equilibrium it is an Err
        let off = (SVector::from_fn(|i, _| if i == 1 { 0.5 } else { equilibrium.0[i] }), equilibrium.1);
        assert!(Lqr::new(&system, off, &q, &r).is_err());
    }
    let pendulum = pendulum();
    let system = Discretised::new(&pendulum, Integrator::Rk4, DT).unwrap();
    let lqr = upright_lqr(&system);
    let l = system.linearise(&UPRIGHT_STATE.into(), &system.equilibrium::<2, 4>(&UPRIGHT).1).unwrap();
    let (open, closed) = (spectral_radius(&l.a), spectral_radius(&(l.a - l.b * lqr.riccati().k)));
    assert!(open > 1.05 && closed < 0.99 && lqr.riccati().residual < 1e-12, "ρ {open} → {closed}");
}

/// Every accepted iteration lowers the cost, a rejected one keeps it.
fn monotone(costs: &[f64]) -> bool {
    costs.windows(2).all(|w| w[1] <= w[0])
}

/// iLQR moves the Panda's tip to its goal in 1 s under a quarter of its torque
/// limits (79 torques at a limit): to 0.5 mm and 10⁻³ rad of the goal (0.10 mm and
/// 7.4·10⁻⁵ rad seen), the joints at rest to 0.05 rad/s (0.013), converged (32
/// iterations: the expected improvement below 10⁻¹⁰ J).
#[test]
fn the_panda_reaches_its_goal_pose_in_one_second() {
    let robot = Panda;
    let run = reach(&robot);
    let (p, r) = tip_error(&robot, &run.plan.states[REACH_STEPS], &run.goal);
    let rate = run.plan.states[REACH_STEPS].fixed_rows::<7>(7).norm();
    let limits = Bounds::symmetric(PANDA_LIMITS).unwrap();
    let at_limit =
        run.plan.controls.iter().flat_map(|u| (0..7).filter(move |&i| u[i].abs() == PANDA_LIMITS[i])).count();
    assert!(monotone(&run.costs) && run.summary.converged, "{:?}", run.summary);
    assert!(p < 5e-4 && r < 1e-3 && rate < 0.05, "{p} m, {r} rad, {rate} rad/s");
    assert!(run.plan.controls.iter().all(|u| limits.contains(u)) && at_limit >= 40, "{at_limit}");
    let distance = tip_error(&robot, &run.plan.states[0], &run.goal).0;
    assert!((0.3..0.4).contains(&distance), "the goal is {distance} m away");
}
