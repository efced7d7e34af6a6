//! Analytical derivatives of the dynamics (Carpentier & Mansard, RSS 2018,
//! "Analytical Derivatives of Rigid Body Dynamics Algorithms"): `∂τ/∂q`,
//! `∂τ/∂q̇` of RNEA (`∂τ/∂q̈ = M`), `∂g/∂q`, and of forward dynamics
//! `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇`, `∂q̈/∂τ = M⁻¹`, in O(n²)
//! (forward dynamics: O(n³) for the products with `M⁻¹`).
//!
//! Everything in the base frame, where velocities and accelerations add up
//! along the tree: `vᵢ = v_λ(i) + Sᵢ q̇ᵢ`, `aᵢ = a_λ(i) + Ṡᵢ q̇ᵢ + Sᵢ q̈ᵢ` with
//! `Ṡᵢ = vᵢ × Sᵢ = v_λ(i) × Sᵢ`, the base accelerating at `a₀ = [0; −g]`, and
//! body forces `fᵢ = Iᵢ aᵢ + vᵢ ×* Iᵢ vᵢ`, `τⱼ = Sⱼᵀ Fⱼ` with `Fⱼ` the sum over
//! the subtree of `j`. Moving joint `k` turns its subtree rigidly about `Sₖ`:
//! `∂Sⱼ/∂qₖ = Sₖ × Sⱼ` and `∂Iᵢ/∂qₖ = Sₖ ×* Iᵢ − Iᵢ Sₖ×` below `k`; what does
//! not turn with it is the parent's motion, so that for `i` below `k`
//! - `∂vᵢ/∂qₖ = Sₖ × vᵢ + Ṡₖ`,
//! - `∂aᵢ/∂qₖ = Sₖ × aᵢ + Ṡₖ × vᵢ + ψₖ`, `ψₖ = a_λ(k) × Sₖ + v_λ(k) × Ṡₖ`,
//! - `∂vᵢ/∂q̇ₖ = Sₖ`, `∂aᵢ/∂q̇ₖ = Sₖ × vᵢ + 2 Ṡₖ`,
//!
//! and `∂fᵢ/∂qₖ = Sₖ ×* fᵢ + Iᵢ ψₖ + Bᵢ Ṡₖ`, `∂fᵢ/∂q̇ₖ = 2 Iᵢ Ṡₖ + Bᵢ Sₖ` with
//! `Bᵢ = İᵢ + (hᵢ ×̄)`, `İᵢ = vᵢ ×* Iᵢ − Iᵢ vᵢ×` ([`Inertia::rate`]), `hᵢ = Iᵢ vᵢ`,
//! `(h ×̄) x = x ×* h`. Summed over subtrees (`Iᶜ`, `İᶜ`, `hᶜ`, `Fᶜ`; `Bᶜ` of
//! the sums), with the power `(Sₖ × Sⱼ)ᵀ F + Sⱼᵀ (Sₖ ×* F) = 0`:
//! - `k` an ancestor of `j` or `j` itself: `∂τⱼ/∂qₖ = (Iᶜⱼ Sⱼ)ᵀ ψₖ + (Bᶜⱼᵀ Sⱼ)ᵀ Ṡₖ`,
//!   `∂τⱼ/∂q̇ₖ = 2 (Iᶜⱼ Sⱼ)ᵀ Ṡₖ + (Bᶜⱼᵀ Sⱼ)ᵀ Sₖ`, where `Bᶜᵀ S = İᶜ S − S ×* hᶜ`;
//! - `k` below `j`: `∂τⱼ/∂qₖ = Sⱼᵀ (Sₖ ×* Fᶜₖ + Iᶜₖ ψₖ + Bᶜₖ Ṡₖ)`,
//!   `∂τⱼ/∂q̇ₖ = Sⱼᵀ (2 Iᶜₖ Ṡₖ + Bᶜₖ Sₖ)`;
//! - otherwise (different branches) 0.
//!
//! `∂g/∂q` is the same at `q̇ = q̈ = 0`.

