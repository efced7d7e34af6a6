articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", frames = ["link2"]);

fn main() {}
