articulate::robot!(Arm, urdf = "tests/ui/data/no_such_file.urdf");

fn main() {}
