articulate::robot!(Arm, urdf = "tests/ui/data/nan_mass.urdf");

fn main() {}
