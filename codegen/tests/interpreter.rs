//! The compiler's graphs, interpreted, equal the generic engine (on the same
//! snapped model) to 1e-12 relative: the bundled robots and random DH robots.

use articulate_codegen::{functions, Function, Kind, Spec};
use articulate_runtime::algorithms as alg;
use articulate_runtime::model::dh::{DhJoint, DhTable};
use articulate_runtime::model::urdf::{load_str, UrdfOptions};
use articulate_runtime::model::{dh, Model, SNAP_TOLERANCE};
use nalgebra::Matrix3;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

fn description(file: &str) -> String {
    std::fs::read_to_string(format!("{}/../robots/descriptions/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn bundled() -> Vec<(&'static str, Model)> {
    let panda = UrdfOptions::tip("panda_hand_tcp").lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    vec![
        ("panda", load_str(&description("panda.urdf"), &panda).unwrap()),
        ("ur5", load_str(&description("ur5.urdf"), &UrdfOptions::tip("tool0")).unwrap()),
        ("iiwa", load_str(&description("iiwa.urdf"), &UrdfOptions::tip("lbr_iiwa_link_7")).unwrap()),
        ("puma560", dh::load_str(&description("puma560.toml")).unwrap()),
        ("planar2r", dh::load_str(&description("planar2r.toml")).unwrap()),
        ("planar3r", dh::load_str(&description("planar3r.toml")).unwrap()),
        ("panda_mdh", dh::load_str(&description("panda_mdh.toml")).unwrap()),
    ]
}

/// The engine's value of `kind` (snapped model), laid out like the graph's outputs.
fn engine(model: &Model, kind: Kind, args: &[Vec<f64>]) -> Vec<f64> {
    let mut d = model.data();
    let pose = |x: &articulate_runtime::spatial::Transform<f64>| {
        let mut v: Vec<f64> = (0..9).map(|k| x.rot[(k / 3, k % 3)]).collect();
        v.extend(x.trans.iter());
        v
    };
    match kind {
        Kind::Fk => pose(&alg::forward_kinematics(model, &mut d, &args[0]).unwrap()[model.tip]),
        Kind::FramePoses => alg::forward_kinematics(model, &mut d, &args[0]).unwrap().iter().flat_map(pose).collect(),
        Kind::Jacobian => alg::frame_jacobian(model, &mut d, &args[0], model.tip).unwrap().as_slice().to_vec(),
        Kind::JacobianDotTimesQd => {
            alg::frame_jacobian_dot_times_qd(model, &mut d, &args[0], &args[1], model.tip).unwrap().as_slice().to_vec()
        }
        Kind::MassMatrix => alg::crba(model, &mut d, &args[0]).unwrap().as_slice().to_vec(),
        Kind::Rnea => alg::rnea(model, &mut d, &args[0], &args[1], &args[2]).unwrap().as_slice().to_vec(),
        Kind::Gravity => alg::gravity(model, &mut d, &args[0]).unwrap().as_slice().to_vec(),
        Kind::Coriolis => alg::coriolis_matrix(model, &mut d, &args[0], &args[1]).unwrap().as_slice().to_vec(),
        Kind::ForwardDynamics => alg::aba(model, &mut d, &args[0], &args[1], &args[2]).unwrap().as_slice().to_vec(),
        Kind::KineticEnergy => vec![alg::kinetic_energy(model, &mut d, &args[0], &args[1]).unwrap()],
        Kind::PotentialEnergy => vec![alg::potential_energy(model, &mut d, &args[0]).unwrap()],
    }
}

fn compare(name: &str, model: &Model, fs: &[Function], state: &[Vec<f64>]) {
    let snapped = model.snapped(SNAP_TOLERANCE);
    for f in fs {
        let args: Vec<&[f64]> = state[..f.kind.args().len()].iter().map(|a| a.as_slice()).collect();
        let got = f.eval(&args);
        let expected = engine(&snapped, f.kind, &state[..f.kind.args().len()]);
        assert_eq!(got.len(), expected.len());
        let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert!((g - e).abs() <= TOL * scale, "{name} {:?}[{k}]: {g} vs {e}", f.kind);
        }
    }
}

fn state(n: usize, seed: f64) -> Vec<Vec<f64>> {
    (0..3).map(|a| (0..n).map(|i| (seed + 1.7 * i as f64 + 2.3 * a as f64).sin() * 1.5).collect()).collect()
}

#[test]
fn bundled_robots() {
    for (name, model) in bundled() {
        let fs = functions(&model, &Spec::new("R"));
        for seed in 0..5 {
            compare(name, &model, &fs, &state(model.dof(), seed as f64));
        }
    }
}

#[test]
fn operation_counts_are_small() {
    for (name, model) in bundled() {
        for f in functions(&model, &Spec::new("R")) {
            let c = f.counts();
            eprintln!(
                "{name:10} {:24} {:6} mul {:6} add {:4} neg {:3} div {:2} sincos",
                f.kind.name(),
                c.mul,
                c.add,
                c.neg,
                c.div,
                c.sin_cos
            );
            assert!(c.sin_cos <= model.dof(), "{name} {:?}: one sin/cos per joint", f.kind);
        }
    }
}

/// Random DH parameters: angles often exact multiples of π/2, lengths often 0.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![(-2i32..=2).prop_map(|k| k as f64 * std::f64::consts::FRAC_PI_2), -3.2..3.2f64]
}

fn length() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), -0.8..0.8f64]
}

fn row() -> impl Strategy<Value = DhJoint> {
    (
        any::<bool>(),
        length(),
        angle(),
        length(),
        angle(),
        0.1..4.0f64,
        [length(), length(), length()],
        [0.01..0.3f64, 0.01..0.3, 0.0..1.0],
    )
        .prop_map(|(prismatic, a, alpha, d, offset, mass, com, [i1, i2, t])| {
            let i3 = (i1 - i2).abs() + t * (i1 + i2 - (i1 - i2).abs());
            let inertia = Matrix3::from_diagonal(&[i1, i2, i3].into());
            let j = if prismatic {
                DhJoint::prismatic(a, alpha, offset).d(d)
            } else {
                DhJoint::revolute(a, alpha, d).theta_offset(offset)
            };
            j.body(mass, com, inertia)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn random_dh_robots(modified in any::<bool>(), rows in prop::collection::vec(row(), 1..=12), seed in 0.0..10.0f64) {
        let mut table = if modified { DhTable::modified("random") } else { DhTable::standard("random") };
        table = table.gravity([0.5, -2.0, -9.81]);
        for r in rows {
            table = table.joint(r);
        }
        let model = table.build().unwrap();
        let fs = functions(&model, &Spec::new("R"));
        compare("random", &model, &fs, &state(model.dof(), seed));
    }
}

#[test]
fn the_expansion_is_deterministic() {
    for (name, model) in bundled().into_iter().take(2) {
        let a = articulate_codegen::expand(&model, &Spec::new("R")).to_string();
        let b = articulate_codegen::expand(&model, &Spec::new("R")).to_string();
        assert!(a == b, "{name}: two expansions differ");
    }
}
