articulate::robot!(Nothing, dh = "tests/ui/data/no_joints.toml");

fn main() {}
