articulate::robot!(Arm, poe = "tests/ui/data/bad_screw_poe.toml");

fn main() {}
