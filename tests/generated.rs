//! The code `robot!` generated for the bundled robots equals the generic engine
//! on many random states: to 1e-12 relative on the model as compiled (angles
//! snapped), and on the file's model to 1e-12 plus `SNAP_GAIN` times the
//! largest angle snapping changed; and it matches the Pinocchio oracle to 1e-9,
//! the derivatives of the dynamics (`derivatives = true`) included.

use articulate::robots::{self, models};
use articulate::runtime::ik::random::Xorshift64;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Derivatives, ForwardDynamicsDerivatives, GenericRobot, Model, RneaDerivatives, Robot};
use nalgebra::DMatrix;
use serde_json::Value;

const TOL: f64 = 1e-12;

/// Relative change of an output per radian snapped (see codegen/tests/interpreter.rs).
const SNAP_GAIN: f64 = 100.0;

/// Entries of every output of `r` at the state, in one flat list per output.
fn outputs<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(
    r: &R,
    frames: usize,
    q: &[f64; N],
    qd: &[f64; N],
    u: &[f64; N],
) -> Vec<(&'static str, Vec<f64>)> {
    let pose = |x: &Transform<f64>| x.to_homogeneous().as_slice().to_vec();
    let mut poses = vec![Transform::identity(); frames];
    r.frame_poses(q, &mut poses);
    vec![
        ("fk", pose(&r.fk(q))),
        ("frame_poses", poses.iter().flat_map(pose).collect()),
        ("jacobian", r.jacobian(q).as_slice().to_vec()),
        ("jacobian_dot_times_qd", r.jacobian_dot_times_qd(q, qd).as_slice().to_vec()),
        ("mass_matrix", r.mass_matrix(q).as_slice().to_vec()),
        ("rnea", r.rnea(q, qd, u).as_slice().to_vec()),
        ("gravity", r.gravity(q).as_slice().to_vec()),
        ("coriolis", r.coriolis(q, qd).as_slice().to_vec()),
        ("forward_dynamics", r.forward_dynamics(q, qd, u).as_slice().to_vec()),
        ("kinetic_energy", vec![r.kinetic_energy(q, qd)]),
        ("potential_energy", vec![r.potential_energy(q)]),
        ("rnea_derivatives ∂τ/∂q", r.rnea_derivatives(q, qd, u).dtau_dq.as_slice().to_vec()),
        ("rnea_derivatives ∂τ/∂q̇", r.rnea_derivatives(q, qd, u).dtau_dqd.as_slice().to_vec()),
        ("forward_dynamics_derivatives q̈", r.forward_dynamics_derivatives(q, qd, u).qdd.as_slice().to_vec()),
        ("forward_dynamics_derivatives ∂q̈/∂q", r.forward_dynamics_derivatives(q, qd, u).dqdd_dq.as_slice().to_vec()),
        ("forward_dynamics_derivatives ∂q̈/∂q̇", r.forward_dynamics_derivatives(q, qd, u).dqdd_dqd.as_slice().to_vec()),
        ("forward_dynamics_derivatives M⁻¹", r.forward_dynamics_derivatives(q, qd, u).minv.as_slice().to_vec()),
        ("gravity_derivatives", r.gravity_derivatives(q).as_slice().to_vec()),
        ("inverse_mass_matrix", r.inverse_mass_matrix(q).as_slice().to_vec()),
    ]
}

/// A deterministic pseudo-random state in [-2, 2].
fn state<const N: usize>(seed: u64, k: u64) -> [f64; N] {
    let mut rng =
        Xorshift64::new(seed.wrapping_mul(6364136223846793005).wrapping_add(k.wrapping_mul(1442695040888963407)));
    core::array::from_fn(|_| rng.range(-2.0, 2.0))
}

/// Every output of `generated` within `tol` (relative to max(1, its largest
/// entry)) of the engine on `model`, on 200 states; what is computed through
/// `M⁻¹` (forward dynamics' derivatives, `M⁻¹`) within `tol · κ(M)`.
fn same_as<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(
    name: &str,
    generated: &R,
    model: &Model,
    tol: f64,
) {
    same_within(name, generated, model, tol, tol)
}

