//! Twists, screws and the product of exponentials (Lynch & Park, *Modern
//! Robotics* chapters 3–5): `se(3)` hat and vee, `exp` and `log` on SE(3),
//! the adjoints `Ad_T` and `ad_V`, forward kinematics `T(q) = e^[S₁]q₁ ⋯ e^[Sₙ]qₙ M`
//! and its space and body Jacobians.
//!
//! A twist `V = (ω, v)` is ordered as in Lynch & Park, angular first, `v` the
//! velocity of the point at the frame's origin (the engine's Jacobian rows are
//! linear then angular, `v` of the tip's origin: [`Poe::geometric_jacobian`]
//! converts). Poses are the engine's [`Transform`]s.

use crate::model::poe::{PoeTable, ScrewFrame};
use crate::model::{Model, Problem};
pub use crate::spatial::{exp, log};
use crate::spatial::{skew, Transform};
use crate::Real;
use nalgebra::{Matrix4, Matrix6, RealField, SMatrix, Vector3, Vector6};

fn angular<T: Real + RealField>(v: &Vector6<T>) -> Vector3<T> {
    Vector3::new(v[0], v[1], v[2])
}

fn linear<T: Real + RealField>(v: &Vector6<T>) -> Vector3<T> {
    Vector3::new(v[3], v[4], v[5])
}

/// `[V] = [[ [ω], v ], [0, 0]]`, the 4 × 4 matrix of `se(3)`.
pub fn hat<T: Real + RealField>(v: &Vector6<T>) -> Matrix4<T> {
    let mut m = Matrix4::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&angular(v)));
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&linear(v));
    m
}

/// The twist of an `se(3)` matrix: the inverse of [`hat`].
pub fn vee<T: Real + RealField>(m: &Matrix4<T>) -> Vector6<T> {
    Vector6::new(m[(2, 1)], m[(0, 2)], m[(1, 0)], m[(0, 3)], m[(1, 3)], m[(2, 3)])
}

/// `Ad_T = [[R, 0], [[p] R, R]]`: a twist in the child frame of `T`, in its parent frame.
pub fn adjoint<T: Real + RealField>(x: &Transform<T>) -> Matrix6<T> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&x.rot);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew(&x.trans) * x.rot));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&x.rot);
    m
}

/// `ad_V = [[ [ω], 0 ], [ [v], [ω] ]]`: `ad_V W = [V, W]`, the Lie bracket of twists.
pub fn ad<T: Real + RealField>(v: &Vector6<T>) -> Matrix6<T> {
    let (wx, vx) = (skew(&angular(v)), skew(&linear(v)));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&wx);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&vx);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&wx);
    m
}

/// A chain of `N` joints in product-of-exponentials form: the tip's home pose
/// `M` and the joints' screw axes in the space frame at home.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poe<const N: usize> {
    /// `M`: the tip's pose at `q = 0`, in the space frame.
    pub home: Transform<f64>,
    /// `Sᵢ = (ωᵢ, vᵢ)`, space frame, at home.
    pub screws: [Vector6<f64>; N],
}

impl<const N: usize> Poe<N> {
    /// The chain of a PoE table (its screws brought to the space frame: `S = Ad_M B`).
    pub fn from_table(table: &PoeTable) -> Result<Self, Problem> {
        if table.joints.len() != N {
            return Err(Problem::Dimension { what: "the table's joint list", expected: N, got: table.joints.len() });
        }
        let home = Transform::new(
            table.home.fixed_view::<3, 3>(0, 0).into_owned(),
            table.home.fixed_view::<3, 1>(0, 3).into_owned(),
        );
        let screw = |k: usize| {
            let s = Vector6::from_row_slice(&table.joints[k].screw);
            match table.frame {
                ScrewFrame::Space => s,
                ScrewFrame::Body => adjoint(&home) * s,
            }
        };
        Ok(Poe { home, screws: core::array::from_fn(screw) })
    }

    /// The chain of any model whose joints all lead to its tip
    /// ([`PoeTable::from_model`]): its home pose and screws at `q = 0`.
    pub fn from_model(model: &Model) -> Result<Self, Problem> {
        Self::from_table(&PoeTable::from_model(model)?)
    }

    /// The screw axes in the body frame at home: `Bᵢ = Ad_{M⁻¹} Sᵢ`.
    pub fn body_screws(&self) -> [Vector6<f64>; N] {
        let ad = adjoint(&self.home.inverse());
        self.screws.map(|s| ad * s)
    }

    /// `T(q) = e^[S₁]q₁ ⋯ e^[Sₙ]qₙ M`.
    pub fn fk(&self, q: &[f64; N]) -> Transform<f64> {
        self.screws.iter().zip(q).rev().fold(self.home, |t, (s, q)| exp(&(s * *q)).compose(&t))
    }

    /// The same in body form, `T(q) = M e^[B₁]q₁ ⋯ e^[Bₙ]qₙ`.
    pub fn fk_body(&self, q: &[f64; N]) -> Transform<f64> {
        self.body_screws().iter().zip(q).fold(self.home, |t, (b, q)| t.compose(&exp(&(b * *q))))
    }

