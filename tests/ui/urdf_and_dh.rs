articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", dh = "tests/ui/data/planar1r.toml");

fn main() {}