/// [`same_as`] with `inverting` (times `κ(M)`) for what goes through `M⁻¹`.
fn same_within<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(
    name: &str,
    generated: &R,
    model: &Model,
    tol: f64,
    inverting: f64,
) {
    assert_eq!(generated.joint_names(), core::array::from_fn::<&str, N, _>(|i| model.joints[i].name.as_str()));
    let frames = model.frames.len();
    let engine = GenericRobot::<N>::new(model.clone()).unwrap();
    for k in 0..200 {
        let (q, qd, u) = (state::<N>(k, 1), state::<N>(k, 2), state::<N>(k, 3));
        let eigen = DMatrix::from_column_slice(N, N, engine.mass_matrix(&q).as_slice()).symmetric_eigenvalues();
        let kappa = eigen.max() / eigen.min();
        for ((what, got), (_, expected)) in
            outputs(generated, frames, &q, &qd, &u).into_iter().zip(outputs(&engine, frames, &q, &qd, &u))
        {
            // what M⁻¹ makes: κ(M) times the rounding of M (the engine's and the generated
            // code's Lᵀ D L round differently)
            let inverts = what.starts_with("forward_dynamics_derivatives") || what == "inverse_mass_matrix";
            let tol = if inverts { inverting * kappa } else { tol };
            let scale = expected.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            for (g, e) in got.iter().zip(&expected) {
                assert!((g - e).abs() <= tol * scale, "{name} {what} at state {k}: {g} vs {e} (tolerance {tol:e})");
            }
        }
    }
}

/// The same on the model as compiled and on the file's model.
fn same_as_engine<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(
    name: &str,
    generated: &R,
    written: Model,
    compiled: Model,
) {
    same_as(name, generated, &compiled, TOL);
    same_as(name, generated, &written, TOL + SNAP_GAIN * compiled.snapping.largest);
}

#[test]
fn generated_equals_engine() {
    use models::compiled;
    same_as_engine("planar2r", &robots::Planar2R, models::planar2r(), compiled::planar2r());
    same_as_engine("planar3r", &robots::Planar3R, models::planar3r(), compiled::planar3r());
    same_as_engine("puma560", &robots::Puma560, models::puma560(), compiled::puma560());
    same_as_engine("puma560_notes", &robots::Puma560Notes, models::puma560_notes(), compiled::puma560_notes());
    same_as_engine("panda_mdh", &robots::PandaMdh, models::panda_mdh(), compiled::panda_mdh());
    same_as_engine("ur5", &robots::Ur5, models::ur5(), compiled::ur5());
    same_as_engine("iiwa", &robots::Iiwa, models::iiwa(), compiled::iiwa());
    same_as_engine("panda", &robots::Panda, models::panda(), compiled::panda());
}

