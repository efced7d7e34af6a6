//! The floating-base engine against Pinocchio 4.1 on a free flyer
//! (`tests/oracle/floating/`: anymal_c, 12 joints; g1, 29 joints; see the
//! README there): every sample, every quantity, at `TOL` (absolute on poses
//! and Jacobians, relative to max(1, |value|) on dynamics; 3.4e-14 seen) but
//! forward dynamics, at `ABA_TOL` (1.6e-12 seen, on g1).

use articulate::runtime::floating::*;
use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::Model;
use nalgebra::DMatrix;
use serde_json::Value;

mod json;
use json::{matrix, max_error, row_major, vector};

fn oracle(robot: &str) -> Value {
    json::read(&format!("floating/{robot}.json"))
}

const TOL: f64 = 1e-12;

/// Forward dynamics: rounding amplified by the condition number of `M`
/// (the humanoid's light hands and wrists make it ill-conditioned).
const ABA_TOL: f64 = 1e-11;

fn model(robot: &str) -> Model {
    let path = format!("{}/tests/data/{robot}.urdf", env!("CARGO_MANIFEST_DIR"));
    Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap()
}

/// Compares, and returns the error (for the report of the worst).
fn close(what: &str, robot: &str, sample: usize, got: &[f64], expected: &[f64], relative: bool) -> f64 {
    let err = max_error(got, expected, relative);
    let tol = if what == "ABA" { ABA_TOL } else { TOL };
    assert!(err <= tol, "{robot} sample {sample}: {what} off by {err:e}\n got {got:?}\n expected {expected:?}");
    err
}

