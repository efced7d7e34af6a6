// A DH row without a body moves no inertia: there is no forward dynamics.
articulate::robot!(Wrist, dh = standard [
    { a: 0.5, alpha: 0.0, d: 0.0, mass: 2.0, com: [-0.25, 0.0, 0.0], inertia: [0.01, 0.05, 0.05] },
    { a: 0.1, alpha: 0.0, d: 0.0 },
]);

// Kinematics only is fine.
articulate::robot!(WristKinematics, dh = standard [
    { a: 0.5, alpha: 0.0, d: 0.0, mass: 2.0, com: [-0.25, 0.0, 0.0], inertia: [0.01, 0.05, 0.05] },
    { a: 0.1, alpha: 0.0, d: 0.0 },
], functions = [fk, jacobian]);

fn main() {
    let _ = WristKinematics::fk(&[0.0, 0.0]);
}