use super::ldlt::{factor, inverse_in_place, solve_in_place};
use super::{check, crba, gravity_acceleration, placements, subspace};
use crate::linalg::negated_product;
use crate::model::{Error, Model};
use crate::spatial::{Force, Inertia, Motion};
use crate::{Data, Real};
use nalgebra::{DMatrix, DVector};

/// `∂τ/∂q` and `∂τ/∂q̇` of `τ = RNEA(q, q̇, q̈)` (into `data.dtau_dq`,
/// `data.dtau_dqd`; `τ` itself into `data.tau`).
pub fn rnea_derivatives<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<(&'d DMatrix<T>, &'d DMatrix<T>), Error> {
    placements(model, data, q)?;
    check(model, "qd", qd)?;
    check(model, "qdd", qdd)?;
    partials(model, data, Some(qd), Some(qdd), fixed_base(model), |_, _| {});
    Ok((&data.dtau_dq, &data.dtau_dqd))
}

/// `∂g/∂q` of the gravity torques (into `data.dtau_dq`; `g` into `data.tau`).
pub fn gravity_derivatives<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
) -> Result<&'d DMatrix<T>, Error> {
    placements(model, data, q)?;
    partials(model, data, None, None, fixed_base(model), |_, _| {});
    Ok(&data.dtau_dq)
}

/// What [`aba_derivatives`] leaves in [`Data`]: views of `q̈` and its derivatives.
#[derive(Clone, Copy, Debug)]
pub struct AbaDerivatives<'d, T: Real> {
    /// `q̈ = M⁻¹ (τ − C q̇ − g)`.
    pub qdd: &'d DVector<T>,
    /// `∂q̈/∂q`.
    pub dqdd_dq: &'d DMatrix<T>,
    /// `∂q̈/∂q̇`.
    pub dqdd_dqd: &'d DMatrix<T>,
    /// `∂q̈/∂τ = M⁻¹`.
    pub minv: &'d DMatrix<T>,
}

/// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` (an `Lᵀ D L` solve) and its
/// derivatives `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇` (RNEA's at that
/// `q̈`), `∂q̈/∂τ = M⁻¹`; an `Err` naming the joint where `M(q)` is singular.
/// `∂τ/∂q`, `∂τ/∂q̇` stay in `data.dtau_dq`, `data.dtau_dqd`.
pub fn aba_derivatives<'d, T: Real>(
    model: &Model,
    data: &'d mut Data<T>,
    q: &[T],
    qd: &[T],
    tau: &[T],
) -> Result<AbaDerivatives<'d, T>, Error> {
    check(model, "qd", qd)?;
    check(model, "tau", tau)?;
    super::nonlinear_effects(model, data, q, qd)?;
    for ((b, t), h) in data.qdd.iter_mut().zip(tau).zip(data.tau.iter()) {
        *b = *t - *h;
    }
    crba(model, data, q)?;
    factor(model, data)?;
    solve_in_place(&data.ldlt, &data.ldlt_inv_d, data.qdd.as_mut_slice());
    inverse_in_place(&data.ldlt, &data.ldlt_inv_d, &mut data.minv);
    // RNEA's partials at q̈ (placements are those of q already)
    let qdd = core::mem::replace(&mut data.qdd, DVector::zeros(0));
    partials(model, data, Some(qd), Some(qdd.as_slice()), fixed_base(model), |_, _| {});
    data.qdd = qdd;
    negated_products(&data.minv, [&data.dtau_dq, &data.dtau_dqd], [&mut data.dqdd_dq, &mut data.dqdd_dqd]);
    Ok(AbaDerivatives { qdd: &data.qdd, dqdd_dq: &data.dqdd_dq, dqdd_dqd: &data.dqdd_dqd, minv: &data.minv })
}