fn check(robot: &str) {
    let model = model(robot);
    let o = oracle(robot);
    let names: Vec<&str> = model.joint_names().collect();
    let expected: Vec<&str> = o["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(names, expected, "{robot}: joint order");
    assert_eq!((nq(&model), nv(&model)), (o["nq"].as_u64().unwrap() as usize, o["nv"].as_u64().unwrap() as usize));
    assert!((total_mass(&model).unwrap() - o["total_mass"].as_f64().unwrap()).abs() < 1e-12, "{robot}: mass");
    assert_eq!(vector(&o["gravity"]), model.gravity.as_slice());
    let frames: Vec<usize> =
        o["frames"].as_array().unwrap().iter().map(|n| model.frame_id(n.as_str().unwrap()).unwrap()).collect();
    let mut data = FloatingData::new(&model);
    let (mut worst, mut worst_aba) = (0.0f64, 0.0f64);
    for (k, s) in o["samples"].as_array().unwrap().iter().enumerate() {
        let (q, v, a) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        let mut err = |what: &str, got: &[f64], expected: &[f64], relative| {
            let e = close(what, robot, k, got, expected, relative);
            match what {
                "ABA" => worst_aba = worst_aba.max(e),
                _ => worst = worst.max(e),
            }
        };
        forward_kinematics(&model, &mut data, &q).unwrap();
        for (f, p) in frames.iter().zip(s["frame_poses"].as_array().unwrap()) {
            let got = data.frame_poses[*f].to_homogeneous().transpose();
            err("frame pose", got.as_slice(), &row_major(&matrix(p)), false);
        }
        for (f, j) in frames.iter().zip(s["frame_jacobians"].as_array().unwrap()) {
            let got = frame_jacobian(&model, &mut data, &q, *f).unwrap().clone();
            err(
                "frame Jacobian",
                &row_major(&DMatrix::from_column_slice(6, got.ncols(), got.as_slice())),
                &row_major(&matrix(j)),
                false,
            );
        }
        let m = crba(&model, &mut data, &q).unwrap().clone();
        err("mass matrix", &row_major(&m), &row_major(&matrix(&s["mass_matrix"])), true);
        err("RNEA", rnea(&model, &mut data, &q, &v, &a).unwrap().as_slice(), &vector(&s["rnea_tau"]), true);
        err("gravity", gravity(&model, &mut data, &q).unwrap().as_slice(), &vector(&s["gravity_tau"]), true);
        let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap();
        err("nonlinear effects", nle.as_slice(), &vector(&s["nonlinear_effects"]), true);
        let qdd = aba(&model, &mut data, &q, &v, &vector(&s["aba_tau"])).unwrap();
        err("ABA", qdd.as_slice(), &vector(&s["aba_qdd"]), true);
        let c = center_of_mass(&model, &mut data, &q).unwrap();
        err("centre of mass", c.as_slice(), &vector(&s["com"]), false);
        let jc = center_of_mass_jacobian(&model, &mut data, &q).unwrap().clone();
        err(
            "CoM Jacobian",
            &row_major(&DMatrix::from_column_slice(3, jc.ncols(), jc.as_slice())),
            &row_major(&matrix(&s["com_jacobian"])),
            false,
        );
        let ag = centroidal_momentum_matrix(&model, &mut data, &q).unwrap().clone();
        let ag = DMatrix::from_column_slice(6, ag.ncols(), ag.as_slice());
        err("A_g", &row_major(&ag), &row_major(&matrix(&s["centroidal_momentum_matrix"])), true);
        let h = centroidal_momentum(&model, &mut data, &q, &v).unwrap();
        err("h_g", h.as_slice(), &vector(&s["centroidal_momentum"]), true);
        let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
        err("kinetic energy", &[t], &[s["kinetic_energy"].as_f64().unwrap()], true);
        let u = potential_energy(&model, &mut data, &q).unwrap();
        err("potential energy", &[u], &[s["potential_energy"].as_f64().unwrap()], true);
    }
    println!("{robot}: worst error {worst:e}, of ABA {worst_aba:e}");
}

#[test]
fn anymal_c_equals_pinocchio() {
    check("anymal_c");
}

#[test]
fn g1_equals_pinocchio() {
    check("g1");
}

/// RNEA's and ABA's derivatives (in `q`'s tangent) against Pinocchio's
/// `computeRNEADerivatives` and `computeABADerivatives`
/// (`tests/oracle/floating/<robot>.derivatives.json`, the first 5 samples):
/// relative to the largest entry, RNEA's at `TOL` (1.7e-15 seen), ABA's at `ABA_TOL` (1.4e-12 seen, g1).
#[test]
fn the_floating_base_derivatives_equal_pinocchio() {
    for robot in ["anymal_c", "g1"] {
        let (model, o) = (model(robot), oracle(robot));
        let d = json::read(&format!("floating/{robot}.derivatives.json"));
        let mut data = FloatingData::new(&model);
        let (mut worst, mut worst_aba) = (0.0f64, 0.0f64);
        for (s, r) in o["samples"].as_array().unwrap().iter().zip(d["samples"].as_array().unwrap()) {
            let (q, v, a, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]), vector(&s["aba_tau"]));
            let relative = |got: &DMatrix<f64>, key: &str| {
                let expected = matrix(&r[key]);
                (got - &expected).amax() / expected.amax().max(1.0)
            };
            let (dq, dv) = rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            worst = worst.max(relative(dq, "drnea_dq")).max(relative(dv, "drnea_dv"));
            let fd = aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
            let e =
                relative(fd.dqdd_dq, "daba_dq").max(relative(fd.dqdd_dqd, "daba_dv")).max(relative(fd.minv, "minv"));
            worst_aba = worst_aba.max(e);
        }
        println!("{robot}: RNEA derivatives {worst:e}, ABA derivatives {worst_aba:e}");
        assert!(worst <= TOL && worst_aba <= ABA_TOL, "{robot}: {worst:e}, {worst_aba:e}");
    }
}

