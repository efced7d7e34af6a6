articulate::robot!(Arm, dh = standard []);

fn main() {}
