articulate::robot!(Arm, dh = "tests/ui/data/planar1r.toml", gravity = [0.0, 0.0, -9.81]);

fn main() {}
