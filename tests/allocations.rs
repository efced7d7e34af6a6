//! The hot paths allocate nothing: a counting global allocator watches every
//! call, the engine's once its `Data` exists and the generated code's always.

use articulate::runtime::algorithms::*;
use articulate::runtime::model::urdf::UrdfOptions;
use articulate::runtime::Model;

mod counting;
use counting::allocations;

/// One algorithm call on the scratch.
type Call<'a> = dyn FnMut(&mut articulate::runtime::Data<f64>) + 'a;

#[test]
fn the_engine_does_not_allocate() {
    let path = format!("{}/robots/descriptions/panda.urdf", env!("CARGO_MANIFEST_DIR"));
    let options = UrdfOptions::tip("panda_hand_tcp").lock("panda_finger_joint1", 0.0).lock("panda_finger_joint2", 0.0);
    let model = Model::from_urdf_file(path, &options).unwrap();
    let mut data = model.data();
    let q = [0.1, -0.4, 0.3, -1.8, 0.2, 1.4, 0.5];
    let qd = [0.5, -0.2, 0.1, 0.3, -0.6, 0.2, 0.9];
    let qdd = [1.0, 0.5, -0.5, 0.2, 0.1, -0.3, 0.4];
    let tip = model.tip;
    let calls: [(&str, &mut Call); 14] = [
        ("forward_kinematics", &mut |d| {
            let _ = forward_kinematics(&model, d, &q).unwrap();
        }),
        ("frame_jacobian", &mut |d| {
            let _ = frame_jacobian(&model, d, &q, tip).unwrap();
        }),
        ("frame_jacobian_dot_times_qd", &mut |d| {
            let _ = frame_jacobian_dot_times_qd(&model, d, &q, &qd, tip).unwrap();
        }),
        ("crba", &mut |d| {
            let _ = crba(&model, d, &q).unwrap();
        }),
        ("rnea", &mut |d| {
            let _ = rnea(&model, d, &q, &qd, &qdd).unwrap();
        }),
        ("gravity", &mut |d| {
            let _ = gravity(&model, d, &q).unwrap();
        }),
        ("coriolis_matrix", &mut |d| {
            let _ = coriolis_matrix(&model, d, &q, &qd).unwrap();
        }),
        ("aba", &mut |d| {
            let _ = aba(&model, d, &q, &qd, &qdd).unwrap();
        }),
        ("mass_matrix_inverse", &mut |d| {
            let _ = mass_matrix_inverse(&model, d, &q).unwrap();
        }),
        ("solve_mass_matrix", &mut |d| {
            let _ = solve_mass_matrix(&model, d, &q, &qdd).unwrap();
        }),
        ("rnea_derivatives", &mut |d| {
            let _ = rnea_derivatives(&model, d, &q, &qd, &qdd).unwrap();
        }),
        ("gravity_derivatives", &mut |d| {
            let _ = gravity_derivatives(&model, d, &q).unwrap();
        }),
        ("aba_derivatives", &mut |d| {
            let _ = aba_derivatives(&model, d, &q, &qd, &qdd).unwrap();
        }),
        ("energies", &mut |d| {
            kinetic_energy(&model, d, &q, &qd).unwrap();
            potential_energy(&model, d, &q).unwrap();
        }),
    ];
    for (name, call) in calls {
        assert_eq!(allocations(|| call(&mut data)), 0, "{name} allocated");
    }
    let mut data = articulate::runtime::Data::with_christoffel(&model);
    let symbols = || {
        let _ = christoffel(&model, &mut data, &q).unwrap();
    };
    assert_eq!(allocations(symbols), 0, "christoffel allocated");
    // the counter does count: making a new Data allocates
    assert!(allocations(|| drop(model.data())) > 0);
}

/// Every method of the `Robot` and `Derivatives` traits on `r`, once.
fn every_function<
    const N: usize,
    R: articulate::runtime::Derivatives<N> + articulate::runtime::Robot<N, Scalar = f64>,
>(
    r: &R,
    frames: &mut [articulate::runtime::spatial::Transform<f64>],
) {
    let q: [f64; N] = core::array::from_fn(|i| 0.1 * i as f64 - 0.3);
    let qd: [f64; N] = core::array::from_fn(|i| 0.2 - 0.05 * i as f64);
    std::hint::black_box((
        r.fk(&q),
        r.jacobian(&q),
        r.jacobian_dot_times_qd(&q, &qd),
        r.mass_matrix(&q),
        r.rnea(&q, &qd, &qd),
        r.gravity(&q),
        r.coriolis(&q, &qd),
        r.forward_dynamics(&q, &qd, &qd),
        r.kinetic_energy(&q, &qd),
        r.potential_energy(&q),
    ));
    std::hint::black_box((
        r.rnea_derivatives(&q, &qd, &qd),
        r.forward_dynamics_derivatives(&q, &qd, &qd),
        r.gravity_derivatives(&q),
        r.inverse_mass_matrix(&q),
    ));
    r.frame_poses(&q, frames);
}

#[test]
fn generated_code_does_not_allocate() {
    use articulate::robots::{Panda, Puma560};
    let mut frames = vec![articulate::runtime::spatial::Transform::identity(); Panda::FRAME_NAMES.len()];
    assert_eq!(allocations(|| every_function(&Panda, &mut frames)), 0, "Panda allocated");
    assert_eq!(allocations(|| every_function(&Puma560, &mut frames)), 0, "Puma560 allocated");
}
