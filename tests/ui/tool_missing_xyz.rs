articulate::robot!(Arm, dh = standard [ { a: 1.0, alpha: 0.0, d: 0.0 } ], tool = { rpy: [0.0, 0.0, 0.0] });

fn main() {}
