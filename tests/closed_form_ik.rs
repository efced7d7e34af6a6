//! Closed-form IK against the generated robots' forward kinematics: FK → IK
//! returns the original joints among its solutions, and every solution
//! reproduces the target pose.

use articulate::robots::{descriptions, models, Planar2R, Planar3R, Puma560, Puma560Notes, Ur5};
use articulate::runtime::ik::closed_form::{
    IkError, Planar2RIk, Planar3RIk, Solution, Solutions, SphericalWristIk, UrIk,
};
use articulate::runtime::ik::numerical::{Options, Solver};
use articulate::runtime::ik::task::Target;
use articulate::runtime::model::dh::{parse_toml, DhJoint, DhTable};
use articulate::runtime::model::{JointKind, Model};
use articulate::runtime::rotation::wrap_angle;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{GenericRobot, Robot};
use core::f64::consts::{FRAC_PI_2, PI, TAU};
use nalgebra::{Isometry3, Vector2};
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};

fn table(toml: &str) -> DhTable {
    parse_toml(toml).unwrap()
}

fn rng() -> TestRng {
    TestRng::from_seed(RngAlgorithm::ChaCha, &[3; 32])
}

/// Joint positions drawn uniformly within `limits`.
fn draw<const N: usize>(limits: &[[f64; 2]; N], rng: &mut TestRng) -> [f64; N] {
    limits.map(|[lower, upper]| rng.random_range(lower..upper))
}

/// The table's joint limits.
fn qlim<const N: usize>(table: &DhTable) -> [[f64; 2]; N] {
    core::array::from_fn(|i| table.joints[i].qlim.unwrap())
}

/// Joint positions drawn uniformly within the table's limits.
fn random_q<const N: usize>(table: &DhTable, rng: &mut TestRng) -> [f64; N] {
    draw(&qlim(table), rng)
}

/// `a` and `b` are the same angles modulo 2π, to `tol`.
fn same_angles(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| wrap_angle(x - y).abs() < tol)
}

/// No two solutions are the same angles: every pair differs by more than 1e-6 rad in some joint.
fn assert_distinct<const N: usize>(solutions: &[Solution<N>]) {
    for (i, a) in solutions.iter().enumerate() {
        for b in &solutions[i + 1..] {
            assert!(!same_angles(&a.q, &b.q, 1e-6), "two solutions coincide: {a:?} {b:?}");
        }
    }
}

/// `within_limits` says exactly whether every joint is inside its limits.
fn assert_limits_flag<const N: usize>(limits: &[[f64; 2]; N], s: &Solution<N>) {
    let inside = s.q.iter().zip(limits).all(|(q, &[lower, upper])| (lower..=upper).contains(q));
    assert_eq!(s.within_limits, inside, "{s:?}");
}

/// `|pose_error(target, x)|`: position and rotation-vector error together.
fn pose_error(target: &Isometry3<f64>, x: &Isometry3<f64>) -> nalgebra::Vector6<f64> {
    articulate::runtime::ik::task::pose_error(&Transform::from_isometry(target), &Transform::from_isometry(x))
}

fn puma_pose(q: &[f64; 6]) -> Isometry3<f64> {
    Puma560.fk(q).to_isometry()
}

/// What [`round_trip`] saw: the largest position (m) and orientation (rad) errors, and how
/// many poses had all 8 solutions.
struct RoundTrip {
    position: f64,
    orientation: f64,
    all_eight: usize,
}

/// FK → IK on `count` joint vectors drawn within `limits`: pairwise distinct solutions, each
/// reaching the target to 1e-9 and flagged within the limits exactly when it is, the original
/// among them and chosen by `closest_to`.
fn round_trip(
    limits: &[[f64; 2]; 6],
    count: usize,
    fk: impl Fn(&[f64; 6]) -> Isometry3<f64>,
    solve: impl Fn(&Isometry3<f64>) -> Result<Solutions<6>, IkError>,
) -> RoundTrip {
    let mut rng = rng();
    let mut worst = (0.0f64, 0.0f64);
    let mut all_eight = 0;
    for _ in 0..count {
        let q = draw(limits, &mut rng);
        let target = fk(&q);
        let solutions = solve(&target).unwrap();
        all_eight += usize::from(solutions.len() == 8);
        assert_distinct(&solutions);
        for s in solutions.iter() {
            let e = pose_error(&target, &fk(&s.q));
            let (position, orientation) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
            assert!(position < 1e-9 && orientation < 1e-9, "{q:?} -> {s:?}: {position:e} m, {orientation:e} rad");
            worst = (worst.0.max(position), worst.1.max(orientation));
            assert_limits_flag(limits, s);
        }
        assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-8)), "{q:?} not among {:?}", &*solutions);
        let closest = solutions.closest_to(&q).unwrap();
        assert!(same_angles(&closest.q, &q, 1e-8), "{q:?}: closest {closest:?}");
    }
    RoundTrip { position: worst.0, orientation: worst.1, all_eight }
}

