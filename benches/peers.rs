//! Generated code (`robot!`) and the generic engine against the Rust peers, side
//! by side, on the same robots and inputs: `cargo bench --bench peers`.
//! `cargo run --release --example bench_table` prints the benchmarks guide's tables.
//!
//! Peers: `k` 0.32 (kinematics only: tip pose, all poses, Jacobian) and
//! `dynibo` 0.5 (poses, Jacobian, mass matrix, RNEA, gravity, forward dynamics;
//! no Coriolis matrix, only the product C(q, q̇) q̇, which is checked but not
//! timed). Both read URDF only, so the DH PUMA 560 is not loaded by the peers.
//!
//! Method of `benches/generated.rs`: each call takes the next of 512 random states
//! (q within the joint limits, q̇, q̈ and τ in [-2, 2]), the same states there and
//! here. Before timing, every peer's values are checked against the generated
//! code on all 512 states (poses and Jacobians to 2e-10; dynamics to 1e-9 relative,
//! forward dynamics to 1e-8, after correcting dynibo's fixed g = 9.80665 m/s² to
//! the model's 9.81), so the timed models are the same model.

use articulate::robots::{self, models};
use articulate::runtime::algorithms::*;
use articulate::runtime::spatial::Transform;
use articulate::runtime::{Model, Robot};
use criterion::{criterion_group, criterion_main, Criterion};

mod common;
use common::{bench, states, States, STATES};

/// dynibo's gravity, fixed in its source (`GRAVITY`, along −z of the root link).
const DYNIBO_G: f64 = 9.80665;
/// Dynamics (relative) and kinematics (absolute: 2.1e-11 seen, the UR5's and
/// the iiwa's snapped 4.9e-12 rad times their size).
const TOL: f64 = 1e-9;
const TOL_KINEMATICS: f64 = 2e-10;
/// Forward dynamics against the generated code: the generated code is compiled
/// with angles snapped (`SNAP_TOLERANCE`: the URDF's 1.57079632679 read as
/// π/2, 4.9e-12 rad away), the peers read the file as it is; forward dynamics
/// amplifies that by M's condition number. Against the engine on the file's
/// model every dynamics quantity is checked to `TOL_FILE`.
const TOL_FD: f64 = 1e-8;
const TOL_FILE: f64 = 1e-12;
use std::path::{Path, PathBuf};

/// Largest deviation seen per quantity, printed after the checks.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    /// Records `|a − b|` (relative to `1 + |b|` when `relative`), panics above `TOL`
    /// (`TOL_KINEMATICS` when absolute).
    fn check(&mut self, what: &'static str, robot: &str, k: usize, a: f64, b: f64, relative: bool) {
        self.check_to(if relative { TOL } else { TOL_KINEMATICS }, what, robot, k, a, b, relative)
    }

    #[allow(clippy::too_many_arguments)]
    fn check_to(&mut self, tol: f64, what: &'static str, robot: &str, k: usize, a: f64, b: f64, relative: bool) {
        let err = (a - b).abs() / if relative { 1.0 + b.abs() } else { 1.0 };
        assert!(
            err <= tol,
            "{robot}: {what} disagrees at state {k}: peer {a}, ours {b} (error {err:e}, tolerance {tol:e})"
        );
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, e)) => *e = e.max(err),
            None => self.0.push((what, err)),
        }
    }
}

/// The peers' models of one robot, checked against the generated code.
struct Peers {
    /// k: the whole URDF tree (all poses) and the chain root → tip.
    k_tree: k::Chain<f64>,
    k_arm: k::SerialChain<f64>,
    dy: dynibo::Robot,
    dy_tip: dynibo::LinkId,
}

