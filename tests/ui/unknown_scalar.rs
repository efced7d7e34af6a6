articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", scalar = f16);

fn main() {}
