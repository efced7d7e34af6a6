//! The generic engine against Pinocchio 4.1 (`tests/oracle/`, see its README):
//! every robot, every sample, every quantity, at 1e-12 (absolute on poses and
//! Jacobians, relative to max(1, |value|) on dynamics; 1.9e-13 seen), as
//! written and read with angles snapped (what the code generator compiles);
//! the derivatives of the dynamics against `<robot>.derivatives.json` likewise.

use articulate::runtime::algorithms::*;
use articulate::runtime::model::SNAP_TOLERANCE;
use articulate::runtime::model::{dh, urdf::UrdfOptions};
use articulate::runtime::Model;
use nalgebra::{DMatrix, Matrix4};
use serde_json::Value;

const TOL: f64 = 1e-12;

/// For models read with angles snapped (what `robot!` compiles): `TOL` plus
/// this gain times the largest angle snapping changed (`Snapping::largest`:
/// 4.9e-12 rad for the URDFs' `1.57079632679`, 6e-17 for an exact-π/2 DH
/// twist): poses move by the angle times the robot's size, and forward
/// dynamics amplifies that by the condition number of `M` (~100 here).
const SNAP_GAIN: f64 = 1e4;

fn descriptions(file: &str) -> String {
    format!("{}/robots/descriptions/{file}", env!("CARGO_MANIFEST_DIR"))
}

fn oracle(robot: &str) -> Value {
    read_oracle(&format!("{robot}.json"))
}

