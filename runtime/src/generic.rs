//! The generic engine behind the [`Robot`] trait.

use crate::algorithms::*;
use crate::model::{Error, Model, Problem};
use crate::spatial::Transform;
use crate::{Data, Derivatives, ForwardDynamicsDerivatives, RneaDerivatives, Robot};
use core::cell::RefCell;
use nalgebra::{SMatrix, SVector};

/// A model with `N` degrees of freedom and its scratch: the interpreted
/// [`Robot`]. Not `Sync` (the scratch is a `RefCell`); make one per thread.
///
/// ```
/// use articulate_runtime::{GenericRobot, Robot};
/// let model = articulate_runtime::model::dh::load_str(include_str!("../../robots/descriptions/planar2r.toml")).unwrap();
/// let arm = GenericRobot::<2>::new(model).unwrap();
/// let m = arm.mass_matrix(&[0.0, 0.3]);
/// assert!(m[(0, 0)] > m[(1, 1)]);
/// ```
#[derive(Clone, Debug)]
pub struct GenericRobot<const N: usize> {
    model: Model,
    data: RefCell<Data<f64>>,
}

impl<const N: usize> GenericRobot<N> {
    /// Wraps `model`; an error unless it has `N` degrees of freedom.
    pub fn new(model: Model) -> Result<Self, Error> {
        if model.dof() != N {
            return Err(Problem::Dimension { what: "the model's joint list", expected: N, got: model.dof() }.into());
        }
        let data = RefCell::new(model.data());
        Ok(GenericRobot { model, data })
    }

    /// The model it computes on.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`; an `Err` naming the joint
    /// where `M(q)` is singular ([`Robot::forward_dynamics`] gives NaN there).
    pub fn try_forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> Result<SVector<f64, N>, Error> {
        aba(&self.model, &mut self.data.borrow_mut(), q, qd, tau).map(vector)
    }

    /// Runs `f` on the model and scratch; `N` matches the model and the
    /// frame is its tip, so the algorithms' checks cannot fail.
    fn with<R>(&self, f: impl FnOnce(&Model, &mut Data<f64>) -> Result<R, Error>) -> R {
        let mut data = self.data.borrow_mut();
        match f(&self.model, &mut data) {
            Ok(r) => r,
            Err(e) => unreachable!("state sizes are checked by the type: {e}"),
        }
    }
}

fn vector<const N: usize>(v: &nalgebra::DVector<f64>) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}

fn matrix<const R: usize, const C: usize>(m: &nalgebra::DMatrix<f64>) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| m[(i, j)])
}

impl<const N: usize> Robot<N> for GenericRobot<N> {
    type Scalar = f64;

    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }

    fn fk(&self, q: &[f64; N]) -> Transform<f64> {
        self.with(|m, d| forward_kinematics(m, d, q).map(|f| f[m.tip]))
    }

    fn frame_poses(&self, q: &[f64; N], out: &mut [Transform<f64>]) {
        self.with(|m, d| {
            let poses = forward_kinematics(m, d, q)?;
            let n = out.len().min(poses.len());
            out[..n].copy_from_slice(&poses[..n]);
            Ok(())
        })
    }

    fn jacobian(&self, q: &[f64; N]) -> SMatrix<f64, 6, N> {
        self.with(|m, d| frame_jacobian(m, d, q, m.tip).map(|j| SMatrix::from_fn(|r, c| j[(r, c)])))
    }

    fn jacobian_dot_times_qd(&self, q: &[f64; N], qd: &[f64; N]) -> SVector<f64, 6> {
        self.with(|m, d| frame_jacobian_dot_times_qd(m, d, q, qd, m.tip))
    }

    fn mass_matrix(&self, q: &[f64; N]) -> SMatrix<f64, N, N> {
        self.with(|m, d| crba(m, d, q).map(matrix))
    }

    fn rnea(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> SVector<f64, N> {
        self.with(|m, d| rnea(m, d, q, qd, qdd).map(vector))
    }

    fn gravity(&self, q: &[f64; N]) -> SVector<f64, N> {
        self.with(|m, d| gravity(m, d, q).map(vector))
    }

    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> SMatrix<f64, N, N> {
        self.with(|m, d| coriolis_matrix(m, d, q, qd).map(matrix))
    }

    /// NaN where `M(q)` is singular, as the generated code's division by the
    /// vanished pivot gives ([`GenericRobot::try_forward_dynamics`] says which
    /// joint; the model's warnings say when `M` is singular everywhere).
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> SVector<f64, N> {
        self.try_forward_dynamics(q, qd, tau).unwrap_or_else(|_| SVector::repeat(f64::NAN))
    }

    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        self.with(|m, d| kinetic_energy(m, d, q, qd))
    }

    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        self.with(|m, d| potential_energy(m, d, q))
    }
}

impl<const N: usize> Derivatives<N> for GenericRobot<N> {
    fn rnea_derivatives(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> RneaDerivatives<f64, N> {
        self.with(|m, d| {
            rnea_derivatives(m, d, q, qd, qdd)
                .map(|(dq, dqd)| RneaDerivatives { dtau_dq: matrix(dq), dtau_dqd: matrix(dqd) })
        })
    }

    /// NaN where `M(q)` is singular (as [`Robot::forward_dynamics`]).
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> ForwardDynamicsDerivatives<f64, N> {
        let mut data = self.data.borrow_mut();
        match aba_derivatives(&self.model, &mut data, q, qd, tau) {
            Ok(d) => ForwardDynamicsDerivatives {
                qdd: vector(d.qdd),
                dqdd_dq: matrix(d.dqdd_dq),
                dqdd_dqd: matrix(d.dqdd_dqd),
                minv: matrix(d.minv),
            },
            Err(_) => ForwardDynamicsDerivatives {
                qdd: SVector::repeat(f64::NAN),
                dqdd_dq: SMatrix::repeat(f64::NAN),
                dqdd_dqd: SMatrix::repeat(f64::NAN),
                minv: SMatrix::repeat(f64::NAN),
            },
        }
    }

    fn gravity_derivatives(&self, q: &[f64; N]) -> SMatrix<f64, N, N> {
        self.with(|m, d| gravity_derivatives(m, d, q).map(matrix))
    }

    /// NaN where `M(q)` is singular.
    fn inverse_mass_matrix(&self, q: &[f64; N]) -> SMatrix<f64, N, N> {
        mass_matrix_inverse(&self.model, &mut self.data.borrow_mut(), q).map_or(SMatrix::repeat(f64::NAN), matrix)
    }
}
