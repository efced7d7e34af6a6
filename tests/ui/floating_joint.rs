articulate::robot!(Drone, urdf = "tests/ui/data/floating.urdf");

fn main() {}
