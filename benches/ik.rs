//! Numerical IK on the Panda and the UR5, side by side with `k` 0.32's
//! `JacobianIkSolver` on the same targets: `cargo bench --bench ik`.
//!
//! Targets: the FK of 1000 joint vectors drawn uniformly within the limits
//! (`Xorshift64` seed 42), full poses. Success: position within 1e-6 m and
//! orientation within 1e-6 rad, checked with our FK for every solver. Before
//! timing, each configuration solves all 1000 targets and its success rate is
//! printed and checked against the README's table (`tests/ik.rs` holds ours
//! too); then criterion times one solve, cycling through the targets.
//! Configurations, all from the same home pose: ours (Levenberg–Marquardt, the
//! defaults: up to 50 restarts when the descent from home stops short), our
//! descent from home alone (`restarts: 0`), k (tolerances 1e-6, its default step
//! multiplier 0.5, 100 iterations).

use articulate::robots::{self, Panda, Ur5};
use articulate::runtime::ik::limits::{self, JointLimits};
use articulate::runtime::ik::numerical::{Options, Solver};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::ik::task::{residuals, Target};
use articulate::runtime::Robot;
use criterion::{criterion_group, criterion_main, Criterion};
use k::InverseKinematicsSolver;
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;

const TARGETS: usize = 1000;
const TOL: f64 = 1e-6;

/// Solves target `i` from home, in place of the solver's own state.
type Solve<'a, const N: usize> = Box<dyn FnMut(&Target<f64>) -> [f64; N] + 'a>;

fn targets<const N: usize, R: Robot<N, Scalar = f64>>(robot: &R, limits: &JointLimits<f64, N>) -> Vec<Target<f64>> {
    let mut rng = Xorshift64::new(42);
    (0..TARGETS).map(|_| Target::Pose(robot.fk(&limits::random_within(&mut rng, limits)))).collect()
}

/// The share of `targets` that `solve` reaches within `TOL`, by our FK, within the limits.
fn success<const N: usize, R: Robot<N, Scalar = f64>>(
    robot: &R,
    limits: &JointLimits<f64, N>,
    targets: &[Target<f64>],
    solve: &mut Solve<N>,
) -> f64 {
    let ok = targets
        .iter()
        .filter(|t| {
            let q = solve(t);
            let (dp, dr) = residuals(t, &robot.fk(&q));
            dp <= TOL && dr <= TOL && limits::contains(&q, limits)
        })
        .count();
    ok as f64 / targets.len() as f64
}

/// A pose as k's isometry (k is on another nalgebra version).
fn k_pose(x: &articulate::runtime::spatial::Transform<f64>) -> k::nalgebra::Isometry3<f64> {
    let iso = x.to_isometry();
    let (p, q) = (iso.translation.vector, iso.rotation.into_inner());
    k::nalgebra::Isometry3::from_parts(
        k::nalgebra::Translation3::new(p.x, p.y, p.z),
        k::nalgebra::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

#[allow(clippy::too_many_arguments)]
fn robot<const N: usize, R: Robot<N, Scalar = f64>>(
    c: &mut Criterion,
    name: &str,
    robot: R,
    limits: JointLimits<f64, N>,
    home: [f64; N],
    urdf: &Path,
    tip: &str,
    rates: [f64; 3],
) {
    let targets = targets(&robot, &limits);
    let solver = Solver::new(&robot, limits, Options::default()).unwrap();
    let descent = Solver::new(&robot, limits, Options { restarts: 0, ..Options::default() }).unwrap();
    let chain = k::Chain::<f64>::from_urdf_file(urdf).unwrap_or_else(|e| panic!("k loads {}: {e}", urdf.display()));
    let arm = k::SerialChain::from_end(chain.find_link(tip).unwrap_or_else(|| panic!("k: no link {tip}")));
    let k_names: Vec<String> = arm.iter_joints().map(|j| j.name.clone()).collect();
    assert_eq!(k_names, robot.joint_names(), "{name}: k's joint order");
    let k_solver = k::JacobianIkSolver::new(TOL, TOL, 0.5, 100);

    let configurations: [(&str, Solve<N>); 3] = [
        ("ours", Box::new(|t| solver.solve(t, &home).unwrap().q)),
        ("ours_descent_only", Box::new(|t| descent.solve(t, &home).unwrap().q)),
        (
            "k_from_home",
            Box::new(|t| {
                let Target::Pose(x) = t else { unreachable!("pose targets") };
                arm.set_joint_positions_clamped(&home);
                let _ = k_solver.solve(&arm, &k_pose(x));
                core::array::from_fn(|i| arm.joint_positions()[i])
            }),
        ),
    ];
    let (iterations, attempts) = targets.iter().fold((0, 0), |(i, a), t| {
        let s = solver.solve(t, &home).unwrap();
        (i + s.iterations, a + s.attempts)
    });
    let per = |n: usize| n as f64 / TARGETS as f64;
    eprintln!("{name} ours: {:.1} iterations and {:.2} attempts per target", per(iterations), per(attempts));
    let mut g = c.benchmark_group(format!("ik_{name}"));
    for ((id, mut solve), expected) in configurations.into_iter().zip(rates) {
        let rate = success(&robot, &limits, &targets, &mut solve);
        eprintln!("{name} {id}: {:.1}% of {TARGETS} pose targets within {TOL:e} m / {TOL:e} rad", 100.0 * rate);
        assert!((rate - expected).abs() < 1e-9, "{name} {id}: {rate}, the README says {expected}");
        let mut i = 0;
        g.bench_function(id, |b| {
            b.iter(|| {
                i = (i + 1) % TARGETS;
                black_box(solve(black_box(&targets[i])))
            })
        });
    }
    g.finish();
}

fn all(c: &mut Criterion) {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let panda_home = [0.0, -PI / 4.0, 0.0, -3.0 * PI / 4.0, 0.0, PI / 2.0, PI / 4.0];
    let ur5_home = [0.0, -PI / 2.0, PI / 2.0, -PI / 2.0, -PI / 2.0, 0.0];
    let panda_urdf = here.join("benches/data/panda_fixed_fingers.urdf");
    robot(c, "panda", Panda, Panda::JOINT_LIMITS, panda_home, &panda_urdf, "panda_hand_tcp", [1.0, 0.816, 0.641]);
    let ur5_urdf = robots::descriptions::dir().join("ur5.urdf");
    robot(c, "ur5", Ur5, Ur5::JOINT_LIMITS, ur5_home, &ur5_urdf, "tool0", [1.0, 0.8, 0.365]);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(2));
    targets = all
}
criterion_main!(benches);
