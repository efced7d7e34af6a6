//! The floating-base algorithms trace over the symbolic scalar (the step
//! before `robot!(..., floating = true)`): their graphs on the ANYmal C,
//! interpreted, equal the `f64` engine.

use articulate_codegen::expr::{record, Expr};
use articulate_codegen::function::Shape;
use articulate_codegen::{Function, Kind};
use articulate_model::floating::{self as fl, FloatingData};
use articulate_model::model::urdf::UrdfOptions;
use articulate_model::Model;

fn anymal() -> Model {
    let path = format!("{}/../tests/data/anymal_c.urdf", env!("CARGO_MANIFEST_DIR"));
    Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap()
}

/// The graph of `f` on symbolic `q` (argument 0), `v` (1) and `a` or `τ` (2).
fn traced(model: &Model, kind: Kind, f: impl FnOnce(&mut FloatingData<Expr>, &[Vec<Expr>]) -> Vec<Expr>) -> Function {
    let (graph, outputs) = record(|| {
        let lengths = [fl::nq(model), fl::nv(model), fl::nv(model)];
        let args: Vec<Vec<Expr>> =
            lengths.iter().enumerate().map(|(a, &n)| (0..n).map(|i| Expr::input(a, i)).collect()).collect();
        f(&mut FloatingData::new(model), &args)
    });
    Function {
        kind,
        dof: model.dof(),
        graph,
        shape: Shape::Vector(outputs.len()),
        outputs,
        formulation: None,
        forward_mode: false,
        composed: None,
    }
}

fn close(got: &[f64], expected: &[f64]) -> bool {
    let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    got.len() == expected.len() && got.iter().zip(expected).all(|(g, e)| (g - e).abs() <= 1e-12 * scale)
}

#[test]
fn the_floating_base_algorithms_trace_and_their_graphs_equal_the_engine() {
    let model = anymal();
    let r = [0.1, -0.3, 0.2, 0.9];
    let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let q: Vec<f64> =
        [0.1, -0.2, 0.5].into_iter().chain(r.map(|x| x / norm)).chain((0..12).map(|i| 0.3 * i as f64 - 1.5)).collect();
    let v: Vec<f64> = (0..18).map(|i| (0.7 * i as f64).sin()).collect();
    let a: Vec<f64> = (0..18).map(|i| (0.3 * i as f64 + 1.0).cos()).collect();
    let foot = model.frame_id("LF_FOOT").unwrap();
    let mut data = FloatingData::new(&model);
    let cases: Vec<(Function, Vec<f64>)> = vec![
        (
            traced(&model, Kind::Rnea, |d, x| {
                fl::rnea(&model, d, &x[0], &x[1], &x[2]).unwrap().iter().copied().collect()
            }),
            fl::rnea(&model, &mut data, &q, &v, &a).unwrap().as_slice().to_vec(),
        ),
        (
            traced(&model, Kind::MassMatrix, |d, x| fl::crba(&model, d, &x[0]).unwrap().iter().copied().collect()),
            fl::crba(&model, &mut data, &q).unwrap().as_slice().to_vec(),
        ),
        (
            traced(&model, Kind::ForwardDynamics, |d, x| {
                fl::aba(&model, d, &x[0], &x[1], &x[2]).unwrap().iter().copied().collect()
            }),
            fl::aba(&model, &mut data, &q, &v, &a).unwrap().as_slice().to_vec(),
        ),
        (
            traced(&model, Kind::Jacobian, |d, x| {
                fl::frame_jacobian(&model, d, &x[0], foot).unwrap().iter().copied().collect()
            }),
            fl::frame_jacobian(&model, &mut data, &q, foot).unwrap().as_slice().to_vec(),
        ),
        (
            traced(&model, Kind::Jacobian, |d, x| {
                fl::centroidal_momentum_matrix(&model, d, &x[0]).unwrap().iter().copied().collect()
            }),
            fl::centroidal_momentum_matrix(&model, &mut data, &q).unwrap().as_slice().to_vec(),
        ),
    ];
    for (f, expected) in cases {
        let got = f.eval(&[&q, &v, &a]);
        assert!(close(&got, &expected), "{:?}: the graph differs from the engine", f.kind);
    }
}
