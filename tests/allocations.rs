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

#[test]
fn the_floating_base_engine_does_not_allocate() {
    use articulate::runtime::floating::*;
    let path = format!("{}/tests/data/anymal_c.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap();
    let mut data = FloatingData::new(&model);
    let q: Vec<f64> = [&[0.1, -0.2, 0.5, 0.0, 0.6, 0.0, 0.8][..], &[0.2; 12]].concat();
    let v: Vec<f64> = (0..18).map(|i| 0.1 * i as f64 - 0.8).collect();
    let foot = model.frame_id("LF_FOOT").unwrap();
    type FloatingCall<'a> = dyn FnMut(&mut FloatingData<f64>) + 'a;
    let calls: [(&str, &mut FloatingCall); 12] = [
        ("forward_kinematics", &mut |d| {
            forward_kinematics(&model, d, &q).unwrap();
        }),
        ("frame_jacobian", &mut |d| {
            frame_jacobian(&model, d, &q, foot).unwrap();
        }),
        ("frame_jacobian_dot_times_v", &mut |d| {
            frame_jacobian_dot_times_v(&model, d, &q, &v, foot).unwrap();
        }),
        ("crba", &mut |d| {
            crba(&model, d, &q).unwrap();
        }),
        ("rnea", &mut |d| {
            rnea(&model, d, &q, &v, &v).unwrap();
        }),
        ("gravity and nonlinear effects", &mut |d| {
            gravity(&model, d, &q).unwrap();
            nonlinear_effects(&model, d, &q, &v).unwrap();
        }),
        ("aba", &mut |d| {
            aba(&model, d, &q, &v, &v).unwrap();
        }),
        ("centre of mass", &mut |d| {
            center_of_mass_jacobian(&model, d, &q).unwrap();
        }),
        ("centroidal", &mut |d| {
            centroidal_momentum_matrix(&model, d, &q).unwrap();
            centroidal_momentum(&model, d, &q, &v).unwrap();
        }),
        ("energies", &mut |d| {
            kinetic_energy(&model, d, &q, &v).unwrap();
            potential_energy(&model, d, &q).unwrap();
        }),
        ("rnea_derivatives", &mut |d| {
            rnea_derivatives(&model, d, &q, &v, &v).unwrap();
        }),
        ("aba_derivatives and mass_matrix_inverse", &mut |d| {
            aba_derivatives(&model, d, &q, &v, &v).unwrap();
            mass_matrix_inverse(&model, d, &q).unwrap();
        }),
    ];
    for (name, call) in calls {
        assert_eq!(allocations(|| call(&mut data)), 0, "floating {name} allocated");
    }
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

articulate::robot!(
    AnymalC,
    urdf = "tests/data/anymal_c.urdf",
    floating = true,
    derivatives = true,
    frames = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"]
);

/// Every method of the `FloatingRobot` and `FloatingDerivatives` traits on `r`, once per frame.
fn every_floating_function<
    const N: usize,
    const NQ: usize,
    const NV: usize,
    R: articulate::runtime::FloatingDerivatives<N, NQ, NV, Scalar = f64>,
>(
    r: &R,
) {
    let mut q: [f64; NQ] = core::array::from_fn(|i| 0.1 * i as f64 - 0.3);
    q[3..7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    let v: [f64; NV] = core::array::from_fn(|i| 0.2 - 0.05 * i as f64);
    for k in 0..r.frame_count() {
        std::hint::black_box((r.frame_pose(&q, k), r.frame_jacobian(&q, k), r.frame_jacobian_dot_times_v(&q, &v, k)));
    }
    std::hint::black_box((
        r.mass_matrix(&q),
        r.rnea(&q, &v, &v),
        r.gravity(&q),
        r.nonlinear_effects(&q, &v),
        r.forward_dynamics(&q, &v, &v),
        r.center_of_mass(&q),
        r.center_of_mass_jacobian(&q),
        r.centroidal_momentum_matrix(&q),
        r.centroidal_momentum(&q, &v),
        r.kinetic_energy(&q, &v),
        r.potential_energy(&q),
    ));
    std::hint::black_box((
        r.rnea_derivatives(&q, &v, &v),
        r.forward_dynamics_derivatives(&q, &v, &v),
        r.inverse_mass_matrix(&q),
    ));
}

#[test]
fn generated_floating_code_does_not_allocate() {
    assert_eq!(allocations(|| every_floating_function(&AnymalC)), 0, "AnymalC allocated");
}

#[test]
fn contacts_and_the_balance_controller_do_not_allocate() {
    use articulate::runtime::balance::Balance;
    use articulate::runtime::contact::{self, ContactRows, FrictionCone};
    use articulate::runtime::floating::{contact_dynamics, ContactData, FloatingData};
    use articulate::runtime::qp::ActiveSet;
    use articulate::runtime::GenericFloating;
    use nalgebra::{Rotation3, SVector, Vector3};
    let path = format!("{}/tests/data/anymal_c.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = Model::from_urdf_file(path, &UrdfOptions::floating()).unwrap();
    let feet = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"];
    let frames: Vec<usize> = feet.iter().map(|f| model.frame_id(f).unwrap()).collect();
    let (mut data, mut contacts) = (FloatingData::new(&model), ContactData::new(&model, &frames).unwrap());
    let robot = GenericFloating::<12, 19, 18>::new(model.clone(), &feet).unwrap();
    let mut q = [0.0; 19];
    q[2..7].copy_from_slice(&[0.5, 0.0, 0.0, 0.0, 1.0]);
    q[7..].copy_from_slice(&[0.0, 0.6, -1.2, 0.0, -0.6, 1.2, 0.0, 0.6, -1.2, 0.0, -0.6, 1.2]);
    let v: [f64; 18] = core::array::from_fn(|i| 0.01 * i as f64 - 0.08);
    let all = [0, 1, 2, 3];
    let cone = FrictionCone { mu: 0.6, facets: 4 };
    let balance = Balance {
        com_target: Vector3::new(0.0, 0.0, 0.5),
        orientation_target: Rotation3::identity(),
        com_gains: [100.0, 20.0],
        orientation_gains: [100.0, 20.0],
        cone,
        limits: [80.0; 12],
        regularisation: 1e-4,
    };
    let engine = allocations(|| {
        contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &[0.0; 18]).unwrap();
    });
    let over_the_trait = allocations(|| {
        contact::contact_dynamics::<12, 19, 18, 4, 12>(&robot, &q, &v, &[0.0; 18], &all).unwrap();
        let rows = ContactRows::<18, 12>::new(&robot, &q, &v, &[0.0; 18], &all).unwrap();
        let _: (SVector<f64, 12>, _) = contact::contact_inverse_dynamics(&rows).unwrap();
        contact::contact_inverse_dynamics_qp::<18, 12, 12, 40>(&rows, &cone, &[80.0; 12]).unwrap();
        balance.command::<19, 18, 4, 12, 40>(&robot, &q, &v, &all, ActiveSet::EMPTY).unwrap();
    });
    assert_eq!((engine, over_the_trait), (0, 0), "contacts allocated");
}

/// Every batch function of `b` over 4k + 3 states, once.
fn every_batch<B: articulate::runtime::batch::Batch<7>>(b: &B, states: &[[f64; 7]], out: &mut Outputs) {
    b.fk_batch(states, &mut out.0).unwrap();
    b.jacobian_batch(states, &mut out.1).unwrap();
    b.mass_matrix_batch(states, &mut out.2).unwrap();
    b.rnea_batch(states, states, states, &mut out.3).unwrap();
    b.gravity_batch(states, &mut out.3).unwrap();
    b.forward_dynamics_batch(states, states, states, &mut out.3).unwrap();
}

type Outputs = (
    Vec<articulate::runtime::spatial::Transform<f64>>,
    Vec<nalgebra::SMatrix<f64, 6, 7>>,
    Vec<nalgebra::SMatrix<f64, 7, 7>>,
    Vec<nalgebra::SVector<f64, 7>>,
);

#[test]
fn batches_do_not_allocate() {
    use articulate::robots::{models, Panda};
    let states: Vec<[f64; 7]> = (0..103).map(|i| core::array::from_fn(|j| 0.01 * (i * 7 + j) as f64 - 1.0)).collect();
    let n = states.len();
    let mut out: Outputs = (
        vec![articulate::runtime::spatial::Transform::identity(); n],
        vec![nalgebra::SMatrix::zeros(); n],
        vec![nalgebra::SMatrix::zeros(); n],
        vec![nalgebra::SVector::zeros(); n],
    );
    assert_eq!(allocations(|| every_batch(&Panda, &states, &mut out)), 0, "the Panda's lanes allocated");
    let engine = articulate::runtime::GenericRobot::<7>::new(models::panda()).unwrap();
    assert_eq!(allocations(|| every_batch(&engine, &states, &mut out)), 0, "the engine's batch allocated");
}
