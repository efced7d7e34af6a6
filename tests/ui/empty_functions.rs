articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", functions = []);

fn main() {}