#[test]
fn puma_fk_then_ik_returns_the_original_joints_and_only_exact_solutions() {
    let table = table(descriptions::PUMA560_TOML);
    let ik = SphericalWristIk::from_dh(&table).unwrap();
    let seen = round_trip(&qlim(&table), 500, puma_pose, |target| ik.solve(target));
    assert_eq!(seen.all_eight, 500);
}

#[test]
fn puma_of_the_notes_solves_all_eight_too() {
    // a3 < 0, α3 = +π/2, α4 = −π/2, α5 = +π/2: the mirrored elbow and wrist frames
    let table = table(descriptions::PUMA560_NOTES_TOML);
    let ik = SphericalWristIk::from_dh(&table).unwrap();
    let fk = |q: &[f64; 6]| Puma560Notes.fk(q).to_isometry();
    let seen = round_trip(&qlim(&table), 500, fk, |target| ik.solve(target));
    assert_eq!(seen.all_eight, 500);
}

#[test]
fn puma_wrist_singularity_gives_exact_solutions_without_nan() {
    let ik = SphericalWristIk::from_dh(&table(descriptions::PUMA560_TOML)).unwrap();
    for q5 in [0.0, 1e-13] {
        let q = [0.3, 0.2, -0.5, 0.7, q5, -0.4];
        let target = puma_pose(&q);
        let solutions = ik.solve(&target).unwrap();
        for s in solutions.iter() {
            assert!(s.q.iter().all(|x| x.is_finite()));
            assert!(pose_error(&target, &puma_pose(&s.q)).norm() < 1e-9, "{s:?}");
        }
        // only q4 + q6 is defined: the arm joints and the sum come back, flagged
        let same_wrist_turn = |s: &&Solution<6>| {
            same_angles(&s.q[..3], &q[..3], 1e-9) && same_angles(&[s.q[3] + s.q[5]], &[q[3] + q[5]], 1e-9)
        };
        assert!(solutions.iter().filter(|s| same_angles(&s.q[..3], &q[..3], 1e-9)).all(|s| s.singular));
        assert!(solutions.iter().any(|s| same_wrist_turn(&s)));
    }
}

#[test]
fn puma_stretched_arm_and_shoulder_singularities_are_solved() {
    let puma = table(descriptions::PUMA560_TOML);
    let ik = SphericalWristIk::from_dh(&puma).unwrap();
    let (a2, a3, d3, d4) = (puma.joints[1].a, puma.joints[2].a, puma.joints[2].d, puma.joints[3].d);
    // stretched: the forearm (a3, d4) of frame {3} along x2
    let stretched = [0.4, 0.9, -d4.atan2(a3), 0.3, 0.6, 0.2];
    // shoulder: the wrist centre's x in frame {1}, a2 c2 + a3 c23 − d4 s23, is 0
    let (s3, c3) = (-0.5f64).sin_cos();
    let shoulder = [0.4, (a2 + a3 * c3 - d4 * s3).atan2(a3 * s3 + d4 * c3), -0.5, 0.3, 0.6, 0.2];
    let mut frames = [articulate::runtime::spatial::Transform::identity(); 7];
    Puma560.frame_poses(&shoulder, &mut frames);
    assert!((frames[4].trans.xy().norm() - d3).abs() < 1e-12, "wrist centre at |d3| from z0");
    for q in [stretched, shoulder] {
        let target = puma_pose(&q);
        let solutions = ik.solve(&target).unwrap();
        assert!(solutions.iter().all(|s| s.singular), "{q:?}");
        assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-6)), "{q:?}");
        assert!(solutions.iter().all(|s| pose_error(&target, &puma_pose(&s.q)).norm() < 1e-9));
    }
}

