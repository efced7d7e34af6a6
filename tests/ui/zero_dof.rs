articulate::robot!(Statue, urdf = "tests/ui/data/fixed_only.urdf");

fn main() {}
