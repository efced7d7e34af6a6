articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", snap = 1e-3);

fn main() {}
