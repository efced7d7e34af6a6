articulate::robot!(Arm, urdf = "tests/ui/data/malformed2.urdf");

fn main() {}
