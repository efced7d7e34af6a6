//! Batches (`runtime::batch`): every function over 403 states (4 · 100 + 3: a
//! partial group of lanes at the end) equals the one-state function, bit for
//! bit, for the Panda in lanes, the generic engine, and both split over
//! threads, and in lanes for models not written here (the UR5, a leg of the
//! ANYmal C, a CAD-exported pendulum: 6, 3 and 2 joints, so groups of four
//! outputs end partial); slices of the wrong length are errors that write nothing.

use articulate::robots::{models, Panda};
use articulate::runtime::batch::{Batch, LengthMismatch, Parallel};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{GenericRobot, Robot};
use nalgebra::{SMatrix, SVector};

const STATES: usize = 403;

fn states<const N: usize>(seed: u64) -> Vec<[f64; N]> {
    let mut rng = Xorshift64::new(seed);
    (0..STATES).map(|_| core::array::from_fn(|_| rng.range(-2.0, 2.0))).collect()
}

/// Entries of every batch function's results at every state, flat.
fn batch<const N: usize, B: Batch<N>>(
    b: &B,
    q: &[[f64; N]],
    qd: &[[f64; N]],
    u: &[[f64; N]],
) -> Vec<(&'static str, Vec<f64>)> {
    let n = q.len();
    let mut poses = vec![Transform::identity(); n];
    let mut jacobians = vec![SMatrix::<f64, 6, N>::zeros(); n];
    let mut masses = vec![SMatrix::<f64, N, N>::zeros(); n];
    let (mut tau, mut g, mut qdd) =
        (vec![SVector::<f64, N>::zeros(); n], vec![SVector::zeros(); n], vec![SVector::zeros(); n]);
    b.fk_batch(q, &mut poses).unwrap();
    b.jacobian_batch(q, &mut jacobians).unwrap();
    b.mass_matrix_batch(q, &mut masses).unwrap();
    b.rnea_batch(q, qd, u, &mut tau).unwrap();
    b.gravity_batch(q, &mut g).unwrap();
    b.forward_dynamics_batch(q, qd, u, &mut qdd).unwrap();
    vec![
        ("fk", poses.iter().flat_map(|p| p.to_homogeneous().as_slice().to_vec()).collect()),
        ("jacobian", jacobians.iter().flat_map(|m| m.as_slice().to_vec()).collect()),
        ("mass_matrix", masses.iter().flat_map(|m| m.as_slice().to_vec()).collect()),
        ("rnea", tau.iter().flat_map(|v| v.as_slice().to_vec()).collect()),
        ("gravity", g.iter().flat_map(|v| v.as_slice().to_vec()).collect()),
        ("forward_dynamics", qdd.iter().flat_map(|v| v.as_slice().to_vec()).collect()),
    ]
}

/// The same through the one-state functions of `r`.
fn one_by_one<const N: usize, R: Robot<N, Scalar = f64>>(
    r: &R,
    q: &[[f64; N]],
    qd: &[[f64; N]],
    u: &[[f64; N]],
) -> Vec<(&'static str, Vec<f64>)> {
    let each = |f: &dyn Fn(usize) -> Vec<f64>| (0..q.len()).flat_map(f).collect::<Vec<f64>>();
    vec![
        ("fk", each(&|i| r.fk(&q[i]).to_homogeneous().as_slice().to_vec())),
        ("jacobian", each(&|i| r.jacobian(&q[i]).as_slice().to_vec())),
        ("mass_matrix", each(&|i| r.mass_matrix(&q[i]).as_slice().to_vec())),
        ("rnea", each(&|i| r.rnea(&q[i], &qd[i], &u[i]).as_slice().to_vec())),
        ("gravity", each(&|i| r.gravity(&q[i]).as_slice().to_vec())),
        ("forward_dynamics", each(&|i| r.forward_dynamics(&q[i], &qd[i], &u[i]).as_slice().to_vec())),
    ]
}

fn assert_bitwise(what: &str, got: Vec<(&str, Vec<f64>)>, expected: Vec<(&str, Vec<f64>)>) {
    for ((f, g), (_, e)) in got.into_iter().zip(expected) {
        assert_eq!(g.len(), e.len());
        for (i, (g, e)) in g.iter().zip(&e).enumerate() {
            assert_eq!(g.to_bits(), e.to_bits(), "{what} {f}: entry {i}: {g} vs {e}");
        }
    }
}

#[test]
fn batches_equal_the_one_state_functions() {
    let (q, qd, u) = (states::<7>(1), states(2), states(3));
    let engine = GenericRobot::<7>::new(models::compiled::panda()).unwrap();
    let expected = one_by_one(&Panda, &q, &qd, &u);
    assert_bitwise("lanes", batch(&Panda, &q, &qd, &u), expected.clone());
    assert_bitwise("lanes on threads", batch(&Parallel(Panda), &q, &qd, &u), expected);
    let expected = one_by_one(&engine, &q, &qd, &u);
    assert_bitwise("engine", batch(&engine, &q, &qd, &u), expected.clone());
    assert_bitwise("engine on threads", batch(&Parallel(engine.clone()), &q, &qd, &u), expected);
    // every length from 0 to 9: empty, partial groups only, and groups with a remainder
    for n in 0..10 {
        assert_bitwise(
            &format!("{n} states"),
            batch(&Parallel(Panda), &q[..n], &qd[..n], &u[..n]),
            one_by_one(&Panda, &q[..n], &qd[..n], &u[..n]),
        );
    }
}

articulate::robot!(Ur5Lanes, urdf = "robots/descriptions/ur5.urdf", tip = "tool0", lanes = 4);
articulate::robot!(AnymalLegLanes, urdf = "tests/data/anymal_c.urdf", root = "base", tip = "LF_FOOT", lanes = 4);
articulate::robot!(CadPendulumLanes, urdf = "tests/data/cad_pendulum.urdf", tip = "tip", lanes = 4);

/// `robot`'s lanes against its one-state functions, bit for bit.
fn lanes_equal_one_state<const N: usize, R: Batch<N> + Robot<N, Scalar = f64>>(robot: &R) {
    let (q, qd, u) = (states::<N>(4), states(5), states(6));
    assert_bitwise(&format!("{N} joints"), batch(robot, &q, &qd, &u), one_by_one(robot, &q, &qd, &u));
}

#[test]
fn lanes_of_models_not_written_here_equal_their_one_state_functions() {
    lanes_equal_one_state(&Ur5Lanes);
    lanes_equal_one_state(&AnymalLegLanes);
    lanes_equal_one_state(&CadPendulumLanes);
}

#[test]
fn slices_of_the_wrong_length_are_errors() {
    let q = states::<7>(1);
    let mut tau = vec![SVector::<f64, 7>::repeat(7.0); STATES];
    let err = Panda.rnea_batch(&q, &q[1..], &q, &mut tau).unwrap_err();
    assert_eq!(err, LengthMismatch { what: "qd", states: STATES, got: STATES - 1 });
    assert_eq!(err.to_string(), "`qd` holds 402 entries, but `q` holds 403 states: one entry per state");
    let err = Parallel(Panda).rnea_batch(&q, &q, &q, &mut tau[..5]).unwrap_err();
    assert_eq!(err, LengthMismatch { what: "out", states: STATES, got: 5 });
    let engine = GenericRobot::<7>::new(models::panda()).unwrap();
    assert_eq!(engine.forward_dynamics_batch(&q, &q, &q[..3], &mut tau).unwrap_err().what, "tau");
    assert!(tau.iter().all(|t| *t == SVector::<f64, 7>::repeat(7.0)), "nothing written");
}