#[test]
fn puma_unreachable_targets_are_errors() {
    let ik = SphericalWristIk::from_dh(&table(descriptions::PUMA560_TOML)).unwrap();
    let far = Isometry3::translation(1.5, 0.0, 0.0);
    let e = ik.solve(&far).unwrap_err().to_string();
    assert!(e.contains("farther than the two links stretched"), "{e}");
    // the wrist centre (the tip: d6 = 0) 5 cm from the base axis, inside the 0.15 m shoulder offset
    let inside = Isometry3::translation(0.05, 0.0, 0.2);
    let e = ik.solve(&inside).unwrap_err().to_string();
    assert!(e.contains("shoulder offset"), "{e}");
}

#[test]
fn solver_construction_names_what_does_not_fit() {
    let e = SphericalWristIk::from_dh(&table(descriptions::PANDA_MDH_TOML)).unwrap_err().to_string();
    assert!(e.contains("standard (distal) DH convention"), "{e}");
    let e = SphericalWristIk::from_dh(&table(descriptions::PLANAR3R_TOML)).unwrap_err().to_string();
    assert_eq!(e, "DH table with 3 joints does not fit the solver: exactly 6 joints");
    let mut puma = table(descriptions::PUMA560_TOML);
    puma.joints[1].alpha = 0.1;
    let e = SphericalWristIk::from_dh(&puma).unwrap_err().to_string();
    assert_eq!(e, "DH row 2 does not fit the solver: alpha = 0 (joints 2 and 3 parallel), found 0.1");
    let e = Planar2RIk::from_dh(&table(descriptions::PUMA560_TOML)).unwrap_err().to_string();
    assert!(e.contains("exactly 2 joints"), "{e}");
}

#[test]
fn puma_with_a_tool_solves_for_the_tool_frame() {
    let puma = table(descriptions::PUMA560_TOML).tool("gripper", [0.01, 0.0, 0.12], [0.0, 0.3, 0.0]);
    let ik = SphericalWristIk::from_dh(&puma).unwrap();
    let robot = articulate::runtime::GenericRobot::<6>::new(puma.build().unwrap()).unwrap();
    let q = [0.5, 0.4, -1.0, 0.3, -0.7, 1.2];
    let target = robot.fk(&q).to_isometry();
    let solutions = ik.solve(&target).unwrap();
    assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-8)));
    assert!(solutions.iter().all(|s| pose_error(&target, &robot.fk(&s.q).to_isometry()).norm() < 1e-9));
}

#[test]
fn planar_2r_both_elbows() {
    let table = table(descriptions::PLANAR2R_TOML);
    let ik = Planar2RIk::from_dh(&table).unwrap();
    let mut rng = rng();
    for _ in 0..500 {
        let q: [f64; 2] = random_q(&table, &mut rng);
        let p = Planar2R.fk(&q).trans;
        let solutions = ik.solve(&Vector2::new(p.x, p.y)).unwrap();
        assert_eq!(solutions.len(), 2);
        assert_distinct(&solutions);
        assert!(solutions[0].q[1] >= 0.0 && solutions[1].q[1] <= 0.0, "positive elbow first");
        assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-8)));
        for s in solutions.iter() {
            assert!((Planar2R.fk(&s.q).trans - p).norm() < 1e-9);
            assert_limits_flag(&qlim(&table), s);
        }
    }
    let e = ik.solve(&Vector2::new(0.1, 0.1)).unwrap_err().to_string();
    assert!(e.contains("nearer than the two links folded"), "{e}");
    let e = ik.solve(&Vector2::new(1.5, 1.5)).unwrap_err().to_string();
    assert!(e.contains("farther than the two links stretched"), "{e}");
}

#[test]
fn planar_3r_position_and_orientation() {
    let table = table(descriptions::PLANAR3R_TOML);
    let ik = Planar3RIk::from_dh(&table).unwrap();
    let mut rng = rng();
    for _ in 0..500 {
        let q: [f64; 3] = random_q(&table, &mut rng);
        let tip = Planar3R.fk(&q);
        let phi = tip.rot[(1, 0)].atan2(tip.rot[(0, 0)]);
        let solutions = ik.solve(&Vector2::new(tip.trans.x, tip.trans.y), phi).unwrap();
        assert_eq!(solutions.len(), 2);
        assert_distinct(&solutions);
        assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-8)));
        for s in solutions.iter() {
            let reached = Planar3R.fk(&s.q);
            assert!((reached.trans - tip.trans).norm() < 1e-9 && (reached.rot - tip.rot).norm() < 1e-9);
        }
    }
    assert!(ik.solve(&Vector2::new(3.0, 0.0), 0.0).is_err());
}

