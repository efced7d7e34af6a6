articulate::robot!(Arm, urdf = "tests/ui/data/negative_mass.urdf");

fn main() {}
