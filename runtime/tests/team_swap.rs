//! Eight robots swap places across a circle through its centre, kept apart by
//! the pairwise barrier certificates of one centralised QP: as single
//! integrators, and as unicycles through the point ahead of each axle.

use articulate_runtime::affine::rk4_step;
use articulate_runtime::cbf::BarrierCertificate;
use articulate_runtime::mobile::flatness::OffsetPoint;
use articulate_runtime::mobile::Unicycle;
use articulate_runtime::qp::{ClarabelQp, Status};
use nalgebra::{SVector, Vector2, Vector3};

const ROBOTS: usize = 8;
/// The stacked inputs and the pairs.
type Certificate = BarrierCertificate<f64, 16, 28>;
/// The circle's radius (m).
const RADIUS: f64 = 1.5;
/// The safety distance `Dₛ` between robot centres (m).
const SAFETY: f64 = 0.3;
/// The nominal controller's gain `k` and turn `β`: `u_nom = k R(β) (goal − p)`.
/// The turn breaks the symmetric deadlock at the centre (all robots pushing
/// on each other head-on): they pass as round a roundabout. `|β| < π/2`
/// keeps the goal exponentially stable (eigenvalues `k e^{±iβ}`).
const GAIN: f64 = 1.0;
const TURN: f64 = 0.3;
const DT: f64 = 0.01;
const STEPS: usize = 1500;

/// Robot `i` starts at angle `2π i / R` on the circle and heads for the opposite point.
fn start_and_goal(i: usize) -> (Vector2<f64>, Vector2<f64>) {
    let angle = std::f64::consts::TAU * i as f64 / ROBOTS as f64;
    let start = Vector2::new(angle.cos(), angle.sin()) * RADIUS;
    (start, -start)
}

fn stack(points: impl Fn(usize) -> Vector2<f64>) -> SVector<f64, 16> {
    SVector::from_iterator((0..ROBOTS).flat_map(|i| {
        let p = points(i);
        [p.x, p.y]
    }))
}

/// The stacked nominal inputs `k R(β) (goalᵢ − pᵢ)`.
fn nominal(goals: &SVector<f64, 16>, positions: &SVector<f64, 16>) -> SVector<f64, 16> {
    let turn = nalgebra::Rotation2::new(TURN).into_inner() * GAIN;
    stack(|i| turn * Certificate::robot(&(goals - positions), i).unwrap())
}

/// The smallest distance between two robots.
fn min_distance(positions: &SVector<f64, 16>) -> f64 {
    let mut min = f64::INFINITY;
    for i in 0..ROBOTS {
        for j in i + 1..ROBOTS {
            min =
                min.min((Certificate::robot(positions, i).unwrap() - Certificate::robot(positions, j).unwrap()).norm());
        }
    }
    min
}

#[test]
fn single_integrators_swap_without_collision() {
    let mut certificate = Certificate::new(SAFETY, 5.0, 0.5).unwrap();
    let goals = stack(|i| start_and_goal(i).1);
    let mut positions = stack(|i| start_and_goal(i).0);
    let mut closest = min_distance(&positions);
    let settings = ClarabelQp::<16, 28>::default_settings();
    let mut clarabel = ClarabelQp::new(&certificate.problem(&positions, &goals), settings).unwrap();
    let mut disagreement = 0.0f64;
    for k in 0..STEPS {
        let u_nom = nominal(&goals, &positions);
        let safe = certificate.filter(&positions, &u_nom);
        assert_eq!(safe.status, Status::Solved, "step {k}");
        if k % 50 == 0 {
            // the interior-point solver agrees with the small one
            clarabel.update(&certificate.problem(&positions, &u_nom));
            let other = clarabel.solve();
            assert_eq!(other.status, Status::Solved, "clarabel at step {k}");
            disagreement = disagreement.max((other.x - safe.u).amax());
        }
        positions += safe.u * DT;
        closest = closest.min(min_distance(&positions));
        assert!(closest >= SAFETY, "two robots {closest} m apart at step {k}");
    }
    let error = (0..ROBOTS).map(|i| (Certificate::robot(&(goals - positions), i).unwrap()).norm()).fold(0.0, f64::max);
    eprintln!(
        "single integrators: closest approach {closest:.6} m (Dₛ = {SAFETY}), worst final error {error:.2e} m, \
         clarabel's inputs within {disagreement:.1e}"
    );
    assert!(disagreement < 1e-5, "clarabel's inputs differ by {disagreement}");
    assert!(closest < SAFETY + 1e-4, "the closest pair stays {closest} m apart: the barriers never bind");
    assert!(error < 1e-4, "a robot is {error} m from its goal");
}

#[test]
fn unicycles_swap_without_collision() {
    const AHEAD: f64 = 0.1;
    let offset = OffsetPoint::new(AHEAD).unwrap();
    // the points ahead 2l further apart keep the axles Dₛ apart
    let mut certificate = Certificate::new(SAFETY + 2.0 * AHEAD, 5.0, 0.5).unwrap();
    let goals = stack(|i| start_and_goal(i).1);
    let mut poses: [Vector3<f64>; ROBOTS] = std::array::from_fn(|i| {
        let (start, goal) = start_and_goal(i);
        let heading = goal - start;
        Vector3::new(start.x, start.y, heading.y.atan2(heading.x))
    });
    let axles = |poses: &[Vector3<f64>; ROBOTS]| stack(|i| poses[i].xy());
    let mut closest = min_distance(&axles(&poses));
    for k in 0..STEPS {
        let points = stack(|i| offset.position(&poses[i]));
        let safe = certificate.filter(&points, &nominal(&goals, &points));
        assert_eq!(safe.status, Status::Solved, "step {k}");
        for (i, pose) in poses.iter_mut().enumerate() {
            let input = offset.inputs(pose, &Certificate::robot(&safe.u, i).unwrap());
            *pose = rk4_step(&Unicycle, 0.0, pose, DT, |_, _| input);
        }
        closest = closest.min(min_distance(&axles(&poses)));
        assert!(closest >= SAFETY, "two axles {closest} m apart at step {k}");
    }
    let points = stack(|i| offset.position(&poses[i]));
    let error = (0..ROBOTS).map(|i| (Certificate::robot(&(goals - points), i).unwrap()).norm()).fold(0.0, f64::max);
    eprintln!("unicycles: closest axle approach {closest:.4} m (Dₛ = {SAFETY}), worst final point error {error:.2e} m");
    assert!(error < 1e-4, "a robot's point is {error} m from its goal");
    assert!((0.452..0.454).contains(&closest), "the closest axle approach is {closest} m");
}
