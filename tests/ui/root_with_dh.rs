articulate::robot!(Arm, dh = "tests/ui/data/planar1r.toml", root = "link0");

fn main() {}
