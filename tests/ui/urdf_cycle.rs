articulate::robot!(Arm, urdf = "tests/ui/data/cycle.urdf");

fn main() {}
