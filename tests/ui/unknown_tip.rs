articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", root = "base", tip = "gripper");

fn main() {}
