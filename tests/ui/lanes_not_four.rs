articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", lanes = 8);

fn main() {}
