articulate::robot!(Arm, dh = standard [
    { name: "shoulder", a: 1.0, alpha: 0.0, d: 0.0 },
    { name: "shoulder", a: 0.8, alpha: 0.0, d: 0.0 },
]);

fn main() {}
