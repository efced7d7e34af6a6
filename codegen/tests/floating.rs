//! The floating-base functions (`robot!(.., floating = true)`), traced and
//! interpreted, against the `f64` engine: on the ANYmal C and the G1 at random
//! states (their operation counts asserted exactly), and on random floating trees.

use articulate_codegen::{functions, trace_floating, Counts, Function, Kind, Spec};
use articulate_model::floating::{self as fl, FloatingData};
use articulate_model::model::urdf::UrdfOptions;
use articulate_model::model::{JointKind, ModelBuilder};
use articulate_model::random::Xorshift64;
use articulate_model::spatial::Transform;
use articulate_model::Model;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

const TOL: f64 = 1e-12;

fn robot(name: &str) -> Model {
    let path = format!("{}/../tests/data/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap()
}

/// A random state: `q` with a random unit quaternion, `v`, `a` (or `τ`).
fn state(model: &Model, rng: &mut Xorshift64) -> [Vec<f64>; 3] {
    let (n, nv) = (model.dof(), fl::nv(model));
    let r: Vec<f64> = (0..4).map(|_| rng.range(-1.0, 1.0)).collect();
    let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let p: Vec<f64> = (0..3).map(|_| rng.range(-1.0, 1.0)).collect();
    let joints: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
    let q = [p, r.iter().map(|x| x / norm).collect(), joints].concat();
    let mut v = || (0..nv).map(|_| rng.range(-2.0, 2.0)).collect::<Vec<f64>>();
    [q, v(), v()]
}

/// What the engine computes for `kind` at `x`, laid out as the traced outputs.
fn engine(model: &Model, kind: Kind, frames: &[usize], x: &[Vec<f64>; 3]) -> Vec<f64> {
    let mut d = FloatingData::new(model);
    let (q, v, a) = (&x[0][..], &x[1][..], &x[2][..]);
    let copy = |m: &[f64]| m.to_vec();
    match kind {
        Kind::FramePoses => {
            fl::forward_kinematics(model, &mut d, q).unwrap();
            frames
                .iter()
                .flat_map(|&k| {
                    let p = d.frame_poses[k];
                    let rot: Vec<f64> = (0..3).flat_map(|r| (0..3).map(move |c| p.rot[(r, c)])).collect();
                    [rot, p.trans.as_slice().to_vec()].concat()
                })
                .collect()
        }
        Kind::FrameJacobians => {
            frames.iter().flat_map(|&k| copy(fl::frame_jacobian(model, &mut d, q, k).unwrap().as_slice())).collect()
        }
        Kind::FrameJacobiansDotTimesV => frames
            .iter()
            .flat_map(|&k| copy(fl::frame_jacobian_dot_times_v(model, &mut d, q, v, k).unwrap().as_slice()))
            .collect(),
        Kind::MassMatrix => copy(fl::crba(model, &mut d, q).unwrap().as_slice()),
        Kind::Rnea => copy(fl::rnea(model, &mut d, q, v, a).unwrap().as_slice()),
        Kind::Gravity => copy(fl::gravity(model, &mut d, q).unwrap().as_slice()),
        Kind::NonlinearEffects => copy(fl::nonlinear_effects(model, &mut d, q, v).unwrap().as_slice()),
        Kind::ForwardDynamics => copy(fl::aba(model, &mut d, q, v, a).unwrap().as_slice()),
        Kind::CenterOfMass => copy(fl::center_of_mass(model, &mut d, q).unwrap().as_slice()),
        Kind::CenterOfMassJacobian => copy(fl::center_of_mass_jacobian(model, &mut d, q).unwrap().as_slice()),
        Kind::CentroidalMomentumMatrix => copy(fl::centroidal_momentum_matrix(model, &mut d, q).unwrap().as_slice()),
        Kind::CentroidalMomentum => copy(fl::centroidal_momentum(model, &mut d, q, v).unwrap().as_slice()),
        Kind::KineticEnergy => vec![fl::kinetic_energy(model, &mut d, q, v).unwrap()],
        Kind::PotentialEnergy => vec![fl::potential_energy(model, &mut d, q).unwrap()],
        Kind::SolveMassMatrix => {
            let m = fl::crba(model, &mut d, q).unwrap().clone();
            copy(m.cholesky().unwrap().solve(&nalgebra::DVector::from_column_slice(a)).as_slice())
        }
        Kind::RneaDerivatives => {
            let (dq, dv) = fl::rnea_derivatives(model, &mut d, q, v, a).unwrap();
            [dq.as_slice(), dv.as_slice()].concat()
        }
        Kind::InverseMassMatrix => copy(fl::mass_matrix_inverse(model, &mut d, q).unwrap().as_slice()),
        _ => unreachable!(),
    }
}

/// The largest difference of the traced `f` from the engine at `x`, relative
/// to max(1, the largest entry).
fn error(model: &Model, f: &Function, frames: &[usize], x: &[Vec<f64>; 3]) -> f64 {
    let m = fl::crba(model, &mut FloatingData::new(model), &x[0]).unwrap().as_slice().to_vec();
    let args: Vec<&[f64]> = match f.kind {
        Kind::SolveMassMatrix => vec![&m, &x[2]], // M(q) and a
        _ => x[..f.args.len()].iter().map(Vec::as_slice).collect(),
    };
    let (got, expected) = (f.eval(&args), engine(model, f.kind, frames, x));
    assert_eq!(got.len(), expected.len(), "{:?}: output count", f.kind);
    let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    got.iter().zip(&expected).map(|(g, e)| (g - e).abs() / scale).fold(0.0, f64::max)
}

/// What `robot!(.., floating = true, frames = [..])` generates (forward
/// dynamics composed of the functions it calls; its graph the whole computation).
fn traced(model: &Model, frames: &[usize]) -> Vec<Function> {
    let names = frames.iter().map(|&k| model.frames[k].name.clone()).collect();
    functions(model, &Spec { floating: Some(names), ..Spec::new("R") }).unwrap()
}

/// Multiplications and additions of every floating-base function, in
/// [`Kind::FLOATING`] order, asserted exactly (regression tests of the
/// compiler); forward dynamics' are those of the three functions it calls
/// and its `τ − h`.
const FLOATING_COUNTS: [(&str, [(usize, usize); 15]); 2] = [
    (
        "anymal_c",
        [
            (442, 337),
            (526, 390),
            (871, 642),
            (828, 830),
            (1119, 964),
            (278, 183),
            (1065, 883),
            (2583, 2296),
            (364, 306),
            (573, 428),
            (1263, 1254),
            (1371, 1356),
            (553, 408),
            (355, 292),
            (690, 565),
        ],
    ),
    (
        "g1",
        [
            (669, 455),
            (1168, 812),
            (1410, 963),
            (2436, 2112),
            (2124, 1813),
            (435, 277),
            (2092, 1740),
            (7223, 6232),
            (807, 639),
            (1367, 956),
            (2638, 2500),
            (2848, 2704),
            (1034, 745),
            (798, 625),
            (2695, 2345),
        ],
    ),
];

const FRAMES: [(&str, [&str; 4]); 2] = [
    ("anymal_c", ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]),
    ("g1", ["left_ankle_roll_link", "right_ankle_roll_link", "left_rubber_hand", "right_rubber_hand"]),
];

