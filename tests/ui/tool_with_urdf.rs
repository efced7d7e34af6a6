articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", tool = { xyz: [0.0, 0.0, 0.1], rpy: [0.0, 0.0, 0.0] });

fn main() {}
