//! Spatial algebra (Featherstone) on nalgebra types.
//!
//! Inside the algorithms, spatial vectors are ordered `[angular; linear]`:
//! a motion `v = [ω; v_O]` (angular velocity and the velocity of the frame's
//! origin) and a force `f = [n_O; f]` (moment about the origin and force).
//! A [`Transform`] `X = (R, p)` is the pose of a child frame in a parent frame:
//! `x_parent = R x_child + p`.

use crate::Real;
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

/// A model constant `x` in the scalar `T`.
#[inline(always)]
pub fn constant<T: Real>(x: f64) -> T {
    T::from_f64(x)
}

/// The vector `v` of model constants in the scalar `T`.
#[inline(always)]
pub fn vector<T: Real>(v: &Vector3<f64>) -> Vector3<T> {
    v.map(T::from_f64)
}

/// The skew matrix `[v]×` with `[v]× u = v × u`.
pub fn skew<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -v.z, v.y, v.z, z, -v.x, -v.y, v.x, z)
}

/// Rotation by `θ` about the unit axis `k`, given `(sin θ, cos θ)`:
/// `R = cos θ (I − k kᵀ) + k kᵀ + sin θ [k]×` (Rodrigues), built entry by entry
/// from the model's constant `k` so that an axis-aligned `k` gives the plain
/// `Rx`, `Ry` or `Rz` with no wasted operation.
pub fn axis_rotation<T: Real>(k: &Vector3<f64>, s: T, c: T) -> Matrix3<T> {
    let kx = skew(k);
    Matrix3::from_fn(|i, j| {
        let kk = k[i] * k[j];
        let delta = if i == j { 1.0 } else { 0.0 };
        T::combination(&[(delta - kk, c), (kx[(i, j)], s)], kk)
    })
}

/// A rigid transform: the pose `(R, p)` of a frame in another.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<T: Real> {
    /// The rotation `R`: the child frame's axes in the parent frame.
    pub rot: Matrix3<T>,
    /// The translation `p`: the child frame's origin in the parent frame, m.
    pub trans: Vector3<T>,
}

impl<T: Real> Transform<T> {
    /// The identity `(1, 0)`: the same frame.
    pub fn identity() -> Self {
        Transform { rot: Matrix3::identity(), trans: Vector3::zeros() }
    }

    /// The transform `(rot, trans)`.
    pub fn new(rot: Matrix3<T>, trans: Vector3<T>) -> Self {
        Transform { rot, trans }
    }

    /// The transform of model constants in `T`.
    pub fn from_f64(x: &Transform<f64>) -> Self {
        Transform { rot: x.rot.map(T::from_f64), trans: vector(&x.trans) }
    }

    /// `self · other`: `(R₁R₂, R₁p₂ + p₁)`.
    pub fn compose(&self, other: &Transform<T>) -> Transform<T> {
        Transform { rot: self.rot * other.rot, trans: self.rot * other.trans + self.trans }
    }

    /// `X⁻¹ = (Rᵀ, −Rᵀp)`.
    pub fn inverse(&self) -> Transform<T> {
        let rt = self.rot.transpose();
        Transform { trans: -(rt * self.trans), rot: rt }
    }

    /// A point of the child frame in the parent frame: `R x + p`.
    pub fn act_point(&self, x: &Vector3<T>) -> Vector3<T> {
        self.rot * x + self.trans
    }

