// The derivatives of forward dynamics need M⁻¹ too: a DH row without a body
// moves no inertia, so `derivatives = true` is an error naming the function.
articulate::robot!(Wrist, dh = standard [
    { a: 0.5, alpha: 0.0, d: 0.0, mass: 2.0, com: [-0.25, 0.0, 0.0], inertia: [0.01, 0.05, 0.05] },
    { a: 0.1, alpha: 0.0, d: 0.0 },
], functions = [fk, rnea], derivatives = true);

fn main() {}
