articulate::robot!(Arm, urdf = "tests/ui/data/planar1r.toml");

fn main() {}
