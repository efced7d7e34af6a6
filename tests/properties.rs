//! Identities of rigid-body dynamics on random kinematic trees (1–12 joints,
//! random axes, origins and inertias), for the generic engine.

use articulate::runtime::algorithms::*;
use articulate::runtime::floating as fl;
use articulate::runtime::model::{JointKind, Limits, ModelBuilder};
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Data, Model};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct JointSpec {
    parent: usize, // 0 = base, else joint parent - 1 (clamped below the joint's index)
    kind: u8,
    axis: [f64; 3],
    aligned: Option<usize>,
    xyz: [f64; 3],
    rpy: [f64; 3],
    mass: f64,
    com: [f64; 3],
    moments: [f64; 3],
    inertia_rpy: [f64; 3],
}

fn coords(r: f64) -> impl Strategy<Value = [f64; 3]> {
    [-r..r, -r..r, -r..r]
}

fn joint_spec() -> impl Strategy<Value = JointSpec> {
    (
        0usize..12,
        0u8..3,
        coords(1.0).prop_filter("non-zero axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.01),
        prop::option::of(0usize..6),
        coords(0.5),
        coords(3.2),
        (0.1..5.0, coords(0.3)),
        ([0.01..0.5, 0.01..0.5], coords(3.2)),
    )
        .prop_map(|(parent, kind, axis, aligned, xyz, rpy, (mass, com), ([a, b], inertia_rpy))| JointSpec {
            parent,
            kind,
            axis,
            aligned,
            xyz,
            rpy,
            mass,
            com,
            // principal moments a, b and a third between |a − b| and a + b: a real body
            moments: [a, b, (a - b).abs() + 0.5 * (a + b - (a - b).abs())],
            inertia_rpy,
        })
}

fn build(specs: &[JointSpec]) -> Model {
    builder(specs, None).build().unwrap()
}

/// The random tree's builder; on a floating base whose body is `base`'s (and
/// a frame on it), when given.
fn builder(specs: &[JointSpec], base: Option<&JointSpec>) -> ModelBuilder {
    let mut b = ModelBuilder::new("random", "base", Vector3::new(0.3, -1.0, -9.81));
    if let Some(s) = base {
        b.floating();
        let r = Rotation3::from_euler_angles(s.inertia_rpy[0], s.inertia_rpy[1], s.inertia_rpy[2]);
        let inertia = r.matrix() * Matrix3::from_diagonal(&Vector3::from(s.moments)) * r.matrix().transpose();
        b.add_body("base", None, &Transform::identity(), s.mass, Vector3::from(s.com), inertia).unwrap();
        b.add_frame("on_base", None, Transform::from_xyz_rpy(s.xyz, s.rpy)).unwrap();
    }
    for (i, s) in specs.iter().enumerate() {
        let parent = if i == 0 { None } else { Some(s.parent % (i + 1)).and_then(|p| p.checked_sub(1)) };
        // a coordinate axis, exactly (k < 3) or tilted by 1e-10 (CAD exports write 1e-13)
        let axis = match s.aligned {
            Some(k) if k < 3 => Vector3::ith(k, if s.axis[k] < 0.0 { -1.0 } else { 1.0 }),
            Some(k) => {
                Vector3::ith(k - 3, if s.axis[k - 3] < 0.0 { -1.0 } else { 1.0 }) + Vector3::from(s.axis) * 1e-10
            }
            None => Vector3::from(s.axis),
        };
        let kind = [JointKind::Revolute, JointKind::Continuous, JointKind::Prismatic][s.kind as usize];
        let limits =
            (kind != JointKind::Continuous).then_some(Limits { lower: -1.0, upper: 1.0, velocity: None, effort: None });
        let name = format!("j{i}");
        let j = b.add_joint(&name, kind, axis, parent, Transform::from_xyz_rpy(s.xyz, s.rpy), limits).unwrap();
        let r = Rotation3::from_euler_angles(s.inertia_rpy[0], s.inertia_rpy[1], s.inertia_rpy[2]);
        let inertia = r.matrix() * Matrix3::from_diagonal(&Vector3::from(s.moments)) * r.matrix().transpose();
        b.add_body(&name, Some(j), &Transform::identity(), s.mass, Vector3::from(s.com), inertia).unwrap();
        b.add_frame(&format!("f{i}"), Some(j), Transform::from_xyz_rpy(s.com, s.rpy)).unwrap();
    }
    b
}

fn model_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    prop::collection::vec(joint_spec(), 1..=12).prop_flat_map(|specs| {
        let n = specs.len();
        let v = |r: f64| prop::collection::vec(-r..r, n);
        (Just(build(&specs)), v(3.0), v(2.0), v(2.0))
    })
}

fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

fn dv(x: &[f64]) -> DVector<f64> {
    DVector::from_row_slice(x)
}

fn shifted(q: &[f64], d: &[f64], h: f64) -> Vec<f64> {
    q.iter().zip(d).map(|(q, d)| q + h * d).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn mass_matrix_is_symmetric_positive_definite((model, q, _qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        prop_assert!(rel_err(&m, &m.transpose()) == 0.0);
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {m}");
        let minv = mass_matrix_inverse(&model, &mut data, &q).unwrap();
        let n = model.dof();
        prop_assert!(rel_err(&(minv * &m), &DMatrix::identity(n, n)) < 1e-8);
    }

    /// `M` by CRBA against its columns by RNEA, `Mₖ = τ(q, 0, eₖ) − g(q)`, to
    /// rounding: CRBA's short cut for coordinate axes must not take a tilted one.
    #[test]
    fn crba_equals_the_rnea_columns((model, q, _qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let g = gravity(&model, &mut data, &q).unwrap().clone();
        let n = model.dof();
        let columns = DMatrix::from_fn(n, n, |r, k| {
            let e: Vec<f64> = (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect();
            rnea(&model, &mut model.data(), &q, &vec![0.0; n], &e).unwrap()[r] - g[r]
        });
        prop_assert!(rel_err(&m, &columns) < 1e-13, "CRBA off RNEA by {:e}", rel_err(&m, &columns));
    }

    #[test]
    fn rnea_is_m_qdd_plus_c_qd_plus_g((model, q, qd, qdd) in model_and_state()) {
        let mut data = model.data();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
        let g = gravity(&model, &mut data, &q).unwrap().clone();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).unwrap().clone();
        let expected = &m * dv(&qdd) + &c * dv(&qd) + &g;
        prop_assert!(rel_err(&DMatrix::from_column_slice(tau.len(), 1, tau.as_slice()), &DMatrix::from_column_slice(tau.len(), 1, expected.as_slice())) < 1e-9,
            "tau {tau} expected {expected}");
    }

    #[test]
    fn aba_inverts_rnea((model, q, qd, qdd) in model_and_state()) {
        let mut data = model.data();
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).unwrap().clone();
        let back = aba(&model, &mut data, &q, &qd, tau.as_slice()).unwrap().clone();
        let rhs = &tau - nonlinear_effects(&model, &mut data, &q, &qd).unwrap();
        let solved = solve_mass_matrix(&model, &mut data, &q, rhs.as_slice()).unwrap().clone();
        let scale = qdd.iter().fold(1.0f64, |a, x| a.max(x.abs()));
        prop_assert!((back - dv(&qdd)).amax() / scale < 1e-8);
        prop_assert!((solved - dv(&qdd)).amax() / scale < 1e-8);
    }

    #[test]
    fn jacobian_is_the_derivative_of_forward_kinematics((model, q, qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let h = 1e-6;
        for frame in 0..model.frames.len() {
            let j = frame_jacobian(&model, &mut data, &q, frame).unwrap().clone();
            let plus = forward_kinematics(&model, &mut data, &shifted(&q, &qd, h)).unwrap()[frame];
            let minus = forward_kinematics(&model, &mut data, &shifted(&q, &qd, -h)).unwrap()[frame];
            let lin = (plus.trans - minus.trans) / (2.0 * h);
            // the small rotation R₊R₋ᵀ ≈ I + [2h ω]×
            let r = plus.rot * minus.rot.transpose();
            let w = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) / (4.0 * h);
            let twist = &j * dv(&qd);
            let expected = nalgebra::Vector6::new(lin.x, lin.y, lin.z, w.x, w.y, w.z);
            prop_assert!((twist.fixed_rows::<6>(0) - expected).amax() < 1e-6 * expected.amax().max(1.0), "frame {frame}: J q̇ {twist} vs {expected}");
        }
    }

    #[test]
    fn jacobian_dot_times_qd_is_the_derivative_of_j_qd((model, q, qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let h = 1e-6;
        let tip = model.tip;
        let jp = frame_jacobian(&model, &mut data, &shifted(&q, &qd, h), tip).unwrap() * dv(&qd);
        let jm = frame_jacobian(&model, &mut data, &shifted(&q, &qd, -h), tip).unwrap() * dv(&qd);
        let expected = (jp - jm) / (2.0 * h);
        let got = frame_jacobian_dot_times_qd(&model, &mut data, &q, &qd, tip).unwrap();
        prop_assert!((got - expected.fixed_rows::<6>(0)).amax() < 1e-5 * expected.amax().max(1.0), "{got} vs {expected}");
    }

    #[test]
    fn m_dot_is_c_plus_c_transpose((model, q, qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let h = 1e-6;
        let mp = crba(&model, &mut data, &shifted(&q, &qd, h)).unwrap().clone();
        let mm = crba(&model, &mut data, &shifted(&q, &qd, -h)).unwrap().clone();
        let m_dot = (mp - mm) / (2.0 * h);
        let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
        prop_assert!(rel_err(&(&c + c.transpose()), &m_dot) < 1e-6, "Ṁ {m_dot} C + Cᵀ {}", &c + c.transpose());
    }

    #[test]
    fn christoffel_symbols_are_the_coriolis_matrix_and_the_mass_matrix_derivative((model, q, qd, _qdd) in model_and_state()) {
        let n = model.dof();
        let mut data = Data::with_christoffel(&model);
        let gamma = christoffel(&model, &mut data, &q).unwrap().to_vec();
        let c = coriolis_matrix(&model, &mut data, &q, &qd).unwrap().clone();
        let from_symbols = gamma.iter().zip(&qd).fold(DMatrix::zeros(n, n), |s, (g, v)| s + g * *v);
        prop_assert!(rel_err(&from_symbols, &c) < 1e-13, "Σ q̇_k Γ_k {from_symbols} C {c}");
        // c_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i), the derivatives by central
        // differences, whose rounding error is ~ε |M| / h: measured against |M| too
        let h = 1e-6;
        let scale = crba(&model, &mut data, &q).unwrap().amax().max(1.0);
        let dm: Vec<DMatrix<f64>> = (0..n).map(|k| {
            let e: Vec<f64> = (0..n).map(|i| if i == k { 1.0 } else { 0.0 }).collect();
            (crba(&model, &mut data, &shifted(&q, &e, h)).unwrap().clone()
                - crba(&model, &mut data, &shifted(&q, &e, -h)).unwrap()) / (2.0 * h)
        }).collect();
        for k in 0..n {
            let expected = DMatrix::from_fn(n, n, |i, j| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]));
            let error = (&gamma[k] - &expected).amax() / scale.max(expected.amax());
            prop_assert!(error < 5e-9, "Γ_{k} {} vs {expected}: {error:e} of |M| = {scale}", gamma[k]);
        }
    }

    #[test]
    fn energies_match_the_mass_matrix_and_gravity((model, q, qd, _qdd) in model_and_state()) {
        let mut data = model.data();
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let t = kinetic_energy(&model, &mut data, &q, &qd).unwrap();
        let expected = 0.5 * dv(&qd).dot(&(&m * dv(&qd)));
        prop_assert!((t - expected).abs() < 1e-10 * expected.abs().max(1.0));
        // g(q) = ∂V/∂q, checked along q̇
        let h = 1e-6;
        let dv_dt = (potential_energy(&model, &mut data, &shifted(&q, &qd, h)).unwrap()
            - potential_energy(&model, &mut data, &shifted(&q, &qd, -h)).unwrap()) / (2.0 * h);
        let g = gravity(&model, &mut data, &q).unwrap();
        prop_assert!((g.dot(&dv(&qd)) - dv_dt).abs() < 1e-6 * dv_dt.abs().max(1.0));
    }

    #[test]
    fn both_newton_euler_formulations_agree((model, q, qd, qdd) in model_and_state()) {
        let (mut a, mut b) = (model.data(), model.data());
        let column = |v: &DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        for (qd, qdd) in [(Some(&qd[..]), Some(&qdd[..])), (Some(&qd[..]), None), (None, None)] {
            let spatial = column(newton_euler(&model, &mut a, Formulation::Spatial, &q, qd, qdd).unwrap());
            let classical = column(newton_euler(&model, &mut b, Formulation::Classical, &q, qd, qdd).unwrap());
            prop_assert!(rel_err(&classical, &spatial) <= 1e-12, "{classical} against {spatial}");
        }
    }

    #[test]
    fn regrouped_parameters_keep_the_joint_space_dynamics((model, q, qd, qdd) in model_and_state()) {
        let regrouped = model.regrouped();
        let (mut a, mut b) = (model.data(), regrouped.data());
        let same = |x: &DMatrix<f64>, y: &DMatrix<f64>| rel_err(y, x) <= 1e-12;
        let column = |v: &DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        prop_assert!(same(crba(&model, &mut a, &q).unwrap(), crba(&regrouped, &mut b, &q).unwrap()));
        prop_assert!(same(&column(rnea(&model, &mut a, &q, &qd, &qdd).unwrap()), &column(rnea(&regrouped, &mut b, &q, &qd, &qdd).unwrap())));
        prop_assert!(same(&column(gravity(&model, &mut a, &q).unwrap()), &column(gravity(&regrouped, &mut b, &q).unwrap())));
        prop_assert!(same(coriolis_matrix(&model, &mut a, &q, &qd).unwrap(), coriolis_matrix(&regrouped, &mut b, &q, &qd).unwrap()));
        let t = kinetic_energy(&model, &mut a, &q, &qd).unwrap();
        prop_assert!((t - kinetic_energy(&regrouped, &mut b, &q, &qd).unwrap()).abs() <= 1e-12 * t.max(1.0));
        // the potential energy, up to the constant the fixed base took
        let v = |m: &Model, d: &mut Data<f64>, x: &[f64]| potential_energy(m, d, x).unwrap();
        let (v0, v1) = (v(&model, &mut a, &q) - v(&model, &mut a, &qd), v(&regrouped, &mut b, &q) - v(&regrouped, &mut b, &qd));
        prop_assert!((v0 - v1).abs() <= 1e-12 * v0.abs().max(1.0));
        // bodies on the base are massless: what they weigh, the base holds
        for joint in regrouped.joints.iter().filter(|j| j.parent.is_none() && j.kind.is_rotational()) {
            prop_assert_eq!(joint.inertia.mass, 0.0);
        }
    }
}

/// One revolute joint about z carrying a body off its axis.
fn revolute_z() -> JointSpec {
    JointSpec {
        parent: 0,
        kind: 0,
        axis: [0.0, 0.0, 1.0],
        aligned: None,
        xyz: [0.0; 3],
        rpy: [0.0; 3],
        mass: 1.0,
        com: [0.1, 0.0, 0.0],
        moments: [0.1, 0.1, 0.1],
        inertia_rpy: [0.0; 3],
    }
}

#[test]
fn wrong_sizes_are_errors() {
    let model = build(&[revolute_z()]);
    let mut data = model.data();
    let e = rnea(&model, &mut data, &[0.0], &[0.0, 1.0], &[0.0]).unwrap_err();
    assert_eq!(e.to_string(), "qd has 2 entries, the robot needs 1");
    assert_eq!(crba(&model, &mut data, &[]).unwrap_err().to_string(), "q has 0 entries, the robot needs 1");
    assert!(aba(&model, &mut data, &[0.0], &[0.0], &[1.0, 2.0]).is_err());
    let e = newton_euler(&model, &mut data, Formulation::Classical, &[0.0], Some(&[0.0]), Some(&[])).unwrap_err();
    assert_eq!(e.to_string(), "qdd has 0 entries, the robot needs 1");
}

#[test]
fn the_engine_runs_in_f32() {
    let model = articulate::robots::models::panda();
    let q = [0.1, -0.4, 0.3, -1.8, 0.2, 1.4, 0.5];
    let qd = [0.5, -0.2, 0.1, 0.3, -0.6, 0.2, 0.9];
    let qdd = [1.0, 0.5, -0.5, 0.2, 0.1, -0.3, 0.4];
    let single = |x: &[f64]| x.iter().map(|&v| v as f32).collect::<Vec<f32>>();
    let mut d64 = model.data();
    let mut d32 = articulate::runtime::Data::<f32>::new(&model);
    let tau = rnea(&model, &mut d64, &q, &qd, &qdd).unwrap().clone();
    let tau32 = rnea(&model, &mut d32, &single(&q), &single(&qd), &single(&qdd)).unwrap();
    for (a, b) in tau.iter().zip(tau32.iter()) {
        assert!((a - *b as f64).abs() < 1e-4 * a.abs().max(1.0), "{a} vs {b}");
    }
    let m = crba(&model, &mut d64, &q).unwrap().clone();
    let m32 = crba(&model, &mut d32, &single(&q)).unwrap();
    assert!(m.iter().zip(m32.iter()).all(|(a, b)| (a - *b as f64).abs() < 1e-5));
}

/// A random tree on a floating base, and a state: `q` (the quaternion random,
/// normalised), `v`, `a`.
fn floating_model_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (joint_spec(), prop::collection::vec(joint_spec(), 1..=12)).prop_flat_map(|(base, specs)| {
        let n = specs.len();
        let v = |r: f64, k: usize| prop::collection::vec(-r..r, k);
        let q = (
            v(2.0, 3),
            v(1.0, 4).prop_filter("a quaternion", |r| r.iter().map(|x| x * x).sum::<f64>() > 0.01),
            v(3.0, n),
        )
            .prop_map(|(p, r, joints)| {
                let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
                [p, r.iter().map(|x| x / norm).collect(), joints].concat()
            });
        (Just(builder(&specs, Some(&base)).build().unwrap()), q, v(2.0, n + 6), v(2.0, n + 6))
    })
}