/// `outᵢ = −M⁻¹ bᵢ` for the two square `bᵢ` ([`negated_product`]): forward
/// dynamics' derivatives from RNEA's.
pub(crate) fn negated_products<T: Real>(minv: &DMatrix<T>, b: [&DMatrix<T>; 2], out: [&mut DMatrix<T>; 2]) {
    for (b, out) in b.into_iter().zip(out) {
        negated_product(minv.nrows(), minv.as_slice(), b.as_slice(), out.as_mut_slice());
    }
}

/// The motion of what the root joints hang from: its velocity and acceleration.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Root<T: Real> {
    pub velocity: Motion<T>,
    pub acceleration: Motion<T>,
}

/// A fixed base: at rest, accelerating at `[0; −g]`.
fn fixed_base<T: Real>(model: &Model) -> Root<T> {
    Root { velocity: Motion::zero(), acceleration: gravity_acceleration(model) }
}

/// What joint `j` adds to the derivatives of its ancestors' torques and what
/// its torque reads of theirs (the terms a floating base's six axes read too):
/// `∂Fᶜⱼ/∂qⱼ = Sⱼ ×* Fᶜⱼ + Iᶜⱼ ψⱼ + Bᶜⱼ Ṡⱼ`, `∂Fᶜⱼ/∂q̇ⱼ = 2 Iᶜⱼ Ṡⱼ + Bᶜⱼ Sⱼ`,
/// `Iᶜⱼ Sⱼ` and `Bᶜⱼᵀ Sⱼ`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Column<T: Real> {
    pub dforce_dq: Force<T>,
    pub dforce_dqd: Force<T>,
    pub momentum: Force<T>,
    pub bias: Force<T>,
}

