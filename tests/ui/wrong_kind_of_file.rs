articulate::robot!(Arm, dh = "tests/ui/data/arm2r.urdf");

fn main() {}
