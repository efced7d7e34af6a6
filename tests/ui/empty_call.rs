articulate::robot!();

fn main() {}