    /// A motion from child to parent coordinates: `[Rω; Rv + p × Rω]`.
    pub fn act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let ang = self.rot * m.ang;
        Motion { lin: self.rot * m.lin + self.trans.cross(&ang), ang }
    }

    /// A motion from parent to child coordinates: `[Rᵀω; Rᵀ(v − p × ω)]`.
    pub fn inv_act_motion(&self, m: &Motion<T>) -> Motion<T> {
        let rt = self.rot.transpose();
        Motion { ang: rt * m.ang, lin: rt * (m.lin - self.trans.cross(&m.ang)) }
    }

    /// A force from child to parent coordinates: `[Rn + p × Rf; Rf]`.
    pub fn act_force(&self, f: &Force<T>) -> Force<T> {
        let lin = self.rot * f.lin;
        Force { ang: self.rot * f.ang + self.trans.cross(&lin), lin }
    }

    /// A force from parent to child coordinates: `[Rᵀ(n − p × f); Rᵀf]`.
    pub fn inv_act_force(&self, f: &Force<T>) -> Force<T> {
        let rt = self.rot.transpose();
        Force { ang: rt * (f.ang - self.trans.cross(&f.lin)), lin: rt * f.lin }
    }

    /// The 6×6 matrix that maps child forces to parent forces:
    /// `X* = [[R, [p]× R], [0, R]]`; its transpose maps parent motions to child motions.
    pub fn force_matrix(&self) -> Matrix6<T> {
        let mut x = Matrix6::zeros();
        let pr = skew(&self.trans) * self.rot;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&pr);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rot);
        x
    }

    /// The homogeneous 4×4 matrix `[[R, p], [0, 1]]`.
    pub fn to_homogeneous(&self) -> Matrix4<T> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }
}

impl Transform<f64> {
    /// `Trans(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)`, as a URDF `<origin>`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let rot = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Transform { rot: *rot.matrix(), trans: Vector3::from(xyz) }
    }

    /// Rotation about x by `a`.
    pub fn rot_x(a: f64) -> Self {
        let (s, c) = Real::sin_cos(a);
        Self::new(axis_rotation(&Vector3::x(), s, c), Vector3::zeros())
    }

    /// Rotation about z by `a`.
    pub fn rot_z(a: f64) -> Self {
        let (s, c) = Real::sin_cos(a);
        Self::new(axis_rotation(&Vector3::z(), s, c), Vector3::zeros())
    }

    /// Translation by `p`.
    pub fn translation(p: Vector3<f64>) -> Self {
        Self::new(Matrix3::identity(), p)
    }

    /// The transform of an `Isometry3`.
    pub fn from_isometry(x: &nalgebra::Isometry3<f64>) -> Self {
        Self::new(*x.rotation.to_rotation_matrix().matrix(), x.translation.vector)
    }

    /// As an `Isometry3` (the rotation re-orthonormalised into a quaternion).
    pub fn to_isometry(&self) -> nalgebra::Isometry3<f64> {
        let rot = nalgebra::Rotation3::from_matrix_unchecked(self.rot);
        nalgebra::Isometry3::from_parts(self.trans.into(), nalgebra::UnitQuaternion::from_rotation_matrix(&rot))
    }
}

/// A spatial motion vector `[ω; v]` (velocity or acceleration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<T: Real> {
    /// The angular part `ω` (rad/s for a velocity, rad/s² for an acceleration).
    pub ang: Vector3<T>,
    /// The linear part `v`, of the frame's origin (m/s, or m/s²).
    pub lin: Vector3<T>,
}

impl<T: Real> Motion<T> {
    /// The zero motion.
    pub fn zero() -> Self {
        Motion { ang: Vector3::zeros(), lin: Vector3::zeros() }
    }

    /// `v × m = [ω × ω_m; ω × v_m + v × ω_m]`.
    pub fn cross(&self, m: &Motion<T>) -> Motion<T> {
        Motion { ang: self.ang.cross(&m.ang), lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang) }
    }

    /// `v ×* f = [ω × n + v × f; ω × f]`.
    pub fn cross_force(&self, f: &Force<T>) -> Force<T> {
        Force { ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin), lin: self.ang.cross(&f.lin) }
    }

    /// The power `vᵀ f`.
    pub fn dot(&self, f: &Force<T>) -> T {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// As the 6-vector `[ω; v]`.
    pub fn to_vector(&self) -> Vector6<T> {
        Vector6::new(self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z)
    }

    /// The motion of the 6-vector `[ω; v]`.
    pub fn from_vector(v: &Vector6<T>) -> Self {
        Motion { ang: Vector3::new(v[0], v[1], v[2]), lin: Vector3::new(v[3], v[4], v[5]) }
    }
}

impl<T: Real> core::ops::Add for Motion<T> {
    type Output = Motion<T>;
    fn add(self, m: Motion<T>) -> Motion<T> {
        Motion { ang: self.ang + m.ang, lin: self.lin + m.lin }
    }
}