fn ur5_pose(q: &[f64; 6]) -> Isometry3<f64> {
    Ur5.fk(q).to_isometry()
}

/// The UR10 in the standard DH table of Universal Robots, limits ±2π.
fn ur10() -> DhTable {
    let rows = [
        (0.0, FRAC_PI_2, 0.1273),
        (-0.612, 0.0, 0.0),
        (-0.5723, 0.0, 0.0),
        (0.0, FRAC_PI_2, 0.163941),
        (0.0, -FRAC_PI_2, 0.1157),
        (0.0, 0.0, 0.0922),
    ];
    let joint = |(a, alpha, d)| DhJoint::revolute(a, alpha, d).limits(-TAU, TAU);
    rows.into_iter().fold(DhTable::standard("ur10"), |table, row| table.joint(joint(row)))
}

/// The model's joint positions of the DH angles `theta` (the inverse of `θ = ±q + offset`).
fn model_q(ik: &UrIk, theta: [f64; 6]) -> [f64; 6] {
    let joints = ik.geometry().joints;
    core::array::from_fn(|i| match joints[i].reversed {
        true => joints[i].offset - theta[i],
        false => theta[i] - joints[i].offset,
    })
}

#[test]
fn ur5_fk_then_ik_returns_the_original_joints_and_only_exact_solutions() {
    let ik = UrIk::from_model(&models::compiled::ur5()).unwrap();
    let RoundTrip { position, orientation, all_eight } =
        round_trip(&Ur5::JOINT_LIMITS, 1000, ur5_pose, |target| ik.solve(target));
    // the flipped wrist moves joint 4's point by 2 d5 and the other shoulder moves it too: near a
    // stretched or folded elbow some branches are out of reach (see the next test)
    assert!((740..=800).contains(&all_eight), "{all_eight} of 1000 poses with 8 solutions");
    // the guide's figures (9.0e-16 m, 2.4e-15 rad), within a small factor
    assert!(position < 1e-14 && orientation < 1e-14, "{position:e} m, {orientation:e} rad");
    eprintln!(
        "UR5, 1000 poses ({all_eight} with 8 solutions): largest FK error {position:.1e} m, {orientation:.1e} rad"
    );
}

#[test]
fn ur5_poses_with_fewer_than_8_solutions_have_no_other() {
    let ik = UrIk::from_model(&models::compiled::ur5()).unwrap();
    let mut rng = rng();
    let mut checked = 0;
    while checked < 20 {
        let q = draw(&Ur5::JOINT_LIMITS, &mut rng);
        let target = Ur5.fk(&q);
        let solutions = ik.solve(&target.to_isometry()).unwrap();
        if solutions.len() == 8 {
            continue;
        }
        checked += 1;
        // local descents from 40 random guesses each end on one of the closed form's solutions or fail
        let within = [[-PI, PI]; 6];
        for seed in 0..40 {
            let solver = Solver::new(&Ur5, within, Options { restarts: 0, ..Options::default() }).unwrap();
            let found = solver.solve(&Target::Pose(target), &draw(&within, &mut rng)).unwrap();
            let known = solutions.iter().any(|s| same_angles(&s.q, &found.q, 1e-4));
            assert!(!found.converged() || known, "{q:?}, guess {seed}: {:?} not among {:?}", found.q, &*solutions);
        }
    }
}

