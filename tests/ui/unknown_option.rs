articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", tips = "flange");

fn main() {}