/// A spatial force vector `[n; f]` (moment about the origin, force).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<T: Real> {
    /// The moment `n` about the frame's origin, N·m.
    pub ang: Vector3<T>,
    /// The force `f`, N.
    pub lin: Vector3<T>,
}

impl<T: Real> Force<T> {
    /// The zero force.
    pub fn zero() -> Self {
        Force { ang: Vector3::zeros(), lin: Vector3::zeros() }
    }

    /// As the 6-vector `[n; f]`.
    pub fn to_vector(&self) -> Vector6<T> {
        Vector6::new(self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z)
    }

    /// The force of the 6-vector `[n; f]`.
    pub fn from_vector(v: &Vector6<T>) -> Self {
        Force { ang: Vector3::new(v[0], v[1], v[2]), lin: Vector3::new(v[3], v[4], v[5]) }
    }
}

impl<T: Real> core::ops::Add for Force<T> {
    type Output = Force<T>;
    fn add(self, f: Force<T>) -> Force<T> {
        Force { ang: self.ang + f.ang, lin: self.lin + f.lin }
    }
}

impl<T: Real> core::ops::Sub for Force<T> {
    type Output = Force<T>;
    fn sub(self, f: Force<T>) -> Force<T> {
        Force { ang: self.ang - f.ang, lin: self.lin - f.lin }
    }
}

impl<T: Real> core::ops::AddAssign for Force<T> {
    fn add_assign(&mut self, f: Force<T>) {
        self.ang += f.ang;
        self.lin += f.lin;
    }
}

/// The spatial inertia of a rigid body about a frame's origin, in the linear
/// parametrisation `(m, h = m c, Ī = I_c + m [c]×ᵀ[c]×)`:
/// `I = [[Ī, [h]×], [[h]×ᵀ, m 1]]`. Sums of bodies are sums of parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: Real> {
    /// The mass `m`, kg.
    pub mass: T,
    /// First moment of mass `h = m c`.
    pub first_moment: Vector3<T>,
    /// Rotational inertia about the frame's origin.
    pub rot: Matrix3<T>,
}

impl<T: Real> Inertia<T> {
    /// No body: zero mass and inertia.
    pub fn zero() -> Self {
        Inertia { mass: T::zero(), first_moment: Vector3::zeros(), rot: Matrix3::zeros() }
    }

    /// The inertia of model constants in `T`.
    pub fn from_f64(i: &Inertia<f64>) -> Self {
        Inertia { mass: T::from_f64(i.mass), first_moment: vector(&i.first_moment), rot: i.rot.map(T::from_f64) }
    }

    /// The body of mass `m`, centre of mass `c` and inertia `I_c` about it.
    pub fn from_com(mass: T, com: Vector3<T>, inertia_com: Matrix3<T>) -> Self {
        let cx = skew(&com);
        Inertia { mass, first_moment: com * mass, rot: inertia_com + cx.transpose() * cx * mass }
    }

    /// The momentum `I v = [Ī ω + h × v; m v − h × ω]`.
    pub fn mul_motion(&self, v: &Motion<T>) -> Force<T> {
        Force {
            ang: self.rot * v.ang + self.first_moment.cross(&v.lin),
            lin: v.lin * self.mass - self.first_moment.cross(&v.ang),
        }
    }

    /// The same body's inertia expressed in the parent frame of `x`:
    /// `h' = R h + m p`, `Ī' = R Ī Rᵀ + m(|p|² 1 − p pᵀ) + 2 (Rh·p) 1 − (Rh pᵀ + p (Rh)ᵀ)`.
    /// Only the upper triangle is computed (the result is symmetric).
    pub fn transformed(&self, x: &Transform<T>) -> Inertia<T> {
        let (r, p, m) = (&x.rot, &x.trans, self.mass);
        let rh = r * self.first_moment;
        let ri = r * self.rot;
        let diag = (p.dot(p) * m) + (rh.dot(p) + rh.dot(p));
        let mut rot = Matrix3::zeros();
        for i in 0..3 {
            for j in i..3 {
                let rir = ri[(i, 0)] * r[(j, 0)] + ri[(i, 1)] * r[(j, 1)] + ri[(i, 2)] * r[(j, 2)];
                let mut e = rir - p[i] * p[j] * m - (rh[i] * p[j] + p[i] * rh[j]);
                if i == j {
                    e += diag;
                }
                rot[(i, j)] = e;
                rot[(j, i)] = e;
            }
        }
        Inertia { mass: m, first_moment: rh + p * m, rot }
    }

