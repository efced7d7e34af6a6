//! The costs of a trajectory `Σₖ ℓ(xₖ, uₖ) + ℓ_f(x_H)` and their second-order
//! expansions, which the backward pass of iLQR reads.

use super::{check_finite, joint_state, Error};
use crate::control::array;
use crate::spatial::Transform;
use crate::{Real, Robot};
use nalgebra::{RealField, SMatrix, SVector, Vector3};

/// `ℓ` and its derivatives at one `(x, u)`: `ℓ_x`, `ℓ_u`, `ℓ_xx`, `ℓ_uu`, `ℓ_ux`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunningExpansion<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// `ℓ_x`.
    pub lx: SVector<T, NX>,
    /// `ℓ_u`.
    pub lu: SVector<T, NU>,
    /// `ℓ_xx`.
    pub lxx: SMatrix<T, NX, NX>,
    /// `ℓ_uu`.
    pub luu: SMatrix<T, NU, NU>,
    /// `ℓ_ux`.
    pub lux: SMatrix<T, NU, NX>,
}

/// A running cost `ℓ(k, x, u)` of step `k`.
pub trait RunningCost<T: RealField + Copy, const NX: usize, const NU: usize> {
    /// `ℓ(k, x, u)`.
    fn value(&self, k: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> T;
    /// Its derivatives at `(k, x, u)` (a Hessian may be a positive semi-definite approximation).
    fn expansion(&self, k: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> RunningExpansion<T, NX, NU>;
}

/// A terminal cost `ℓ_f(x)`.
pub trait TerminalCost<T: RealField + Copy, const NX: usize> {
    /// `ℓ_f(x)`.
    fn value(&self, x: &SVector<T, NX>) -> T;
    /// `ℓ_f,x` and `ℓ_f,xx` at `x` (the Hessian may be a positive semi-definite approximation).
    fn expansion(&self, x: &SVector<T, NX>) -> (SVector<T, NX>, SMatrix<T, NX, NX>);
}

/// `½ (x − x̄)ᵀ Q (x − x̄)`: a terminal cost, and the state part of [`QuadraticCost`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateCost<T: RealField + Copy, const NX: usize> {
    x_ref: SVector<T, NX>,
    q: SMatrix<T, NX, NX>,
}

impl<T: RealField + Copy, const NX: usize> StateCost<T, NX> {
    /// The cost of the distance to `x̄` weighted by `Q`; `Err` unless every entry is
    /// finite and `Q` symmetric (positive semi-definite for iLQR to converge).
    pub fn new(x_ref: SVector<T, NX>, q: SMatrix<T, NX, NX>) -> Result<Self, Error> {
        check_finite("x_ref", x_ref.iter())?;
        symmetric("Q", &q)?;
        Ok(StateCost { x_ref, q })
    }
}

impl<T: RealField + Copy, const NX: usize> TerminalCost<T, NX> for StateCost<T, NX> {
    fn value(&self, x: &SVector<T, NX>) -> T {
        let dx = x - self.x_ref;
        dx.dot(&(self.q * dx)) * nalgebra::convert(0.5)
    }

    fn expansion(&self, x: &SVector<T, NX>) -> (SVector<T, NX>, SMatrix<T, NX, NX>) {
        (self.q * (x - self.x_ref), self.q)
    }
}

/// `½ (x − x̄)ᵀ Q (x − x̄) + ½ (u − ū)ᵀ R (u − ū)`, the same at every step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticCost<T: RealField + Copy, const NX: usize, const NU: usize> {
    state: StateCost<T, NX>,
    u_ref: SVector<T, NU>,
    r: SMatrix<T, NU, NU>,
}

impl<T: RealField + Copy, const NX: usize, const NU: usize> QuadraticCost<T, NX, NU> {
    /// The state cost `state` plus the cost of the distance to `ū` weighted by `R`;
    /// `Err` unless `ū`, `R` are finite and `R` symmetric (positive definite, or
    /// semi-definite and regularised, for iLQR).
    pub fn new(state: StateCost<T, NX>, u_ref: SVector<T, NU>, r: SMatrix<T, NU, NU>) -> Result<Self, Error> {
        check_finite("u_ref", u_ref.iter())?;
        symmetric("R", &r)?;
        Ok(QuadraticCost { state, u_ref, r })
    }
}

/// `Err` naming `name` unless `m` is finite and symmetric.
fn symmetric<T: RealField + Copy, const M: usize>(name: &'static str, m: &SMatrix<T, M, M>) -> Result<(), Error> {
    check_finite(name, m.iter())?;
    let scale = m.amax() * T::default_epsilon() * nalgebra::convert(16.0);
    match (m - m.transpose()).amax() <= scale {
        true => Ok(()),
        false => Err(Error::Parameter { name, value: super::to_f64(m.amax()), requirement: "symmetric" }),
    }
}

