articulate::robot!(Arm, urdf = "tests/ui/data/two_roots.urdf");

fn main() {}
