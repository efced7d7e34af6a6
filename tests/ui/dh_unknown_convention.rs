articulate::robot!(Arm, dh = craig [ { a: 1.0, alpha: 0.0, d: 0.0 } ]);

fn main() {}
