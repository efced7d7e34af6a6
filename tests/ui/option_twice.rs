articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", tip = "link2", tip = "flange");

fn main() {}
