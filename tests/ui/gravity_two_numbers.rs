articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", gravity = [0.0, -9.81]);

fn main() {}