/// The two passes, on the placements in `data`, the root joints hanging from
/// `root`; without `qd` (and `qdd`) at rest, and `∂τ/∂q̇` is left alone.
/// `column(j, c)` sees each joint's [`Column`]; the subtrees' sums stay in
/// `data.world_*` of the root joints.
pub(crate) fn partials<T: Real>(
    model: &Model,
    data: &mut Data<T>,
    qd: Option<&[T]>,
    qdd: Option<&[T]>,
    root: Root<T>,
    mut column: impl FnMut(usize, &Column<T>),
) {
    for (i, joint) in model.joints.iter().enumerate() {
        let x = &data.joint_poses[i];
        let s = x.act_motion(&subspace(joint));
        let inertia = Inertia::from_f64(&joint.inertia).transformed(x);
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (data.world_velocity[p], data.world_acceleration[p]),
            None => (root.velocity, root.acceleration),
        };
        let (v, s_dot) = match qd {
            Some(qd) => (v_parent + scaled(&s, qd[i]), v_parent.cross(&s)),
            None => (v_parent, Motion::zero()),
        };
        let mut a = a_parent;
        if let Some(qd) = qd {
            a = a + scaled(&s_dot, qd[i]);
        }
        if let Some(qdd) = qdd {
            a = a + scaled(&s, qdd[i]);
        }
        data.world_axis[i] = s;
        data.world_axis_dot[i] = s_dot;
        data.world_velocity[i] = v;
        data.world_acceleration[i] = a;
        data.world_psi[i] = match qd {
            Some(_) => a_parent.cross(&s) + v_parent.cross(&s_dot),
            None => a_parent.cross(&s),
        };
        data.world_composite[i] = inertia;
        match qd {
            Some(_) => {
                let h = inertia.mul_motion(&v);
                data.world_rate[i] = inertia.rate(&v);
                data.world_momentum[i] = h;
                data.world_force[i] = inertia.mul_motion(&a) + v.cross_force(&h);
            }
            None => data.world_force[i] = inertia.mul_motion(&a),
        }
    }
    let n = model.dof();
    data.dtau_dq.fill(T::zero());
    if qd.is_some() {
        data.dtau_dqd.fill(T::zero());
    }
    for j in (0..n).rev() {
        let (ic, fc, sj) = (data.world_composite[j], data.world_force[j], data.world_axis[j]);
        let (sj_dot, psi) = (data.world_axis_dot[j], data.world_psi[j]);
        data.tau[j] = sj.dot(&fc);
        let row_i = ic.mul_motion(&sj);
        // column j: the force's derivatives, read by j and its ancestors
        let mut dfdq = sj.cross_force(&fc) + ic.mul_motion(&psi);
        let mut dfdv = Force::zero();
        let mut row_b = Force::zero();
        if qd.is_some() {
            let (rate, h) = (data.world_rate[j], data.world_momentum[j]);
            let b = |x: &Motion<T>| rate.mul_motion(x) + x.cross_force(&h);
            dfdq += b(&sj_dot);
            let ic_sdot = ic.mul_motion(&sj_dot);
            dfdv = ic_sdot + ic_sdot + b(&sj);
            row_b = rate.mul_motion(&sj) - sj.cross_force(&h);
        }
        // the diagonal by the ancestors' form, which has no `Sⱼᵀ (Sⱼ ×* F) = 0` to cancel
        let mut diagonal = psi.dot(&row_i);
        if qd.is_some() {
            diagonal += sj_dot.dot(&row_b);
            let r = sj_dot.dot(&row_i);
            data.dtau_dqd[(j, j)] = (r + r) + sj.dot(&row_b);
        }
        data.dtau_dq[(j, j)] = diagonal;
        column(j, &Column { dforce_dq: dfdq, dforce_dqd: dfdv, momentum: row_i, bias: row_b });
        let mut next = model.joints[j].parent;
        while let Some(k) = next {
            let sk = data.world_axis[k];
            data.dtau_dq[(k, j)] = sk.dot(&dfdq);
            let psi_k = data.world_psi[k];
            let mut dq = psi_k.dot(&row_i);
            if qd.is_some() {
                let sk_dot = data.world_axis_dot[k];
                dq += sk_dot.dot(&row_b);
                data.dtau_dqd[(k, j)] = sk.dot(&dfdv);
                let r = sk_dot.dot(&row_i);
                data.dtau_dqd[(j, k)] = (r + r) + sk.dot(&row_b);
            }
            data.dtau_dq[(j, k)] = dq;
            next = model.joints[k].parent;
        }
        if let Some(p) = model.joints[j].parent {
            data.world_composite[p] += ic;
            data.world_force[p] += fc;
            if qd.is_some() {
                let (rate, h) = (data.world_rate[j], data.world_momentum[j]);
                data.world_rate[p] += rate;
                data.world_momentum[p] += h;
            }
        }
    }
}

/// `m x`.
fn scaled<T: Real>(m: &Motion<T>, x: T) -> Motion<T> {
    Motion { ang: m.ang * x, lin: m.lin * x }
}

#[cfg(test)]
mod tests {
    //! The analytical derivatives against forward-mode dual numbers run
    //! through the engine itself, on random trees.
    use super::*;
    use crate::model::{JointKind, ModelBuilder};
    use crate::random::Xorshift64;
    use crate::spatial::Transform;
    use core::ops::*;
    use nalgebra::{Matrix3, Rotation3, Vector3};

    /// `re + eps ε` with `ε² = 0`: one directional derivative.
    #[derive(Clone, Copy, Debug, PartialEq)]
    struct Dual {
        re: f64,
        eps: f64,
    }

    impl Dual {
        fn new(re: f64, eps: f64) -> Self {
            Dual { re, eps }
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $tra:ident, $fa:ident, |$a:ident, $b:ident| $e:expr) => {
            impl $tr for Dual {
                type Output = Dual;
                fn $f(self, $b: Dual) -> Dual {
                    let $a = self;
                    $e
                }
            }
            impl $tra for Dual {
                fn $fa(&mut self, b: Dual) {
                    *self = $tr::$f(*self, b);
                }
            }
        };
    }
    binary!(Add, add, AddAssign, add_assign, |a, b| Dual::new(a.re + b.re, a.eps + b.eps));
    binary!(Sub, sub, SubAssign, sub_assign, |a, b| Dual::new(a.re - b.re, a.eps - b.eps));
    binary!(Mul, mul, MulAssign, mul_assign, |a, b| Dual::new(a.re * b.re, a.re * b.eps + a.eps * b.re));
    binary!(Div, div, DivAssign, div_assign, |a, b| Dual::new(
        a.re / b.re,
        (a.eps * b.re - a.re * b.eps) / (b.re * b.re)
    ));