impl<T: RealField + Copy, const NX: usize, const NU: usize> RunningCost<T, NX, NU> for QuadraticCost<T, NX, NU> {
    fn value(&self, _: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> T {
        let du = u - self.u_ref;
        self.state.value(x) + du.dot(&(self.r * du)) * nalgebra::convert(0.5)
    }

    fn expansion(&self, _: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> RunningExpansion<T, NX, NU> {
        let (lx, lxx) = self.state.expansion(x);
        RunningExpansion { lx, lu: self.r * (u - self.u_ref), lxx, luu: self.r, lux: SMatrix::zeros() }
    }
}

/// The terminal cost of a robot's tip pose and rate,
/// `½ w_p ‖p(q) − p*‖² + ½ w_R ‖R(q) − R*‖²_F + ½ w_v ‖q̇‖²`.
///
/// Its gradient is exact through the Jacobian `J = [J_v; J_ω]`:
/// `∂/∂q = w_p J_vᵀ (p − p*) + w_R J_ωᵀ vex(M − Mᵀ)` with `M = R R*ᵀ` (from
/// `Ṙ = [ω]× R` and `½ ‖R − R*‖²_F = 3 − tr(R*ᵀ R)`); its Hessian is Gauss–Newton's,
/// the residuals' `JᵀJ`: `w_p J_vᵀ J_v + 2 w_R J_ωᵀ J_ω` (the Frobenius residual's
/// Jacobian has `JᵀJ = 2I` in `ω`) and `w_v I`.
#[derive(Clone, Copy, Debug)]
pub struct TipPoseCost<'a, R, T: Real, const N: usize> {
    robot: &'a R,
    target: Transform<T>,
    weights: [T; 3],
}

impl<'a, R, T: Real + RealField, const N: usize> TipPoseCost<'a, R, T, N> {
    /// The cost of the distance of `robot`'s tip to `target`, weighted by
    /// `[w_p, w_R, w_v]`; `Err` unless the weights are finite and ≥ 0.
    pub fn new(robot: &'a R, target: Transform<T>, weights: [T; 3]) -> Result<Self, Error> {
        match weights.iter().find(|w| !(w.is_finite() && **w >= T::zero())) {
            Some(w) => {
                Err(Error::Parameter { name: "weights", value: super::to_f64(*w), requirement: "finite, ≥ 0" })
            }
            None => Ok(TipPoseCost { robot, target, weights }),
        }
    }

    /// `p − p*` and `vex(M − Mᵀ)`, `M = R R*ᵀ`, at the tip pose `tip`.
    fn residuals(&self, tip: &Transform<T>) -> (Vector3<T>, Vector3<T>) {
        let m = tip.rot * self.target.rot.transpose();
        let vex = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
        (tip.trans - self.target.trans, vex)
    }
}

impl<R: Robot<N, Scalar = T>, T: Real + RealField, const N: usize, const S: usize> TerminalCost<T, S>
    for TipPoseCost<'_, R, T, N>
{
    fn value(&self, x: &SVector<T, S>) -> T {
        let state = joint_state::<T, N, S>(x);
        let tip = self.robot.fk(array(&state.q));
        let [wp, wr, wv] = self.weights;
        let three: T = nalgebra::convert(3.0);
        let position = (tip.trans - self.target.trans).norm_squared();
        let orientation = three - (self.target.rot.transpose() * tip.rot).trace();
        (wp * position + wv * state.qd.norm_squared()) * nalgebra::convert(0.5) + wr * orientation
    }

    fn expansion(&self, x: &SVector<T, S>) -> (SVector<T, S>, SMatrix<T, S, S>) {
        let state = joint_state::<T, N, S>(x);
        let q = array(&state.q);
        let (tip, j) = (self.robot.fk(q), self.robot.jacobian(q));
        let (jv, jw) = (j.fixed_rows::<3>(0), j.fixed_rows::<3>(3));
        let (dp, vex) = self.residuals(&tip);
        let [wp, wr, wv] = self.weights;
        let mut lx = SVector::<T, S>::zeros();
        lx.fixed_rows_mut::<N>(0).copy_from(&(jv.transpose() * dp * wp + jw.transpose() * vex * wr));
        lx.fixed_rows_mut::<N>(N).copy_from(&(state.qd * wv));
        let mut lxx = SMatrix::<T, S, S>::zeros();
        let two: T = nalgebra::convert(2.0);
        lxx.fixed_view_mut::<N, N>(0, 0).copy_from(&(jv.transpose() * jv * wp + jw.transpose() * jw * (wr * two)));
        lxx.fixed_view_mut::<N, N>(N, N).fill_diagonal(wv);
        (lx, lxx)
    }
}

#[cfg(all(test, feature = "toml"))]
mod tests {
    use super::*;
    use crate::control::JointState;
    use crate::optimal::state;
    use crate::GenericRobot;
    use articulate_model::random::Xorshift64;
    use nalgebra::SVector;

