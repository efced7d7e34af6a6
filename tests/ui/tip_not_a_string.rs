articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", tip = flange);

fn main() {}
