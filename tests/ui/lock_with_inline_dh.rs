articulate::robot!(Arm, dh = standard [ { a: 1.0, alpha: 0.0, d: 0.0 } ], lock = { joint1: 0.0 });

fn main() {}