/// `q ⊕ h v`.
fn moved(model: &Model, q: &[f64], v: &[f64], h: f64) -> Vec<f64> {
    let mut out = vec![0.0; q.len()];
    fl::integrate(model, q, &v.iter().map(|v| v * h).collect::<Vec<_>>(), &mut out).unwrap();
    out
}

/// Central differences along the manifold: `(f(q ⊕ h v) − f(q ⊖ h v)) / 2h`.
fn along(model: &Model, q: &[f64], v: &[f64], f: impl Fn(&[f64]) -> DVector<f64>) -> DVector<f64> {
    let h = 1e-6;
    (f(&moved(model, q, v, h)) - f(&moved(model, q, v, -h))) / (2.0 * h)
}

/// The velocity `[ṗ; ω]` (world axes) of a pose along the manifold, by central differences.
fn pose_rate(model: &Model, q: &[f64], v: &[f64], pose: impl Fn(&[f64]) -> Transform<f64>) -> DVector<f64> {
    let h = 1e-6;
    let (plus, minus) = (pose(&moved(model, q, v, h)), pose(&moved(model, q, v, -h)));
    let lin = (plus.trans - minus.trans) / (2.0 * h);
    // the small rotation R₊R₋ᵀ ≈ I + [2h ω]×
    let r = plus.rot * minus.rot.transpose();
    let w = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) / (4.0 * h);
    DVector::from_row_slice(&[lin.x, lin.y, lin.z, w.x, w.y, w.z])
}