fn oracle(robot: &str) -> Value {
    let path = format!("{}/tests/oracle/{robot}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

/// Row-major entries of a column-major matrix.
fn row_major(m: &[f64], rows: usize) -> Vec<f64> {
    let cols = m.len() / rows;
    DMatrix::from_column_slice(rows, cols, m).transpose().as_slice().to_vec()
}

/// Forward dynamics' change per radian snapped, relative: the condition
/// number of `M` amplifies the UR5's and the iiwa's 4.9e-12 rad (their
/// `1.57079632679` read as π/2) to 1.4e-9 (iiwa, largest of the samples).
const FD_SNAP_GAIN: f64 = 1e3;

/// The generated code against the oracle at 1e-9; forward dynamics at 1e-9 +
/// `FD_SNAP_GAIN · δ` for `δ` the largest angle snapping changed.
fn check<const N: usize, R: Derivatives<N> + Robot<N, Scalar = f64>>(robot: &str, r: &R, delta: f64) {
    let o = oracle(robot);
    let od = oracle(&format!("{robot}.derivatives"));
    let close = |what: &str, k: usize, got: &[f64], expected: &[f64], tol: f64| {
        for (g, e) in got.iter().zip(expected) {
            assert!((g - e).abs() <= tol * e.abs().max(1.0), "{robot} sample {k}: {what} {g} vs {e}");
        }
    };
    for (k, s) in o["samples"].as_array().unwrap().iter().enumerate() {
        let arr = |key: &str| -> [f64; N] { flat(&s[key]).try_into().unwrap() };
        let (q, qd, qdd) = (arr("q"), arr("qd"), arr("qdd"));
        let tip = r.fk(&q).to_homogeneous();
        close("tip pose", k, &row_major(tip.as_slice(), 4), &flat(&s["tip_pose"]), 1e-9);
        close("jacobian", k, &row_major(r.jacobian(&q).as_slice(), 6), &flat(&s["jacobian"]), 1e-9);
        close("mass matrix", k, &row_major(r.mass_matrix(&q).as_slice(), N), &flat(&s["mass_matrix"]), 1e-9);
        close("rnea", k, r.rnea(&q, &qd, &qdd).as_slice(), &flat(&s["rnea_tau"]), 1e-9);
        close("gravity", k, r.gravity(&q).as_slice(), &flat(&s["gravity_tau"]), 1e-9);
        close("coriolis", k, &row_major(r.coriolis(&q, &qd).as_slice(), N), &flat(&s["coriolis_matrix"]), 1e-9);
        close(
            "forward dynamics",
            k,
            r.forward_dynamics(&q, &qd, &arr("aba_tau")).as_slice(),
            &flat(&s["aba_qdd"]),
            1e-9 + FD_SNAP_GAIN * delta,
        );
        // the derivatives: ∂τ/∂q, ∂τ/∂q̇, ∂g/∂q at 1e-9 plus what snapping moves
        // (the UR5's ∂τ/∂q by 2.2e-10 at 4.9e-12 rad); ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ norm-wise,
        // their largest error over their largest entry (κ(M) amplifies the rounding
        // of M in their small entries: see tests/oracle.rs)
        let d = &od["samples"][k];
        let rd = r.rnea_derivatives(&q, &qd, &qdd);
        let tol = 1e-9 + SNAP_GAIN * delta;
        close("∂τ/∂q", k, &row_major(rd.dtau_dq.as_slice(), N), &flat(&d["drnea_dq"]), tol);
        close("∂τ/∂q̇", k, &row_major(rd.dtau_dqd.as_slice(), N), &flat(&d["drnea_dqd"]), tol);
        close("∂g/∂q", k, &row_major(r.gravity_derivatives(&q).as_slice(), N), &flat(&d["dgravity_dq"]), tol);
        let fd = r.forward_dynamics_derivatives(&q, &qd, &arr("aba_tau"));
        let normwise = |what: &str, got: &[f64], key: &str| {
            let expected = flat(&d[key]);
            let largest = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = got.iter().zip(&expected).fold(0.0f64, |m, (g, e)| m.max((g - e).abs())) / largest;
            assert!(err <= 1e-9 + FD_SNAP_GAIN * delta, "{robot} sample {k}: {what} off by {err:e}");
        };
        close("q̈", k, fd.qdd.as_slice(), &flat(&s["aba_qdd"]), 1e-9 + FD_SNAP_GAIN * delta);
        normwise("∂q̈/∂q", &row_major(fd.dqdd_dq.as_slice(), N), "daba_dq");
        normwise("∂q̈/∂q̇", &row_major(fd.dqdd_dqd.as_slice(), N), "daba_dqd");
        normwise("M⁻¹", &row_major(fd.minv.as_slice(), N), "minv");
        normwise("inverse_mass_matrix", &row_major(r.inverse_mass_matrix(&q).as_slice(), N), "minv");
    }
}

#[test]
fn generated_matches_oracle() {
    use models::compiled;
    // the largest angle snapping changed: none on the planar robots, the f64 nearest π/2 (6.1e-17)
    // on the PUMA and the Pandas, and the URDFs' 1.57079632679 (4.9e-12) on the UR5 and the iiwa
    let snapped = [
        (compiled::planar2r(), 0.0),
        (compiled::planar3r(), 0.0),
        (compiled::puma560(), 6.1e-17),
        (compiled::panda_mdh(), 6.1e-17),
        (compiled::panda(), 6.1e-17),
        (compiled::ur5(), 4.9e-12),
        (compiled::iiwa(), 4.9e-12),
    ];
    for (model, largest) in snapped {
        assert!((model.snapping.largest - largest).abs() <= 0.01 * largest, "{}: {:?}", model.name, model.snapping);
    }
    check("planar2r", &robots::Planar2R, compiled::planar2r().snapping.largest);
    check("planar3r", &robots::Planar3R, compiled::planar3r().snapping.largest);
    check("puma560", &robots::Puma560, compiled::puma560().snapping.largest);
    check("panda_mdh", &robots::PandaMdh, compiled::panda_mdh().snapping.largest);
    check("ur5", &robots::Ur5, compiled::ur5().snapping.largest);
    check("iiwa", &robots::Iiwa, compiled::iiwa().snapping.largest);
    check("panda", &robots::Panda, compiled::panda().snapping.largest);
}

articulate::robot!(CadPendulum, urdf = "tests/data/cad_pendulum.urdf", tip = "tip", derivatives = true);
articulate::robot!(
    CadPendulumAsWritten,
    urdf = "tests/data/cad_pendulum.urdf",
    tip = "tip",
    snap = 0.0,
    derivatives = true
);

/// A CAD export (tests/data/cad_pendulum.urdf: COM offsets of 2.6e-13 and
/// 1.9e-10 m, products of inertia of 1e-13, an ill-conditioned mass matrix)
/// compiles to its own physics: only its π/2 written to 13 digits and its
/// 1e-13 axis component snap, and nothing else changes.
#[test]
fn a_cad_export_compiles_to_its_own_physics() {
    use articulate::runtime::model::{urdf::UrdfOptions, SNAP_TOLERANCE};
    let path = format!("{}/tests/data/cad_pendulum.urdf", env!("CARGO_MANIFEST_DIR"));
    let written = Model::from_urdf_file(&path, &UrdfOptions::tip("tip")).unwrap();
    let compiled = Model::from_urdf_file(&path, &UrdfOptions::tip("tip").snap(SNAP_TOLERANCE)).unwrap();
    assert_eq!(compiled.snapping.snapped, 2, "the rpy's π/2 and the axis' 1e-13");
    assert!(compiled.snapping.largest < 1e-12, "{:?}", compiled.snapping);
    let first_moment = |m: &Model| m.joints.iter().map(|j| j.inertia.first_moment).collect::<Vec<_>>();
    assert_eq!(first_moment(&compiled)[1].x, first_moment(&written)[1].x, "CAD noise kept");
    // the noise matters: without it q̈ moves by 1e-8 relative, 10⁴ times the tolerance
    let text = std::fs::read_to_string(&path).unwrap();
    let cleaned = ["2.60208521396521E-13", "1.89626326467498E-10", "-1.0001234E-12"]
        .iter()
        .fold(text, |t, noise| t.replace(noise, "0"));
    let without_noise = articulate::runtime::model::urdf::load_str(&cleaned, &UrdfOptions::tip("tip")).unwrap();
    let (q, qd, tau) = ([0.4, 1.3], [1.5, -2.0], [0.3, 0.01]);
    let fd = |m: &Model| GenericRobot::<2>::new(m.clone()).unwrap().forward_dynamics(&q, &qd, &tau);
    let change = (fd(&written) - fd(&without_noise)).norm() / fd(&written).norm();
    assert!(change > 1e-9, "{change:e}");
    same_as("cad_pendulum", &CadPendulumAsWritten, &written, TOL);
    same_as("cad_pendulum", &CadPendulum, &compiled, TOL);
    // ∂q̈/∂q of this pendulum (M⁻¹ up to 8e5, κ(M) ≈ 500) moves by 5e-8 relative to
    // its largest entry when its 1e-13 axis component snaps: 1e3 δ κ(M), within 1e4 δ κ(M)
    let delta = compiled.snapping.largest;
    same_within("cad_pendulum", &CadPendulum, &written, TOL + SNAP_GAIN * delta, TOL + 10.0 * FD_SNAP_GAIN * delta);
}

/// The Panda's lane-parallel functions (`robot!(.., lanes = 4)`) as a
/// one-state [`Robot`]: the state goes into lane `lane` (turning 0 → 3 call
/// after call) among three other states, and that lane's result comes out,
/// so the engine and oracle checks above hold every lane to the same bounds.
struct PandaLanes {
    lane: std::cell::Cell<usize>,
}

impl PandaLanes {
    /// The state `x` in the next lane; the others hold `x` shifted by 0.3, 0.6, 0.9.
    fn lanes(&self, x: &[f64; 7]) -> (usize, [[f64; 7]; 4]) {
        let lane = self.lane.get();
        self.lane.set((lane + 1) % 4);
        (lane, core::array::from_fn(|l| if l == lane { *x } else { x.map(|v| v + 0.3 * (l + 1) as f64) }))
    }

    /// The lanes of the arguments, the same lane of each.
    fn args<const K: usize>(&self, xs: [&[f64; 7]; K]) -> (usize, [[[f64; 7]; 4]; K]) {
        let lane = self.lane.get();
        let all = xs.map(|x| {
            self.lane.set(lane);
            self.lanes(x).1
        });
        (lane, all)
    }
}

/// The four results of a lane-parallel function `f`, which stores them in
/// its `out` (first filled with `zero`).
fn lanes<R: Copy>(zero: R, f: impl FnOnce(&mut [R; 4])) -> [R; 4] {
    let mut out = [zero; 4];
    f(&mut out);
    out
}

impl Robot<7> for PandaLanes {
    type Scalar = f64;
    fn joint_names(&self) -> [&str; 7] {
        robots::Panda::JOINT_NAMES
    }
    fn fk(&self, q: &[f64; 7]) -> Transform<f64> {
        let (l, [q]) = self.args([q]);
        lanes(Transform::identity(), |o| robots::Panda::fk_lanes(&q, o))[l]
    }
    fn frame_poses(&self, q: &[f64; 7], out: &mut [Transform<f64>]) {
        let (l, [q]) = self.args([q]);
        let mut all = [[Transform::identity(); robots::Panda::FRAME_NAMES.len()]; 4];
        robots::Panda::frame_poses_lanes(&q, &mut all);
        out.copy_from_slice(&all[l]);
    }
    fn jacobian(&self, q: &[f64; 7]) -> nalgebra::SMatrix<f64, 6, 7> {
        let (l, [q]) = self.args([q]);
        lanes(nalgebra::SMatrix::zeros(), |o| robots::Panda::jacobian_lanes(&q, o))[l]
    }
    fn jacobian_dot_times_qd(&self, q: &[f64; 7], qd: &[f64; 7]) -> nalgebra::SVector<f64, 6> {
        let (l, [q, qd]) = self.args([q, qd]);
        lanes(nalgebra::SVector::zeros(), |o| robots::Panda::jacobian_dot_times_qd_lanes(&q, &qd, o))[l]
    }
    fn mass_matrix(&self, q: &[f64; 7]) -> nalgebra::SMatrix<f64, 7, 7> {
        let (l, [q]) = self.args([q]);
        lanes(nalgebra::SMatrix::zeros(), |o| robots::Panda::mass_matrix_lanes(&q, o))[l]
    }
    fn rnea(&self, q: &[f64; 7], qd: &[f64; 7], qdd: &[f64; 7]) -> nalgebra::SVector<f64, 7> {
        let (l, [q, qd, qdd]) = self.args([q, qd, qdd]);
        lanes(nalgebra::SVector::zeros(), |o| robots::Panda::rnea_lanes(&q, &qd, &qdd, o))[l]
    }
    fn gravity(&self, q: &[f64; 7]) -> nalgebra::SVector<f64, 7> {
        let (l, [q]) = self.args([q]);
        lanes(nalgebra::SVector::zeros(), |o| robots::Panda::gravity_lanes(&q, o))[l]
    }
    fn coriolis(&self, q: &[f64; 7], qd: &[f64; 7]) -> nalgebra::SMatrix<f64, 7, 7> {
        let (l, [q, qd]) = self.args([q, qd]);
        lanes(nalgebra::SMatrix::zeros(), |o| robots::Panda::coriolis_lanes(&q, &qd, o))[l]
    }
    fn forward_dynamics(&self, q: &[f64; 7], qd: &[f64; 7], tau: &[f64; 7]) -> nalgebra::SVector<f64, 7> {
        let (l, [q, qd, tau]) = self.args([q, qd, tau]);
        lanes(nalgebra::SVector::zeros(), |o| robots::Panda::forward_dynamics_lanes(&q, &qd, &tau, o))[l]
    }
    fn kinetic_energy(&self, q: &[f64; 7], qd: &[f64; 7]) -> f64 {
        let (l, [q, qd]) = self.args([q, qd]);
        lanes(0.0, |o| robots::Panda::kinetic_energy_lanes(&q, &qd, o))[l]
    }
    fn potential_energy(&self, q: &[f64; 7]) -> f64 {
        let (l, [q]) = self.args([q]);
        lanes(0.0, |o| robots::Panda::potential_energy_lanes(&q, o))[l]
    }
}

impl Derivatives<7> for PandaLanes {
    fn rnea_derivatives(&self, q: &[f64; 7], qd: &[f64; 7], qdd: &[f64; 7]) -> RneaDerivatives<f64, 7> {
        let (l, [q, qd, qdd]) = self.args([q, qd, qdd]);
        lanes(RneaDerivatives { dtau_dq: nalgebra::SMatrix::zeros(), dtau_dqd: nalgebra::SMatrix::zeros() }, |o| {
            robots::Panda::rnea_derivatives_lanes(&q, &qd, &qdd, o)
        })[l]
    }
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; 7],
        qd: &[f64; 7],
        tau: &[f64; 7],
    ) -> ForwardDynamicsDerivatives<f64, 7> {
        let (l, [q, qd, tau]) = self.args([q, qd, tau]);
        lanes(
            ForwardDynamicsDerivatives {
                qdd: nalgebra::SVector::zeros(),
                dqdd_dq: nalgebra::SMatrix::zeros(),
                dqdd_dqd: nalgebra::SMatrix::zeros(),
                minv: nalgebra::SMatrix::zeros(),
            },
            |o| robots::Panda::forward_dynamics_derivatives_lanes(&q, &qd, &tau, o),
        )[l]
    }
    fn gravity_derivatives(&self, q: &[f64; 7]) -> nalgebra::SMatrix<f64, 7, 7> {
        let (l, [q]) = self.args([q]);
        lanes(nalgebra::SMatrix::zeros(), |o| robots::Panda::gravity_derivatives_lanes(&q, o))[l]
    }
    fn inverse_mass_matrix(&self, q: &[f64; 7]) -> nalgebra::SMatrix<f64, 7, 7> {
        let (l, [q]) = self.args([q]);
        lanes(nalgebra::SMatrix::zeros(), |o| robots::Panda::inverse_mass_matrix_lanes(&q, o))[l]
    }
}

#[test]
fn lanes_equal_engine_and_oracle() {
    let lanes = PandaLanes { lane: std::cell::Cell::new(0) };
    same_as_engine("panda lanes", &lanes, models::panda(), models::compiled::panda());
    check("panda", &lanes, models::compiled::panda().snapping.largest);
}

/// Every lane of every lane-parallel function is the one-state function's
/// value bit for bit (the same operations in the same order, and sines and
/// cosines bit for bit those of the one-state call), on 200 groups of
/// states, and on groups with an angle beyond the sine's fast reduction.
#[test]
fn lanes_equal_the_one_state_functions_bit_for_bit() {
    let lanes = PandaLanes { lane: std::cell::Cell::new(0) };
    let frames = robots::Panda::FRAME_NAMES.len();
    for k in 0..800 {
        let (mut q, qd, u) = (state::<7>(k, 1), state::<7>(k, 2), state::<7>(k, 3));
        if k % 50 == 0 {
            q[3] = 3e5;
        }
        for ((what, got), (_, one)) in
            outputs(&lanes, frames, &q, &qd, &u).into_iter().zip(outputs(&robots::Panda, frames, &q, &qd, &u))
        {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&one), "{what} at state {k}");
        }
    }
}
