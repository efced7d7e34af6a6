//! Rigid point contacts on the ANYmal C (its four feet): forward dynamics with
//! contacts holds the feet still (`Jc q̈ + J̇c v = 0`) under the forces it
//! returns (`M q̈ + C v + g = τ + Jcᵀ λ`), at the oracle's 20 random states,
//! in the engine and over `FloatingRobot`; inverse dynamics with the base
//! unactuated (least squares and the friction-cone QP) produces the base's
//! wrench, inside the cones, and says why when it cannot.

use articulate::runtime::contact::{self, ContactRows, FrictionCone};
use articulate::runtime::floating::*;
use articulate::runtime::model::{urdf::UrdfOptions, Problem};
use articulate::runtime::Model;
use nalgebra::{DVector, SVector, Vector3};
use serde_json::Value;
use stance::{robot, standing, ALL, CONE};

mod stance;

fn vector(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

const FEET: [&str; 4] = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"];

fn anymal() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/anymal_c.urdf");
    Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap()
}

fn feet(model: &Model) -> Vec<usize> {
    FEET.iter().map(|f| model.frame_id(f).unwrap()).collect()
}

fn samples() -> Vec<Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/oracle/floating/anymal_c.json");
    let o: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    o["samples"].as_array().unwrap().clone()
}

/// `(‖Jc q̈ + J̇c v‖∞, ‖M q̈ + C v + g − τ − Jcᵀ λ‖∞ / max(1, ‖τ‖∞))` of a solution.
fn residuals(
    model: &Model,
    data: &mut FloatingData<f64>,
    c: &ContactData<f64>,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> (f64, f64) {
    let (qdd, lambda) = (c.qdd.clone(), c.forces.clone());
    let hold = (&c.jacobian * &qdd + &c.drift).amax();
    let m = crba(model, data, q).unwrap().clone();
    let nle = nonlinear_effects(model, data, q, v).unwrap().clone();
    let tau = DVector::from_column_slice(tau);
    let balance = (m * qdd + nle - &tau - c.jacobian.transpose() * lambda).amax() / tau.amax().max(1.0);
    (hold, balance)
}

#[test]
fn four_feet_stay_still_under_the_forces_returned() {
    let model = anymal();
    let mut data = FloatingData::new(&model);
    let mut contacts = ContactData::new(&model, &feet(&model)).unwrap();
    let (mut worst_hold, mut worst_balance) = (0.0f64, 0.0f64);
    for s in samples() {
        let (q, v, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["aba_tau"]));
        contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau).unwrap();
        let (hold, balance) = residuals(&model, &mut data, &contacts, &q, &v, &tau);
        worst_hold = worst_hold.max(hold);
        worst_balance = worst_balance.max(balance);
    }
    println!("anymal_c, 4 feet: ‖Jc q̈ + J̇c v‖ {worst_hold:e}, dynamics {worst_balance:e}");
    assert!(worst_hold < 1e-10 && worst_balance < 1e-10, "{worst_hold:e} {worst_balance:e}");
}

#[test]
fn without_contacts_it_is_aba() {
    let model = anymal();
    let mut data = FloatingData::new(&model);
    let mut contacts = ContactData::new(&model, &[]).unwrap();
    for s in samples() {
        let (q, v, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["aba_tau"]));
        let qdd = contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau).unwrap().0.clone();
        let expected = aba(&model, &mut data, &q, &v, &tau).unwrap();
        assert!((qdd - expected).amax() < 1e-10 * expected.amax().max(1.0));
    }
}

#[test]
fn dependent_contacts_are_an_err() {
    let model = anymal();
    let mut data = FloatingData::new(&model);
    let foot = model.frame_id("LF_FOOT").unwrap();
    let mut contacts = ContactData::new(&model, &[foot, foot]).unwrap();
    let s = &samples()[0];
    let (q, v, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["aba_tau"]));
    let e = contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau).unwrap_err();
    assert!(matches!(&e.problem, Problem::DependentContact { frame, axis: 0, .. } if frame == "LF_FOOT"), "{e}");
    assert!(e.to_string().contains("rank-deficient"), "{e}");
    let e = ContactData::<f64>::new(&model, &[model.frames.len()]).unwrap_err();
    assert!(matches!(e.problem, Problem::UnknownFrameIndex { .. }), "{e}");
    let mut contacts = ContactData::new(&model, &[foot]).unwrap();
    let e = contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau[..17]).unwrap_err();
    assert!(matches!(e.problem, Problem::Dimension { what: "tau", .. }), "{e}");
}

