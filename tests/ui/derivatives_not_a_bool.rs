articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", derivatives = yes);

fn main() {}