    impl Neg for Dual {
        type Output = Dual;
        fn neg(self) -> Dual {
            Dual::new(-self.re, -self.eps)
        }
    }

    impl num_traits::Zero for Dual {
        fn zero() -> Self {
            Dual::new(0.0, 0.0)
        }
        fn is_zero(&self) -> bool {
            self.re == 0.0 && self.eps == 0.0
        }
    }

    impl num_traits::One for Dual {
        fn one() -> Self {
            Dual::new(1.0, 0.0)
        }
    }

    impl Real for Dual {
        const EPSILON: f64 = f64::EPSILON;
        fn from_f64(x: f64) -> Self {
            Dual::new(x, 0.0)
        }
        fn value(self) -> Option<f64> {
            Some(self.re)
        }
        fn sin_cos(self) -> (Self, Self) {
            let (s, c) = self.re.sin_cos();
            (Dual::new(s, self.eps * c), Dual::new(c, -self.eps * s))
        }
        fn sqrt(self) -> Self {
            let r = self.re.sqrt();
            Dual::new(r, self.eps / (2.0 * r))
        }
    }

    /// A random tree of `n` joints: parents anywhere before, axes often
    /// along a coordinate axis, every kind of joint, real bodies.
    fn random_tree(rng: &mut Xorshift64, n: usize) -> Model {
        random_model(rng, n, false)
    }