/// `‖first 6 rows of M q̈ + C v + g − Jcᵀ λ‖∞`: the base unactuated.
fn base_residual(rows: &ContactRows<18, 12>, lambda: &SVector<f64, 12>) -> f64 {
    (rows.bias - rows.jacobian.transpose() * lambda).fixed_rows::<6>(0).amax()
}

#[test]
fn over_the_trait_it_is_the_engine() {
    let (model, robot) = (anymal(), robot());
    let mut data = FloatingData::new(&model);
    let mut contacts = ContactData::new(&model, &feet(&model)).unwrap();
    for s in samples() {
        let (q, v, tau) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["aba_tau"]));
        let (qdd, lambda) = contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau).unwrap();
        let (q, v, tau): ([f64; 19], [f64; 18], [f64; 18]) =
            (q.try_into().unwrap(), v.try_into().unwrap(), tau.try_into().unwrap());
        let (qdd2, lambda2) = contact::contact_dynamics::<12, 19, 18, 4, 12>(&robot, &q, &v, &tau, &ALL).unwrap();
        assert!((qdd2 - qdd).amax() < 1e-9 * qdd.amax().max(1.0), "{}", (qdd2 - qdd).amax());
        assert!((lambda2 - lambda).amax() < 1e-9 * lambda.amax().max(1.0));
    }
    let e = contact::contact_dynamics::<12, 19, 18, 2, 6>(&robot, &standing(), &[0.0; 18], &[0.0; 18], &[1, 1]);
    assert!(matches!(e.unwrap_err().problem, Problem::DependentContact { axis: 0, .. }));
    let e = contact::contact_dynamics::<12, 19, 18, 1, 3>(&robot, &standing(), &[0.0; 18], &[0.0; 18], &[4]);
    assert!(matches!(e.unwrap_err().problem, Problem::UnknownFrameIndex { index: 4, frames: 4 }));
}

#[test]
fn least_squares_forces_hold_the_base_and_forward_dynamics_agrees() {
    let robot = robot();
    let weight = 9.81 * total_mass(robot.model()).unwrap();
    let q = standing();
    let rows = ContactRows::<18, 12>::new(&robot, &q, &[0.0; 18], &[0.0; 18], &ALL).unwrap();
    let (tau, lambda): (SVector<f64, 12>, _) = contact::contact_inverse_dynamics(&rows).unwrap();
    assert!(base_residual(&rows, &lambda) < 1e-9 * weight);
    let vertical: f64 = (0..4).map(|k| lambda[3 * k + 2]).sum();
    assert!((vertical - weight).abs() < 1e-9 * weight, "{vertical} vs {weight}");
    // those torques, the base unactuated: the robot stays still under the same forces
    let mut full = [0.0; 18];
    full[6..].copy_from_slice(tau.as_slice());
    let (qdd, forces) = contact::contact_dynamics::<12, 19, 18, 4, 12>(&robot, &q, &[0.0; 18], &full, &ALL).unwrap();
    assert!(
        qdd.amax() < 1e-9 && (forces - lambda).amax() < 1e-9 * weight,
        "{} {}",
        qdd.amax(),
        (forces - lambda).amax()
    );
    // at the oracle's random states, any desired acceleration
    for s in samples() {
        let (q, v, a) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        let (q, v, a): ([f64; 19], [f64; 18], [f64; 18]) =
            (q.try_into().unwrap(), v.try_into().unwrap(), a.try_into().unwrap());
        let rows = ContactRows::<18, 12>::new(&robot, &q, &v, &a, &ALL).unwrap();
        let (_, lambda): (SVector<f64, 12>, _) = contact::contact_inverse_dynamics(&rows).unwrap();
        assert!(base_residual(&rows, &lambda) < 1e-9 * rows.bias.amax().max(1.0));
    }
    // one foot cannot turn the base about itself
    let mut a = [0.0; 18];
    a[3] = 1.0;
    let rows = ContactRows::<18, 3>::new(&robot, &q, &[0.0; 18], &a, &[0]).unwrap();
    let e = contact::contact_inverse_dynamics::<18, 3, 12>(&rows).unwrap_err();
    assert!(matches!(e.problem, Problem::UnreachableBaseWrench { .. }), "{e}");
}

