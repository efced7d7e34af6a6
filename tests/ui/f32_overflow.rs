articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0 },
    { a: 1.0, alpha: 0.0, d: 0.0, mass: 1e39 },
], scalar = f32);

fn main() {}
