articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0, mass: 1e300, com: [1e300, 0.0, 0.0] },
]);

fn main() {}
