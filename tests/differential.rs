//! Manipulability and singularities on the generated robots, at configurations
//! computed from their DH constants; the analytical Jacobian against finite
//! differences of the tip's Euler angles.

use articulate::robots::{descriptions, Planar2R, Puma560};
use articulate::runtime::ik::redundancy::manipulability_gradient;
use articulate::runtime::manipulability::{
    is_singular, linear_velocity_ellipsoid, manipulability, manipulability_of, smallest_singular_value, Block,
    Threshold,
};
use articulate::runtime::model::dh::parse_toml;
use articulate::runtime::rotation::EulerSequence;
use articulate::runtime::Robot;
use nalgebra::{Rotation3, SVector, Vector3};

#[test]
fn planar_2r_manipulability_is_l1_l2_sin_q2() {
    let table = parse_toml(descriptions::PLANAR2R_TOML).unwrap();
    let (l1, l2) = (table.joints[0].a, table.joints[1].a);
    for q in [[0.0f64, 0.3], [1.2, -2.0], [-2.5, 1.57], [0.4, 3.0], [0.1, 0.0]] {
        let expected = l1 * l2 * q[1].sin().abs();
        let j = Planar2R.jacobian(&q);
        assert!((manipulability_of(&j.fixed_view::<2, 2>(0, 0).into_owned()) - expected).abs() < 1e-12);
        assert!((manipulability(&Planar2R, &q, Block::Linear) - expected).abs() < 1e-12, "{q:?}");
        let e = linear_velocity_ellipsoid(&Planar2R, &q);
        assert!((e.semi_axes[0] * e.semi_axes[1] - expected).abs() < 1e-12);
        assert_eq!(e.semi_axes[2], 0.0);
    }
    // stretched and folded: singular; the long axis of the ellipsoid is then across the arm
    for q2 in [0.0, std::f64::consts::PI] {
        let q = [0.7, q2];
        assert!(smallest_singular_value(&Planar2R, &q, Block::Linear) < 1e-7);
        assert!(is_singular(&Planar2R, &q, Block::Linear, Threshold::Manipulability(1e-6)));
        let across = Vector3::new(-0.7f64.sin(), 0.7f64.cos(), 0.0);
        assert!(linear_velocity_ellipsoid(&Planar2R, &q).axes.column(0).dot(&across).abs() > 1.0 - 1e-12);
    }
}

#[test]
fn the_manipulability_gradient_of_the_planar_2r_is_l1_l2_cos_q2() {
    // w = l₁ l₂ |sin q₂|: ∂w/∂q = (0, l₁ l₂ cos q₂ sgn sin q₂)
    let table = parse_toml(descriptions::PLANAR2R_TOML).unwrap();
    let (l1, l2) = (table.joints[0].a, table.joints[1].a);
    for q in [[0.0f64, 0.3], [1.2, -2.0], [-2.5, 1.2], [0.4, 3.0]] {
        let g = manipulability_gradient::<_, _, 2, 2>(&Planar2R, &q, 1e-6);
        let expected = [0.0, l1 * l2 * q[1].cos() * q[1].sin().signum()];
        assert!((g[0] - expected[0]).abs() < 1e-8 && (g[1] - expected[1]).abs() < 1e-8, "{q:?}: {g:?}");
    }
}

/// The PUMA 560's three singularities, from its DH constants.
struct PumaSingularities {
    wrist: [f64; 6],
    stretched: [f64; 6],
    shoulder: [f64; 6],
}

fn puma_singularities() -> PumaSingularities {
    let t = parse_toml(descriptions::PUMA560_TOML).unwrap();
    let (a2, a3, d4) = (t.joints[1].a, t.joints[2].a, t.joints[3].d);
    let (s3, c3) = (-0.5f64).sin_cos();
    PumaSingularities {
        // axes 4 and 6 aligned
        wrist: [0.3, 0.6, -1.0, 0.4, 0.0, 0.2],
        // the forearm (a3, d4) of frame {3} along x2: the arm stretched
        stretched: [0.3, 0.6, -d4.atan2(a3), 0.4, 0.7, 0.2],
        // wrist centre on the z0-parallel line through the shoulder offset: a2 c2 + a3 c23 − d4 s23 = 0
        shoulder: [0.3, (a2 + a3 * c3 - d4 * s3).atan2(a3 * s3 + d4 * c3), -0.5, 0.4, 0.7, 0.2],
    }
}

#[test]
fn puma_singularities_have_a_zero_singular_value_and_nearby_configurations_do_not() {
    let s = puma_singularities();
    let threshold = Threshold::SmallestSingularValue(1e-4);
    for (name, q, joint) in [("wrist", s.wrist, 4), ("stretched", s.stretched, 2), ("shoulder", s.shoulder, 1)] {
        let sigma = smallest_singular_value(&Puma560, &q, Block::Full);
        assert!(sigma < 1e-7, "{name}: σ_min = {sigma}");
        assert!(manipulability(&Puma560, &q, Block::Full) < 1e-7, "{name}");
        assert!(is_singular(&Puma560, &q, Block::Full, threshold), "{name}");
        let mut near = q;
        near[joint] += 0.1;
        let sigma = smallest_singular_value(&Puma560, &near, Block::Full);
        assert!(sigma > 1e-3, "{name} + 0.1 rad on joint {}: σ_min = {sigma}", joint + 1);
        assert!(!is_singular(&Puma560, &near, Block::Full, threshold), "{name}");
    }
    // the wrist singularity does not touch the arm: the linear block keeps full rank
    assert!(smallest_singular_value(&Puma560, &s.wrist, Block::Linear) > 1e-2);
}

#[test]
fn puma_analytical_jacobian_is_the_derivative_of_the_euler_angles() {
    let q = [0.3, 0.6, -1.0, 0.4, 0.9, 0.2];
    let qd = SVector::<f64, 6>::new(0.5, -0.3, 0.2, 0.8, -0.6, 0.4);
    let h = 1e-6;
    let at = |t: f64| -> [f64; 6] { core::array::from_fn(|i| q[i] + t * qd[i]) };
    for sequence in [EulerSequence::Zyz, EulerSequence::Zyx] {
        let angles = |t: f64| sequence.angles(&Rotation3::from_matrix_unchecked(Puma560.fk(&at(t)).rot)).angles;
        let ja = sequence.analytical_jacobian(&angles(0.0), &Puma560.jacobian(&q)).unwrap();
        let rates = (angles(h) - angles(-h)) / (2.0 * h);
        assert!(((ja * qd).fixed_rows::<3>(3) - rates).norm() < 1e-7, "{sequence:?}");
    }
}