#[test]
fn the_qp_keeps_forces_in_their_cones_and_torques_in_their_limits() {
    let robot = robot();
    let q = standing();
    let limits = [80.0; 12];
    let mut a = [0.0; 18];
    a[0] = 2.0; // the base accelerates forward at 2 m/s², and rolls
    a[3] = 1.0;
    let rows = ContactRows::<18, 12>::new(&robot, &q, &[0.0; 18], &a, &ALL).unwrap();
    let (tau, lambda) = contact::contact_inverse_dynamics_qp::<18, 12, 12, 40>(&rows, &CONE, &limits).unwrap();
    let weight = 9.81 * total_mass(robot.model()).unwrap();
    assert!(base_residual(&rows, &lambda) < 1e-9 * weight, "{}", base_residual(&rows, &lambda));
    for k in 0..4 {
        let f = Vector3::new(lambda[3 * k], lambda[3 * k + 1], lambda[3 * k + 2]);
        assert!(CONE.contains(&f, 1e-9 * weight), "foot {k}: {f:?}");
    }
    assert!(tau.iter().all(|t| t.abs() <= 80.0 + 1e-9));
    assert!((tau - rows.torques::<12>(&lambda)).amax() < 1e-12);
}

#[test]
fn infeasible_requests_are_errs() {
    let robot = robot();
    let q = standing();
    let mut a = [0.0; 18];
    a[0] = 3.0; // 3 m/s² forward: |f_x| / f_z = 0.31 on average, the square pyramid allows μ cos(π/4)
    let rows = ContactRows::<18, 12>::new(&robot, &q, &[0.0; 18], &a, &ALL).unwrap();
    let slippery = FrictionCone { mu: 0.3, facets: 4 };
    let e = contact::contact_inverse_dynamics_qp::<18, 12, 12, 40>(&rows, &slippery, &[80.0; 12]).unwrap_err();
    assert!(matches!(e.problem, Problem::InfeasibleContactForces { .. }), "{e}");
    assert!(contact::contact_inverse_dynamics_qp::<18, 12, 12, 40>(&rows, &CONE, &[80.0; 12]).is_ok());
    let e = contact::contact_inverse_dynamics_qp::<18, 12, 12, 40>(&rows, &CONE, &[1.0; 12]).unwrap_err();
    assert!(e.to_string().contains("torque limits"), "{e}");
    let e = contact::contact_inverse_dynamics_qp::<18, 12, 12, 36>(&rows, &CONE, &[80.0; 12]).unwrap_err();
    assert!(matches!(e.problem, Problem::Dimension { expected: 40, got: 36, .. }), "{e}");
    let bad = FrictionCone { mu: 0.6, facets: 2 };
    let e = contact::contact_inverse_dynamics_qp::<18, 12, 12, 32>(&rows, &bad, &[80.0; 12]).unwrap_err();
    assert!(e.to_string().contains("3 facets"), "{e}");
}

#[test]
fn the_quadruped_recovers_from_a_push() {
    let run = stance::simulate(stance::PUSH, 2.0);
    let distance: Vec<f64> = run.com_offset.iter().map(|d| d.norm()).collect();
    let worst = distance.iter().copied().fold(0.0, f64::max);
    let (before, end) = (distance[499], distance[distance.len() - 1]);
    println!(
        "balance: CoM off by {before:e} m at 0.5 s, at most {worst:e} m, {end:e} m at 2 s; \
         cones violated by at most {:e} N, lowest normal force {} N",
        run.outside, run.lowest
    );
    assert!(worst > 5e-3 && worst < 2e-2, "the push moves the CoM by about 1 cm: {worst:e}");
    assert!(end < 1e-5, "back on target 1.4 s after the push: {end:e} m");
    assert!(run.outside < 1e-9, "the simulated contact forces stay inside their cones: {:e}", run.outside);
    assert!(run.lowest > 30.0, "no foot pulls, none lifts: {} N", run.lowest);
}