    /// The space Jacobian: column `i` is `Ad_{e^[S₁]q₁ ⋯ e^[Sᵢ₋₁]qᵢ₋₁} Sᵢ`, so
    /// that `V_s = J_s q̇` is the tip's twist in the space frame.
    pub fn space_jacobian(&self, q: &[f64; N]) -> SMatrix<f64, 6, N> {
        let mut j = SMatrix::<f64, 6, N>::zeros();
        let mut t = Transform::<f64>::identity();
        for (i, (s, q)) in self.screws.iter().zip(q).enumerate() {
            j.set_column(i, &(adjoint(&t) * s));
            t = t.compose(&exp(&(s * *q)));
        }
        j
    }

    /// The body Jacobian: column `i` is `Ad_{(e^[Bᵢ₊₁]qᵢ₊₁ ⋯ e^[Bₙ]qₙ)⁻¹} Bᵢ`
    /// (`= Ad_{T⁻¹} J_s`): the tip's twist in the tip frame.
    pub fn body_jacobian(&self, q: &[f64; N]) -> SMatrix<f64, 6, N> {
        let b = self.body_screws();
        let mut j = SMatrix::<f64, 6, N>::zeros();
        let mut t = Transform::<f64>::identity();
        for i in (0..N).rev() {
            j.set_column(i, &(adjoint(&t.inverse()) * b[i]));
            t = exp(&(b[i] * q[i])).compose(&t);
        }
        j
    }

    /// The engine's Jacobian from the space one: rows the linear velocity of
    /// the tip's origin `v + ω × p`, then `ω`, in the base frame.
    pub fn geometric_jacobian(&self, q: &[f64; N]) -> SMatrix<f64, 6, N> {
        let p = self.fk(q).trans;
        let js = self.space_jacobian(q);
        SMatrix::from_fn(|r, c| {
            let (w, v) =
                (Vector3::new(js[(0, c)], js[(1, c)], js[(2, c)]), Vector3::new(js[(3, c)], js[(4, c)], js[(5, c)]));
            if r < 3 {
                (v + w.cross(&p))[r]
            } else {
                w[r - 3]
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    fn twist(w: &Vector3<f64>, v: &Vector3<f64>) -> Vector6<f64> {
        Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
    }
    use core::f64::consts::PI;

    fn close(a: &Transform<f64>, b: &Transform<f64>) -> f64 {
        (a.rot - b.rot).amax().max((a.trans - b.trans).amax())
    }

    #[test]
    fn exp_and_log_round_trip_exactly_at_zero_and_pi() {
        let axis = Vector3::new(0.36, -0.48, 0.8);
        for theta in [0.0, 1e-9, 1e-3, 0.019, 0.021, 0.5, 2.0, PI - 1e-9, PI] {
            let w = axis * theta;
            let v = Vector3::new(0.3, -0.2, 0.7);
            let x = exp(&twist(&w, &v));
            assert!((x.rot.transpose() * x.rot - Matrix3::identity()).amax() < 1e-15);
            let back = exp(&log(&x));
            assert!(close(&back, &x) < 1e-14, "θ = {theta}: {}", close(&back, &x));
            if theta < PI {
                assert!((log(&x) - twist(&w, &v)).amax() < 1e-14, "θ = {theta}");
            }
        }
        assert_eq!(
            exp(&Vector6::new(0.0, 0.0, 0.0, 1.0, 2.0, 3.0)),
            Transform::new(Matrix3::identity(), Vector3::new(1.0, 2.0, 3.0))
        );
        assert_eq!(log(&Transform::<f64>::identity()), Vector6::zeros());
        // half a turn about z through (1, 0, 0): the point (2, 0, 0) goes to (0, 0, 0)
        let s = twist(&Vector3::z(), &-Vector3::z().cross(&Vector3::x()));
        let x = exp(&(s * PI));
        assert!((x.act_point(&Vector3::new(2.0, 0.0, 0.0))).norm() < 1e-15);
        assert!((log(&x) - s * PI).amax() < 1e-15);
    }

    #[test]
    fn hat_vee_and_the_adjoints() {
        let v = Vector6::new(0.1, -0.2, 0.3, 0.4, 0.5, -0.6);
        assert_eq!(vee(&hat(&v)), v);
        let x = exp(&Vector6::new(0.3, 0.2, -0.4, 1.0, -0.5, 0.2));
        let xm = x.to_homogeneous();
        // Ad_T V = vee(T [V] T⁻¹)
        assert!((adjoint(&x) * v - vee(&(xm * hat(&v) * xm.try_inverse().unwrap()))).amax() < 1e-15);
        // ad_V W = vee([V][W] − [W][V])
        let w = Vector6::new(-0.3, 0.1, 0.2, 0.0, 0.7, 0.1);
        assert!((ad(&v) * w - vee(&(hat(&v) * hat(&w) - hat(&w) * hat(&v)))).amax() < 1e-15);
    }
}
