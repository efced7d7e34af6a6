//! `robot!(.., floating = true, frames = [..])` against Pinocchio 4.1 (the
//! oracle of `tests/oracle/floating/`) and against the engine
//! (`GenericFloating`), through the `FloatingRobot` trait: one check, written
//! once, serves the generated and the interpreted robots. `robot!` reads
//! angles within 1e-9 rad of a multiple of π/2 as exact (the ANYmal's
//! `1.57079632679`, 5e-12 off): against the oracle, which reads them as
//! written, the ANYmal is compiled with `snap = 0`; against the engine, both
//! read them snapped.

use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::model::SNAP_TOLERANCE;
use articulate::runtime::{FloatingDerivatives, FloatingRobot, GenericFloating, Model};
use nalgebra::DMatrix;
use serde_json::Value;

mod json;
use json::{matrix, max_error, row_major, vector};

articulate::robot!(
    AnymalC,
    urdf = "tests/data/anymal_c.urdf",
    floating = true,
    frames = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]
);
articulate::robot!(
    AnymalAsWritten,
    urdf = "tests/data/anymal_c.urdf",
    floating = true,
    snap = 0,
    derivatives = true,
    frames = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]
);
articulate::robot!(
    G1,
    urdf = "tests/data/g1.urdf",
    floating = true,
    derivatives = true,
    frames = ["left_ankle_roll_link", "right_ankle_roll_link", "left_rubber_hand", "right_rubber_hand"]
);

/// Absolute on poses and Jacobians, relative to max(1, |value|) on dynamics.
const TOL: f64 = 1e-12;
/// Forward dynamics: rounding amplified by the condition number of `M` (as in `tests/floating.rs`).
const ABA_TOL: f64 = 1e-11;

