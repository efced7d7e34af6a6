articulate::robot!(Arm, dh = "tests/ui/data/planar1r.toml", dh = standard [ { a: 1.0, alpha: 0.0, d: 0.0 } ]);

fn main() {}