    /// The inertia in a frame rotated about coordinate axis `k` by the angle
    /// of sine `s` and cosine `c` (`R` with `Rᵢᵢ = c`, `Rⱼᵢ = s` for `i, j, k`
    /// cyclic): `h' = R h` and `Ī' = R Ī Rᵀ` by the double-angle form
    /// `Ī'ᵢᵢ = Īᵢᵢ − t`, `Ī'ⱼⱼ = Īⱼⱼ + t`, `t = s²(Īᵢᵢ − Īⱼⱼ) + 2cs Īᵢⱼ`,
    /// `Ī'ᵢⱼ = cs(Īᵢᵢ − Īⱼⱼ) + (c² − s²) Īᵢⱼ`, `Ī'ᵢₖ = c Īᵢₖ − s Īⱼₖ`,
    /// `Ī'ⱼₖ = s Īᵢₖ + c Īⱼₖ`: 11 multiplications instead of 18.
    pub fn rotated_about(&self, k: usize, s: T, c: T) -> Inertia<T> {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let (h, r) = (&self.first_moment, &self.rot);
        let (ss, cs, c2) = (s * s, c * s, (c - s) * (c + s));
        let d = r[(i, i)] - r[(j, j)];
        let u = cs * r[(i, j)];
        let t = ss * d + (u + u);
        let mut rot = *r;
        rot[(i, i)] = r[(i, i)] - t;
        rot[(j, j)] = r[(j, j)] + t;
        rot[(i, j)] = cs * d + c2 * r[(i, j)];
        rot[(i, k)] = c * r[(i, k)] - s * r[(j, k)];
        rot[(j, k)] = s * r[(i, k)] + c * r[(j, k)];
        for (a, b) in [(i, j), (i, k), (j, k)] {
            rot[(b, a)] = rot[(a, b)];
        }
        let mut first_moment = *h;
        first_moment[i] = c * h[i] - s * h[j];
        first_moment[j] = s * h[i] + c * h[j];
        Inertia { mass: self.mass, first_moment, rot }
    }

    /// The rate of change of this inertia when its body moves with velocity
    /// `v = [ω; u]` (both in this frame): `İ = v ×* I − I v×`, again of the
    /// inertia's form, with `ṁ = 0`, `ḣ = ω × h + m u`, `Ī̇ = [ω]× Ī − Ī [ω]× + 2 (h·u) 1 − (h uᵀ + u hᵀ)`.
    pub fn rate(&self, v: &Motion<T>) -> Inertia<T> {
        let (w, u, h) = (&v.ang, &v.lin, &self.first_moment);
        let a = skew(w) * self.rot;
        let hu = h.dot(u);
        let mut rot = Matrix3::zeros();
        for i in 0..3 {
            for j in i..3 {
                let mut e = a[(i, j)] + a[(j, i)] - (h[i] * u[j] + u[i] * h[j]);
                if i == j {
                    e += hu + hu;
                }
                rot[(i, j)] = e;
                rot[(j, i)] = e;
            }
        }
        Inertia { mass: T::zero(), first_moment: w.cross(h) + u * self.mass, rot }
    }

    /// The 6×6 matrix `[[Ī, [h]×], [[h]×ᵀ, m 1]]`.
    pub fn to_matrix(&self) -> Matrix6<T> {
        let hx = skew(&self.first_moment);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&Matrix3::from_diagonal_element(self.mass));
        m
    }
}

impl<T: Real> core::ops::Add for Inertia<T> {
    type Output = Inertia<T>;
    fn add(self, o: Inertia<T>) -> Inertia<T> {
        Inertia { mass: self.mass + o.mass, first_moment: self.first_moment + o.first_moment, rot: self.rot + o.rot }
    }
}

