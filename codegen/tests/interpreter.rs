//! The compiler's graphs, interpreted, against the generic engine: the
//! bundled robots (operation counts asserted exactly) and random DH robots
//! with tiny constants, ill-conditioned mass matrices and angles near
//! multiples of π/2.
//!
//! What is held, norm-wise per output (`‖graph − engine‖ ≤ tol · ‖engine‖`,
//! or `tol` times the size of the terms the output sums where it cancels to
//! less, see `natural_scale`):
//! - against the engine on the model as compiled (angles snapped): 1e-12;
//! - against the engine on the model as written: 1e-12 + `SNAP_GAIN · δ`,
//!   `δ` the largest angle snapping changed ([`Snapping::largest`]): a 6e-17
//!   rad change of an exact-π/2 twist is invisible, the UR5's 4.9e-12 rad is not;
//! - forward dynamics, against the engine's `Lᵀ D L` solve: both tolerances
//!   times the condition number `κ(M)`, which amplifies any rounding of `M`.

use articulate_codegen::{functions, Function, Kind, Spec};
use articulate_model::algorithms as alg;
use articulate_model::model::dh::{DhJoint, DhTable};
use articulate_model::model::urdf::{load_str, UrdfOptions};
use articulate_model::model::{dh, Model, Snapping, SNAP_TOLERANCE};
use articulate_model::Data;
use nalgebra::{DVector, Matrix3};
use proptest::prelude::*;

const TOL: f64 = 1e-12;

/// How much a snapped angle of δ rad can change an output, relative: poses
/// move by δ times the distances in the model, dynamics by as much again.
/// (Measured on the UR5 and the iiwa, δ = 4.9e-12: at most 0.024 of the
/// allowance.)
const SNAP_GAIN: f64 = 100.0;

