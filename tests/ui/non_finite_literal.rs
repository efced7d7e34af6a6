articulate::robot!(Arm, dh = standard [
    { a: 1e999, alpha: 0.0, d: 0.0 },
]);

fn main() {}
