articulate::robot!(Arm, urdf = "tests/ui/data/malformed.urdf");

fn main() {}
