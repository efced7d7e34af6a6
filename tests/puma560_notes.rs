//! The course notes' PUMA 560 table (`puma560_notes.toml`) against Corke's
//! (`puma560.toml`): the same physical arm in other joint conventions
//! (`q3 + π, q4 + π, −q5`), but for d3 (0.1502 against 0.15005 m).

use articulate::robots::{descriptions, models, Puma560, Puma560Notes};
use articulate::runtime::model::dh::parse_toml;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{GenericRobot, Robot};
use core::f64::consts::PI;
use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3, Vector6};
use proptest::prelude::RngExt;
use proptest::test_runner::{RngAlgorithm, TestRng};

/// Corke's joint positions (or velocities, with `turn = 0`) in the notes' conventions.
fn notes_q(q: &[f64; 6], turn: f64) -> [f64; 6] {
    [q[0], q[1], q[2] + turn, q[3] + turn, -q[4], q[5]]
}

/// Joint 5's sign flip, `S` with `τ_notes = S τ_corke`, `M_notes = S M S`.
fn flip() -> Matrix6<f64> {
    Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 1.0, -1.0, 1.0))
}

fn random_q(rng: &mut TestRng) -> [f64; 6] {
    core::array::from_fn(|_| rng.random_range(-PI..PI))
}

#[test]
fn every_link_frame_is_corkes_turned_and_shifted_by_the_d3_rounding() {
    let (corke, notes) = (models::puma560(), models::puma560_notes());
    let (mut a, mut b) =
        (vec![Transform::identity(); corke.frames.len()], vec![Transform::identity(); notes.frames.len()]);
    // the notes' frame {i} in Corke's: {3} turned by π about z3, {4} by π about x4, the others the same
    let turn = |i: usize| match i {
        3 => Rotation3::from_axis_angle(&Vector3::z_axis(), PI).into_inner(),
        4 => Rotation3::from_axis_angle(&Vector3::x_axis(), PI).into_inner(),
        _ => Matrix3::identity(),
    };
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    for _ in 0..200 {
        let q = random_q(&mut rng);
        Puma560.frame_poses(&q, &mut a);
        Puma560Notes.frame_poses(&notes_q(&q, PI), &mut b);
        let z2 = a[corke.frame_id("link2").unwrap()].rot.column(2).into_owned();
        for i in 1..=6 {
            let name = format!("link{i}");
            let (c, n) = (a[corke.frame_id(&name).unwrap()], b[notes.frame_id(&name).unwrap()]);
            assert!((c.rot * turn(i) - n.rot).norm() < 1e-12, "{name} at {q:?}");
            let shift = if i >= 3 { z2 * (0.1502 - 0.15005) } else { Vector3::zeros() };
            assert!((n.trans - c.trans - shift).norm() < 1e-12, "{name} at {q:?}");
        }
    }
}

#[test]
fn with_corkes_d3_the_dynamics_are_corkes() {
    let mut table = parse_toml(descriptions::PUMA560_NOTES_TOML).unwrap();
    table.joints[2].d = 0.15005;
    let notes = GenericRobot::<6>::new(table.build().unwrap()).unwrap();
    let s = flip();
    let mut rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[8; 32]);
    for _ in 0..200 {
        let (q, qd, qdd) = (random_q(&mut rng), random_q(&mut rng), random_q(&mut rng));
        let (nq, nqd, nqdd) = (notes_q(&q, PI), notes_q(&qd, 0.0), notes_q(&qdd, 0.0));
        let tip = (Puma560.fk(&q).to_isometry(), notes.fk(&nq).to_isometry());
        assert!(tip.0.translation.vector.metric_distance(&tip.1.translation.vector) < 1e-12);
        assert!(tip.0.rotation.angle_to(&tip.1.rotation) < 1e-12);
        let m = Puma560.mass_matrix(&q);
        assert!((notes.mass_matrix(&nq) - s * m * s).norm() < 1e-12 * m.norm(), "{q:?}");
        assert!((notes.gravity(&nq) - s * Puma560.gravity(&q)).norm() < 1e-12, "{q:?}");
        let tau = Puma560.rnea(&q, &qd, &qdd);
        assert!((notes.rnea(&nq, &nqd, &nqdd) - s * tau).norm() < 1e-12 * tau.norm().max(1.0), "{q:?}");
    }
}
