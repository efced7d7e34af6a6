//! Floating-base robots, the generated code (`robot!(.., floating = true)`)
//! against the engine, side by side on the ANYmal C and the Unitree G1:
//! `cargo bench --bench floating`; `cargo run --release --example bench_table`
//! prints the table with Pinocchio's column (its `pin_bench_floating`).
//!
//! The derivatives are those of Pinocchio's `computeRNEADerivatives` and
//! `computeABADerivatives` (in `q`'s tangent; `∂a/∂q`, `∂a/∂v` and `M⁻¹`).
//!
//! Each call takes the next of 512 random states, drawn as Pinocchio's peer
//! benchmark draws them: the base anywhere with a random orientation, the
//! joints within their limits, `v` and `a` (or `τ`) in [-2, 2].

use articulate::runtime::floating::*;
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::{FloatingDerivatives, Model};
use criterion::{criterion_group, criterion_main, measurement::WallTime, BenchmarkGroup, Criterion};
use std::hint::black_box;

articulate::robot!(
    AnymalC,
    urdf = "tests/data/anymal_c.urdf",
    floating = true,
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

const STATES: usize = 512;

struct States<const NQ: usize, const NV: usize> {
    q: Vec<[f64; NQ]>,
    v: Vec<[f64; NV]>,
    u: Vec<[f64; NV]>,
}

fn states<const NQ: usize, const NV: usize>(model: &Model) -> States<NQ, NV> {
    let mut rng = Xorshift64::new(0x9E3779B97F4A7C15);
    let mut q = vec![];
    for _ in 0..STATES {
        let mut x = [0.0; NQ];
        x[..3].iter_mut().for_each(|p| *p = rng.range(-1.0, 1.0));
        let r: [f64; 4] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        x[3..7].iter_mut().zip(r).for_each(|(x, r)| *x = r / norm);
        for (x, j) in x[7..].iter_mut().zip(&model.joints) {
            let (lo, hi) = j.limits.map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| (l.lower, l.upper));
            *x = rng.range(lo, hi);
        }
        q.push(x);
    }
    let mut wave = || (0..STATES).map(|_| std::array::from_fn(|_| rng.range(-2.0, 2.0))).collect();
    States { q, v: wave(), u: wave() }
}

/// Benchmarks `f` over the states, cycling; the result is black-boxed by
/// reference (a 35 × 35 mass matrix moved by value would be copied).
fn bench<const NQ: usize, const NV: usize, R>(
    g: &mut BenchmarkGroup<WallTime>,
    id: &str,
    s: &States<NQ, NV>,
    mut f: impl FnMut(&[f64; NQ], &[f64; NV], &[f64; NV]) -> R,
) {
    let mut k = 0;
    g.bench_function(id, |b| {
        b.iter(|| {
            k = (k + 1) % STATES;
            let r = f(black_box(&s.q[k]), black_box(&s.v[k]), black_box(&s.u[k]));
            black_box(&r);
        })
    });
}

