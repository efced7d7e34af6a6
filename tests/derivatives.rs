//! The derivatives of the dynamics through the `Derivatives` trait, on every
//! bundled robot: `∂q̈/∂τ · M = I`, forward dynamics and RNEA against central
//! differences of the functions they differentiate, and the identities that
//! tie the two (`∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈`, `∂τ/∂q = ∂g/∂q` at rest).
//! (Against Pinocchio: `tests/oracle.rs`; against dual numbers through the
//! engine on random trees: the engine's own tests.)

use articulate::robots::models;
use articulate::runtime::{Derivatives, GenericRobot, Robot};
use nalgebra::{SMatrix, SVector};

fn state<const N: usize>(seed: f64) -> [[f64; N]; 3] {
    core::array::from_fn(|a| core::array::from_fn(|i| (seed + 1.3 * i as f64 + 2.1 * a as f64).sin() * 1.4))
}

/// `∂f/∂x` by central differences, column `j` from `x ± h eⱼ`.
fn central<const N: usize>(x: &[f64; N], h: f64, f: impl Fn(&[f64; N]) -> SVector<f64, N>) -> SMatrix<f64, N, N> {
    let mut d = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        d.set_column(j, &((f(&plus) - f(&minus)) / (2.0 * h)));
    }
    d
}

fn relative<const N: usize>(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

fn check<const N: usize>(name: &str, robot: &GenericRobot<N>) {
    for seed in 0..10 {
        let [q, qd, u] = state::<N>(seed as f64);
        let tau: [f64; N] = robot.rnea(&q, &qd, &u).into();
        let fd = robot.forward_dynamics_derivatives(&q, &qd, &tau);
        let m = robot.mass_matrix(&q);
        let identity = SMatrix::<f64, N, N>::identity();
        assert!(relative(&(fd.minv * m), &identity) < 1e-12, "{name}: ∂q̈/∂τ · M ≠ I");
        assert!((robot.inverse_mass_matrix(&q) - fd.minv).amax() == 0.0, "{name}: two M⁻¹");
        assert!((fd.qdd - SVector::from(u)).amax() < 1e-10, "{name}: q̈ ≠ ABA(RNEA(q̈))");
        let r = robot.rnea_derivatives(&q, &qd, &fd.qdd.into());
        assert!(relative(&fd.dqdd_dq, &(-fd.minv * r.dtau_dq)) < 1e-12, "{name}: ∂q̈/∂q ≠ −M⁻¹ ∂τ/∂q");
        assert!(relative(&fd.dqdd_dqd, &(-fd.minv * r.dtau_dqd)) < 1e-12, "{name}: ∂q̈/∂q̇ ≠ −M⁻¹ ∂τ/∂q̇");
        // central differences: error h² ≈ 1e-10 of the third derivative
        let h = 1e-5;
        let tol = 1e-7;
        let r = robot.rnea_derivatives(&q, &qd, &u);
        let dq = central(&q, h, |q| robot.rnea(q, &qd, &u));
        let dqd = central(&qd, h, |qd| robot.rnea(&q, qd, &u));
        assert!(relative(&r.dtau_dq, &dq) < tol, "{name}: ∂τ/∂q off {:e}", relative(&r.dtau_dq, &dq));
        assert!(relative(&r.dtau_dqd, &dqd) < tol, "{name}: ∂τ/∂q̇ off {:e}", relative(&r.dtau_dqd, &dqd));
        let dg = central(&q, h, |q| robot.gravity(q));
        assert!(relative(&robot.gravity_derivatives(&q), &dg) < tol, "{name}: ∂g/∂q");
        assert_eq!(robot.gravity_derivatives(&q), robot.rnea_derivatives(&q, &[0.0; N], &[0.0; N]).dtau_dq);
        let dq = central(&q, h, |q| robot.forward_dynamics(q, &qd, &tau));
        let dqd = central(&qd, h, |qd| robot.forward_dynamics(&q, qd, &tau));
        let dtau = central(&tau, h, |tau| robot.forward_dynamics(&q, &qd, tau));
        assert!(relative(&fd.dqdd_dq, &dq) < tol, "{name}: ∂q̈/∂q off {:e}", relative(&fd.dqdd_dq, &dq));
        assert!(relative(&fd.dqdd_dqd, &dqd) < tol, "{name}: ∂q̈/∂q̇ off {:e}", relative(&fd.dqdd_dqd, &dqd));
        assert!(relative(&fd.minv, &dtau) < tol, "{name}: ∂q̈/∂τ off {:e}", relative(&fd.minv, &dtau));
    }
}

#[test]
fn the_bundled_robots_derivatives_and_their_identities() {
    for (name, model) in models::all() {
        match model.dof() {
            2 => check(name, &GenericRobot::<2>::new(model).unwrap()),
            3 => check(name, &GenericRobot::<3>::new(model).unwrap()),
            6 => check(name, &GenericRobot::<6>::new(model).unwrap()),
            7 => check(name, &GenericRobot::<7>::new(model).unwrap()),
            n => panic!("{name}: {n} DoF"),
        }
    }
}
