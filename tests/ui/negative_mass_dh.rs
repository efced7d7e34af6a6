articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0, mass: 1.0, com: [-0.5, 0.0, 0.0], inertia: [0.0, 0.1, 0.1] },
    { a: 0.8, alpha: 0.0, d: 0.0, mass: -0.9, com: [-0.4, 0.0, 0.0], inertia: [0.0, 0.05, 0.05] },
]);

fn main() {}