/// Loads the peers' models of `urdf` and checks them on every state against the
/// generated code (and, for dynamics, against the engine on `file_model`, the
/// unsnapped model of the same file).
#[allow(clippy::too_many_arguments)]
fn load_peers<const N: usize, R: Robot<N, Scalar = f64>>(
    name: &str,
    urdf: &Path,
    tip: &str,
    generated: &R,
    model: &Model,
    file_model: &Model,
    s: &States<N>,
) -> Peers {
    let g = model.gravity;
    assert!(g.x == 0.0 && g.y == 0.0 && g.z < 0.0, "{name}: the peers' gravity is along −z");
    let scale = -g.z / DYNIBO_G; // generated gravity torques = scale · dynibo's
    let names = generated.joint_names();

    let k_tree = k::Chain::<f64>::from_urdf_file(urdf).unwrap_or_else(|e| panic!("k loads {}: {e}", urdf.display()));
    let k_arm = k::SerialChain::from_end(k_tree.find_link(tip).unwrap_or_else(|| panic!("k: no link {tip}")));
    assert_eq!(k_tree.dof(), N, "{name}: k's tree DoF");
    assert_eq!(k_arm.dof(), N, "{name}: k's chain DoF");
    let k_names: Vec<String> = k_arm.iter_joints().map(|j| j.name.clone()).collect();
    assert_eq!(k_names, names, "{name}: k's joint order");

    let mut dy = dynibo::Robot::from_urdf(urdf).unwrap_or_else(|e| panic!("dynibo loads {}: {e}", urdf.display()));
    let dy_tip = dy.link_id(tip).unwrap();
    assert_eq!(dy.joint_count(), N, "{name}: dynibo's DoF");
    let dy_names: Vec<&str> = (0..N).map(|i| dy.joint_name(i).unwrap()).collect();
    assert_eq!(dy_names, names, "{name}: dynibo's joint order");

    let mut w = Worst::default();
    let mut fd = file_model.data();
    let mut poses = vec![Transform::identity(); model.frames.len()];
    let mut dy_poses = vec![dynibo::Frame::identity(); dy.link_count()];
    let (mut dj, mut dm, mut dg, mut dt, mut da, mut dc) =
        (vec![0.0; 6 * N], vec![0.0; N * N], vec![0.0; N], vec![0.0; N], vec![0.0; N], vec![0.0; N]);
    for k in 0..STATES {
        let (q, qd, u) = (&s.q[k], &s.qd[k], &s.u[k]);
        let tip_pose = generated.fk(q);
        let jac = generated.jacobian(q);
        generated.frame_poses(q, &mut poses);

        // k: tip pose, every pose of the tree, Jacobian (rows linear then angular, as ours).
        k_arm.set_joint_positions_unchecked(q);
        let t = k_arm.end_transform();
        let r = t.rotation.to_rotation_matrix();
        for i in 0..3 {
            w.check("k tip pose", name, k, t.translation.vector[i], tip_pose.trans[i], false);
            for j in 0..3 {
                w.check("k tip pose", name, k, r[(i, j)], tip_pose.rot[(i, j)], false);
            }
        }
        let kj = k::jacobian(&k_arm);
        for r in 0..6 {
            for c in 0..N {
                w.check("k Jacobian", name, k, kj[(r, c)], jac[(r, c)], false);
            }
        }
        k_tree.set_joint_positions_unchecked(q);
        k_tree.update_transforms();
        let mut seen = 0;
        for node in k_tree.iter() {
            let Some(link) = node.link().as_ref().map(|l| l.name.clone()) else { continue };
            let Some(f) = model.frame_id(&link) else { continue };
            let t = node.world_transform().unwrap();
            let r = t.rotation.to_rotation_matrix();
            for i in 0..3 {
                w.check("k all poses", name, k, t.translation.vector[i], poses[f].trans[i], false);
                for j in 0..3 {
                    w.check("k all poses", name, k, r[(i, j)], poses[f].rot[(i, j)], false);
                }
            }
            seen += 1;
        }
        assert_eq!(seen, model.frames.len(), "{name}: k has a pose for every frame");

        // dynibo: poses, Jacobian (column-major, angular rows first).
        let t = dy.forward_kinematics(q, dy_tip).unwrap();
        let r = t.rotation.to_rotation_matrix();
        for i in 0..3 {
            w.check("dynibo tip pose", name, k, t.translation.vector[i], tip_pose.trans[i], false);
            for j in 0..3 {
                w.check("dynibo tip pose", name, k, r[(i, j)], tip_pose.rot[(i, j)], false);
            }
        }
        dy.forward_kinematics_all(q, &mut dy_poses).unwrap();
        for (l, t) in dy_poses.iter().enumerate() {
            let link = dy.link_name(dy.link_id_at(l).unwrap()).unwrap();
            let f = model.frame_id(link).unwrap_or_else(|| panic!("{name}: no frame {link}"));
            let r = t.rotation.to_rotation_matrix();
            for i in 0..3 {
                w.check("dynibo all poses", name, k, t.translation.vector[i], poses[f].trans[i], false);
                for j in 0..3 {
                    w.check("dynibo all poses", name, k, r[(i, j)], poses[f].rot[(i, j)], false);
                }
            }
        }
        assert_eq!(dy_poses.len(), model.frames.len(), "{name}: dynibo has a pose for every frame");
        dy.jacobian(q, dy_tip, &mut dj).unwrap();
        for r in 0..6 {
            for c in 0..N {
                w.check("dynibo Jacobian", name, k, dj[6 * c + (r + 3) % 6], jac[(r, c)], false);
            }
        }

        // dynibo: dynamics, gravity g_d = 9.80665 against the generated 9.81 (scale).
        let m = generated.mass_matrix(q);
        let grav = generated.gravity(q);
        let tau = generated.rnea(q, qd, u);
        let cm = generated.coriolis(q, qd);
        let cqd = cm * nalgebra::SVector::<f64, N>::from(*qd);
        dy.mass_matrix(q, &mut dm).unwrap();
        dy.gravity(q, &[], &mut dg).unwrap();
        dy.inverse_dynamics(q, qd, u, &[], &mut dt).unwrap();
        dy.velocity_product_forces(q, qd, &mut dc).unwrap();
        // aba_d(τ) = M⁻¹(τ − C q̇ − g_d), so it is ours at τ + g − g_d.
        let tau_fd: [f64; N] = core::array::from_fn(|i| u[i] + (scale - 1.0) * dg[i]);
        let acc = generated.forward_dynamics(q, qd, &tau_fd);
        dy.forward_dynamics(q, qd, u, &[], &mut da).unwrap();
        for i in 0..N {
            for j in 0..N {
                w.check("dynibo mass matrix", name, k, dm[N * j + i], m[(i, j)], true);
            }
            w.check("dynibo gravity (× 9.81/9.80665)", name, k, scale * dg[i], grav[i], true);
            w.check("dynibo RNEA (+ (9.81/9.80665 − 1) g_d)", name, k, dt[i] + (scale - 1.0) * dg[i], tau[i], true);
            w.check("dynibo C(q, q̇) q̇", name, k, dc[i], cqd[i], true);
            w.check_to(TOL_FD, "dynibo forward dynamics (τ + g − g_d)", name, k, da[i], acc[i], true);
        }
        // The same against the engine on the file's (unsnapped) model.
        let m = crba(file_model, &mut fd, q).unwrap().clone_owned();
        let grav = gravity(file_model, &mut fd, q).unwrap().clone_owned();
        let tau = rnea(file_model, &mut fd, q, qd, u).unwrap().clone_owned();
        let acc = aba(file_model, &mut fd, q, qd, &tau_fd).unwrap().clone_owned();
        for i in 0..N {
            for j in 0..N {
                w.check_to(TOL_FILE, "dynibo mass matrix vs unsnapped engine", name, k, dm[N * j + i], m[(i, j)], true);
            }
            w.check_to(TOL_FILE, "dynibo gravity vs unsnapped engine", name, k, scale * dg[i], grav[i], true);
            w.check_to(
                TOL_FILE,
                "dynibo RNEA vs unsnapped engine",
                name,
                k,
                dt[i] + (scale - 1.0) * dg[i],
                tau[i],
                true,
            );
            w.check_to(TOL_FILE, "dynibo forward dynamics vs unsnapped engine", name, k, da[i], acc[i], true);
        }
    }
    for (what, e) in &w.0 {
        eprintln!("{name}: {what}: largest error {e:.1e} over {STATES} states");
    }
    Peers { k_tree, k_arm, dy, dy_tip }
}

