articulate::robot!(Arm, urdf = "tests/ui/data/arm2r.urdf", floating = true, frames = ["link2", "lnik2"]);

fn main() {}
