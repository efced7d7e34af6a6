articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", scalar = f32, lanes = 4);

fn main() {}
