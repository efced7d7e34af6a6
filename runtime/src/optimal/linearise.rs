//! The discrete dynamics of a robot under the simulator's steps
//! ([`sim::step`](crate::sim::step), torque held over the step) and their exact
//! linearisation, by the chain rule through the stages.

use super::{Dynamics, Error};
use crate::control::{array, JointState};
use crate::sim::{self, Integrator};
use crate::{Derivatives, ForwardDynamicsDerivatives, Real};
use core::ops::{Add, Mul};
use nalgebra::{RealField, SMatrix, SVector};

/// `x⁺ = f(x, u)`, `A = ∂x⁺/∂x`, `B = ∂x⁺/∂u` at one `(x, u)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearisation<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// `x⁺`.
    pub next: SVector<T, NX>,
    /// `A = ∂x⁺/∂x`.
    pub a: SMatrix<T, NX, NX>,
    /// `B = ∂x⁺/∂u`.
    pub b: SMatrix<T, NX, NU>,
}

/// A robot stepped by `integrator` over `dt` under a torque held over the step:
/// the discrete system `x⁺ = f(x, u)` with `x = (q, q̇)` and `u = τ`.
///
/// Its [`Dynamics::step`] is [`sim::step`]; its [`Dynamics::linearise`] differentiates
/// exactly that step. Semi-implicit Euler, `q̇⁺ = q̇ + h q̈`, `q⁺ = q + h q̇⁺`:
/// `∂q̇⁺/∂(q, q̇, τ) = h (∂q̈/∂q, ∂q̈/∂q̇ + I/h, M⁻¹)`, `∂q⁺ = (I, h I, 0) + h ∂q̇⁺`.
/// RK4: the same RK4 step of the variational equations `Ẋ = F_x X + F_u U`
/// (`X = ∂x/∂x₀`, from `I`; `U = ∂x/∂u`, from 0; `F_x = [0 I; ∂q̈/∂q ∂q̈/∂q̇]`,
/// `F_u = [0; M⁻¹]`), which is the derivative of the RK4 step.
#[derive(Clone, Copy, Debug)]
pub struct Discretised<'a, R, T> {
    robot: &'a R,
    integrator: Integrator,
    dt: T,
}

impl<'a, R, T: RealField + Copy> Discretised<'a, R, T> {
    /// `robot` stepped by `integrator` over `dt`; `Err` unless `dt` is finite and positive.
    pub fn new(robot: &'a R, integrator: Integrator, dt: T) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > T::zero()) {
            let value = super::to_f64(dt);
            return Err(Error::Parameter { name: "dt", value, requirement: "finite and > 0" });
        }
        Ok(Discretised { robot, integrator, dt })
    }
}

/// The state `x = (q, q̇)` of `joints`, `S = 2N` (checked at compile time).
pub fn state<T: RealField + Copy, const N: usize, const S: usize>(joints: &JointState<T, N>) -> SVector<T, S> {
    const { assert!(S == 2 * N, "the state (q, q̇) of N joints has S = 2N entries") };
    let mut x = SVector::<T, S>::zeros();
    x.fixed_rows_mut::<N>(0).copy_from(&joints.q);
    x.fixed_rows_mut::<N>(N).copy_from(&joints.qd);
    x
}

/// The joint state `(q, q̇)` of `x`, `S = 2N` (checked at compile time).
pub fn joint_state<T: RealField + Copy, const N: usize, const S: usize>(x: &SVector<T, S>) -> JointState<T, N> {
    const { assert!(S == 2 * N, "the state (q, q̇) of N joints has S = 2N entries") };
    JointState { q: x.fixed_rows::<N>(0).into_owned(), qd: x.fixed_rows::<N>(N).into_owned() }
}

impl<R, T: Real + RealField> Discretised<'_, R, T> {
    /// The equilibrium `x* = (q*, 0)`, `u* = g(q*)` at rest at `q*`: gravity held.
    pub fn equilibrium<const N: usize, const S: usize>(&self, q: &[T; N]) -> (SVector<T, S>, SVector<T, N>)
    where
        R: Derivatives<N, Scalar = T>,
    {
        (state(&JointState::at_rest(*q)), self.robot.gravity(q))
    }

    /// `∂x⁺/∂(x, u)` of the semi-implicit Euler step (see the type).
    fn euler<const N: usize, const S: usize>(&self, x: &JointState<T, N>, u: &SVector<T, N>) -> Linearisation<T, S, N>
    where
        R: Derivatives<N, Scalar = T>,
    {
        let h = self.dt;
        let d = self.robot.forward_dynamics_derivatives(array(&x.q), array(&x.qd), array(u));
        let eye = SMatrix::<T, N, N>::identity();
        let mut s = Sensitivity::<T, N, S>::zeros();
        // q̇⁺ = q̇ + h q̈
        s.v = x.qd + d.qdd * h;
        s.v_x.fixed_columns_mut::<N>(0).copy_from(&(d.dqdd_dq * h));
        s.v_x.fixed_columns_mut::<N>(N).copy_from(&(d.dqdd_dqd * h + eye));
        s.v_u = d.minv * h;
        // q⁺ = q + h q̇⁺
        s.q = x.q + s.v * h;
        s.q_x = s.v_x * h;
        let mut dq_dq = s.q_x.fixed_columns_mut::<N>(0);
        dq_dq += eye;
        s.q_u = s.v_u * h;
        s.linearisation()
    }

    /// `∂x⁺/∂(x, u)` of the RK4 step: RK4 on the variational equations (see the type).
    fn rk4<const N: usize, const S: usize>(&self, x: &JointState<T, N>, u: &SVector<T, N>) -> Linearisation<T, S, N>
    where
        R: Derivatives<N, Scalar = T>,
    {
        let mut start = Sensitivity::<T, N, S>::zeros();
        (start.q, start.v) = (x.q, x.qd);
        start.q_x.fixed_columns_mut::<N>(0).fill_with_identity();
        start.v_x.fixed_columns_mut::<N>(N).fill_with_identity();
        let end = sim::rk4(T::zero(), self.dt, start, |_, s| {
            let d = self.robot.forward_dynamics_derivatives(array(&s.q), array(&s.v), array(u));
            s.tangent(&d)
        });
        end.linearisation()
    }
}