#[test]
fn the_floating_functions_of_anymal_and_g1_equal_the_engine() {
    let mut failed = false;
    for ((name, frames), (_, counts)) in FRAMES.iter().zip(&FLOATING_COUNTS) {
        let model = robot(name);
        let frames: Vec<usize> = frames.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let fs = traced(&model, &frames);
        let mut rng = Xorshift64::new(7);
        for _ in 0..3 {
            let x = state(&model, &mut rng);
            for f in &fs {
                let e = error(&model, f, &frames, &x);
                assert!(e <= TOL, "{name}: {:?} differs from the engine by {e:e}", f.kind);
            }
        }
        let got: Vec<(usize, usize)> = fs.iter().map(|f| f.counts()).map(|c: Counts| (c.mul, c.add)).collect();
        println!("    (\"{name}\", {got:?}),");
        failed |= got[..] != counts[..];
    }
    assert!(!failed, "the operation counts (mul, add) in Kind::FLOATING order changed: printed above");
}

/// Multiplications and additions of the floating-base derivatives, in
/// [`Kind::FLOATING_DERIVATIVES`] order (forward dynamics' composed: the
/// functions it calls and its two `nv × nv` products), asserted exactly.
const FLOATING_DERIVATIVE_COUNTS: [(usize, usize); 6] =
    [(4493, 4741), (14954, 14766), (2376, 2104), (13786, 13800), (68158, 66689), (9650, 8484)];

