articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", floating = true, tip = "link2");

fn main() {}
