articulate::robot!(Arm, "tests/ui/data/arm2r.urdf");

fn main() {}