fn robot<const N: usize, const NQ: usize, const NV: usize, R: FloatingDerivatives<N, NQ, NV, Scalar = f64>>(
    c: &mut Criterion,
    name: &str,
    generated: R,
    mut frame_poses: impl FnMut(&[f64; NQ]),
    frame_jacobians: impl Fn(&[f64; NQ]) -> [nalgebra::SMatrix<f64, 6, NV>; 4],
) {
    let path = format!("{}/tests/data/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    let model =
        Model::from_urdf_file(path, &UrdfOptions::floating().snap(articulate::runtime::model::SNAP_TOLERANCE)).unwrap();
    let frames: Vec<usize> =
        (0..generated.frame_count()).map(|k| model.frame_id(generated.frame_name(k).unwrap()).unwrap()).collect();
    let s = states::<NQ, NV>(&model);
    let (m, mut d) = (&model, FloatingData::new(&model));
    let mut g = c.benchmark_group(format!("floating_{name}"));
    bench(&mut g, "fk_frames/generated", &s, |q, _, _| frame_poses(q));
    bench(&mut g, "fk_frames/engine", &s, |q, _, _| forward_kinematics(m, &mut d, q).unwrap()[frames[0]]);
    bench(&mut g, "contact_jacobians/generated", &s, |q, _, _| frame_jacobians(q));
    bench(&mut g, "contact_jacobians/engine", &s, |q, _, _| {
        frames.iter().map(|&f| frame_jacobian(m, &mut d, q, f).unwrap()[(0, NV - 1)]).sum::<f64>()
    });
    bench(&mut g, "mass_matrix/generated", &s, |q, _, _| generated.mass_matrix(q));
    bench(&mut g, "mass_matrix/engine", &s, |q, _, _| crba(m, &mut d, q).unwrap()[(0, NV - 1)]);
    bench(&mut g, "rnea/generated", &s, |q, v, a| generated.rnea(q, v, a));
    bench(&mut g, "rnea/engine", &s, |q, v, a| rnea(m, &mut d, q, v, a).unwrap()[0]);
    bench(&mut g, "gravity/generated", &s, |q, _, _| generated.gravity(q));
    bench(&mut g, "gravity/engine", &s, |q, _, _| gravity(m, &mut d, q).unwrap()[0]);
    bench(&mut g, "nonlinear_effects/generated", &s, |q, v, _| generated.nonlinear_effects(q, v));
    bench(&mut g, "nonlinear_effects/engine", &s, |q, v, _| nonlinear_effects(m, &mut d, q, v).unwrap()[0]);
    bench(&mut g, "forward_dynamics/generated", &s, |q, v, u| generated.forward_dynamics(q, v, u));
    bench(&mut g, "forward_dynamics/engine", &s, |q, v, u| aba(m, &mut d, q, v, u).unwrap()[0]);
    bench(&mut g, "com_jacobian/generated", &s, |q, _, _| generated.center_of_mass_jacobian(q));
    bench(&mut g, "com_jacobian/engine", &s, |q, _, _| center_of_mass_jacobian(m, &mut d, q).unwrap()[(0, 0)]);
    // A_g and h_g = A_g v, as Pinocchio's ccrba returns both
    bench(&mut g, "centroidal/generated", &s, |q, v, _| {
        let ag = generated.centroidal_momentum_matrix(q);
        (ag, ag * nalgebra::SVector::from(*v))
    });
    bench(&mut g, "centroidal/engine", &s, |q, v, _| {
        let ag = centroidal_momentum_matrix(m, &mut d, q).unwrap();
        (ag[(0, 0)], (ag * nalgebra::DVector::from_column_slice(v))[0])
    });
    // as Pinocchio's computeRNEADerivatives and computeABADerivatives (∂a/∂q, ∂a/∂v and M⁻¹)
    bench(&mut g, "rnea_derivatives/generated", &s, |q, v, a| generated.rnea_derivatives(q, v, a));
    bench(&mut g, "rnea_derivatives/engine", &s, |q, v, a| rnea_derivatives(m, &mut d, q, v, a).unwrap().0[(0, 0)]);
    bench(&mut g, "forward_dynamics_derivatives/generated", &s, |q, v, u| {
        generated.forward_dynamics_derivatives(q, v, u)
    });
    bench(&mut g, "forward_dynamics_derivatives/engine", &s, |q, v, u| {
        aba_derivatives(m, &mut d, q, v, u).unwrap().dqdd_dq[(0, 0)]
    });
    g.finish();
}

fn floating(c: &mut Criterion) {
    let mut poses = [articulate::runtime::spatial::Transform::identity(); 4];
    robot(
        c,
        "anymal_c",
        AnymalC,
        |q| {
            AnymalC::frame_poses(q, &mut poses);
            black_box(&poses);
        },
        AnymalC::frame_jacobians,
    );
    let mut poses = [articulate::runtime::spatial::Transform::identity(); 4];
    robot(
        c,
        "g1",
        G1,
        |q| {
            G1::frame_poses(q, &mut poses);
            black_box(&poses);
        },
        G1::frame_jacobians,
    );
}

criterion_group!(benches, floating);
criterion_main!(benches);
