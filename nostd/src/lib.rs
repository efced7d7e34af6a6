//! Proof that the code `robot!` generates is `no_std`-ready: three robots
//! compiled to `f32` (the PUMA 560 from its DH file, a planar 2R arm from an
//! inline DH table, with the derivatives of its dynamics, the ANYmal C on a
//! floating base), and the runtime's PD + gravity controller and simulation
//! driving them through the [`Robot`] trait, built on `articulate-runtime` without its `std`
//! feature (libm trigonometry, stack-only nalgebra types).
//!
//! `tests/nostd_build.rs` (in the root crate) builds this crate alone, so that
//! no other package can turn the runtime's `std` on, and with
//! `--cfg articulate_nostd_check`, which adds a `#[panic_handler]`: it
//! collides with std's if anything in the dependency graph links std.
#![cfg_attr(not(test), no_std)]

use articulate_macros::robot;
use articulate_runtime::control::{JointGains, JointReference, JointState, PdGravity};
use articulate_runtime::nalgebra::RealField;
use articulate_runtime::nalgebra::SVector;
use articulate_runtime::sim::{self, simulate, Integrator};
use articulate_runtime::{Derivatives, FloatingRobot, ForwardDynamicsDerivatives, Real, Robot};

robot!(Puma560F32, dh = "../robots/descriptions/puma560.toml", scalar = f32, runtime = ::articulate_runtime);

robot!(
    Planar2RF32,
    dh = standard [
        { name: "joint1", a: 1.0, alpha: 0.0, d: 0.0, mass: 1.2, com: [-0.5, 0.0, 0.0], inertia: [0.0, 0.1, 0.1] },
        { name: "joint2", a: 0.8, alpha: 0.0, d: 0.0, mass: 0.9, com: [-0.4, 0.0, 0.0], inertia: [0.0, 0.048, 0.048] },
    ],
    gravity = [0.0, -9.81, 0.0],
    scalar = f32,
    derivatives = true,
    runtime = ::articulate_runtime
);

robot!(
    AnymalF32,
    urdf = "../tests/data/anymal_c.urdf",
    floating = true,
    derivatives = true,
    frames = ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"],
    scalar = f32,
    runtime = ::articulate_runtime
);

/// What holds the ANYmal C still at `q` with its four feet on the ground:
/// gravity's generalised force `g(q)` (base wrench, then joint torques).
pub fn anymal_standing_load(q: &[f32; 19]) -> SVector<f32, 18> {
    standing_load(&AnymalF32, q)
}

/// `g(q)` of any floating-base robot.
pub fn standing_load<const N: usize, const NQ: usize, const NV: usize, R: FloatingRobot<N, NQ, NV>>(
    robot: &R,
    q: &[R::Scalar; NQ],
) -> SVector<R::Scalar, NV> {
    robot.gravity(q)
}

/// The PUMA 560 under [`PdGravity`] towards `target`: `steps` semi-implicit
/// Euler steps of `dt` from `state` (`Err` where the simulation diverges).
pub fn puma560_regulate(
    state: &mut JointState<f32, 6>,
    target: &JointReference<f32, 6>,
    gains: &JointGains<f32, 6>,
    dt: f32,
    steps: usize,
) -> Result<(), sim::Error> {
    regulate(&Puma560F32, state, target, gains, (dt, steps))
}

/// The planar 2R arm under [`PdGravity`], as [`puma560_regulate`].
pub fn planar2r_regulate(
    state: &mut JointState<f32, 2>,
    target: &JointReference<f32, 2>,
    gains: &JointGains<f32, 2>,
    dt: f32,
    steps: usize,
) -> Result<(), sim::Error> {
    regulate(&Planar2RF32, state, target, gains, (dt, steps))
}

/// The planar 2R arm's forward dynamics and its derivatives (`derivatives =
/// true`) at `(q, q̇, τ)`: what a linearisation `A`, `B` is made of.
pub fn planar2r_linearise(q: &[f32; 2], qd: &[f32; 2], tau: &[f32; 2]) -> ForwardDynamicsDerivatives<f32, 2> {
    linearise(&Planar2RF32, q, qd, tau)
}

/// The forward dynamics' derivatives of any robot that has them.
pub fn linearise<const N: usize, R: Derivatives<N>>(
    robot: &R,
    q: &[R::Scalar; N],
    qd: &[R::Scalar; N],
    tau: &[R::Scalar; N],
) -> ForwardDynamicsDerivatives<R::Scalar, N> {
    robot.forward_dynamics_derivatives(q, qd, tau)
}

/// `steps` semi-implicit Euler steps of `dt` under [`PdGravity`] towards `target`,
/// the torque computed once a step (a sampled controller); `Err` where it diverges.
pub fn regulate<const N: usize, R: Robot<N>>(
    robot: &R,
    state: &mut JointState<R::Scalar, N>,
    target: &JointReference<R::Scalar, N>,
    gains: &JointGains<R::Scalar, N>,
    (dt, steps): (R::Scalar, usize),
) -> Result<(), sim::Error>
where
    R::Scalar: RealField,
{
    let control = PdGravity::new(*gains);
    simulate(
        robot,
        Integrator::SemiImplicitEuler,
        (R::Scalar::from_f64(0.0), dt, steps),
        state,
        |_, s| control.torque(robot, s, target),
        |_, _| {},
    )
}

#[cfg(all(articulate_nostd_check, not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

#[cfg(test)]
mod tests;