/// The engine's robot, its angles read as written or, `snapped`, as `robot!` reads them.
fn generic<const N: usize, const NQ: usize, const NV: usize>(robot: &str, snapped: bool) -> GenericFloating<N, NQ, NV> {
    let path = format!("{}/tests/data/{robot}.urdf", env!("CARGO_MANIFEST_DIR"));
    let snap = if snapped { SNAP_TOLERANCE } else { 0.0 };
    let model = Model::from_urdf_file(path, &UrdfOptions::floating().snap(snap)).unwrap();
    let o = json::read(&format!("floating/{robot}.json"));
    let frames: Vec<&str> = o["frames"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
    GenericFloating::new(model, &frames).unwrap()
}

fn column_major_to_rows(r: usize, c: usize, m: &[f64]) -> Vec<f64> {
    row_major(&DMatrix::from_column_slice(r, c, m))
}

/// Every quantity of every oracle sample of `robot`, through the trait; the worst error.
fn check<R, const N: usize, const NQ: usize, const NV: usize>(r: &R, robot: &str) -> f64
where
    R: FloatingRobot<N, NQ, NV, Scalar = f64>,
{
    let o = json::read(&format!("floating/{robot}.json"));
    let names: Vec<&str> = o["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(r.joint_names().to_vec(), names, "{robot}: joint order");
    let frames: Vec<&str> = o["frames"].as_array().unwrap().iter().map(|f| f.as_str().unwrap()).collect();
    assert_eq!((0..r.frame_count()).map(|k| r.frame_name(k).unwrap()).collect::<Vec<_>>(), frames);
    let mut worst = 0.0f64;
    for (k, s) in o["samples"].as_array().unwrap().iter().enumerate() {
        let q: [f64; NQ] = vector(&s["q"]).try_into().unwrap();
        let v: [f64; NV] = vector(&s["qd"]).try_into().unwrap();
        let a: [f64; NV] = vector(&s["qdd"]).try_into().unwrap();
        let tau: [f64; NV] = vector(&s["aba_tau"]).try_into().unwrap();
        let mut err = |what: &str, got: &[f64], expected: &[f64], relative: bool| {
            let e = max_error(got, expected, relative);
            let tol = if what == "ABA" { ABA_TOL } else { TOL };
            assert!(e <= tol, "{robot} sample {k}: {what} off by {e:e}");
            worst = worst.max(e);
        };
        let rows = |m: &Value| row_major(&matrix(m));
        for (f, (p, j)) in
            s["frame_poses"].as_array().unwrap().iter().zip(s["frame_jacobians"].as_array().unwrap()).enumerate()
        {
            err("frame pose", r.frame_pose(&q, f).to_homogeneous().transpose().as_slice(), &rows(p), false);
            err("frame Jacobian", &column_major_to_rows(6, NV, r.frame_jacobian(&q, f).as_slice()), &rows(j), false);
        }
        err("mass matrix", &column_major_to_rows(NV, NV, r.mass_matrix(&q).as_slice()), &rows(&s["mass_matrix"]), true);
        err("RNEA", r.rnea(&q, &v, &a).as_slice(), &vector(&s["rnea_tau"]), true);
        err("gravity", r.gravity(&q).as_slice(), &vector(&s["gravity_tau"]), true);
        err("nonlinear effects", r.nonlinear_effects(&q, &v).as_slice(), &vector(&s["nonlinear_effects"]), true);
        err("ABA", r.forward_dynamics(&q, &v, &tau).as_slice(), &vector(&s["aba_qdd"]), true);
        err("centre of mass", r.center_of_mass(&q).as_slice(), &vector(&s["com"]), false);
        let jc = r.center_of_mass_jacobian(&q);
        err("CoM Jacobian", &column_major_to_rows(3, NV, jc.as_slice()), &rows(&s["com_jacobian"]), false);
        let ag = r.centroidal_momentum_matrix(&q);
        err("A_g", &column_major_to_rows(6, NV, ag.as_slice()), &rows(&s["centroidal_momentum_matrix"]), true);
        err("h_g", r.centroidal_momentum(&q, &v).as_slice(), &vector(&s["centroidal_momentum"]), true);
        err("kinetic energy", &[r.kinetic_energy(&q, &v)], &[s["kinetic_energy"].as_f64().unwrap()], true);
        err("potential energy", &[r.potential_energy(&q)], &[s["potential_energy"].as_f64().unwrap()], true);
    }
    worst
}

/// RNEA's and forward dynamics' derivatives against Pinocchio's
/// (`tests/oracle/floating/<robot>.derivatives.json`), relative to the largest
/// entry, through the `FloatingDerivatives` trait; the worst error.
fn check_derivatives<R, const N: usize, const NQ: usize, const NV: usize>(r: &R, robot: &str) -> f64
where
    R: FloatingDerivatives<N, NQ, NV, Scalar = f64>,
{
    let (o, d) =
        (json::read(&format!("floating/{robot}.json")), json::read(&format!("floating/{robot}.derivatives.json")));
    let mut worst = 0.0f64;
    for (k, (s, x)) in o["samples"].as_array().unwrap().iter().zip(d["samples"].as_array().unwrap()).enumerate() {
        let q: [f64; NQ] = vector(&s["q"]).try_into().unwrap();
        let v: [f64; NV] = vector(&s["qd"]).try_into().unwrap();
        let a: [f64; NV] = vector(&s["qdd"]).try_into().unwrap();
        let tau: [f64; NV] = vector(&s["aba_tau"]).try_into().unwrap();
        let mut err = |what: &str, got: &[f64], key: &str, tol: f64| {
            let expected = row_major(&matrix(&x[key]));
            let scale = expected.iter().fold(1.0f64, |m, e| m.max(e.abs()));
            let e = max_error(&column_major_to_rows(NV, NV, got), &expected, false) / scale;
            assert!(e <= tol, "{robot} sample {k}: {what} off by {e:e}");
            worst = worst.max(e);
        };
        let r_d = r.rnea_derivatives(&q, &v, &a);
        err("∂τ/∂q", r_d.dtau_dq.as_slice(), "drnea_dq", TOL);
        err("∂τ/∂v", r_d.dtau_dqd.as_slice(), "drnea_dv", TOL);
        let fd = r.forward_dynamics_derivatives(&q, &v, &tau);
        err("∂a/∂q", fd.dqdd_dq.as_slice(), "daba_dq", ABA_TOL);
        err("∂a/∂v", fd.dqdd_dqd.as_slice(), "daba_dv", ABA_TOL);
        err("M⁻¹", fd.minv.as_slice(), "minv", ABA_TOL);
        err("inverse mass matrix", r.inverse_mass_matrix(&q).as_slice(), "minv", ABA_TOL);
        let e = max_error(fd.qdd.as_slice(), &vector(&s["aba_qdd"]), true);
        assert!(e <= ABA_TOL, "{robot} sample {k}: a off by {e:e}");
    }
    worst
}

/// The generated derivatives and the engine's equal Pinocchio's: the ANYmal's
/// (angles as written) and the G1's; 1.4e-12 seen (the G1's `M⁻¹`, both alike).
#[test]
fn the_generated_floating_derivatives_equal_pinocchio_as_the_engine_does() {
    let generated = check_derivatives(&AnymalAsWritten, "anymal_c");
    let engine = check_derivatives(&generic::<12, 19, 18>("anymal_c", false), "anymal_c");
    println!("anymal_c derivatives: worst error generated {generated:e}, engine {engine:e}");
    let generated = check_derivatives(&G1, "g1");
    let engine = check_derivatives(&generic::<29, 36, 35>("g1", false), "g1");
    println!("g1 derivatives: worst error generated {generated:e}, engine {engine:e}");
}

#[test]
fn the_generated_anymal_equals_pinocchio_as_the_engine_does() {
    let generated = check(&AnymalAsWritten, "anymal_c");
    let engine = check(&generic::<12, 19, 18>("anymal_c", false), "anymal_c");
    println!("anymal_c: worst error generated {generated:e}, engine {engine:e}");
}

#[test]
fn the_generated_g1_equals_pinocchio_as_the_engine_does() {
    let generated = check(&G1, "g1");
    let engine = check(&generic::<29, 36, 35>("g1", false), "g1");
    println!("g1: worst error generated {generated:e}, engine {engine:e}");
}

/// A state in Pinocchio's layout: a random unit quaternion, random joints and rates.
fn random_state<const NQ: usize, const NV: usize>(seed: u64) -> ([f64; NQ], [f64; NV], [f64; NV]) {
    let mut rng = articulate::runtime::ik::random::Xorshift64::new(seed);
    let mut q: [f64; NQ] = std::array::from_fn(|_| rng.range(-2.0, 2.0));
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    q[3..7].iter_mut().for_each(|x| *x /= norm);
    (q, std::array::from_fn(|_| rng.range(-3.0, 3.0)), std::array::from_fn(|_| rng.range(-3.0, 3.0)))
}

/// The largest difference between the generated and the interpreted robot
/// over 20 random states, relative to max(1, |value|).
fn against_engine<A, B, const N: usize, const NQ: usize, const NV: usize>(a: &A, b: &B) -> f64
where
    A: FloatingRobot<N, NQ, NV, Scalar = f64>,
    B: FloatingRobot<N, NQ, NV, Scalar = f64>,
{
    let mut worst = 0.0f64;
    for seed in 1..=20 {
        let (q, v, x) = random_state::<NQ, NV>(seed);
        let mut err = |g: &[f64], e: &[f64]| worst = worst.max(max_error(g, e, true));
        for k in 0..a.frame_count() {
            err(a.frame_pose(&q, k).to_homogeneous().as_slice(), b.frame_pose(&q, k).to_homogeneous().as_slice());
            err(a.frame_jacobian(&q, k).as_slice(), b.frame_jacobian(&q, k).as_slice());
            err(a.frame_jacobian_dot_times_v(&q, &v, k).as_slice(), b.frame_jacobian_dot_times_v(&q, &v, k).as_slice());
        }
        err(a.mass_matrix(&q).as_slice(), b.mass_matrix(&q).as_slice());
        err(a.rnea(&q, &v, &x).as_slice(), b.rnea(&q, &v, &x).as_slice());
        err(a.gravity(&q).as_slice(), b.gravity(&q).as_slice());
        err(a.nonlinear_effects(&q, &v).as_slice(), b.nonlinear_effects(&q, &v).as_slice());
        err(a.center_of_mass(&q).as_slice(), b.center_of_mass(&q).as_slice());
        err(a.center_of_mass_jacobian(&q).as_slice(), b.center_of_mass_jacobian(&q).as_slice());
        err(a.centroidal_momentum_matrix(&q).as_slice(), b.centroidal_momentum_matrix(&q).as_slice());
        err(a.centroidal_momentum(&q, &v).as_slice(), b.centroidal_momentum(&q, &v).as_slice());
        err(&[a.kinetic_energy(&q, &v)], &[b.kinetic_energy(&q, &v)]);
        err(&[a.potential_energy(&q)], &[b.potential_energy(&q)]);
        // forward dynamics relative to the accelerations' size: M's condition number amplifies rounding
        let (fa, fb) = (a.forward_dynamics(&q, &v, &x), b.forward_dynamics(&q, &v, &x));
        err((fa / fb.amax().max(1.0)).as_slice(), (fb / fb.amax().max(1.0)).as_slice());
    }
    worst
}

#[test]
fn the_generated_robots_equal_the_engine_at_random_states() {
    let e = against_engine(&AnymalC, &generic::<12, 19, 18>("anymal_c", true));
    assert!(e <= 1e-12, "anymal_c: generated and engine differ by {e:e}");
    let e = against_engine(&G1, &generic::<29, 36, 35>("g1", true));
    assert!(e <= 1e-12, "g1: generated and engine differ by {e:e}");
}

#[test]
fn a_non_unit_quaternion_or_a_frame_out_of_range_gives_nan() {
    let (mut q, v, a) = random_state::<19, 18>(3);
    assert!(AnymalC.frame_pose(&q, 4).trans.x.is_nan(), "frame 4 of 4");
    assert!(AnymalC.frame_jacobian(&q, 9).iter().all(|x| x.is_nan()));
    assert!(!AnymalC.frame_jacobian(&q, 3)[(0, 0)].is_nan());
    q[6] *= 1.01;
    let r = &AnymalC;
    let all_nan = |x: &[f64]| x.iter().all(|x| x.is_nan());
    assert!(all_nan(r.mass_matrix(&q).as_slice()), "M's base block is constant: NaN all the same");
    assert!(all_nan(r.rnea(&q, &v, &a).as_slice()));
    assert!(all_nan(r.forward_dynamics(&q, &v, &a).as_slice()));
    assert!(all_nan(r.frame_jacobian(&q, 0).as_slice()));
    assert!(all_nan(r.centroidal_momentum_matrix(&q).as_slice()));
    assert!(r.kinetic_energy(&q, &v).is_nan() && r.potential_energy(&q).is_nan());
    let mut poses = [articulate::runtime::spatial::Transform::identity(); 4];
    AnymalC::frame_poses(&q, &mut poses);
    assert!(poses.iter().all(|p| p.trans.x.is_nan()));
    // a quaternion within the tolerance is read normalised, as the engine reads it
    let (mut q, _, _) = random_state::<19, 18>(4);
    let m = r.mass_matrix(&q);
    q[3..7].iter_mut().for_each(|x| *x *= 1.0 + 1e-7);
    assert!(max_error(r.mass_matrix(&q).as_slice(), m.as_slice(), true) < 1e-12);
}

#[test]
fn the_constants_describe_the_robot() {
    assert_eq!((AnymalC::DOF, AnymalC::NQ, AnymalC::NV), (12, 19, 18));
    assert_eq!((G1::DOF, G1::NQ, G1::NV), (29, 36, 35));
    assert_eq!(AnymalC::FRAME_NAMES[3], "RH_FOOT");
    let o = json::read("floating/anymal_c.json");
    assert!((AnymalC::TOTAL_MASS - o["total_mass"].as_f64().unwrap()).abs() < 1e-12);
    assert_eq!(AnymalC::GRAVITY.to_vec(), vector(&o["gravity"]));
}

#[test]
fn several_frames_in_one_call_are_the_frames_one_by_one() {
    let (q, v, _) = random_state::<19, 18>(5);
    let engine = generic::<12, 19, 18>("anymal_c", true);
    let frames = [3, 0, 7]; // 7: out of range
    let mut poses = [articulate::runtime::spatial::Transform::identity(); 3];
    let mut jacobians = [nalgebra::SMatrix::<f64, 6, 18>::zeros(); 3];
    let mut drifts = [nalgebra::SVector::<f64, 6>::zeros(); 3];
    for r in [&AnymalC as &dyn FloatingRobot<12, 19, 18, Scalar = f64>, &engine] {
        r.frame_poses(&q, &frames, &mut poses);
        r.frame_jacobians(&q, &frames, &mut jacobians);
        r.frame_jacobians_dot_times_v(&q, &v, &frames, &mut drifts);
        for (i, &k) in frames[..2].iter().enumerate() {
            assert!(
                max_error(
                    poses[i].to_homogeneous().as_slice(),
                    AnymalC.frame_pose(&q, k).to_homogeneous().as_slice(),
                    true
                ) < 1e-12
            );
            assert!(max_error(jacobians[i].as_slice(), AnymalC.frame_jacobian(&q, k).as_slice(), true) < 1e-12);
            assert!(
                max_error(drifts[i].as_slice(), AnymalC.frame_jacobian_dot_times_v(&q, &v, k).as_slice(), true) < 1e-12
            );
        }
        assert!(poses[2].trans.x.is_nan() && jacobians[2][(0, 0)].is_nan() && drifts[2][0].is_nan());
    }
}
