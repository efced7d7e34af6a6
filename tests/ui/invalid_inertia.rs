articulate::robot!(Arm, urdf = "tests/ui/data/bad_inertia.urdf");

fn main() {}
