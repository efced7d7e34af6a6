//! The `f32` code agrees with the `f64` code `robot!` generates for the same
//! robot (which `tests/generated.rs` checks against the generic engine to
//! 1e-12), on the same states, to `f32` precision.

use super::*;
use articulate_runtime::ik::random::Xorshift64;
use articulate_runtime::spatial::Transform;
use articulate_runtime::Real;

robot!(Puma560F64, dh = "../robots/descriptions/puma560.toml", scalar = f64, runtime = ::articulate_runtime);

robot!(
    Planar2RF64,
    dh = standard [
        { name: "joint1", a: 1.0, alpha: 0.0, d: 0.0, mass: 1.2, com: [-0.5, 0.0, 0.0], inertia: [0.0, 0.1, 0.1] },
        { name: "joint2", a: 0.8, alpha: 0.0, d: 0.0, mass: 0.9, com: [-0.4, 0.0, 0.0], inertia: [0.0, 0.048, 0.048] },
    ],
    gravity = [0.0, -9.81, 0.0],
    scalar = f64,
    derivatives = true,
    runtime = ::articulate_runtime
);

/// Relative to the largest entry of the `f64` output (at least 1).
const TOL: f64 = 1e-4;

type Outputs = Vec<(&'static str, Vec<f64>)>;

/// Every output of `r` at the state, each flattened to `f64`.
fn outputs<const N: usize, R: Robot<N>>(
    r: &R,
    frames: usize,
    q: &[R::Scalar; N],
    qd: &[R::Scalar; N],
    u: &[R::Scalar; N],
) -> Outputs
where
    R::Scalar: Into<f64> + RealField,
{
    let flat = |x: &[R::Scalar]| x.iter().map(|&v| v.into()).collect::<Vec<f64>>();
    let pose = |x: &Transform<R::Scalar>| flat(x.to_homogeneous().as_slice());
    let mut poses = vec![Transform::identity(); frames];
    r.frame_poses(q, &mut poses);
    let gains = JointGains::new([R::Scalar::from_f64(50.0); N], [R::Scalar::from_f64(50.0); N]).unwrap();
    let pd_gravity = PdGravity::new(gains).torque(r, &JointState::new(*q, *qd), &JointReference::set_point(*u));
    vec![
        ("fk", pose(&r.fk(q))),
        ("frame_poses", poses.iter().flat_map(pose).collect()),
        ("jacobian", flat(r.jacobian(q).as_slice())),
        ("jacobian_dot_times_qd", flat(r.jacobian_dot_times_qd(q, qd).as_slice())),
        ("mass_matrix", flat(r.mass_matrix(q).as_slice())),
        ("rnea", flat(r.rnea(q, qd, u).as_slice())),
        ("gravity", flat(r.gravity(q).as_slice())),
        ("coriolis", flat(r.coriolis(q, qd).as_slice())),
        ("forward_dynamics", flat(r.forward_dynamics(q, qd, u).as_slice())),
        ("kinetic_energy", flat(&[r.kinetic_energy(q, qd)])),
        ("potential_energy", flat(&[r.potential_energy(q)])),
        ("pd_gravity", flat(pd_gravity.as_slice())),
    ]
}

/// A deterministic pseudo-random state in [-2, 2], exact in `f32`.
fn state<const N: usize>(seed: u64, k: u64) -> [f32; N] {
    let mut rng =
        Xorshift64::new(seed.wrapping_mul(6364136223846793005).wrapping_add(k.wrapping_mul(1442695040888963407)));
    core::array::from_fn(|_| (rng.next_u64() % 65_536) as f32 / 16_384.0 - 2.0)
}

/// `f32` against `f64` on `states` states; returns the worst relative error
/// of each output.
fn agree<const N: usize>(
    name: &str,
    lo: &impl Robot<N, Scalar = f32>,
    hi: &impl Robot<N, Scalar = f64>,
    frames: usize,
    states: u64,
) -> Vec<(&'static str, f64)> {
    assert_eq!(lo.joint_names(), hi.joint_names());
    let mut worst: Vec<(&'static str, f64)> = vec![];
    for k in 0..states {
        let (q, qd, u) = (state::<N>(k, 1), state::<N>(k, 2), state::<N>(k, 3));
        let wide = |x: [f32; N]| x.map(f64::from);
        let got = outputs(lo, frames, &q, &qd, &u);
        let expected = outputs(hi, frames, &wide(q), &wide(qd), &wide(u));
        if worst.is_empty() {
            worst = got.iter().map(|(w, _)| (*w, 0.0)).collect();
        }
        for (((what, got), (_, expected)), (_, w)) in got.iter().zip(&expected).zip(&mut worst) {
            let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (g, e) in got.iter().zip(expected) {
                let err = (g - e).abs() / scale;
                *w = w.max(err);
                assert!(err <= TOL, "{name} {what} at state {k}: {g} (f32) vs {e} (f64), {err:e} relative");
            }
        }
    }
    worst
}

#[test]
fn puma560_f32_agrees_with_f64() {
    let worst = agree("puma560", &Puma560F32, &Puma560F64, Puma560F64::FRAME_NAMES.len(), 200);
    println!("puma560 worst relative errors: {worst:?}");
}

#[test]
fn planar2r_f32_agrees_with_f64() {
    let worst = agree("planar2r", &Planar2RF32, &Planar2RF64, Planar2RF64::FRAME_NAMES.len(), 200);
    println!("planar2r worst relative errors: {worst:?}");
}

/// The derivatives in `f32` against `f64`, through [`linearise`].
#[test]
fn planar2r_f32_derivatives_agree_with_f64() {
    for k in 0..200 {
        let (q, qd, u) = (state::<2>(k, 1), state::<2>(k, 2), state::<2>(k, 3));
        let wide = |x: [f32; 2]| x.map(f64::from);
        let (lo, hi) = (planar2r_linearise(&q, &qd, &u), linearise(&Planar2RF64, &wide(q), &wide(qd), &wide(u)));
        let pairs = [
            (lo.qdd.as_slice(), hi.qdd.as_slice()),
            (lo.dqdd_dq.as_slice(), hi.dqdd_dq.as_slice()),
            (lo.dqdd_dqd.as_slice(), hi.dqdd_dqd.as_slice()),
            (lo.minv.as_slice(), hi.minv.as_slice()),
        ];
        for (what, (lo, hi)) in ["q̈", "∂q̈/∂q", "∂q̈/∂q̇", "M⁻¹"].into_iter().zip(pairs) {
            let scale = hi.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (g, e) in lo.iter().zip(hi) {
                assert!((f64::from(*g) - e).abs() <= TOL * scale, "{what} at state {k}: {g} (f32) vs {e} (f64)");
            }
        }
        let (lo, hi) =
            (Planar2RF32.rnea_derivatives(&q, &qd, &u), Planar2RF64.rnea_derivatives(&wide(q), &wide(qd), &wide(u)));
        for (lo, hi) in
            [(lo.dtau_dq.as_slice(), hi.dtau_dq.as_slice()), (lo.dtau_dqd.as_slice(), hi.dtau_dqd.as_slice())]
        {
            let scale = hi.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (g, e) in lo.iter().zip(hi) {
                assert!((f64::from(*g) - e).abs() <= TOL * scale, "∂τ at state {k}: {g} (f32) vs {e} (f64)");
            }
        }
    }
}

#[test]
fn the_inline_arm_is_the_bundled_planar2r() {
    let file = {
        robot!(Planar2RFile, dh = "../robots/descriptions/planar2r.toml", scalar = f32, runtime = ::articulate_runtime);
        Planar2RFile
    };
    for k in 0..20 {
        let (q, qd, u) = (state::<2>(k, 1), state::<2>(k, 2), state::<2>(k, 3));
        // The file's inertias are 0.1 and 0.048 to within an f64 ulp.
        for ((what, a), (_, b)) in outputs(&Planar2RF32, 3, &q, &qd, &u).iter().zip(outputs(&file, 3, &q, &qd, &u)) {
            let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            assert!(
                a.iter().zip(&b).all(|(a, b)| (a - b).abs() <= 1e-6 * scale),
                "{what} at state {k}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn constants_are_rounded_f64_constants() {
    assert_eq!(Puma560F32::JOINT_NAMES, Puma560F64::JOINT_NAMES);
    assert_eq!(Puma560F32::GRAVITY, Puma560F64::GRAVITY.map(|g| g as f32));
    assert_eq!(Puma560F32::JOINT_LIMITS, Puma560F64::JOINT_LIMITS.map(|l| l.map(|x| x as f32)));
    assert_eq!(Planar2RF32::TIP, Planar2RF64::TIP);
}

#[test]
fn pd_gravity_regulates_to_the_set_point() {
    // Gains from the diagonal of M at the start: ω = 10 rad/s, critically damped.
    fn gains<const N: usize>(m: [f32; N]) -> JointGains<f32, N> {
        JointGains::new(m.map(|m| 100.0 * m), m.map(|m| 20.0 * m)).unwrap()
    }

    let target = JointReference::set_point([0.6, -0.4]);
    let mut state = JointState::at_rest([0.0f32; 2]);
    let m = Planar2RF32::mass_matrix(&[0.0; 2]);
    planar2r_regulate(&mut state, &target, &gains(core::array::from_fn(|i| m[(i, i)])), 1e-3, 3_000).unwrap();
    for i in 0..2 {
        assert!((state.q[i] - target.q[i]).abs() < 1e-3 && state.qd[i].abs() < 1e-3, "planar2r joint {i}: {state:?}");
    }

    let target = JointReference::set_point([0.3, 0.5, -0.8, 0.2, 0.4, -0.3]);
    let mut state = JointState::at_rest([0.0f32; 6]);
    let m = Puma560F32::mass_matrix(&[0.0; 6]);
    puma560_regulate(&mut state, &target, &gains(core::array::from_fn(|i| m[(i, i)])), 1e-3, 3_000).unwrap();
    for i in 0..6 {
        assert!((state.q[i] - target.q[i]).abs() < 1e-3 && state.qd[i].abs() < 1e-3, "puma560 joint {i}: {state:?}");
    }
}

robot!(
    AnymalF64,
    urdf = "../tests/data/anymal_c.urdf",
    floating = true,
    derivatives = true,
    frames = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"],
    scalar = f64,
    runtime = ::articulate_runtime
);

#[test]
fn the_f32_floating_robot_agrees_with_f64() {
    for k in 0..20 {
        let mut q = state::<19>(k, 1);
        let norm = q[3..7].iter().map(|x| x * x).sum::<f32>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let (v, a) = (state::<18>(k, 2), state::<18>(k, 3));
        let wide = |x: &[f32]| x.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
        let (q64, v64, a64): ([f64; 19], [f64; 18], [f64; 18]) =
            (wide(&q).try_into().unwrap(), wide(&v).try_into().unwrap(), wide(&a).try_into().unwrap());
        let pairs = [
            ("gravity", wide(anymal_standing_load(&q).as_slice()), AnymalF64::gravity(&q64).as_slice().to_vec()),
            (
                "rnea",
                wide(AnymalF32::rnea(&q, &v, &a).as_slice()),
                AnymalF64::rnea(&q64, &v64, &a64).as_slice().to_vec(),
            ),
            (
                "mass_matrix",
                wide(AnymalF32::mass_matrix(&q).as_slice()),
                AnymalF64::mass_matrix(&q64).as_slice().to_vec(),
            ),
            (
                "frame_jacobian",
                wide(AnymalF32.frame_jacobian(&q, 2).as_slice()),
                AnymalF64.frame_jacobian(&q64, 2).as_slice().to_vec(),
            ),
            (
                "rnea_derivatives",
                wide(AnymalF32::rnea_derivatives(&q, &v, &a).dtau_dq.as_slice()),
                AnymalF64::rnea_derivatives(&q64, &v64, &a64).dtau_dq.as_slice().to_vec(),
            ),
        ];
        for (what, got, expected) in pairs {
            let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let err = got.iter().zip(&expected).map(|(g, e)| (g - e).abs() / scale).fold(0.0, f64::max);
            assert!(err <= TOL, "anymal {what} at state {k}: {err:e} relative");
        }
    }
}