/// `derivatives = true` on a floating base: RNEA's derivatives and `M⁻¹` equal
/// the engine's at random states; forward dynamics' derivatives are composed of
/// them (no graph of their own: their count is their calls' and the two products,
/// `n` operations for each entry of `∂τ/∂q` and `∂τ/∂v` not structurally zero).
#[test]
fn the_floating_derivatives_of_anymal_and_g1_equal_the_engine() {
    let mut counts = vec![];
    for (name, frames) in FRAMES {
        let model = robot(name);
        let frames: Vec<usize> = frames.iter().map(|f| model.frame_id(f).unwrap()).collect();
        let names = frames.iter().map(|&k| model.frames[k].name.clone()).collect();
        let mut spec = Spec { floating: Some(names), ..Spec::new("R") };
        spec.functions.extend(Kind::DERIVATIVES);
        let fs = functions(&model, &spec).unwrap();
        let derivatives: Vec<&Function> = fs.iter().filter(|f| Kind::FLOATING_DERIVATIVES.contains(&f.kind)).collect();
        assert_eq!(derivatives.len(), 3, "{name}");
        let mut rng = Xorshift64::new(8);
        for _ in 0..3 {
            let x = state(&model, &mut rng);
            for f in derivatives.iter().filter(|f| f.kind != Kind::ForwardDynamicsDerivatives) {
                let e = error(&model, f, &frames, &x);
                assert!(e <= TOL, "{name}: {:?} differs from the engine by {e:e}", f.kind);
            }
        }
        counts.extend(derivatives.iter().map(|f| (f.counts().mul, f.counts().add)));
    }
    assert_eq!(counts, FLOATING_DERIVATIVE_COUNTS, "(mul, add): ANYmal C, then G1");
}

#[test]
fn a_fixed_base_model_has_no_floating_functions() {
    let model = Model::from_urdf_file(
        format!("{}/../tests/data/anymal_c.urdf", env!("CARGO_MANIFEST_DIR")),
        &UrdfOptions::default(),
    )
    .unwrap();
    let e = trace_floating(&model, Kind::MassMatrix, &[]).unwrap_err();
    assert!(e.to_string().contains("fixed"), "{e}");
}

