//! The IK solvers allocate nothing, per iteration or per solve: a counting
//! global allocator (`tests/counting`) watches whole solves.

use articulate::robots::{Panda, Ur5};
use articulate::runtime::ik::numerical::{Method, Objective, Options, Solver};
use articulate::runtime::ik::task::Target;
use articulate::runtime::nalgebra::Vector3;
mod counting;
use counting::allocations;

#[test]
fn solving_does_not_allocate() {
    let home = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let pose = Target::Pose(Panda::fk(&[0.9, 0.6, -0.8, -1.2, 1.1, 2.9, -1.4]));
    let position = Target::Position(Vector3::new(0.4, -0.3, 0.6));
    let methods = [
        Method::levenberg_marquardt(),
        Method::null_space(Objective::JointLimits),
        Method::null_space(Objective::Manipulability),
    ];
    for method in methods {
        let solver =
            Solver::new(&Panda, Panda::JOINT_LIMITS, Options { method, restarts: 5, ..Options::default() }).unwrap();
        for target in [pose, position] {
            let mut iterations = 0;
            let n = allocations(|| {
                let s = solver.solve(&target, &home).unwrap();
                iterations = s.iterations;
            });
            assert_eq!(n, 0, "{method:?} allocated {n} times in {iterations} iterations");
            assert!(iterations > 3, "{method:?}: the solve iterated ({iterations})");
        }
    }
    // Newton–Raphson needs a square Jacobian: the UR5's pose
    let ur5 =
        Solver::new(&Ur5, Ur5::JOINT_LIMITS, Options { method: Method::NewtonRaphson, ..Options::default() }).unwrap();
    let target = Target::Pose(Ur5::fk(&[0.3, -1.2, 1.3, -1.8, -1.2, 0.4]));
    let ur5_home = [0.0, -1.571, 1.571, -1.571, -1.571, 0.0];
    let mut iterations = 0;
    assert_eq!(allocations(|| iterations = ur5.solve(&target, &ur5_home).unwrap().iterations), 0);
    assert!(iterations > 3, "Newton–Raphson iterated ({iterations})");
    // the restarts (their seed and guesses) allocate nothing either: a target out of reach runs them all
    let solver = Solver::new(&Panda, Panda::JOINT_LIMITS, Options { restarts: 5, ..Options::default() }).unwrap();
    let far = Target::Position(Vector3::new(3.0, 0.0, 0.5));
    let mut attempts = 0;
    assert_eq!(allocations(|| attempts = solver.solve(&far, &home).unwrap().attempts), 0);
    assert_eq!(attempts, 6);
    // the counter does count
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 8]))) > 0);
}

#[test]
fn closed_form_ik_does_not_allocate() {
    use articulate::robots::{descriptions, Puma560};
    use articulate::runtime::ik::closed_form::SphericalWristIk;
    use articulate::runtime::model::dh::parse_toml;
    let ik = SphericalWristIk::from_dh(&parse_toml(descriptions::PUMA560_TOML).unwrap()).unwrap();
    let target = Puma560::fk(&[0.3, 0.5, -0.4, 0.8, 0.6, -1.1]).to_isometry();
    let mut found = 0;
    assert_eq!(allocations(|| found = ik.solve(&target).unwrap().len()), 0, "closed-form IK allocated");
    assert_eq!(found, 8);
    let q = [0.3, -1.2, 1.3, -1.8, -1.2, 0.4];
    let ur = articulate::runtime::ik::closed_form::UrIk::from_model(&articulate::robots::models::ur5()).unwrap();
    let target = Ur5::fk(&q).to_isometry();
    let mut closest = None;
    assert_eq!(allocations(|| closest = ur.solve(&target).unwrap().closest_to(&q).copied()), 0, "UR IK allocated");
    assert!(closest.is_some_and(|s| s.q.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)), "{closest:?}");
}
