articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", root = "link2", tip = "link1");

fn main() {}