impl<R: Derivatives<N, Scalar = T>, T: Real + RealField, const N: usize, const S: usize> Dynamics<T, S, N>
    for Discretised<'_, R, T>
{
    fn step(&self, x: &SVector<T, S>, u: &SVector<T, N>) -> Result<SVector<T, S>, Error> {
        let mut joints = joint_state(x);
        sim::step(self.robot, self.integrator, T::zero(), self.dt, &mut joints, |_, _| *u)?;
        Ok(state(&joints))
    }

    fn linearise(&self, x: &SVector<T, S>, u: &SVector<T, N>) -> Result<Linearisation<T, S, N>, Error> {
        super::check_finite("x", x.iter())?;
        super::check_finite("u", u.iter())?;
        let joints = joint_state(x);
        let l: Linearisation<T, S, N> = match self.integrator {
            Integrator::SemiImplicitEuler => self.euler(&joints, u),
            Integrator::Rk4 => self.rk4(&joints, u),
        };
        match l.next.iter().chain(l.a.iter()).chain(l.b.iter()).all(|v| v.is_finite()) {
            true => Ok(l),
            false => Err(Error::NonFinite),
        }
    }
}

/// A state `(q, q̇)` with its derivatives with respect to the initial state `x₀` and
/// the control `u`: what RK4 adds and scales on the variational equations.
#[derive(Clone, Copy)]
struct Sensitivity<T: RealField + Copy, const N: usize, const S: usize> {
    q: SVector<T, N>,
    v: SVector<T, N>,
    q_x: SMatrix<T, N, S>,
    v_x: SMatrix<T, N, S>,
    q_u: SMatrix<T, N, N>,
    v_u: SMatrix<T, N, N>,
}

impl<T: Real + RealField, const N: usize, const S: usize> Sensitivity<T, N, S> {
    fn zeros() -> Self {
        let (v, x, u) = (SVector::zeros(), SMatrix::zeros(), SMatrix::zeros());
        Sensitivity { q: v, v, q_x: x, v_x: x, q_u: u, v_u: u }
    }

    /// The vector field and its variation: `(q̇, q̈, Q̇ = V, V̇ = ∂q̈/∂q Q + ∂q̈/∂q̇ V (+ M⁻¹))`.
    fn tangent(&self, d: &ForwardDynamicsDerivatives<T, N>) -> Self {
        Sensitivity {
            q: self.v,
            v: d.qdd,
            q_x: self.v_x,
            v_x: d.dqdd_dq * self.q_x + d.dqdd_dqd * self.v_x,
            q_u: self.v_u,
            v_u: d.dqdd_dq * self.q_u + d.dqdd_dqd * self.v_u + d.minv,
        }
    }

    /// `x⁺ = (q, q̇)`, `A = [∂q/∂x₀; ∂q̇/∂x₀]`, `B = [∂q/∂u; ∂q̇/∂u]`.
    fn linearisation(&self) -> Linearisation<T, S, N> {
        let mut l = Linearisation::<T, S, N> { next: SVector::zeros(), a: SMatrix::zeros(), b: SMatrix::zeros() };
        l.next.fixed_rows_mut::<N>(0).copy_from(&self.q);
        l.next.fixed_rows_mut::<N>(N).copy_from(&self.v);
        l.a.fixed_view_mut::<N, S>(0, 0).copy_from(&self.q_x);
        l.a.fixed_view_mut::<N, S>(N, 0).copy_from(&self.v_x);
        l.b.fixed_rows_mut::<N>(0).copy_from(&self.q_u);
        l.b.fixed_rows_mut::<N>(N).copy_from(&self.v_u);
        l
    }
}

impl<T: RealField + Copy, const N: usize, const S: usize> Add for Sensitivity<T, N, S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Sensitivity {
            q: self.q + o.q,
            v: self.v + o.v,
            q_x: self.q_x + o.q_x,
            v_x: self.v_x + o.v_x,
            q_u: self.q_u + o.q_u,
            v_u: self.v_u + o.v_u,
        }
    }
}

impl<T: RealField + Copy, const N: usize, const S: usize> Mul<T> for Sensitivity<T, N, S> {
    type Output = Self;
    fn mul(self, h: T) -> Self {
        Sensitivity {
            q: self.q * h,
            v: self.v * h,
            q_x: self.q_x * h,
            v_x: self.v_x * h,
            q_u: self.q_u * h,
            v_u: self.v_u * h,
        }
    }
}
