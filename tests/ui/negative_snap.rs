articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", snap = -1e-9);

fn main() {}
