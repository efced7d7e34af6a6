//! A PUMA 560 on a unicycle base reaches a point 3 m away, one QP over the
//! base's `(v, ω)` and the six joint rates: damped least-squares tracking of
//! the tip, filtered by a disc the base must drive round, the joint limits and
//! a floor for the tip.

use articulate::robots::{models, Puma560};
use articulate::runtime::affine::rk4_step;
use articulate::runtime::cbf::{Barrier, DiscAhead, LieDerivatives, SafetyFilter};
use articulate::runtime::mobile::{MobileManipulator, Unicycle};
use articulate::runtime::qp::Status;
use nalgebra::{SMatrix, SVector, Vector2, Vector3};

type Inputs = SVector<f64, 8>;

const MOUNT: Vector3<f64> = Vector3::new(0.1, 0.0, 0.4);
const START_Q: [f64; 6] = [0.0, 0.7, -2.0, 0.0, 0.5, 0.0];
const TARGET: Vector3<f64> = Vector3::new(3.0, 0.4, 0.5);
const FLOOR: f64 = 0.3;
/// The base keeps its axle out of this disc (through the point 0.2 m ahead).
const DISC: DiscAhead = DiscAhead { centre: Vector2::new(1.5, 0.1), radius: 0.4, ahead: 0.2 };
/// The class-K gain `γ` of every barrier, `ḣ ≥ −γ h`.
const GAMMA: f64 = 2.0;

fn robot() -> MobileManipulator<Puma560, 6, 8> {
    MobileManipulator::new(Puma560, MOUNT)
}

#[test]
fn the_whole_body_jacobian_is_the_tip_velocity() {
    let robot = robot();
    let (pose, q) = (Vector3::new(0.3, -0.2, 0.9), [0.2, 0.5, -1.5, 0.3, 0.7, -0.4]);
    let u = Inputs::from_column_slice(&[0.4, -0.6, 0.3, -0.2, 0.5, 0.1, -0.3, 0.7]);
    let eps = 1e-6;
    let tip_at = |t: f64| {
        let pose = rk4_step(&Unicycle, 0.0, &pose, t, |_, _| u.fixed_rows::<2>(0).into_owned());
        let q: [f64; 6] = core::array::from_fn(|k| q[k] + u[k + 2] * t);
        robot.tip(&pose, &q)
    };
    let velocity = (tip_at(eps) - tip_at(-eps)) / (2.0 * eps);
    let j = robot.jacobian(&pose, &q) * u;
    assert!((velocity - j).norm() < 1e-8, "{velocity} vs {j}");
}

/// The disc for the base, the tip's floor `z − z_min`, then the lower and
/// upper limit of every joint; each `(h, barrier)`.
fn barriers(
    robot: &MobileManipulator<Puma560, 6, 8>,
    pose: &Vector3<f64>,
    q: &[f64; 6],
    limits: &[(f64, f64); 6],
) -> [(f64, Barrier<f64, 8>); 14] {
    let disc = LieDerivatives::<3, 2>::of(&Unicycle, &DISC, pose).unwrap();
    let floor_gradient = robot.jacobian(pose, q).row(2).transpose();
    core::array::from_fn(|i| {
        let (h, lg_h) = match i {
            0 => (disc.value, Inputs::from_iterator(disc.lg.iter().copied().chain([0.0; 6]))),
            1 => (robot.tip(pose, q).z - FLOOR, floor_gradient),
            i => {
                let (joint, lower) = ((i - 2) / 2, i % 2 == 0);
                let sign = if lower { 1.0 } else { -1.0 };
                let h = if lower { q[joint] - limits[joint].0 } else { limits[joint].1 - q[joint] };
                (h, Inputs::from_fn(|k, _| if k == joint + 2 { sign } else { 0.0 }))
            }
        };
        (h, Barrier { lf_h: 0.0, lg_h, alpha_h: GAMMA * h })
    })
}

/// 20 s of the closed loop from the origin, the tracking input filtered or not:
/// the smallest value of each barrier, the final tip error and base pose.
fn simulate(filtered: bool) -> ([f64; 14], f64, Vector3<f64>) {
    let robot = robot();
    let model = models::puma560();
    let limits: [(f64, f64); 6] = core::array::from_fn(|k| {
        let l = model.joints[k].limits.expect("the PUMA's joints have limits");
        (l.lower, l.upper)
    });
    let bound = Inputs::from_column_slice(&[0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    let mut filter = SafetyFilter::<f64, 8, 14>::new(SMatrix::identity(), -bound, bound, Inputs::zeros());
    // the joints cost more than the wheels: the base does the travelling
    let damping =
        SMatrix::<f64, 8, 8>::from_diagonal(&Inputs::from_column_slice(&[0.01, 0.01, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]));
    let (mut pose, mut q, dt) = (Vector3::zeros(), START_Q, 0.01);
    let mut min_h = [f64::INFINITY; 14];
    for k in 0..2000 {
        // damped least squares: min ‖J u − k e‖² + uᵀ Λ u = min ½ (u − u_nom)ᵀ H (u − u_nom) + const
        let j = robot.jacobian(&pose, &q);
        let weight = j.tr_mul(&j) + damping;
        let nominal = weight.cholesky().unwrap().solve(&(j.tr_mul(&(TARGET - robot.tip(&pose, &q)))));
        filter.weight = weight;
        let barriers = barriers(&robot, &pose, &q, &limits);
        for (min, (h, _)) in min_h.iter_mut().zip(&barriers) {
            *min = min.min(*h);
        }
        let u = if filtered {
            let safe = filter.filter(&nominal, &barriers.map(|(_, b)| b)).unwrap();
            assert_eq!(safe.status, Status::Solved, "step {k}");
            safe.u
        } else {
            nominal
        };
        pose = rk4_step(&Unicycle, 0.0, &pose, dt, |_, _| u.fixed_rows::<2>(0).into_owned());
        q = core::array::from_fn(|i| q[i] + u[i + 2] * dt);
    }
    (min_h, (robot.tip(&pose, &q) - TARGET).norm(), pose)
}

#[test]
fn the_mobile_puma_reaches_past_the_disc() {
    let (unfiltered, ..) = simulate(false);
    assert!((-0.352..-0.35).contains(&unfiltered[0]), "the tracking alone crosses the disc: h ≥ {}", unfiltered[0]);
    let (min_h, error, pose) = simulate(true);
    assert!(min_h.iter().all(|&h| h >= 0.0), "a barrier went negative: {min_h:?}");
    eprintln!(
        "minimum margins: disc hₚ {:.3} m² (unfiltered {:.3}), floor {:.3} m, joints {:.3?} rad; \
         final tip error {error:.1e} m, base at {:.3?}",
        min_h[0],
        unfiltered[0],
        min_h[1],
        &min_h[2..],
        pose.as_slice()
    );
    assert!((0.0085..0.0095).contains(&min_h[0]) && (0.1515..0.1525).contains(&min_h[1]), "{min_h:?}");
    assert!(error < 6.5e-7, "the tip ends {error} m from the target");
}