#[test]
fn ur5_geometry_is_the_published_dh_table() {
    for model in [models::ur5(), models::compiled::ur5()] {
        let g = *UrIk::from_model(&model).unwrap().geometry();
        let lengths = [g.d1, g.a1, g.a2, g.a3, g.d4, g.d5, g.d6];
        let published = [0.089159, 0.0, -0.425, -0.39225, 0.10915, 0.09465, 0.0823];
        assert!(lengths.iter().zip(published).all(|(x, y)| (x - y).abs() < 1e-12), "{lengths:?}");
        // URDF zero: the arm along +x, DH zero along −x from a base turned by π (ROS-Industrial's `base`)
        let offsets = g.joints.map(|j| wrap_angle(j.offset));
        let expected = [PI, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(offsets.iter().zip(expected).all(|(x, y)| wrap_angle(x - y).abs() < 1e-10), "{offsets:?}");
        assert!(g.joints.iter().all(|j| !j.reversed));
    }
}

#[test]
fn ur5_as_written_solves_through_the_engine() {
    let model = models::ur5();
    let ik = UrIk::from_model(&model).unwrap();
    let robot = GenericRobot::<6>::new(model).unwrap();
    let fk = |q: &[f64; 6]| robot.fk(q).to_isometry();
    round_trip(&Ur5::JOINT_LIMITS, 200, fk, |target| ik.solve(target));
}

#[test]
fn ur10_dh_table_solves_and_reads_as_written() {
    let table = ur10();
    let model = table.build().unwrap();
    let ik = UrIk::from_model(&model).unwrap();
    let g = ik.geometry();
    let lengths = [g.d1, g.a1, g.a2, g.a3, g.d4, g.d5, g.d6];
    let written = [0.1273, 0.0, -0.612, -0.5723, 0.163941, 0.1157, 0.0922];
    assert!(lengths.iter().zip(written).all(|(x, y)| (x - y).abs() < 1e-15), "{lengths:?}");
    assert!(g.joints.iter().all(|j| !j.reversed && j.offset.abs() < 1e-15), "{:?}", g.joints);
    assert!(g.base.translation.vector.norm() < 1e-15 && g.base.rotation.angle() < 1e-15);
    assert!(g.tool.translation.vector.norm() < 1e-15 && g.tool.rotation.angle() < 1e-15);
    let robot = GenericRobot::<6>::new(model).unwrap();
    round_trip(&qlim(&table), 500, |q| robot.fk(q).to_isometry(), |target| ik.solve(target));
}

#[test]
fn ur_with_a_tool_and_turned_joints_solves_for_the_tool_frame() {
    // joint 3 turning the other way (its axis −z₂: α₂ = π, α₃ = π), a turned base and a tool
    let mut table = ur10().tool("gripper", [0.01, 0.02, 0.15], [0.3, -0.2, 0.5]);
    table.joints[1].alpha = PI;
    table.joints[2].alpha = PI;
    table.joints[0].theta_offset = 0.4;
    let model = table.build().unwrap();
    let ik = UrIk::from_model(&model).unwrap();
    assert!(ik.geometry().joints[2].reversed && !ik.geometry().joints[3].reversed);
    let robot = GenericRobot::<6>::new(model).unwrap();
    round_trip(&qlim(&table), 200, |q| robot.fk(q).to_isometry(), |target| ik.solve(target));
}

#[test]
fn ur5_wrist_singularity_gives_exact_solutions_without_nan() {
    let ik = UrIk::from_model(&models::compiled::ur5()).unwrap();
    for q5 in [0.0, 1e-13, -1e-10, PI] {
        let q = [0.3, -1.2, 1.4, -0.7, q5, 0.5];
        let target = ur5_pose(&q);
        let solutions = ik.solve(&target).unwrap();
        for s in solutions.iter() {
            assert!(s.q.iter().all(|x| x.is_finite()), "{q:?} -> {s:?}");
            assert!(pose_error(&target, &ur5_pose(&s.q)).norm() < 1e-9, "{q:?} -> {s:?}");
        }
        // on the original's shoulder joint 6 is parallel to joints 2-4: those solutions are flagged
        let same_shoulder: Vec<_> = solutions.iter().filter(|s| same_angles(&s.q[..1], &q[..1], 1e-9)).collect();
        assert!(!same_shoulder.is_empty() && same_shoulder.iter().all(|s| s.singular), "{q:?}: {:?}", &*solutions);
    }
}

#[test]
fn ur5_shoulder_and_elbow_singularities_are_solved() {
    let model = models::compiled::ur5();
    let ik = UrIk::from_model(&model).unwrap();
    // shoulder: the wrist point p₅ at |d4| from joint 1's axis, u = a₂ cos θ₂ + a₃ cos θ₂₃ + d₅ sin θ₂₃₄ = 0
    let shoulder = model_q(&ik, [0.4, FRAC_PI_2, 0.0, -FRAC_PI_2, 0.6, 0.2]);
    let mut frames = vec![Transform::identity(); model.frames.len()];
    Ur5.frame_poses(&shoulder, &mut frames);
    let wrist = frames[model.frame_id("wrist_3_link").unwrap()].trans;
    assert!((wrist.xy().norm() - ik.geometry().d4).abs() < 1e-12, "{wrist}");
    // elbow stretched (θ₃ = 0) and folded (θ₃ = π)
    let stretched = model_q(&ik, [0.4, -0.3, 0.0, 0.5, 0.6, 0.2]);
    let folded = model_q(&ik, [0.4, -0.3, PI, 0.5, 0.6, 0.2]);
    for q in [shoulder, stretched, folded] {
        let target = ur5_pose(&q);
        let solutions = ik.solve(&target).unwrap();
        assert!(solutions.iter().any(|s| same_angles(&s.q, &q, 1e-6)), "{q:?} not among {:?}", &*solutions);
        for s in solutions.iter() {
            assert!(s.q.iter().all(|x| x.is_finite()), "{q:?} -> {s:?}");
            assert!(pose_error(&target, &ur5_pose(&s.q)).norm() < 1e-9, "{q:?} -> {s:?}");
        }
        assert!(solutions.iter().filter(|s| same_angles(&s.q, &q, 1e-6)).all(|s| s.singular), "{q:?}");
    }
}

#[test]
fn ur5_unreachable_and_non_finite_targets_are_errors() {
    let ik = UrIk::from_model(&models::compiled::ur5()).unwrap();
    let e = ik.solve(&Isometry3::translation(1.5, 0.0, 0.3)).unwrap_err().to_string();
    assert!(e.contains("farther than the two links stretched"), "{e}");
    // the flange above the base with z₆ up: the wrist point 2 cm from joint 1's axis, inside |d4| = 0.109 m
    let g = ik.geometry();
    let flange = Isometry3::translation(0.02, 0.0, 0.4);
    let e = ik.solve(&(g.base * flange * g.tool)).unwrap_err();
    assert!(e.to_string().contains("shoulder offset |d4|"), "{e}");
    assert!(matches!(e, IkError::Unreachable { by, .. } if (by - (0.10915 - 0.02)).abs() < 1e-12), "{e}");
    let not_finite = IkError::NonFinite { what: "the target" };
    assert_eq!(ik.solve(&Isometry3::translation(0.3, f64::NAN, 0.2)).unwrap_err(), not_finite);
    let nan_rotation = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    let pose = Isometry3::from_parts(Isometry3::translation(0.3, 0.1, 0.2).translation, nan_rotation);
    assert_eq!(ik.solve(&pose).unwrap_err(), not_finite);
}

#[test]
fn ur_solver_construction_names_what_does_not_fit() {
    let message = |model: &Model| UrIk::from_model(model).unwrap_err().to_string();
    assert_eq!(message(&models::panda()), "the model does not fit the solver: it needs 6 joints, it has 7");
    assert_eq!(
        message(&models::puma560()),
        "the model does not fit the solver: joints 2, 3 and 4 are not parallel: the sine of their largest angle is 1"
    );
    let mut ur5 = models::ur5();
    ur5.tip = ur5.frame_id("wrist_2_link").unwrap();
    assert!(message(&ur5).ends_with("the tip does not move with joint 6 but with joint (0: the base) 5"));
    ur5.joints[3].parent = Some(1);
    assert!(message(&ur5).ends_with("a joint is not moved by the one before it: joint 4"));
    // the UR10 with one DH row changed
    type Edit = dyn Fn(&mut DhJoint);
    let cases: [(usize, &Edit, &str); 8] = [
        (0, &|j| j.alpha = 1.2, "joints 1 and 2 are not perpendicular: the cosine of their angle is 3.624e-1"),
        (2, &|j| j.alpha = 0.1, "joints 2, 3 and 4 are not parallel: the sine of their largest angle is 9.983e-2"),
        (3, &|j| j.alpha = 1.0, "joints 4 and 5 are not perpendicular"),
        (4, &|j| j.alpha = -1.0, "joints 5 and 6 are not perpendicular"),
        (3, &|j| j.a = 0.01, "the axes of joints 4 and 5 do not meet: their distance (m) is 1.000e-2"),
        (4, &|j| j.a = 0.01, "the axes of joints 5 and 6 do not meet"),
        (1, &|j| j.a = 0.0, "the axes of joints 2 and 3 coincide"),
        (2, &|j| j.kind = JointKind::Prismatic, "a joint is prismatic: joint 3"),
    ];
    for (row, edit, expected) in cases {
        let mut table = ur10();
        edit(&mut table.joints[row]);
        let e = message(&table.build().unwrap());
        assert!(e.contains(expected), "{e}");
    }
}