fn description(file: &str) -> String {
    std::fs::read_to_string(format!("{}/../robots/descriptions/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The bundled robots read with angles snapped at `snap`.
fn bundled(snap: f64) -> Vec<(&'static str, Model)> {
    let urdf = |file: &str, options: UrdfOptions| load_str(&description(file), &options.snap(snap)).unwrap();
    let dh = |file: &str| dh::parse_toml(&description(file)).unwrap().snap(snap).build().unwrap();
    let panda = UrdfOptions::tip("panda_hand_tcp").lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    vec![
        ("panda", urdf("panda.urdf", panda)),
        ("ur5", urdf("ur5.urdf", UrdfOptions::tip("tool0"))),
        ("iiwa", urdf("iiwa.urdf", UrdfOptions::tip("lbr_iiwa_link_7"))),
        ("puma560", dh("puma560.toml")),
        ("puma560_notes", dh("puma560_notes.toml")),
        ("planar2r", dh("planar2r.toml")),
        ("planar3r", dh("planar3r.toml")),
        ("panda_mdh", dh("panda_mdh.toml")),
    ]
}

/// The engine's value of `kind`, laid out like the graph's outputs;
/// forward dynamics by `M⁻¹ (τ − h)`, the algorithm the graph unrolls.
fn engine(model: &Model, kind: Kind, args: &[Vec<f64>]) -> Vec<f64> {
    let mut d = model.data();
    let pose = |x: &articulate_model::spatial::Transform<f64>| {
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
        Kind::ForwardDynamics => {
            let h = alg::nonlinear_effects(model, &mut d, &args[0], &args[1]).unwrap().clone();
            let b: Vec<f64> = args[2].iter().zip(h.iter()).map(|(t, h)| t - h).collect();
            alg::solve_mass_matrix(model, &mut d, &args[0], &b).unwrap().as_slice().to_vec()
        }
        Kind::KineticEnergy => vec![alg::kinetic_energy(model, &mut d, &args[0], &args[1]).unwrap()],
        Kind::PotentialEnergy => vec![alg::potential_energy(model, &mut d, &args[0]).unwrap()],
        Kind::Christoffel => alg::christoffel(model, &mut Data::with_christoffel(model), &args[0])
            .unwrap()
            .iter()
            .flat_map(|g| g.as_slice().to_vec())
            .collect(),
        Kind::RneaDerivatives => {
            let (dq, dqd) = alg::rnea_derivatives(model, &mut d, &args[0], &args[1], &args[2]).unwrap();
            dq.iter().chain(dqd.iter()).copied().collect()
        }
        Kind::ForwardDynamicsDerivatives => {
            let r = alg::aba_derivatives(model, &mut d, &args[0], &args[1], &args[2]).unwrap();
            r.qdd.iter().chain(r.dqdd_dq.iter()).chain(r.dqdd_dqd.iter()).chain(r.minv.iter()).copied().collect()
        }
        Kind::GravityDerivatives => alg::gravity_derivatives(model, &mut d, &args[0]).unwrap().as_slice().to_vec(),
        Kind::InverseMassMatrix => alg::mass_matrix_inverse(model, &mut d, &args[0]).unwrap().as_slice().to_vec(),
        Kind::NonlinearEffects => {
            alg::nonlinear_effects(model, &mut d, &args[0], &args[1]).unwrap().as_slice().to_vec()
        }
        k => unreachable!("{k:?} is a floating-base function (codegen/tests/floating.rs)"),
    }
}

/// The 2-norm condition number of `M(q)`.
fn condition(model: &Model, q: &[f64]) -> f64 {
    let m = alg::crba(model, &mut model.data(), q).unwrap().clone();
    let e = m.symmetric_eigenvalues();
    e.max() / e.min()
}

/// The magnitude an output of `kind` is measured against besides its own
/// norm (so that an output that cancels to nearly 0, a Coriolis matrix of
/// one joint, the potential energy of an arm level with its base, `q̈` where
/// `τ` nearly holds gravity, is not held to its own rounding): the sizes of
/// the terms it sums.
fn natural_scale(model: &Model, kind: Kind, state: &[Vec<f64>]) -> f64 {
    let mut d = model.data();
    let poses = alg::forward_kinematics(model, &mut d, &state[0]).unwrap();
    let reach = poses.iter().fold(1.0f64, |r, x| r.max(x.trans.norm()));
    let m = alg::crba(model, &mut d, &state[0]).unwrap().norm();
    let (qd, qdd) = (DVector::from_column_slice(&state[1]).norm(), DVector::from_column_slice(&state[2]).norm());
    let weight = model.total_mass() * model.gravity.norm() * reach;
    let tau = DVector::from_column_slice(&state[2]).norm();
    let h = alg::nonlinear_effects(model, &mut d, &state[0], &state[1]).unwrap().norm();
    match kind {
        Kind::Fk | Kind::FramePoses | Kind::Jacobian => reach,
        Kind::JacobianDotTimesQd => reach * qd * qd,
        Kind::MassMatrix | Kind::Christoffel => m,
        Kind::Coriolis => m * qd,
        Kind::Rnea | Kind::RneaDerivatives => m * (qdd + qd * qd) + weight,
        Kind::Gravity | Kind::PotentialEnergy | Kind::GravityDerivatives => weight,
        // their own norms (and κ(M) in the allowance)
        Kind::ForwardDynamicsDerivatives | Kind::InverseMassMatrix => 0.0,
        Kind::KineticEnergy => m * qd * qd,
        Kind::ForwardDynamics => (tau + h) / m,
        Kind::NonlinearEffects => m * qd * qd + weight,
        k => unreachable!("{k:?} is a floating-base function (codegen/tests/floating.rs)"),
    }
}

/// The largest `‖graph − engine‖ / max(‖engine‖, natural scale)` over the
/// functions, each divided by its allowance (`tol`, times `κ(M)` for forward
/// dynamics); panics past 1.
fn compare(name: &str, fs: &[Function], model: &Model, state: &[Vec<f64>], tol: f64) -> f64 {
    let kappa = condition(model, &state[0]);
    let mut worst: f64 = 0.0;
    for f in fs {
        let args: Vec<&[f64]> = state[..f.kind.args().len()].iter().map(|a| a.as_slice()).collect();
        let got = DVector::from_vec(f.eval(&args));
        let expected = DVector::from_vec(engine(model, f.kind, &state[..f.kind.args().len()]));
        let inverts = [Kind::ForwardDynamics, Kind::ForwardDynamicsDerivatives, Kind::InverseMassMatrix];
        let allowed = if inverts.contains(&f.kind) { tol * kappa } else { tol };
        let scale = expected.norm().max(natural_scale(model, f.kind, state)).max(f64::MIN_POSITIVE);
        let error = (&got - &expected).norm() / scale;
        assert!(
            error <= allowed,
            "{name} {:?}: off by {error:e} relative, allowed {allowed:e} (κ(M) = {kappa:e})",
            f.kind
        );
        worst = worst.max(error / allowed);
    }
    worst
}

fn state(n: usize, seed: f64) -> Vec<Vec<f64>> {
    (0..3).map(|a| (0..n).map(|i| (seed + 1.7 * i as f64 + 2.3 * a as f64).sin() * 1.5).collect()).collect()
}

/// What `robot!` compiles (`Spec::new`: every function).
fn traced(model: &Model) -> Vec<Function> {
    functions(model, &Spec::new("R")).unwrap()
}

/// What `derivatives = true` adds (and `rnea`, which
/// `forward_dynamics_derivatives` calls).
fn derivatives_only(model: &Model) -> Vec<Function> {
    functions(model, &Spec { functions: Kind::DERIVATIVES.to_vec(), ..Spec::new("R") }).unwrap()
}

#[test]
fn bundled_robots_equal_the_engine_as_compiled_and_as_written() {
    for ((name, compiled), (_, written)) in bundled(SNAP_TOLERANCE).into_iter().zip(bundled(0.0)) {
        let mut fs = traced(&compiled);
        fs.extend(derivatives_only(&compiled));
        let delta = compiled.snapping.largest;
        for seed in 0..5 {
            let s = state(compiled.dof(), seed as f64);
            compare(name, &fs, &compiled, &s, TOL);
            compare(name, &fs, &written, &s, TOL + SNAP_GAIN * delta);
        }
    }
}

/// `articulate expand`'s table for the bundled robots: mul, add, neg, div,
/// sin/cos of each function in `Kind::DEFAULT` order. Losing a simplification
/// fails here; a change that saves operations updates it (and the README).
#[rustfmt::skip]
const COUNTS: [(&str, [[usize; 5]; 11]); 8] = [
    ("panda", [
        [92, 50, 2, 0, 7], [98, 64, 16, 0, 7], [102, 69, 12, 0, 6], [236, 139, 3, 0, 7],
        [195, 195, 6, 0, 6], [360, 289, 1, 0, 6], [64, 39, 1, 0, 6], [1358, 1414, 3, 0, 7],
        [673, 571, 0, 6, 6], [171, 116, 0, 0, 6], [51, 36, 0, 0, 6],
    ]),
    ("ur5", [
        [56, 30, 1, 0, 6], [61, 38, 19, 0, 6], [63, 47, 14, 0, 5], [167, 102, 2, 0, 6],
        [88, 84, 2, 0, 5], [178, 128, 0, 0, 5], [11, 6, 1, 0, 3], [365, 256, 8, 0, 5],
        [305, 252, 0, 5, 5], [77, 45, 0, 0, 5], [16, 13, 0, 0, 3],
    ]),
    ("iiwa", [
        [77, 42, 2, 0, 7], [77, 48, 13, 0, 7], [87, 61, 11, 0, 6], [201, 119, 3, 0, 7],
        [147, 137, 3, 0, 5], [261, 200, 1, 0, 6], [43, 23, 1, 0, 5], [1077, 823, 7, 0, 6],
        [515, 417, 0, 5, 6], [112, 71, 0, 0, 5], [40, 28, 0, 0, 5],
    ]),
    ("puma560", [
        [55, 26, 2, 0, 6], [57, 29, 15, 0, 6], [51, 30, 8, 0, 5], [156, 91, 4, 0, 6],
        [85, 84, 5, 0, 4], [194, 148, 2, 0, 5], [29, 12, 1, 0, 4], [480, 350, 15, 0, 5],
        [333, 272, 0, 4, 5], [82, 52, 0, 0, 4], [23, 13, 0, 0, 4],
    ]),
    ("puma560_notes", [
        [55, 26, 1, 0, 6], [57, 28, 12, 0, 6], [51, 28, 6, 0, 5], [156, 91, 4, 0, 6],
        [85, 84, 4, 0, 4], [194, 148, 0, 0, 5], [28, 12, 1, 0, 4], [480, 351, 14, 0, 5],
        [333, 272, 0, 4, 5], [82, 52, 0, 0, 4], [23, 13, 0, 0, 4],
    ]),
    ("planar2r", [
        [6, 4, 1, 0, 2], [6, 4, 2, 0, 2], [6, 6, 1, 0, 2], [15, 8, 0, 0, 2],
        [1, 4, 0, 0, 1], [14, 10, 0, 0, 2], [7, 2, 0, 0, 2], [4, 4, 1, 0, 1],
        [17, 14, 0, 1, 2], [9, 4, 0, 0, 1], [6, 3, 0, 0, 2],
    ]),
    ("planar3r", [
        [12, 8, 1, 0, 3], [12, 8, 3, 0, 3], [12, 12, 1, 0, 3], [30, 18, 0, 0, 3],
        [6, 12, 0, 0, 2], [30, 23, 0, 0, 3], [12, 5, 1, 0, 3], [18, 16, 1, 0, 2],
        [44, 38, 0, 2, 3], [18, 10, 0, 0, 2], [14, 8, 0, 0, 3],
    ]),
    ("panda_mdh", [
        [80, 44, 2, 0, 7], [80, 50, 15, 0, 7], [102, 69, 12, 0, 6], [208, 125, 3, 0, 7],
        [195, 195, 4, 0, 6], [360, 289, 1, 0, 6], [64, 39, 1, 0, 6], [1358, 1414, 4, 0, 7],
        [673, 571, 0, 6, 6], [171, 116, 0, 0, 6], [51, 36, 0, 0, 6],
    ]),
];

/// The bundled robots as `robot!` reads them, each with its row of `table`
/// (one row per robot, in order).
fn with_counts<C: Clone>(table: &[(&str, C)]) -> Vec<(&'static str, Model, C)> {
    let robots = bundled(SNAP_TOLERANCE);
    assert_eq!(robots.len(), table.len(), "a row of counts for every bundled robot");
    let rows = robots.into_iter().zip(table);
    rows.map(|((name, model), (row_name, counts))| {
        assert_eq!(name, *row_name);
        (name, model, counts.clone())
    })
    .collect()
}

#[test]
fn operation_counts_of_the_bundled_robots() {
    let mut failed = false;
    for (name, model, expected) in with_counts(&COUNTS) {
        let counts: Vec<[usize; 5]> = traced(&model)
            .iter()
            .map(|f| {
                let c = f.counts();
                [c.mul, c.add, c.neg, c.div, c.sin_cos]
            })
            .collect();
        println!("    (\"{name}\", {counts:?}),");
        failed |= counts != expected;
    }
    assert!(!failed, "the operation counts (mul, add, neg, div, sin/cos) per function changed: printed above");
}

/// An angle: an exact multiple of π/2 as `f64` writes it, one a file writes
/// to 11 digits (`1.57079632679`: snapped), or any angle.
fn angle() -> impl Strategy<Value = f64> {
    let quarter = |k: i32| k as f64 * std::f64::consts::FRAC_PI_2;
    prop_oneof![
        (-2i32..=2).prop_map(quarter),
        ((-2i32..=2), -1.0..1.0f64).prop_map(move |(k, e)| quarter(k) + e * 5e-12),
        -3.2..3.2f64
    ]
}

/// A length: often 0, sometimes CAD noise (1e-13), else up to 0.8 m.
fn length() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), -1e-13..1e-13f64, -0.8..0.8f64]
}

