//! Closed-form IK against the generated robots' forward kinematics: FK → IK
//! returns the original joints among its solutions, and every solution
//! reproduces the target pose.

use articulate::robots::{descriptions, Planar2R, Planar3R, Puma560};
use articulate::runtime::ik::closed_form::{Planar2RIk, Planar3RIk, Solution, SphericalWristIk};
use articulate::runtime::model::dh::{parse_toml, DhTable};
use articulate::runtime::rotation::wrap_angle;
use articulate::runtime::spatial::Transform;
use articulate::runtime::Robot;
use nalgebra::{Isometry3, Vector2};
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};

fn table(toml: &str) -> DhTable {
    parse_toml(toml).unwrap()
}

fn rng() -> TestRng {
    TestRng::from_seed(RngAlgorithm::ChaCha, &[3; 32])
}

/// Joint positions drawn uniformly within the table's limits.
fn random_q<const N: usize>(table: &DhTable, rng: &mut TestRng) -> [f64; N] {
    core::array::from_fn(|i| {
        let [lower, upper] = table.joints[i].qlim.unwrap();
        rng.random_range(lower..upper)
    })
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
fn assert_limits_flag<const N: usize>(table: &DhTable, s: &Solution<N>) {
    let inside = s.q.iter().zip(&table.joints).all(|(q, j)| {
        let [lower, upper] = j.qlim.unwrap();
        (lower..=upper).contains(q)
    });
    assert_eq!(s.within_limits, inside, "{s:?}");
}

/// `|pose_error(target, x)|`: position and rotation-vector error together.
fn pose_error(target: &Isometry3<f64>, x: &Isometry3<f64>) -> nalgebra::Vector6<f64> {
    articulate::runtime::ik::task::pose_error(&Transform::from_isometry(target), &Transform::from_isometry(x))
}

fn puma_pose(q: &[f64; 6]) -> Isometry3<f64> {
    Puma560.fk(q).to_isometry()
}

#[test]
fn puma_fk_then_ik_returns_the_original_joints_and_only_exact_solutions() {
    let table = table(descriptions::PUMA560_TOML);
    let ik = SphericalWristIk::from_dh(&table).unwrap();
    let mut rng = rng();
    for _ in 0..500 {
        let q: [f64; 6] = random_q(&table, &mut rng);
        let target = puma_pose(&q);
        let solutions = ik.solve(&target).unwrap();
        assert_eq!(solutions.len(), 8);
        assert_distinct(&solutions);
        for s in solutions.iter() {
            assert!(pose_error(&target, &puma_pose(&s.q)).norm() < 1e-9, "{q:?} -> {s:?}");
            assert_limits_flag(&table, s);
        }
        let original = solutions.iter().find(|s| same_angles(&s.q, &q, 1e-8));
        assert!(original.is_some_and(|s| s.within_limits), "{q:?} not among {:?}", &*solutions);
    }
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
            assert_limits_flag(&table, s);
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