#[test]
fn the_generic_floating_robot_is_the_engine() {
    use articulate::runtime::{FloatingRobot, GenericFloating};
    let feet = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"];
    let robot = GenericFloating::<12, 19, 18>::new(model("anymal_c"), &feet).unwrap();
    let o = oracle("anymal_c");
    let s = &o["samples"][3];
    let q: [f64; 19] = vector(&s["q"]).try_into().unwrap();
    let v: [f64; 18] = vector(&s["qd"]).try_into().unwrap();
    assert_eq!(robot.frame_name(1), Some("RF_FOOT"));
    assert_eq!(robot.joint_names()[2], "LF_KFE");
    let m = robot.mass_matrix(&q);
    assert!(
        max_error(
            &row_major(&DMatrix::from_column_slice(18, 18, m.as_slice())),
            &row_major(&matrix(&s["mass_matrix"])),
            true
        ) < TOL
    );
    let j = robot.frame_jacobian(&q, 2);
    assert!(
        max_error(
            &row_major(&DMatrix::from_column_slice(6, 18, j.as_slice())),
            &row_major(&matrix(&s["frame_jacobians"][2])),
            false
        ) < TOL
    );
    // τ = g(q) holds it still, and A_g v = h_g
    let held = robot.forward_dynamics(&q, &[0.0; 18], &robot.gravity(&q).into());
    assert!(held.amax() < 1e-9, "{held}");
    assert!(
        (robot.centroidal_momentum_matrix(&q) * nalgebra::SVector::from(v) - robot.centroidal_momentum(&q, &v)).amax()
            < 1e-12
    );
    // a non-unit quaternion and a frame out of range give NaN; wrong lengths are errors
    let mut bad = q;
    bad[6] += 0.1;
    assert!(robot.check_configuration(&bad).is_err() && robot.gravity(&bad)[0].is_nan());
    assert!(robot.frame_pose(&q, 4).trans.x.is_nan() && robot.frame_name(4).is_none());
    let e = GenericFloating::<12, 19, 19>::new(model("anymal_c"), &feet).unwrap_err();
    assert_eq!(e.to_string(), "NV has 19 entries, the robot needs 18");
    assert!(GenericFloating::<12, 19, 18>::new(model("anymal_c"), &["nose"]).is_err());
}

/// The engine is generic over the scalar: in `f32` it gives the `f64`
/// numbers to `f32`'s precision (5e-7 seen; the quaternion, rounded to `f32`, passes).
#[test]
fn the_floating_base_engine_runs_in_f32() {
    let model = model("g1");
    let o = oracle("g1");
    let s = &o["samples"][5];
    let (q, v, a) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
    let single = |x: &[f64]| x.iter().map(|&x| x as f32).collect::<Vec<f32>>();
    let mut data = FloatingData::<f32>::new(&model);
    let tau: Vec<f64> =
        rnea(&model, &mut data, &single(&q), &single(&v), &single(&a)).unwrap().iter().map(|&x| x as f64).collect();
    assert!(max_error(&tau, &vector(&s["rnea_tau"]), true) < 1e-5);
    let m = crba(&model, &mut data, &single(&q)).unwrap().map(|x| x as f64);
    assert!(max_error(&row_major(&m), &row_major(&matrix(&s["mass_matrix"])), true) < 1e-5);
}

/// Regrouped inertial parameters (`Model::regrouped`) on a floating base: what
/// the root joints' bodies cannot feel joins the base body, so the floating
/// dynamics, energies included, are unchanged.
#[test]
fn regrouping_onto_a_floating_base_keeps_its_dynamics() {
    for robot in ["anymal_c", "g1"] {
        let model = model(robot);
        let regrouped = model.regrouped();
        assert_ne!(regrouped.base, model.base, "{robot}: the base body takes on the root bodies' parts");
        let (mut a, mut b) = (FloatingData::new(&model), FloatingData::new(&regrouped));
        for s in oracle(robot)["samples"].as_array().unwrap().iter().take(5) {
            let (q, v, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
            let m = crba(&model, &mut a, &q).unwrap().clone();
            assert!(max_error(crba(&regrouped, &mut b, &q).unwrap().as_slice(), m.as_slice(), true) <= TOL);
            let tau = rnea(&model, &mut a, &q, &v, &qdd).unwrap().clone();
            assert!(max_error(rnea(&regrouped, &mut b, &q, &v, &qdd).unwrap().as_slice(), tau.as_slice(), true) <= TOL);
            let energy = |m: &Model, d: &mut FloatingData<f64>| {
                kinetic_energy(m, d, &q, &v).unwrap() + potential_energy(m, d, &q).unwrap()
            };
            let e = energy(&model, &mut a);
            assert!((energy(&regrouped, &mut b) - e).abs() <= TOL * e.abs().max(1.0), "{robot}: energy");
        }
    }
}