/// A link: mass over five decades (ill-conditioned mass matrices), principal
/// moments meeting the triangle inequality, products of inertia of CAD noise.
fn row() -> impl Strategy<Value = DhJoint> {
    (
        any::<bool>(),
        length(),
        angle(),
        length(),
        angle(),
        -4.0..1.0f64,
        [length(), length(), length()],
        [0.01..0.3f64, 0.01..0.3, 0.0..1.0],
        [-1e-13..1e-13f64, -1e-13..1e-13, -1e-13..1e-13],
    )
        .prop_map(|(prismatic, a, alpha, d, offset, decade, com, [i1, i2, t], products)| {
            let mass = 10f64.powf(decade);
            let i3 = (i1 - i2).abs() + t * (i1 + i2 - (i1 - i2).abs());
            let [xy, xz, yz] = products;
            let inertia = Matrix3::new(i1, xy, xz, xy, i2, yz, xz, yz, i3) * mass;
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
        let compiled = table.clone().snap(SNAP_TOLERANCE).build().unwrap();
        let written = table.build().unwrap();
        let placements = compiled.joints.iter().map(|j| &j.placement).chain(compiled.frames.iter().map(|f| &f.placement));
        for x in placements {
            let error = (x.rot.transpose() * x.rot - Matrix3::identity()).amax();
            prop_assert!(error <= 4.0 * f64::EPSILON, "a snapped rotation {error:e} from orthonormal");
        }
        let mut fs = traced(&compiled);
        fs.extend(derivatives_only(&compiled));
        let s = state(compiled.dof(), seed);
        compare("random", &fs, &compiled, &s, TOL);
        compare("random", &fs, &written, &s, TOL + SNAP_GAIN * compiled.snapping.largest);
    }
}

/// One joint of a random tree: its parent (taken modulo the joints before
/// it), kind, axis (often a coordinate axis), placement, and its body.
type TreeJoint = (usize, u8, [f64; 3], [f64; 3], [f64; 3], DhJoint);

fn tree_joint() -> impl Strategy<Value = TreeJoint> {
    let axis = prop_oneof![
        (0usize..3, any::<bool>()).prop_map(|(k, s)| {
            let mut a = [0.0; 3];
            a[k] = if s { 1.0 } else { -1.0 };
            a
        }),
        [-1.0..1.0f64, -1.0..1.0, 0.2..1.0]
    ];
    (0usize..8, 0u8..3, axis, [length(), length(), length()], [angle(), angle(), angle()], row())
}

/// A random tree built with `ModelBuilder` (branches, not only chains), the
/// same tiny constants and ill-conditioned masses as the DH rows.
fn tree(joints: &[TreeJoint]) -> Model {
    use articulate_model::model::{JointKind, ModelBuilder};
    use articulate_model::spatial::Transform;
    let mut b = ModelBuilder::new("tree", "base", nalgebra::Vector3::new(0.3, -1.0, -9.81));
    for (i, (parent, kind, axis, xyz, rpy, body)) in joints.iter().enumerate() {
        let parent = (i > 0).then(|| parent % i);
        let kind = [JointKind::Revolute, JointKind::Continuous, JointKind::Prismatic][*kind as usize];
        let placement = Transform::from_xyz_rpy(*xyz, *rpy);
        let j = b.add_joint(&format!("j{i}"), kind, (*axis).into(), parent, placement, None).unwrap();
        let body_frame = Transform::from_xyz_rpy(body.com, [body.alpha, 0.0, body.theta_offset]);
        b.add_body(&format!("l{i}"), Some(j), &body_frame, body.mass, nalgebra::Vector3::zeros(), body.inertia)
            .unwrap();
        b.add_frame(&format!("f{i}"), Some(j), placement).unwrap();
    }
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn random_trees(joints in prop::collection::vec(tree_joint(), 1..=8), seed in 0.0..10.0f64) {
        let model = tree(&joints);
        let mut fs = traced(&model);
        fs.extend(christoffel_only(&model));
        fs.extend(derivatives_only(&model));
        compare("tree", &fs, &model, &state(model.dof(), seed), TOL);
    }
}

/// The Christoffel symbols' operation counts (mul, add, neg, div, sin/cos), a
/// function outside the default set (so outside [`COUNTS`]): for the Panda's
/// 343 symbols fewer than the Coriolis matrix's 49 entries.
const CHRISTOFFEL_COUNTS: [(&str, [usize; 5]); 8] = [
    ("panda", [1351, 1317, 34, 0, 7]),
    ("ur5", [431, 410, 23, 0, 6]),
    ("iiwa", [1102, 1056, 37, 0, 6]),
    ("puma560", [561, 534, 26, 0, 5]),
    ("puma560_notes", [561, 534, 24, 0, 5]),
    ("planar2r", [8, 4, 1, 0, 2]),
    ("planar3r", [20, 18, 3, 0, 3]),
    ("panda_mdh", [1351, 1312, 41, 0, 7]),
];

fn christoffel_only(model: &Model) -> Vec<Function> {
    functions(model, &Spec { functions: vec![Kind::Christoffel], ..Spec::new("R") }).unwrap()
}

#[test]
fn christoffel_symbols_of_the_bundled_robots() {
    for (name, model, expected) in with_counts(&CHRISTOFFEL_COUNTS) {
        let fs = christoffel_only(&model);
        for seed in 0..5 {
            compare(name, &fs, &model, &state(model.dof(), seed as f64), TOL);
        }
        let c = fs[0].counts();
        assert_eq!([c.mul, c.add, c.neg, c.div, c.sin_cos], expected, "{name}: the Christoffel symbols' counts");
    }
}

#[test]
fn an_unsnapped_reading_changes_nothing() {
    let table = dh::parse_toml(&description("puma560.toml")).unwrap();
    assert_eq!(table.clone().snap(0.0).build().unwrap().snapping, Snapping::default());
    assert_eq!(table.clone().build(), table.snap(0.0).build());
}

#[test]
fn the_expansion_is_deterministic() {
    for (name, model) in bundled(SNAP_TOLERANCE).into_iter().take(2) {
        let a = articulate_codegen::expand(&model, &Spec::new("R")).unwrap().to_string();
        let b = articulate_codegen::expand(&model, &Spec::new("R")).unwrap().to_string();
        assert!(a == b, "{name}: two expansions differ");
    }
}

/// The derivatives' operation counts (mul, add, neg, div, sin/cos) in
/// `Kind::DERIVATIVES` order: `rnea_derivatives`, `forward_dynamics_derivatives`
/// (`rnea`, `inverse_mass_matrix` and `rnea_derivatives`, which it calls,
/// `q̈ = M⁻¹ (τ − h)`, and its two products `−M⁻¹ B` over `B`'s entries not
/// structurally zero),
/// `gravity_derivatives`, `inverse_mass_matrix`.
#[rustfmt::skip]
const DERIVATIVE_COUNTS: [(&str, [[usize; 5]; 4]); 8] = [
    ("panda", [[2440, 2402, 26, 0, 7], [3870, 3723, 29, 6, 19], [270, 158, 7, 0, 7], [384, 339, 2, 6, 6]]),
    ("ur5", [[720, 556, 18, 0, 5], [1501, 1279, 22, 5, 15], [12, 5, 0, 0, 3], [177, 163, 4, 5, 5]]),
    ("iiwa", [[2104, 1676, 14, 0, 6], [3315, 2783, 27, 5, 17], [179, 105, 4, 0, 5], [320, 270, 12, 5, 5]]),
    ("puma560", [[921, 721, 21, 0, 5], [1682, 1418, 29, 4, 14], [77, 40, 4, 0, 4], [177, 153, 6, 4, 4]]),
    ("puma560_notes", [[918, 723, 20, 0, 5], [1679, 1420, 26, 4, 14], [78, 40, 6, 0, 4], [177, 153, 6, 4, 4]]),
    ("planar2r", [[21, 12, 3, 0, 2], [58, 48, 4, 1, 5], [6, 2, 0, 0, 2], [5, 6, 1, 1, 1]]),
    ("planar3r", [[60, 42, 5, 0, 3], [171, 149, 7, 2, 8], [12, 5, 0, 0, 3], [21, 21, 2, 2, 2]]),
    ("panda_mdh", [[2440, 2402, 27, 0, 7], [3870, 3723, 31, 6, 19], [270, 158, 7, 0, 7], [384, 339, 3, 6, 6]]),
];

#[test]
fn operation_counts_of_the_derivatives() {
    let mut failed = false;
    for (name, model, expected) in with_counts(&DERIVATIVE_COUNTS) {
        let counts: Vec<[usize; 5]> = derivatives_only(&model)
            .iter()
            .filter(|f| Kind::DERIVATIVES.contains(&f.kind))
            .map(|f| {
                let c = f.counts();
                [c.mul, c.add, c.neg, c.div, c.sin_cos]
            })
            .collect();
        println!("    (\"{name}\", {counts:?}),");
        failed |= counts != expected;
    }
    assert!(!failed, "the derivatives' operation counts (mul, add, neg, div, sin/cos) changed: printed above");
}

/// Forward-mode differentiation of the traced RNEA (`forward_mode`, one
/// tangent pass per entry of `q` and `q̇`), the alternative to tracing the
/// analytical recursions, against what `rnea_derivatives` compiles to (the
/// cheaper of the two, both on the regrouped model): the same values, and the
/// operations (mul + add + neg) of each, `(robot, forward mode, compiled)`.
/// Forward mode is compiled but for the Panda, where the analytical
/// recursions are cheaper.
const FORWARD_MODE_COUNTS: [(&str, usize, usize); 8] = [
    ("panda", 6083, 4868),
    ("ur5", 1294, 1294),
    ("iiwa", 3794, 3794),
    ("puma560", 1663, 1663),
    ("puma560_notes", 1661, 1661),
    ("planar2r", 36, 36),
    ("planar3r", 107, 107),
    ("panda_mdh", 6082, 4869),
];

#[test]
fn forward_mode_of_rnea_against_the_analytical_derivatives() {
    let total = |c: articulate_codegen::Counts| c.mul + c.add + c.neg;
    let mut failed = false;
    for (name, model, (forward_ops, analytical_ops)) in
        with_counts(&FORWARD_MODE_COUNTS.map(|(name, f, a)| (name, (f, a))))
    {
        let rnea = functions(&model, &Spec { functions: vec![Kind::Rnea], ..Spec::new("R") }).unwrap();
        let forward = articulate_codegen::forward_mode(&rnea[0], &[0, 1]);
        let analytical = &derivatives_only(&model)[0];
        for seed in 0..5 {
            let s = state(model.dof(), seed as f64);
            let args: Vec<&[f64]> = s.iter().map(|a| a.as_slice()).collect();
            let (a, b) = (DVector::from_vec(forward.eval(&args)), DVector::from_vec(analytical.eval(&args)));
            let scale = b.norm().max(natural_scale(&model, Kind::Rnea, &s));
            assert!((&a - &b).norm() <= TOL * scale, "{name}: forward mode ≠ analytical");
        }
        assert!(total(analytical.counts()) <= total(forward.counts()), "{name}: the cheaper is compiled");
        let counts = (total(forward.counts()), total(analytical.counts()));
        println!("    (\"{name}\", {}, {}),", counts.0, counts.1);
        failed |= counts != (forward_ops, analytical_ops);
    }
    assert!(!failed, "the forward mode's or the compiled derivatives' operations changed: printed above");
}
