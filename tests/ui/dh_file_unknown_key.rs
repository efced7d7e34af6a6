articulate::robot!(Arm, dh = "tests/ui/data/unknown_key.toml");

fn main() {}