fn close(got: &DVector<f64>, expected: &DVector<f64>, tol: f64) -> bool {
    (got - expected).amax() <= tol * expected.amax().max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, ..ProptestConfig::default() })]

    #[test]
    fn floating_aba_inverts_rnea((model, q, v, a) in floating_model_and_state()) {
        let mut data = fl::FloatingData::new(&model);
        let tau = fl::rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let got = fl::aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap().clone();
        let m = fl::crba(&model, &mut data, &q).unwrap().clone();
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite: {m}");
        prop_assert!(close(&got, &dv(&a), 1e-8), "ABA {got} vs a {:?}", a);
    }

    #[test]
    fn both_floating_newton_euler_formulations_agree((model, q, v, a) in floating_model_and_state()) {
        use articulate::runtime::algorithms::Formulation;
        let (mut x, mut y) = (fl::FloatingData::new(&model), fl::FloatingData::new(&model));
        let column = |t: &DVector<f64>| DMatrix::from_column_slice(t.len(), 1, t.as_slice());
        for (v, a) in [(Some(&v[..]), Some(&a[..])), (Some(&v[..]), None), (None, Some(&a[..])), (None, None)] {
            let spatial = column(fl::newton_euler(&model, &mut x, Formulation::Spatial, &q, v, a).unwrap());
            let classical = column(fl::newton_euler(&model, &mut y, Formulation::Classical, &q, v, a).unwrap());
            prop_assert!(rel_err(&classical, &spatial) <= 1e-12, "{classical} against {spatial}");
        }
    }

    #[test]
    fn floating_rnea_is_m_a_plus_nonlinear_effects((model, q, v, a) in floating_model_and_state()) {
        let mut data = fl::FloatingData::new(&model);
        let m = fl::crba(&model, &mut data, &q).unwrap().clone();
        prop_assert!(rel_err(&m, &m.transpose()) == 0.0);
        let nle = fl::nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
        let tau = fl::rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        prop_assert!(close(&(&m * dv(&a) + nle), &tau, 1e-10), "M a + nle vs {tau}");
        let t = fl::kinetic_energy(&model, &mut data, &q, &v).unwrap();
        let expected = 0.5 * dv(&v).dot(&(&m * dv(&v)));
        prop_assert!((t - expected).abs() < 1e-10 * expected.abs().max(1.0), "T {t} vs ½ vᵀ M v {expected}");
        // g = ∂V/∂q along v
        let g = fl::gravity(&model, &mut data, &q).unwrap().clone();
        let dv_dt = along(&model, &q, &v, |q| DVector::from_element(1, fl::potential_energy(&model, &mut fl::FloatingData::new(&model), q).unwrap()));
        prop_assert!((g.dot(&dv(&v)) - dv_dt[0]).abs() < 1e-6 * dv_dt[0].abs().max(1.0), "gᵀ v {} vs V̇ {}", g.dot(&dv(&v)), dv_dt[0]);
    }

    #[test]
    fn floating_jacobians_are_derivatives_along_the_manifold((model, q, v, _a) in floating_model_and_state()) {
        let mut data = fl::FloatingData::new(&model);
        for frame in 0..model.frames.len() {
            let twist = fl::frame_jacobian(&model, &mut data, &q, frame).unwrap() * dv(&v);
            let expected = pose_rate(&model, &q, &v, |q| fl::forward_kinematics(&model, &mut fl::FloatingData::new(&model), q).unwrap()[frame]);
            prop_assert!(close(&DVector::from_column_slice(twist.as_slice()), &expected, 1e-6), "frame {frame}: J v {twist} vs {expected}");
            let got = fl::frame_jacobian_dot_times_v(&model, &mut data, &q, &v, frame).unwrap();
            let expected = along(&model, &q, &v, |q| {
                let j = fl::frame_jacobian(&model, &mut fl::FloatingData::new(&model), q, frame).unwrap() * dv(&v);
                DVector::from_column_slice(j.as_slice())
            });
            prop_assert!(close(&DVector::from_column_slice(got.as_slice()), &expected, 1e-5), "frame {frame}: J̇ v {got} vs {expected}");
        }
        let jc = fl::center_of_mass_jacobian(&model, &mut data, &q).unwrap() * dv(&v);
        let expected = along(&model, &q, &v, |q| {
            let c = fl::center_of_mass(&model, &mut fl::FloatingData::new(&model), q).unwrap();
            DVector::from_column_slice(c.as_slice())
        });
        prop_assert!(close(&DVector::from_column_slice(jc.as_slice()), &expected, 1e-6), "J_c v {jc} vs {expected}");
    }

    #[test]
    fn centroidal_momentum_is_a_g_v((model, q, v, _a) in floating_model_and_state()) {
        let mut data = fl::FloatingData::new(&model);
        let ag = fl::centroidal_momentum_matrix(&model, &mut data, &q).unwrap().clone();
        let h = fl::centroidal_momentum(&model, &mut data, &q, &v).unwrap();
        let from_matrix = &ag * dv(&v);
        prop_assert!(close(&DVector::from_column_slice(h.as_slice()), &DVector::from_column_slice(from_matrix.as_slice()), 1e-12), "h_g {h} vs A_g v {from_matrix}");
        // the linear momentum is m ċ
        let cdot = fl::center_of_mass_jacobian(&model, &mut data, &q).unwrap() * dv(&v) * fl::total_mass(&model).unwrap();
        prop_assert!((h.fixed_rows::<3>(0) - cdot).amax() < 1e-12 * cdot.amax().max(1.0), "L {h} vs m ċ {cdot}");
    }

    /// With its base at the world's origin and at rest, the floating model is
    /// the fixed-base one: the joints' rows of every quantity agree.
    #[test]
    fn a_held_base_is_the_fixed_base_engine((model, q, v, a) in floating_model_and_state()) {
        let n = model.dof();
        let q = [&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &q[7..]].concat();
        let (v, a) = ([&[0.0; 6], &v[6..]].concat(), [&[0.0; 6], &a[6..]].concat());
        let (mut fd, mut data) = (fl::FloatingData::new(&model), model.data());
        let joints = |x: &DVector<f64>| x.rows(6, n).into_owned();
        let tau = fl::rnea(&model, &mut fd, &q, &v, &a).unwrap().clone();
        prop_assert!(close(&joints(&tau), &rnea(&model, &mut data, &q[7..], &v[6..], &a[6..]).unwrap().clone(), 1e-13));
        let m = fl::crba(&model, &mut fd, &q).unwrap().view((6, 6), (n, n)).into_owned();
        prop_assert!(rel_err(&m, crba(&model, &mut data, &q[7..]).unwrap()) < 1e-13);
        let poses = fl::forward_kinematics(&model, &mut fd, &q).unwrap().to_vec();
        for (p, f) in poses.iter().zip(forward_kinematics(&model, &mut data, &q[7..]).unwrap()) {
            prop_assert!((p.to_homogeneous() - f.to_homogeneous()).amax() < 1e-14);
        }
        let j = fl::frame_jacobian(&model, &mut fd, &q, model.tip).unwrap().columns(6, n).into_owned();
        prop_assert!((j - frame_jacobian(&model, &mut data, &q[7..], model.tip).unwrap()).amax() < 1e-14);
    }

    #[test]
    fn contact_dynamics_holds_the_contacts_under_its_forces((model, q, v, tau) in floating_model_and_state()) {
        // on the base, and on the last joint's body: dependent only if that body cannot move from the base's
        let frames = [model.frame_id("on_base").unwrap(), model.frames.len() - 1];
        let mut data = fl::FloatingData::new(&model);
        let mut none = fl::ContactData::new(&model, &[]).unwrap();
        let free = fl::contact_dynamics(&model, &mut data, &mut none, &q, &v, &tau).unwrap().0.clone();
        let aba = fl::aba(&model, &mut data, &q, &v, &tau).unwrap();
        prop_assert!(close(&free, aba, 1e-9));
        let mut contacts = fl::ContactData::new(&model, &frames).unwrap();
        match fl::contact_dynamics(&model, &mut data, &mut contacts, &q, &v, &tau) {
            Ok(_) => {
                // residuals of a backward-stable solve: the rounding of the largest terms they cancel,
                // q̈ = q̈_free + M⁻¹ Jcᵀ λ and M q̈ = τ − h + Jcᵀ λ
                let (qdd, lambda) = (contacts.qdd.clone(), contacts.forces.clone());
                let m = fl::crba(&model, &mut data, &q).unwrap().clone();
                let jc = &contacts.jacobian;
                let schur = jc * m.clone().cholesky().unwrap().solve(&jc.transpose());
                let hold = jc * &qdd + &contacts.drift;
                let largest = |terms: [f64; 3]| terms.into_iter().fold(1.0, f64::max);
                let scale = largest([jc.amax() * qdd.amax().max(free.amax()), schur.amax() * lambda.amax(), contacts.drift.amax()]);
                prop_assert!(hold.amax() < 1e-11 * scale, "Jc q̈ + J̇c v = {} (largest term {scale})", hold.amax());
                let nle = fl::nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
                let balance = &m * &qdd + &nle - dv(&tau) - jc.transpose() * &lambda;
                let scale = largest([m.amax() * qdd.amax(), jc.amax() * lambda.amax(), nle.amax().max(dv(&tau).amax())]);
                prop_assert!(balance.amax() < 1e-11 * scale, "M q̈ + h − τ − Jcᵀ λ = {} (largest term {scale})", balance.amax());
            }
            Err(e) => {
                let s = contacts.jacobian.clone().singular_values();
                prop_assert!(matches!(e.problem, articulate::runtime::model::Problem::DependentContact { .. }), "{e}");
                prop_assert!(s.min() < 1e-3 * s.max(), "{e}, yet Jc's singular values are {s:?}");
            }
        }
    }

    #[test]
    fn integrate_and_difference_are_inverse((model, q, v, _a) in floating_model_and_state()) {
        let mut back = vec![0.0; v.len()];
        let moved = moved(&model, &q, &v, 0.5);
        fl::difference(&model, &q, &moved, &mut back).unwrap();
        prop_assert!(close(&dv(&back), &(dv(&v) * 0.5), 1e-12), "{back:?} vs {v:?} / 2");
        let r = &moved[3..7];
        prop_assert!((r.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-15);
        // a step keeps the quaternion's sign continuous
        prop_assert!(r.iter().zip(&q[3..7]).map(|(a, b)| a * b).sum::<f64>() > 0.0);
    }
}

#[test]
fn floating_inputs_are_checked() {
    let spec = revolute_z();
    let model = builder(std::slice::from_ref(&spec), Some(&spec)).build().unwrap();
    let mut data = fl::FloatingData::new(&model);
    let q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.8, 0.3];
    assert!(fl::crba(&model, &mut data, &q).is_ok());
    let e = fl::crba(&model, &mut data, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.3]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the base orientation's quaternion (q[3..7], x y z w) has norm 2: it must be a unit quaternion"
    );
    // within the tolerance: read as the unit quaternion it is close to
    assert!(fl::crba(&model, &mut data, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.6, 0.8 + 1e-7, 0.3]).is_ok());
    let e = fl::rnea(&model, &mut data, &q, &[0.0; 6], &[0.0; 7]).unwrap_err();
    assert_eq!(e.to_string(), "v has 6 entries, the robot needs 7");
    assert!(fl::gravity(&model, &mut data, &q[..7]).is_err());
    let fixed = build(&[spec]);
    let e = fl::crba(&fixed, &mut fl::FloatingData::new(&fixed), &q).unwrap_err();
    assert!(e.to_string().starts_with("the model has a fixed base"), "{e}");
}