fn read_oracle(file: &str) -> Value {
    let path = format!("{}/tests/oracle/{file}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vector).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn pose(v: &Value) -> Matrix4<f64> {
    let m = matrix(v);
    Matrix4::from_fn(|i, j| m[(i, j)])
}

/// Largest error relative to max(1, |expected|).
fn max_error(got: &[f64], expected: &[f64], relative: bool) -> f64 {
    assert_eq!(got.len(), expected.len());
    got.iter()
        .zip(expected)
        .map(|(g, e)| (g - e).abs() / if relative { e.abs().max(1.0) } else { 1.0 })
        .fold(0.0, f64::max)
}

fn assert_close(what: &str, robot: &str, sample: usize, got: &[f64], expected: &[f64], relative: bool, tol: f64) {
    let err = max_error(got, expected, relative);
    assert!(err <= tol, "{robot} sample {sample}: {what} off by {err:e}\n got {got:?}\n expected {expected:?}");
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

fn check(robot: &str, model: &Model, tol: f64) {
    let o = oracle(robot);
    let names: Vec<&str> = model.joint_names().collect();
    let expected: Vec<&str> = o["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(names, expected, "{robot}: joint order");
    assert!((model.total_mass() - o["total_mass"].as_f64().unwrap()).abs() < 1e-12, "{robot}: total mass");
    assert_eq!(model.tip_frame().name, o["tip_frame"].as_str().unwrap());
    assert_eq!(vector(&o["gravity"]), model.gravity.as_slice());
    let dh_frames: Option<Vec<usize>> = o
        .get("dh_frame_names")
        .map(|n| n.as_array().unwrap().iter().map(|n| model.frame_id(n.as_str().unwrap()).unwrap()).collect());
    let mut data = model.data();
    for (k, s) in o["samples"].as_array().unwrap().iter().enumerate() {
        let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        forward_kinematics(model, &mut data, &q).unwrap();
        for (i, p) in s["joint_poses"].as_array().unwrap().iter().enumerate() {
            let got = data.joint_poses[i].to_homogeneous();
            assert_close(&format!("pose of joint {i}"), robot, k, got.as_slice(), pose(p).as_slice(), false, tol);
        }
        if let Some(ids) = &dh_frames {
            for (p, &f) in s["dh_frame_poses"].as_array().unwrap().iter().zip(ids) {
                let got = data.frame_poses[f].to_homogeneous();
                assert_close(&format!("pose of frame {f}"), robot, k, got.as_slice(), pose(p).as_slice(), false, tol);
            }
        }
        let tip = data.frame_poses[model.tip].to_homogeneous();
        assert_close("tip pose", robot, k, tip.as_slice(), pose(&s["tip_pose"]).as_slice(), false, tol);
        let j = frame_jacobian(model, &mut data, &q, model.tip).unwrap();
        let j = DMatrix::from_fn(6, model.dof(), |r, c| j[(r, c)]);
        assert_close("Jacobian", robot, k, &row_major(&j), &row_major(&matrix(&s["jacobian"])), false, tol);
        let m = crba(model, &mut data, &q).unwrap().clone();
        assert_close("mass matrix", robot, k, &row_major(&m), &row_major(&matrix(&s["mass_matrix"])), true, tol);
        let tau = rnea(model, &mut data, &q, &qd, &qdd).unwrap();
        assert_close("RNEA", robot, k, tau.as_slice(), &vector(&s["rnea_tau"]), true, tol);
        let g = gravity(model, &mut data, &q).unwrap().clone();
        assert_close("gravity", robot, k, g.as_slice(), &vector(&s["gravity_tau"]), true, tol);
        let c = coriolis_matrix(model, &mut data, &q, &qd).unwrap().clone();
        assert_close(
            "Coriolis matrix",
            robot,
            k,
            &row_major(&c),
            &row_major(&matrix(&s["coriolis_matrix"])),
            true,
            tol,
        );
        let cqd = nonlinear_effects(model, &mut data, &q, &qd).unwrap() - &g;
        assert_close("C q̇", robot, k, cqd.as_slice(), &vector(&s["coriolis_times_qd"]), true, tol);
        let cqd_from_c = &c * nalgebra::DVector::from_row_slice(&qd);
        assert_close("C q̇ from C", robot, k, cqd_from_c.as_slice(), &vector(&s["coriolis_times_qd"]), true, tol);
        let aba_tau = vector(&s["aba_tau"]);
        let qdd_aba = aba(model, &mut data, &q, &qd, &aba_tau).unwrap();
        assert_close("ABA", robot, k, qdd_aba.as_slice(), &vector(&s["aba_qdd"]), true, tol);
        let rhs: Vec<f64> = aba_tau
            .iter()
            .zip(nonlinear_effects(model, &mut data, &q, &qd).unwrap().iter())
            .map(|(t, h)| t - h)
            .collect();
        let qdd_ldlt = solve_mass_matrix(model, &mut data, &q, &rhs).unwrap();
        assert_close("M⁻¹ (τ − h)", robot, k, qdd_ldlt.as_slice(), &vector(&s["aba_qdd"]), true, tol);
    }
    check_derivatives(robot, model, tol);
}

/// The derivatives of the dynamics against `<robot>.derivatives.json`
/// (Pinocchio's `computeRNEADerivatives`, `computeABADerivatives`,
/// `computeGeneralizedGravityDerivatives`) at the same samples: `∂τ/∂q`,
/// `∂τ/∂q̇` and `∂g/∂q` entry by entry at `tol` relative to max(1, |value|)
/// (2.6e-14 seen on the models as written); `∂q̈/∂q`, `∂q̈/∂q̇` and `M⁻¹`,
/// which a rounding of `M` moves by its condition number `κ(M)` times as much,
/// norm-wise (largest error over the largest entry) at `tol · κ(M)` (on the
/// models as written 9.1e-13 seen, on the PUMA 560, whose `κ(M)` is the largest).
fn check_derivatives(robot: &str, model: &Model, tol: f64) {
    let o = read_oracle(&format!("{robot}.derivatives.json"));
    let dynamics = oracle(robot);
    let names: Vec<&str> = model.joint_names().collect();
    let expected: Vec<&str> = o["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(names, expected, "{robot}: joint order of the derivatives");
    let mut data = model.data();
    for (k, s) in o["samples"].as_array().unwrap().iter().enumerate() {
        let (q, qd, qdd, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]), vector(&s["aba_tau"]));
        let entries = |what: &str, got: &DMatrix<f64>, key: &str| {
            assert_close(what, robot, k, &row_major(got), &row_major(&matrix(&s[key])), true, tol)
        };
        let eigen = crba(model, &mut data, &q).unwrap().clone().symmetric_eigenvalues();
        let kappa = eigen.max() / eigen.min();
        let normwise = |what: &str, got: &DMatrix<f64>, key: &str| {
            let expected = matrix(&s[key]);
            let err = (got - &expected).amax() / expected.amax();
            assert!(err <= tol * kappa, "{robot} sample {k}: {what} off by {err:e} (κ(M) = {kappa:e})");
        };
        let (dq, dqd) = rnea_derivatives(model, &mut data, &q, &qd, &qdd).unwrap();
        entries("∂τ/∂q", dq, "drnea_dq");
        entries("∂τ/∂q̇", dqd, "drnea_dqd");
        entries("∂g/∂q", gravity_derivatives(model, &mut data, &q).unwrap(), "dgravity_dq");
        let fd = aba_derivatives(model, &mut data, &q, &qd, &tau).unwrap();
        assert_close("q̈", robot, k, fd.qdd.as_slice(), &vector(&dynamics["samples"][k]["aba_qdd"]), true, tol * kappa);
        normwise("∂q̈/∂q", fd.dqdd_dq, "daba_dq");
        normwise("∂q̈/∂q̇", fd.dqdd_dqd, "daba_dqd");
        normwise("M⁻¹", fd.minv, "minv");
        normwise("M⁻¹ (mass_matrix_inverse)", mass_matrix_inverse(model, &mut data, &q).unwrap(), "minv");
    }
}

fn urdf(robot: &str, file: &str, options: UrdfOptions) {
    let model = Model::from_urdf_file(descriptions(file), &options).unwrap();
    check(robot, &model, TOL);
    let snapped = Model::from_urdf_file(descriptions(file), &options.snap(SNAP_TOLERANCE)).unwrap();
    check(robot, &snapped, TOL + SNAP_GAIN * snapped.snapping.largest);
}

fn dh(robot: &str) {
    let path = descriptions(&format!("{robot}.toml"));
    let model = Model::from_dh_file(&path).unwrap();
    check(robot, &model, TOL);
    let snapped = dh::read_file(path.as_ref()).unwrap().snap(SNAP_TOLERANCE).build().unwrap();
    check(robot, &snapped, TOL + SNAP_GAIN * snapped.snapping.largest);
}

#[test]
fn panda() {
    let options = UrdfOptions::chain("panda_link0", "panda_hand_tcp")
        .lock("panda_finger_joint1", 0.0)
        .lock("panda_finger_joint2", 0.0);
    urdf("panda", "panda.urdf", options);
}

#[test]
fn ur5() {
    urdf("ur5", "ur5.urdf", UrdfOptions::tip("tool0"));
}

#[test]
fn iiwa() {
    urdf("iiwa", "iiwa.urdf", UrdfOptions::tip("lbr_iiwa_link_7"));
}

#[test]
fn puma560() {
    dh("puma560");
}

#[test]
fn planar2r() {
    dh("planar2r");
}

#[test]
fn planar3r() {
    dh("planar3r");
}

#[test]
fn panda_mdh() {
    dh("panda_mdh");
}
