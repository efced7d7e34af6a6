//! The floating-base engine behind the [`FloatingRobot`] trait.

use crate::floating::*;
use crate::model::{Error, Model, Problem};
use crate::spatial::Transform;
use crate::{FloatingDerivatives, FloatingRobot, ForwardDynamicsDerivatives, RneaDerivatives};
use core::cell::RefCell;
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};

/// A floating-base model with `N` joints, the frames it was made for, and its
/// scratch: the interpreted [`FloatingRobot`]. Not `Sync` (the scratch is a
/// `RefCell`); make one per thread.
#[derive(Clone, Debug)]
pub struct GenericFloating<const N: usize, const NQ: usize, const NV: usize> {
    model: Model,
    frames: Vec<usize>,
    data: RefCell<FloatingData<f64>>,
}

impl<const N: usize, const NQ: usize, const NV: usize> GenericFloating<N, NQ, NV> {
    /// Wraps `model` (loaded with a floating base) with the frames called
    /// `frames`; an error unless it has `N` joints, `NQ = N + 7`, `NV = N + 6`
    /// and every frame exists.
    pub fn new(model: Model, frames: &[&str]) -> Result<Self, Error> {
        total_mass(&model)?; // a floating base
        if model.dof() != N {
            return Err(Problem::Dimension { what: "the model's joint list", expected: N, got: model.dof() }.into());
        }
        if let Err(expected) = crate::floating_robot::check_lengths::<N, NQ, NV>() {
            let (what, got) = if expected == N + 7 { ("NQ", NQ) } else { ("NV", NV) };
            return Err(Problem::Dimension { what, expected, got }.into());
        }
        let frames = frames
            .iter()
            .map(|f| model.frame_id(f).ok_or_else(|| Problem::UnknownFrame { role: "contact", name: f.to_string() }))
            .collect::<Result<Vec<_>, _>>()?;
        let data = RefCell::new(FloatingData::new(&model));
        Ok(GenericFloating { model, frames, data })
    }

    /// The model it computes on.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// `Ok` when the quaternion of `q` is a unit one (within the tolerance).
    pub fn check_configuration(&self, q: &[f64; NQ]) -> Result<(), Error> {
        Configuration::read(&self.model, q).map(|_| ())
    }

    /// The model's index of frame `k` of the robot's.
    fn frame(&self, k: usize) -> Result<usize, Error> {
        let frames = self.frames.len();
        self.frames.get(k).copied().ok_or_else(|| Problem::UnknownFrameIndex { index: k, frames }.into())
    }

    /// Runs `f` on the model and scratch. The sizes match the model (the types
    /// say so); a non-unit quaternion, a frame index out of range or a
    /// singular `M` (forward dynamics) give NaN.
    fn with<R: Undefined>(&self, f: impl FnOnce(&Model, &mut FloatingData<f64>) -> Result<R, Error>) -> R {
        let mut data = self.data.borrow_mut();
        match f(&self.model, &mut data) {
            Ok(r) => r,
            Err(e) => match e.problem {
                Problem::NotUnitQuaternion { .. }
                | Problem::UnknownFrameIndex { .. }
                | Problem::SingularBase { .. }
                | Problem::SingularMassMatrix { .. } => R::nan(),
                _ => unreachable!("state sizes are checked by the type: {e}"),
            },
        }
    }
}

/// A result of NaNs: what a non-unit quaternion gives.
trait Undefined {
    fn nan() -> Self;
}

impl<const R: usize, const C: usize> Undefined for SMatrix<f64, R, C> {
    fn nan() -> Self {
        Self::repeat(f64::NAN)
    }
}

impl Undefined for f64 {
    fn nan() -> Self {
        f64::NAN
    }
}

impl Undefined for Transform<f64> {
    fn nan() -> Self {
        Transform::new(SMatrix::repeat(f64::NAN), Vector3::repeat(f64::NAN))
    }
}

impl<const N: usize> Undefined for RneaDerivatives<f64, N> {
    fn nan() -> Self {
        RneaDerivatives { dtau_dq: SMatrix::nan(), dtau_dqd: SMatrix::nan() }
    }
}

impl<const N: usize> Undefined for ForwardDynamicsDerivatives<f64, N> {
    fn nan() -> Self {
        let nan = SMatrix::nan();
        ForwardDynamicsDerivatives { qdd: SVector::nan(), dqdd_dq: nan, dqdd_dqd: nan, minv: nan }
    }
}

fn vector<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}

fn matrix<const R: usize, const C: usize>(m: &DMatrix<f64>) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| m[(i, j)])
}

