articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0, mass: 1.0, com: [-0.5, 0.0, 0.0], inertia: [0.1, 0.1, -0.1] },
]);

fn main() {}
