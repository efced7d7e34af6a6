articulate::robot!(Arm, dh = 42);

fn main() {}
