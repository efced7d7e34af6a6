//! Proof that the code `robot!` generates is `no_std`-ready: two robots
//! compiled to `f32` (the PUMA 560 from its DH file, a planar 2R arm from an
//! inline DH table), and a controller and a simulation step that use them
//! through the [`Robot`] trait, built on `articulate-runtime` without its `std`
//! feature (libm trigonometry, stack-only nalgebra types).
//!
//! `tests/nostd_build.rs` (in the root crate) builds this crate alone, so that
//! no other package can turn the runtime's `std` on, and with
//! `--cfg articulate_nostd_check`, which adds a `#[panic_handler]`: it
//! collides with std's if anything in the dependency graph links std.
#![cfg_attr(not(test), no_std)]

use articulate_macros::robot;
use articulate_runtime::Robot;

robot!(Puma560F32, dh = "../robots/descriptions/puma560.toml", scalar = f32, runtime = ::articulate_runtime);

robot!(
    Planar2RF32,
    dh = standard [
        { name: "joint1", a: 1.0, alpha: 0.0, d: 0.0, mass: 1.2, com: [-0.5, 0.0, 0.0], inertia: [0.0, 0.1, 0.1] },
        { name: "joint2", a: 0.8, alpha: 0.0, d: 0.0, mass: 0.9, com: [-0.4, 0.0, 0.0], inertia: [0.0, 0.048, 0.048] },
    ],
    gravity = [0.0, -9.81, 0.0],
    scalar = f32,
    runtime = ::articulate_runtime
);

/// PD control with gravity compensation, `τ = Kp (q_d − q) − Kd q̇ + g(q)`,
/// with diagonal gains.
pub fn pd_gravity<const N: usize, R: Robot<N>>(
    robot: &R,
    q: &[R::Scalar; N],
    qd: &[R::Scalar; N],
    q_desired: &[R::Scalar; N],
    kp: &[R::Scalar; N],
    kd: &[R::Scalar; N],
) -> [R::Scalar; N] {
    let g = robot.gravity(q);
    core::array::from_fn(|i| kp[i] * (q_desired[i] - q[i]) - kd[i] * qd[i] + g[i])
}

/// One semi-implicit Euler step of length `dt` of the free dynamics under the
/// torques `tau`: `q̇ += q̈(q, q̇, τ) dt`, then `q += q̇ dt`.
pub fn step<const N: usize, R: Robot<N>>(
    robot: &R,
    q: &mut [R::Scalar; N],
    qd: &mut [R::Scalar; N],
    tau: &[R::Scalar; N],
    dt: R::Scalar,
) {
    let qdd = robot.forward_dynamics(q, qd, tau);
    for i in 0..N {
        qd[i] += qdd[i] * dt;
        q[i] += qd[i] * dt;
    }
}

/// The PUMA 560 under [`pd_gravity`] with gains `kp`, `kd`, simulated from
/// `q`, `qd` towards `q_desired` for `steps` steps of `dt`.
pub fn puma560_regulate(
    (q, qd): (&mut [f32; 6], &mut [f32; 6]),
    q_desired: &[f32; 6],
    (kp, kd): (&[f32; 6], &[f32; 6]),
    dt: f32,
    steps: usize,
) {
    regulate(&Puma560F32, (q, qd), q_desired, (kp, kd), dt, steps)
}

/// The planar 2R arm under [`pd_gravity`], as [`puma560_regulate`].
pub fn planar2r_regulate(
    (q, qd): (&mut [f32; 2], &mut [f32; 2]),
    q_desired: &[f32; 2],
    (kp, kd): (&[f32; 2], &[f32; 2]),
    dt: f32,
    steps: usize,
) {
    regulate(&Planar2RF32, (q, qd), q_desired, (kp, kd), dt, steps)
}

/// `steps` [`step`]s of `dt` under [`pd_gravity`] towards `q_desired`.
pub fn regulate<const N: usize, R: Robot<N>>(
    robot: &R,
    (q, qd): (&mut [R::Scalar; N], &mut [R::Scalar; N]),
    q_desired: &[R::Scalar; N],
    (kp, kd): (&[R::Scalar; N], &[R::Scalar; N]),
    dt: R::Scalar,
    steps: usize,
) {
    for _ in 0..steps {
        let tau = pd_gravity(robot, q, qd, q_desired, kp, kd);
        step(robot, q, qd, &tau, dt);
    }
}

#[cfg(all(articulate_nostd_check, not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[cfg(test)]
mod tests;