    fn puma() -> GenericRobot<6> {
        let text = include_str!("../../../robots/descriptions/puma560.toml");
        GenericRobot::new(crate::model::dh::load_str(text).unwrap()).unwrap()
    }

    #[cfg(feature = "urdf")]
    fn panda() -> GenericRobot<7> {
        use crate::model::urdf::{load_str, UrdfOptions};
        let options = UrdfOptions::chain("panda_link0", "panda_hand_tcp")
            .lock("panda_finger_joint1", 0.0)
            .lock("panda_finger_joint2", 0.0);
        GenericRobot::new(load_str(include_str!("../../../robots/descriptions/panda.urdf"), &options).unwrap()).unwrap()
    }

    /// The gradient is exact: central differences (step 10⁻⁶, error ~10⁻¹⁰) agree to
    /// 10⁻⁷; the Gauss–Newton Hessian is the exact one at the target.
    fn check_tip_pose_cost<const N: usize, const S: usize>(arm: &GenericRobot<N>, at: [f64; N]) {
        let mut rng = Xorshift64::new(3);
        let cost = TipPoseCost::new(arm, arm.fk(&at), [10.0, 3.0, 0.5]).unwrap();
        let value = |x: &SVector<f64, S>| TerminalCost::<f64, S>::value(&cost, x);
        let basis = |i: usize, eps: f64| SVector::<f64, S>::from_fn(|j, _| if i == j { eps } else { 0.0 });
        for _ in 0..20 {
            let x = SVector::<f64, S>::from_fn(|_, _| rng.range(-1.5, 1.5));
            let (lx, lxx) = TerminalCost::<f64, S>::expansion(&cost, &x);
            let eps = 1e-6;
            let fd = SVector::<f64, S>::from_fn(|i, _| {
                (value(&(x + basis(i, eps))) - value(&(x - basis(i, eps)))) / (2.0 * eps)
            });
            assert!((lx - fd).norm() < 1e-7 * (1.0 + fd.norm()), "{lx} vs {fd}");
            let eigenvalues = nalgebra::DMatrix::from_column_slice(S, S, lxx.as_slice()).symmetric_eigenvalues();
            assert!((lxx - lxx.transpose()).norm() == 0.0 && eigenvalues.min() > -1e-9);
        }
        // zero at the target at rest, and its Gauss–Newton Hessian the exact one there
        let at = state::<f64, N, S>(&JointState::at_rest(at));
        let (lx, lxx) = TerminalCost::<f64, S>::expansion(&cost, &at);
        assert!(value(&at).abs() < 1e-14 && lx.norm() < 1e-12);
        let eps = 1e-4;
        for i in 0..N {
            let second = (value(&(at + basis(i, eps))) - 2.0 * value(&at) + value(&(at - basis(i, eps)))) / (eps * eps);
            assert!((second - lxx[(i, i)]).abs() < 1e-5 * (1.0 + lxx[(i, i)]), "{i}: {second} vs {}", lxx[(i, i)]);
        }
    }

    #[test]
    fn the_tip_pose_cost_gradient_is_its_finite_difference() {
        check_tip_pose_cost::<6, 12>(&puma(), [0.3, -0.5, 0.4, 0.2, 0.6, -0.1]);
        #[cfg(feature = "urdf")]
        check_tip_pose_cost::<7, 14>(&panda(), [0.8, -0.2, -0.4, -1.8, 0.5, 1.9, 0.2]);
    }

    #[test]
    fn bad_weights_or_an_asymmetric_q_are_an_err() {
        let arm = puma();
        let tip = arm.fk(&[0.0; 6]);
        assert!(TipPoseCost::<_, _, 6>::new(&arm, tip, [1.0, -1.0, 0.0]).is_err());
        assert!(TipPoseCost::<_, _, 6>::new(&arm, tip, [f64::NAN, 1.0, 0.0]).is_err());
        let q = nalgebra::Matrix2::new(1.0, 0.5, 0.0, 1.0);
        let e = StateCost::new(SVector::<f64, 2>::zeros(), q).unwrap_err();
        assert!(matches!(e, Error::Parameter { name: "Q", requirement: "symmetric", .. }), "{e}");
    }
}