impl<T: Real> core::ops::Sub for Inertia<T> {
    type Output = Inertia<T>;
    fn sub(self, o: Inertia<T>) -> Inertia<T> {
        Inertia { mass: self.mass - o.mass, first_moment: self.first_moment - o.first_moment, rot: self.rot - o.rot }
    }
}

impl<T: Real> core::ops::AddAssign for Inertia<T> {
    fn add_assign(&mut self, o: Inertia<T>) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rot += o.rot;
    }
}

impl Inertia<f64> {
    /// `½ I`, exact in binary: algorithms that need `½ I` fold it into the
    /// model's constants.
    pub fn halved(&self) -> Inertia<f64> {
        Inertia { mass: 0.5 * self.mass, first_moment: self.first_moment * 0.5, rot: self.rot * 0.5 }
    }

    /// The centre of mass `c = h / m` (the origin for a massless body).
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// The rotational inertia about the centre of mass, `I_c = Ī − m [c]×ᵀ[c]×`.
    pub fn inertia_com(&self) -> Matrix3<f64> {
        let cx = skew(&self.com());
        self.rot - cx.transpose() * cx * self.mass
    }
}

// The exponential map of SE(3), on twists `V = [ω; v]` (the order of [`Motion`];
// Lynch & Park's): `articulate-runtime`'s `screw` module builds on them.

/// Below this angle the coefficients of [`exp`] and [`log`] come from their
/// Taylor series (the closed forms cancel: `θ − sin θ` loses `6ε/θ²` relative).
const SERIES_BELOW: f64 = 0.02;

/// `e^[V]` for the twist `V = S θ` (not necessarily unit): with `θ = |ω|`,
/// `R = 1 + A [ω] + B [ω]²`, `p = (1 + B [ω] + C [ω]²) v`, `A = sin θ / θ`,
/// `B = (1 − cos θ) / θ²`, `C = (θ − sin θ) / θ³`; exact at `θ = 0` (`(1, v)`).
pub fn exp<T: Real + nalgebra::RealField>(v: &Vector6<T>) -> Transform<T> {
    let (w, u) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
    let theta = w.norm();
    let t2 = theta * theta;
    let (a, b, c) = if theta < nalgebra::convert(SERIES_BELOW) {
        let k = |x: f64| -> T { nalgebra::convert(x) };
        (
            T::one() - t2 * (k(1.0 / 6.0) - t2 * (k(1.0 / 120.0) - t2 * k(1.0 / 5040.0))),
            k(0.5) - t2 * (k(1.0 / 24.0) - t2 * (k(1.0 / 720.0) - t2 * k(1.0 / 40320.0))),
            k(1.0 / 6.0) - t2 * (k(1.0 / 120.0) - t2 * (k(1.0 / 5040.0) - t2 * k(1.0 / 362880.0))),
        )
    } else {
        let (s, co) = Real::sin_cos(theta);
        (s / theta, (T::one() - co) / t2, (theta - s) / (t2 * theta))
    };
    let wx = skew(&w);
    let wx2 = wx * wx;
    let rot = Matrix3::identity() + wx * a + wx2 * b;
    let trans = (Matrix3::identity() + wx * b + wx2 * c) * u;
    Transform::new(rot, trans)
}