    /// The same on a fixed or a floating base (the base body: 3 kg, an inertia of 0.1–0.3).
    fn random_model(rng: &mut Xorshift64, n: usize, floating: bool) -> Model {
        let mut b = ModelBuilder::new("tree", "base", Vector3::new(0.3, -1.0, -9.81));
        if floating {
            b.floating();
            let inertia = Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3));
            b.add_body("torso", None, &Transform::identity(), 3.0, Vector3::new(0.05, -0.02, 0.1), inertia).unwrap();
        }
        let v = |rng: &mut Xorshift64, r: f64| Vector3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r));
        for i in 0..n {
            let parent = (i > 0 && rng.uniform() < 0.8).then(|| (rng.next_u64() % i as u64) as usize);
            let kind =
                [JointKind::Revolute, JointKind::Continuous, JointKind::Prismatic][(rng.next_u64() % 3) as usize];
            let axis = if rng.uniform() < 0.5 {
                Vector3::ith((rng.next_u64() % 3) as usize, if rng.uniform() < 0.5 { -1.0 } else { 1.0 })
            } else {
                v(rng, 1.0).normalize()
            };
            let rpy = v(rng, 3.0);
            let placement = Transform::from_xyz_rpy(v(rng, 0.5).into(), [rpy.x, rpy.y, rpy.z]);
            let j = b.add_joint(&format!("j{i}"), kind, axis, parent, placement, None).unwrap();
            let (m1, m2) = (rng.range(0.01, 0.5), rng.range(0.01, 0.5));
            let m3 = (m1 - m2).abs() + rng.uniform() * (m1 + m2 - (m1 - m2).abs());
            let r = Rotation3::from_euler_angles(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            let inertia = r.matrix() * Matrix3::from_diagonal(&Vector3::new(m1, m2, m3)) * r.matrix().transpose();
            let mass = rng.range(0.1, 5.0);
            b.add_body(&format!("l{i}"), Some(j), &Transform::identity(), mass, v(rng, 0.3), inertia).unwrap();
            b.add_frame(&format!("f{i}"), Some(j), Transform::identity()).unwrap();
        }
        b.build().unwrap()
    }

    fn duals(x: &[f64], seed: Option<usize>) -> Vec<Dual> {
        x.iter().enumerate().map(|(i, &x)| Dual::new(x, if Some(i) == seed { 1.0 } else { 0.0 })).collect()
    }

    /// `max |a − b| / max(1, max |b|)`.
    fn error(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        (a - b).amax() / b.amax().max(1.0)
    }

    #[test]
    fn the_derivatives_equal_dual_numbers_through_the_engine_on_random_trees() {
        use crate::algorithms::{aba, gravity, rnea};
        let mut rng = Xorshift64::new(14);
        // ∂τ/∂q, ∂τ/∂q̇, ∂g/∂q, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ, q̈
        let mut worst = [0.0f64; 7];
        for case in 0..300 {
            let n = 1 + case % 12;
            let model = random_tree(&mut rng, n);
            let mut state = || (0..n).map(|_| rng.range(-2.0, 2.0)).collect::<Vec<f64>>();
            let (q, qd, qdd, tau) = (state(), state(), state(), state());
            let mut data = model.data();
            let (dq, dqd) = rnea_derivatives(&model, &mut data, &q, &qd, &qdd).unwrap();
            let (dq, dqd) = (dq.clone(), dqd.clone());
            let dg = gravity_derivatives(&model, &mut data, &q).unwrap().clone();
            let fd = aba_derivatives(&model, &mut data, &q, &qd, &tau).unwrap();
            let got = [dq, dqd, dg, fd.dqdd_dq.clone(), fd.dqdd_dqd.clone(), fd.minv.clone()];
            let qdd_fd = fd.qdd.clone();
            let mut dual = Data::<Dual>::new(&model);
            let mut expected = [(); 6].map(|_| DMatrix::<f64>::zeros(n, n));
            let none = |x: &[f64]| duals(x, None);
            for k in 0..n {
                let seeded = |x: &[f64]| duals(x, Some(k));
                let eps = |d: &DVector<Dual>| DVector::from_iterator(n, d.iter().map(|x| x.eps));
                expected[0].set_column(k, &eps(rnea(&model, &mut dual, &seeded(&q), &none(&qd), &none(&qdd)).unwrap()));
                expected[1].set_column(k, &eps(rnea(&model, &mut dual, &none(&q), &seeded(&qd), &none(&qdd)).unwrap()));
                expected[2].set_column(k, &eps(gravity(&model, &mut dual, &seeded(&q)).unwrap()));
                expected[3].set_column(k, &eps(aba(&model, &mut dual, &seeded(&q), &none(&qd), &none(&tau)).unwrap()));
                expected[4].set_column(k, &eps(aba(&model, &mut dual, &none(&q), &seeded(&qd), &none(&tau)).unwrap()));
                expected[5].set_column(k, &eps(aba(&model, &mut dual, &none(&q), &none(&qd), &seeded(&tau)).unwrap()));
            }
            let qdd_aba = aba(&model, &mut model.data(), &q, &qd, &tau).unwrap().clone();
            // forward dynamics: relative to the condition number of M
            let m = crate::algorithms::crba(&model, &mut model.data(), &q).unwrap().clone();
            let e = m.symmetric_eigenvalues();
            let kappa = e.max() / e.min();
            for (i, (g, x)) in got.iter().zip(&expected).enumerate() {
                let allowed = if i >= 3 { kappa } else { 1.0 };
                worst[i] = worst[i].max(error(g, x) / allowed);
            }
            let e = (&qdd_fd - &qdd_aba).amax() / qdd_aba.amax().max(1.0) / kappa;
            worst[6] = worst[6].max(e);
        }
        assert!(worst.iter().all(|w| *w < 1e-13), "{worst:?}");
        println!("worst: {worst:?}");
    }

    /// `q + ε ∂q/∂δ_c`: the configuration moved along the tangent `e_c` (the base's
    /// displacement in its axes, its rotation `½ q ⊗ (0, e)`, a joint).
    fn tangent(q: &[f64], c: usize) -> Vec<Dual> {
        let mut dq = vec![0.0; q.len()];
        let (v, w) = (Vector3::new(q[3], q[4], q[5]), q[6]);
        let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, v.x, v.y, v.z));
        match c {
            0..3 => dq[..3].copy_from_slice((r * Vector3::ith(c, 1.0)).as_slice()),
            3..6 => {
                let e = Vector3::ith(c - 3, 1.0);
                let d = (e * w + v.cross(&e)) * 0.5;
                dq[3..6].copy_from_slice(d.as_slice());
                dq[6] = -0.5 * v.dot(&e);
            }
            _ => dq[c + 1] = 1.0,
        }
        q.iter().zip(&dq).map(|(&x, &e)| Dual::new(x, e)).collect()
    }

    #[test]
    fn the_floating_base_derivatives_equal_dual_numbers_through_the_engine() {
        use crate::floating::{aba, aba_derivatives, rnea, rnea_derivatives, FloatingData};
        let mut rng = Xorshift64::new(15);
        // ∂τ/∂q, ∂τ/∂v, ∂a/∂q, ∂a/∂v, ∂a/∂τ
        let mut worst = [0.0f64; 5];
        for case in 0..200 {
            let n = 1 + case % 10;
            let model = random_model(&mut rng, n, true);
            let nv = n + 6;
            let mut state = || (0..nv).map(|_| rng.range(-2.0, 2.0)).collect::<Vec<f64>>();
            let (v, a, tau) = (state(), state(), state());
            let mut q = vec![rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
            let quat = nalgebra::UnitQuaternion::from_euler_angles(
                rng.range(-3.0, 3.0),
                rng.range(-1.5, 1.5),
                rng.range(-3.0, 3.0),
            );
            q.extend([quat.i, quat.j, quat.k, quat.w]);
            q.extend((0..n).map(|_| rng.range(-2.0, 2.0)));
            let mut data = FloatingData::new(&model);
            let (dq, dv) = rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            let (dq, dv) = (dq.clone(), dv.clone());
            let fd = aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
            let got = [dq, dv, fd.dqdd_dq.clone(), fd.dqdd_dqd.clone(), fd.minv.clone()];
            let mut dual = FloatingData::<Dual>::new(&model);
            let mut expected = [(); 5].map(|_| DMatrix::<f64>::zeros(nv, nv));
            let none = |x: &[f64]| duals(x, None);
            for c in 0..nv {
                let (seeded, along) = (|x: &[f64]| duals(x, Some(c)), tangent(&q, c));
                let eps = |d: &DVector<Dual>| DVector::from_iterator(nv, d.iter().map(|x| x.eps));
                expected[0].set_column(c, &eps(rnea(&model, &mut dual, &along, &none(&v), &none(&a)).unwrap()));
                expected[1].set_column(c, &eps(rnea(&model, &mut dual, &none(&q), &seeded(&v), &none(&a)).unwrap()));
                expected[2].set_column(c, &eps(aba(&model, &mut dual, &along, &none(&v), &none(&tau)).unwrap()));
                expected[3].set_column(c, &eps(aba(&model, &mut dual, &none(&q), &seeded(&v), &none(&tau)).unwrap()));
                expected[4].set_column(c, &eps(aba(&model, &mut dual, &none(&q), &none(&v), &seeded(&tau)).unwrap()));
            }
            let m = crate::floating::crba(&model, &mut FloatingData::new(&model), &q).unwrap().clone();
            let e = m.symmetric_eigenvalues();
            let kappa = e.max() / e.min();
            for (i, (g, x)) in got.iter().zip(&expected).enumerate() {
                let allowed = if i >= 2 { kappa } else { 1.0 };
                worst[i] = worst[i].max(error(g, x) / allowed);
            }
        }
        println!("worst: {worst:?}");
        assert!(worst.iter().all(|w| *w < 1e-13), "{worst:?}");
    }
}
