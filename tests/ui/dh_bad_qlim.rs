articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0, qlim: [-1.0, 1.0] },
    { a: 0.8, alpha: 0.0, d: 0.0, qlim: [1.0, -1.0] },
]);

fn main() {}
