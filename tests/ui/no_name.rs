articulate::robot!(urdf = "tests/ui/data/arm2r.urdf");

fn main() {}
