articulate::robot!(Arm, dh = "tests/ui/data/planar1r.toml", tool = { xyz: [0.0, 0.0, 0.1], rpy: [0.0, 0.0, 0.0] });

fn main() {}
