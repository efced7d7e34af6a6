articulate::robot!(Arm, dh = standard [
    { a: 1.0, alpha: 0.0, d: 0.0 },
], tool = { xyz: [0.1, 0.0, 0.0], rpy: [0.0, 0.0, 0.0], name: "link1" });

fn main() {}