/// A random tree of `n` joints on a floating base with a body of its own.
fn floating_tree(n: usize, seed: u64) -> Model {
    let mut rng = Xorshift64::new(seed);
    let mut r = |lo: f64, hi: f64| rng.range(lo, hi);
    let mut b = ModelBuilder::new("tree", "base", Vector3::new(0.3, -1.0, -9.81));
    b.floating();
    let inertia = |r: &mut dyn FnMut(f64, f64) -> f64| {
        let d = Vector3::new(r(0.05, 1.0), r(0.05, 1.0), r(0.05, 1.0));
        let rot = Transform::from_xyz_rpy([0.0; 3], [r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0)]).rot;
        rot * Matrix3::from_diagonal(&d) * rot.transpose()
    };
    let base_inertia = inertia(&mut r);
    b.add_body("base", None, &Transform::identity(), r(1.0, 5.0), Vector3::new(r(-0.2, 0.2), 0.0, 0.1), base_inertia)
        .unwrap();
    for i in 0..n {
        // 0: on the base, else below joint p − 1
        let parent = (r(0.0, i as f64 + 1.0) as usize).min(i).checked_sub(1);
        let kind = [JointKind::Revolute, JointKind::Prismatic, JointKind::Continuous][(r(0.0, 3.0) as usize).min(2)];
        let axis = match (r(0.0, 2.0) as usize).min(1) {
            0 => Vector3::ith((r(0.0, 3.0) as usize).min(2), 1.0),
            _ => Vector3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(0.2, 1.0)),
        };
        let placement =
            Transform::from_xyz_rpy([r(-0.5, 0.5), r(-0.5, 0.5), r(-0.5, 0.5)], [r(-3.0, 3.0), 0.0, r(-1.0, 1.0)]);
        let j = b.add_joint(&format!("j{i}"), kind, axis, parent, placement, None).unwrap();
        let com = Transform::from_xyz_rpy([r(-0.3, 0.3), r(-0.3, 0.3), r(-0.3, 0.3)], [0.0; 3]);
        let link_inertia = inertia(&mut r);
        b.add_body(&format!("l{i}"), Some(j), &com, r(0.1, 3.0), Vector3::zeros(), link_inertia).unwrap();
        b.add_frame(&format!("f{i}"), Some(j), placement).unwrap();
    }
    b.build().unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn random_floating_trees(n in 1usize..=6, seed in 1u64..u64::MAX) {
        let model = floating_tree(n, seed);
        let frames: Vec<usize> = (0..model.frames.len()).filter(|k| model.frames[*k].name.starts_with('f')).collect();
        let names = frames.iter().map(|&k| model.frames[k].name.clone()).collect();
        // with the derivatives (forward dynamics' composed of others, no graph to compare)
        let mut spec = Spec { floating: Some(names), ..Spec::new("R") };
        spec.functions.extend(Kind::DERIVATIVES);
        let fs = functions(&model, &spec).unwrap();
        let mut rng = Xorshift64::new(seed ^ 0x5eed);
        let x = state(&model, &mut rng);
        for f in fs.iter().filter(|f| f.kind != Kind::ForwardDynamicsDerivatives) {
            let e = error(&model, f, &frames, &x);
            prop_assert!(e <= TOL, "{:?} differs from the engine by {e:e}", f.kind);
        }
    }
}

/// Multiplications and additions of the nodes `outputs` need.
fn live_counts(graph: &articulate_codegen::expr::Graph, outputs: &[articulate_codegen::expr::Expr]) -> (usize, usize) {
    use articulate_codegen::expr::Node;
    let nodes = graph.nodes();
    let mut needed = vec![false; nodes.len()];
    outputs.iter().for_each(|o| needed[o.0 as usize] = true);
    for i in (0..nodes.len()).rev() {
        if needed[i] {
            nodes[i].operands().for_each(|e| needed[e.0 as usize] = true);
        }
    }
    let count = |f: fn(&Node) -> bool| nodes.iter().zip(&needed).filter(|(n, &k)| k && f(n)).count();
    (count(|n| matches!(n, Node::Mul(..))), count(|n| matches!(n, Node::Add(..) | Node::Sub(..))))
}

/// The figures behind the compiler's choices (`docs/floating-base.md`):
/// forward dynamics by `Lᵀ D L` (traced as one graph) costs fewer operations
/// than the articulated-body algorithm traced the same way, and the centroidal
/// momentum traced on its own fewer than `A_g v`, which it is generated as.
#[test]
fn the_floating_forward_dynamics_costs_less_than_aba() {
    use articulate_codegen::expr::{record, Expr};
    let expected =
        [("anymal_c", (2523, 2248), (4199, 3543), (1141, 970)), ("g1", (6960, 6074), (9175, 7646), (2507, 2070))];
    for (name, ltdl, aba, momentum) in expected {
        let model = robot(name);
        let c = |f: &Function| (f.graph_counts().mul, f.graph_counts().add);
        assert_eq!(c(&trace_floating(&model, Kind::ForwardDynamics, &[]).unwrap()), ltdl, "{name}: Lᵀ D L");
        assert_eq!(c(&trace_floating(&model, Kind::CentroidalMomentum, &[]).unwrap()), momentum, "{name}: h_g");
        let regrouped = model.regrouped();
        let (graph, outputs) = record(|| {
            let x = |a: usize, n: usize| (0..n).map(|i| Expr::input(a, i)).collect::<Vec<_>>();
            let (q, v, tau) = (x(0, fl::nq(&regrouped)), x(1, fl::nv(&regrouped)), x(2, fl::nv(&regrouped)));
            fl::aba(&regrouped, &mut FloatingData::new(&regrouped), &q, &v, &tau).unwrap().as_slice().to_vec()
        });
        assert_eq!(live_counts(&graph, &outputs), aba, "{name}: ABA");
    }
}
