articulate::robot!(Arm, scalar = f32);

fn main() {}