fn robot<const N: usize, R: Robot<N, Scalar = f64>>(
    c: &mut Criterion,
    name: &str,
    generated: R,
    file_model: Model,
    peer_urdf: Option<(PathBuf, &str)>,
) {
    let model = file_model.clone();
    let s = states::<N>(&model);
    let mut d = model.data();
    let tip = model.tip;
    let m = &model;
    let peers = peer_urdf.map(|(urdf, tip)| {
        assert_eq!(model.tip_frame().name, tip, "{name}: tip frame");
        load_peers(name, &urdf, tip, &generated, &model, &file_model, &s)
    });
    let mut g = c.benchmark_group(format!("peers_{name}"));
    let mut poses = vec![Transform::identity(); model.frames.len()];
    bench(&mut g, "fk_tip/generated", &s, |q, _, _| generated.fk(q));
    bench(&mut g, "fk_tip/engine", &s, |q, _, _| frame_forward_kinematics(m, &mut d, q, tip).unwrap());
    bench(&mut g, "fk_all/generated", &s, |q, _, _| generated.frame_poses(q, &mut poses));
    bench(&mut g, "fk_all/engine", &s, |q, _, _| forward_kinematics(m, &mut d, q).unwrap()[tip]);
    bench(&mut g, "jacobian/generated", &s, |q, _, _| generated.jacobian(q));
    bench(&mut g, "jacobian/engine", &s, |q, _, _| frame_jacobian(m, &mut d, q, tip).unwrap()[(0, 0)]);
    bench(&mut g, "mass_matrix/generated", &s, |q, _, _| generated.mass_matrix(q));
    bench(&mut g, "mass_matrix/engine", &s, |q, _, _| crba(m, &mut d, q).unwrap()[(0, 0)]);
    bench(&mut g, "rnea/generated", &s, |q, qd, u| generated.rnea(q, qd, u));
    bench(&mut g, "rnea/engine", &s, |q, qd, u| rnea(m, &mut d, q, qd, u).unwrap()[0]);
    bench(&mut g, "gravity/generated", &s, |q, _, _| generated.gravity(q));
    bench(&mut g, "gravity/engine", &s, |q, _, _| gravity(m, &mut d, q).unwrap()[0]);
    bench(&mut g, "forward_dynamics/generated", &s, |q, qd, u| generated.forward_dynamics(q, qd, u));
    bench(&mut g, "forward_dynamics/engine", &s, |q, qd, u| aba(m, &mut d, q, qd, u).unwrap()[0]);
    if let Some(Peers { k_tree, k_arm, mut dy, dy_tip }) = peers {
        bench(&mut g, "fk_tip/k", &s, |q, _, _| {
            k_arm.set_joint_positions_unchecked(q);
            k_arm.end_transform()
        });
        bench(&mut g, "fk_all/k", &s, |q, _, _| {
            k_tree.set_joint_positions_unchecked(q);
            k_tree.update_transforms()
        });
        bench(&mut g, "jacobian/k", &s, |q, _, _| {
            k_arm.set_joint_positions_unchecked(q);
            k::jacobian(&k_arm)
        });
        let mut out = vec![dynibo::Frame::identity(); dy.link_count()];
        let (mut j, mut mm, mut v) = (vec![0.0; 6 * N], vec![0.0; N * N], vec![0.0; N]);
        bench(&mut g, "fk_tip/dynibo", &s, |q, _, _| dy.forward_kinematics(q, dy_tip).unwrap());
        bench(&mut g, "fk_all/dynibo", &s, |q, _, _| {
            dy.forward_kinematics_all(q, &mut out).unwrap();
            out[0]
        });
        bench(&mut g, "jacobian/dynibo", &s, |q, _, _| {
            dy.jacobian(q, dy_tip, &mut j).unwrap();
            j[0]
        });
        bench(&mut g, "mass_matrix/dynibo", &s, |q, _, _| {
            dy.mass_matrix(q, &mut mm).unwrap();
            mm[0]
        });
        bench(&mut g, "rnea/dynibo", &s, |q, qd, u| {
            dy.inverse_dynamics(q, qd, u, &[], &mut v).unwrap();
            v[0]
        });
        bench(&mut g, "gravity/dynibo", &s, |q, _, _| {
            dy.gravity(q, &[], &mut v).unwrap();
            v[0]
        });
        bench(&mut g, "forward_dynamics/dynibo", &s, |q, qd, u| {
            dy.forward_dynamics(q, qd, u, &[], &mut v).unwrap();
            v[0]
        });
    }
    g.finish();
}

fn all(c: &mut Criterion) {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let desc = robots::descriptions::dir();
    // Panda: the copy with the finger joints fixed (locked at 0) and no <mimic>.
    robot(
        c,
        "panda",
        robots::Panda,
        models::panda(),
        Some((here.join("benches/data/panda_fixed_fingers.urdf"), "panda_hand_tcp")),
    );
    robot(c, "ur5", robots::Ur5, models::ur5(), Some((desc.join("ur5.urdf"), "tool0")));
    robot(c, "iiwa", robots::Iiwa, models::iiwa(), Some((desc.join("iiwa.urdf"), "lbr_iiwa_link_7")));
    // PUMA 560 is a DH table: neither k nor dynibo reads DH, so only ours.
    robot(c, "puma560", robots::Puma560, models::puma560(), None);
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = all
}
criterion_main!(benches);