/// `log T`: the twist `V = S θ` with `e^[V] = T` and `θ ∈ [0, π]`:
/// `ω θ = log R` (through the quaternion, exact at 0 and π), `v θ = (1 − [ω]/2 + D [ω]²) p`,
/// `D = (1 − (θ/2) cot(θ/2)) / θ²` (`1/12` at 0, `1/π²` at π).
pub fn log<T: Real + nalgebra::RealField>(x: &Transform<T>) -> Vector6<T> {
    let w = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(x.rot))
        .scaled_axis();
    let theta = w.norm();
    let d = if theta < nalgebra::convert(SERIES_BELOW) {
        let t2 = theta * theta;
        let k = |x: f64| -> T { nalgebra::convert(x) };
        k(1.0 / 12.0) + t2 * (k(1.0 / 720.0) + t2 * k(1.0 / 30240.0))
    } else {
        let half = theta * nalgebra::convert(0.5);
        (T::one() - half * half.cos() / half.sin()) / (theta * theta)
    };
    let wx = skew(&w);
    let v = (Matrix3::identity() - wx * nalgebra::convert::<f64, T>(0.5) + wx * wx * d) * x.trans;
    Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_transform() -> Transform<f64> {
        Transform::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -1.1, 2.0])
    }

    #[test]
    fn the_rate_of_an_inertia_is_v_cross_star_i_minus_i_v_cross() {
        let inertia = Inertia::from_com(
            2.5,
            Vector3::new(0.1, -0.3, 0.2),
            Matrix3::new(0.4, 0.05, -0.02, 0.05, 0.3, 0.01, -0.02, 0.01, 0.2),
        );
        let v = Motion { ang: Vector3::new(0.3, -0.7, 1.1), lin: Vector3::new(-0.4, 0.2, 0.9) };
        let (w, u) = (skew(&v.ang), skew(&v.lin));
        let mut cross = Matrix6::zeros();
        cross.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        cross.fixed_view_mut::<3, 3>(3, 0).copy_from(&u);
        cross.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        let i = inertia.to_matrix();
        // v ×* = −(v ×)ᵀ
        let expected = -cross.transpose() * i - i * cross;
        assert!((inertia.rate(&v).to_matrix() - expected).amax() < 1e-15);
    }

    #[test]
    fn axis_rotation_matches_nalgebra() {
        let k = Vector3::new(1.0, -2.0, 0.5).normalize();
        let r = axis_rotation(&k, 0.7f64.sin(), 0.7f64.cos());
        let expected = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(k), 0.7);
        assert!((r - expected.matrix()).norm() < 1e-15);
    }

    #[test]
    fn motion_and_force_transforms_are_consistent() {
        let x = sample_transform();
        let v = Motion { ang: Vector3::new(0.1, 0.2, -0.3), lin: Vector3::new(1.0, -0.5, 0.25) };
        let f = Force { ang: Vector3::new(-0.7, 0.2, 0.9), lin: Vector3::new(0.3, 0.1, -0.4) };
        // power is frame independent
        assert!((x.act_motion(&v).dot(&x.act_force(&f)) - v.dot(&f)).abs() < 1e-14);
        assert!((x.inv_act_motion(&x.act_motion(&v)).to_vector() - v.to_vector()).norm() < 1e-14);
        assert!((x.inv_act_force(&x.act_force(&f)).to_vector() - f.to_vector()).norm() < 1e-14);
        let xf = x.force_matrix();
        assert!((xf * f.to_vector() - x.act_force(&f).to_vector()).norm() < 1e-14);
        assert!((xf.transpose() * x.act_motion(&v).to_vector() - v.to_vector()).norm() < 1e-14);
    }

    #[test]
    fn rotation_about_a_coordinate_axis_matches_the_general_transform() {
        let i = Inertia::from_com(
            1.7,
            Vector3::new(0.2, -0.1, 0.4),
            Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.25),
        );
        for k in 0..3 {
            for (sign, angle) in [(1.0, 0.7), (-1.0, 2.9), (1.0, -1.3)] {
                let axis = Vector3::ith(k, sign);
                let x = Transform::new(axis_rotation(&axis, f64::sin(angle), f64::cos(angle)), Vector3::zeros());
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                let rotated = i.rotated_about(k, x.rot[(b, a)], x.rot[(a, a)]);
                assert!((rotated.to_matrix() - i.transformed(&x).to_matrix()).norm() < 1e-15, "axis {k}");
            }
        }
    }

    #[test]
    fn inertia_transform_matches_matrix_form() {
        let x = sample_transform();
        let i = Inertia::from_com(
            2.5,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.25),
        );
        let xf = x.force_matrix();
        let expected = xf * i.to_matrix() * xf.transpose();
        assert!((i.transformed(&x).to_matrix() - expected).norm() < 1e-13);
        let v = Motion { ang: Vector3::new(0.1, 0.2, -0.3), lin: Vector3::new(1.0, -0.5, 0.25) };
        assert!((i.mul_motion(&v).to_vector() - i.to_matrix() * v.to_vector()).norm() < 1e-14);
        assert!((i.com() - Vector3::new(0.1, -0.2, 0.3)).norm() < 1e-15);
    }
}
