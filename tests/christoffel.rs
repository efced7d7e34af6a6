//! The engine's Christoffel symbols on the bundled robots: `Σ_k c_ijk q̇_k` is
//! the Coriolis matrix, `∂M/∂q_k` and the symbols are the central differences
//! of the mass matrix, and a `Data` without the scratch is an error.

use articulate::robots::models;
use articulate::runtime::algorithms::{christoffel, coriolis_matrix, crba};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::{Data, Model};
use nalgebra::DMatrix;

/// `M(q)`.
fn mass(model: &Model, q: &[f64]) -> DMatrix<f64> {
    crba(model, &mut model.data(), q).unwrap().clone()
}

/// `∂M/∂q_k` by a central difference of step `h`, and the symbols from them.
fn differences(model: &Model, q: &[f64], h: f64) -> (Vec<DMatrix<f64>>, Vec<DMatrix<f64>>) {
    let n = model.dof();
    let dm: Vec<DMatrix<f64>> = (0..n)
        .map(|k| {
            let moved = |s: f64| -> Vec<f64> { (0..n).map(|i| q[i] + if i == k { s * h } else { 0.0 }).collect() };
            (mass(model, &moved(1.0)) - mass(model, &moved(-1.0))) / (2.0 * h)
        })
        .collect();
    let c =
        (0..n).map(|k| DMatrix::from_fn(n, n, |i, j| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]))).collect();
    (dm, c)
}

/// The largest entry of `a − b` over the list, relative to the largest of `b` (at least 1).
fn relative(a: &[DMatrix<f64>], b: &[DMatrix<f64>]) -> f64 {
    let scale = b.iter().fold(1.0f64, |s, m| s.max(m.amax()));
    a.iter().zip(b).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max) / scale
}

/// On each bundled robot at 20 random states: the worst `Σ_k q̇_k Γ_k` against
/// `coriolis_matrix`, `∂M/∂q` and `Γ` against central differences of `M`.
fn measure() -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    let mut rng = Xorshift64::new(7);
    for (name, model) in models::all() {
        let n = model.dof();
        let mut data = Data::with_christoffel(&model);
        for k in 0..20 {
            let q: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
            let gamma = christoffel(&model, &mut data, &q).unwrap().to_vec();
            let dm = data.mass_matrix_derivative.clone();
            let from_symbols = gamma.iter().zip(&qd).fold(DMatrix::zeros(n, n), |c, (g, v)| c + g * *v);
            let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
            let (fd_dm, fd_gamma) = differences(&model, &q, 1e-6);
            let errors = [relative(&[from_symbols], &[c]), relative(&dm, &fd_dm), relative(&gamma, &fd_gamma)];
            for (w, e) in worst.iter_mut().zip(errors) {
                assert!(e.is_finite(), "{name} at state {k}: {errors:?}");
                *w = w.max(e);
            }
            for (i, g) in gamma.iter().enumerate() {
                for j in 0..n {
                    assert!((0..n).all(|l| g[(l, j)] == gamma[j][(l, i)]), "{name}: c_ijk = c_ikj");
                }
            }
        }
    }
    worst
}

#[test]
fn the_symbols_give_the_coriolis_matrix_and_differentiate_the_mass_matrix() {
    let [coriolis, dm, gamma] = measure();
    println!("bundled robots: Σ q̇_k Γ_k vs C {coriolis:.1e}; ∂M/∂q vs differences {dm:.1e}, Γ {gamma:.1e}");
    assert!(coriolis < 1e-14, "Σ_k q̇_k Γ_k is off the Coriolis matrix by {coriolis:e}");
    assert!(dm < 2e-9 && gamma < 2e-9, "∂M/∂q off by {dm:e}, Γ by {gamma:e}");
}

#[test]
fn the_symbols_need_their_scratch() {
    let model = models::planar2r();
    let e = christoffel(&model, &mut model.data(), &[0.1, 0.2]).unwrap_err().to_string();
    assert!(e.contains("Data::with_christoffel"), "{e}");
    let e = christoffel(&model, &mut Data::with_christoffel(&model), &[0.1]).unwrap_err().to_string();
    assert_eq!(e, "q has 1 entries, the robot needs 2");
}

articulate::robot!(PandaSymbols, urdf = "robots/descriptions/panda.urdf", root = "panda_link0", tip = "panda_hand_tcp",
    lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 }, functions = [christoffel]);
articulate::robot!(
    Puma,
    dh = "robots/descriptions/puma560.toml",
    functions = [
        fk,
        frame_poses,
        jacobian,
        jacobian_dot_times_qd,
        mass_matrix,
        rnea,
        gravity,
        coriolis,
        forward_dynamics,
        kinetic_energy,
        potential_energy,
        christoffel
    ]
);

/// The generated symbols against the engine on the model as compiled, to 1e-12
/// relative to the largest symbol (at least 1).
fn generated_matches<const N: usize>(
    model: &Model,
    generated: impl Fn(&[f64; N]) -> [nalgebra::SMatrix<f64, N, N>; N],
) {
    let mut data = Data::with_christoffel(model);
    let mut rng = Xorshift64::new(11);
    for _ in 0..50 {
        let q: [f64; N] = core::array::from_fn(|_| rng.range(-2.0, 2.0));
        let expected = christoffel(model, &mut data, &q).unwrap().to_vec();
        let got: Vec<DMatrix<f64>> =
            generated(&q).iter().map(|g| DMatrix::from_column_slice(N, N, g.as_slice())).collect();
        assert!(relative(&got, &expected) < 1e-12, "{}: {}", model.name, relative(&got, &expected));
    }
}

#[test]
fn the_generated_symbols_equal_the_engine() {
    generated_matches(&models::compiled::panda(), PandaSymbols::christoffel);
    generated_matches(&models::compiled::puma560(), Puma::christoffel);
    // the default functions are all there: the Robot trait too
    fn coriolis<R: articulate::runtime::Robot<6, Scalar = f64>>(
        r: &R,
        q: &[f64; 6],
        qd: &[f64; 6],
    ) -> nalgebra::Matrix6<f64> {
        r.coriolis(q, qd)
    }
    let (q, qd) = ([0.3, -0.5, 1.2, 0.1, 0.8, -0.4], [0.5, 1.0, -0.7, 0.2, -0.3, 0.9]);
    let from_symbols = Puma::christoffel(&q).iter().zip(qd).fold(nalgebra::Matrix6::zeros(), |c, (g, v)| c + g * v);
    assert!((from_symbols - coriolis(&Puma, &q, &qd)).amax() < 1e-12 * coriolis(&Puma, &q, &qd).amax());
}
