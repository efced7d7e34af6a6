articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", lock = { joint1: 0.0, joint2: 0.5 });

fn main() {}