impl<const N: usize, const NQ: usize, const NV: usize> FloatingRobot<N, NQ, NV> for GenericFloating<N, NQ, NV> {
    type Scalar = f64;

    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }

    fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn frame_name(&self, k: usize) -> Option<&str> {
        self.frames.get(k).map(|&f| self.model.frames[f].name.as_str())
    }

    fn frame_pose(&self, q: &[f64; NQ], k: usize) -> Transform<f64> {
        self.with(|m, d| Ok(forward_kinematics(m, d, q)?[self.frame(k)?]))
    }

    fn frame_jacobian(&self, q: &[f64; NQ], k: usize) -> SMatrix<f64, 6, NV> {
        self.with(|m, d| frame_jacobian(m, d, q, self.frame(k)?).map(|j| SMatrix::from_fn(|r, c| j[(r, c)])))
    }

    fn frame_jacobian_dot_times_v(&self, q: &[f64; NQ], v: &[f64; NV], k: usize) -> SVector<f64, 6> {
        self.with(|m, d| frame_jacobian_dot_times_v(m, d, q, v, self.frame(k)?))
    }

    fn mass_matrix(&self, q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {
        self.with(|m, d| crba(m, d, q).map(matrix))
    }

    fn rnea(&self, q: &[f64; NQ], v: &[f64; NV], a: &[f64; NV]) -> SVector<f64, NV> {
        self.with(|m, d| rnea(m, d, q, v, a).map(vector))
    }

    fn gravity(&self, q: &[f64; NQ]) -> SVector<f64, NV> {
        self.with(|m, d| gravity(m, d, q).map(vector))
    }

    fn nonlinear_effects(&self, q: &[f64; NQ], v: &[f64; NV]) -> SVector<f64, NV> {
        self.with(|m, d| nonlinear_effects(m, d, q, v).map(vector))
    }

    /// NaN where `M(q)` is singular (as the fixed-base `GenericRobot`).
    fn forward_dynamics(&self, q: &[f64; NQ], v: &[f64; NV], tau: &[f64; NV]) -> SVector<f64, NV> {
        self.with(|m, d| aba(m, d, q, v, tau).map(vector))
    }

    fn center_of_mass(&self, q: &[f64; NQ]) -> Vector3<f64> {
        self.with(|m, d| center_of_mass(m, d, q))
    }

    fn center_of_mass_jacobian(&self, q: &[f64; NQ]) -> SMatrix<f64, 3, NV> {
        self.with(|m, d| center_of_mass_jacobian(m, d, q).map(|j| SMatrix::from_fn(|r, c| j[(r, c)])))
    }

    fn centroidal_momentum_matrix(&self, q: &[f64; NQ]) -> SMatrix<f64, 6, NV> {
        self.with(|m, d| centroidal_momentum_matrix(m, d, q).map(|a| SMatrix::from_fn(|r, c| a[(r, c)])))
    }

    fn centroidal_momentum(&self, q: &[f64; NQ], v: &[f64; NV]) -> SVector<f64, 6> {
        self.with(|m, d| centroidal_momentum(m, d, q, v))
    }

    fn kinetic_energy(&self, q: &[f64; NQ], v: &[f64; NV]) -> f64 {
        self.with(|m, d| kinetic_energy(m, d, q, v))
    }

    fn potential_energy(&self, q: &[f64; NQ]) -> f64 {
        self.with(|m, d| potential_energy(m, d, q))
    }
}

impl<const N: usize, const NQ: usize, const NV: usize> FloatingDerivatives<N, NQ, NV> for GenericFloating<N, NQ, NV> {
    fn rnea_derivatives(&self, q: &[f64; NQ], v: &[f64; NV], a: &[f64; NV]) -> RneaDerivatives<f64, NV> {
        self.with(|m, d| {
            let (dq, dv) = rnea_derivatives(m, d, q, v, a)?;
            Ok(RneaDerivatives { dtau_dq: matrix(dq), dtau_dqd: matrix(dv) })
        })
    }

    /// NaN where `M(q)` is singular.
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; NQ],
        v: &[f64; NV],
        tau: &[f64; NV],
    ) -> ForwardDynamicsDerivatives<f64, NV> {
        self.with(|m, d| {
            let fd = aba_derivatives(m, d, q, v, tau)?;
            Ok(ForwardDynamicsDerivatives {
                qdd: vector(fd.qdd),
                dqdd_dq: matrix(fd.dqdd_dq),
                dqdd_dqd: matrix(fd.dqdd_dqd),
                minv: matrix(fd.minv),
            })
        })
    }

    /// NaN where `M(q)` is singular.
    fn inverse_mass_matrix(&self, q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {
        self.with(|m, d| mass_matrix_inverse(m, d, q).map(matrix))
    }
}
