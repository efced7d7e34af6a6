articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", root = "pedestal", tip = "flange");

fn main() {}
