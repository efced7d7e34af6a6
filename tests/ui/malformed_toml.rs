articulate::robot!(Arm, dh = "tests/ui/data/malformed.toml");

fn main() {}
