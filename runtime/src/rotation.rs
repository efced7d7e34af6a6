//! Orientation representations on nalgebra's `Rotation3`, `UnitQuaternion` and
//! `Isometry3`: Euler angles (ZYZ and ZYX) both ways with their gimbal locks,
//! the SO(3) log map, the Euler-rate matrix `T(φ)` and the analytical Jacobian.
//!
//! Euler angles `φ = (φ₁, φ₂, φ₃)` are listed in the order of the sequence's
//! axes, rotations about the moving (intrinsic) axes:
//! ZYZ `R = Rz(φ) Ry(θ) Rz(ψ)`, ZYX (yaw, pitch, roll) `R = Rz(α) Ry(β) Rx(γ)`
//! (nalgebra's `Rotation3::from_euler_angles(γ, β, α)`).
//!
//! Why not nalgebra's `euler_angles`/`euler_angles_ordered` and
//! `Rotation3::scaled_axis`: they lose accuracy near the singular cases. The
//! middle Euler angle comes from `asin`/`acos` (1e-9 from the lock, `R` comes
//! back with an error of 1e-9) and `euler_angles_ordered` locks within 1e-6;
//! `Rotation3`'s angle is an `acos` of the trace (`scaled_axis` is 0 for
//! `θ = 1e-8`, and off by 0.6 in `R` at `θ = π`). The functions here reproduce
//! `R` to rounding everywhere; the tests show both.

use nalgebra::{Matrix3, RealField, Rotation3, SMatrix, UnitQuaternion, Vector3};

/// `x` wrapped into `(−π, π]`: `x − 2π ⌈(x − π) / 2π⌉`.
///
/// ```
/// use articulate_runtime::rotation::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
pub fn wrap_angle<T: RealField + Copy>(x: T) -> T {
    if x > -T::pi() && x <= T::pi() {
        return x;
    }
    let turns = ((x - T::pi()) / T::two_pi()).ceil();
    x - T::two_pi() * turns
}

/// The SO(3) log map `ω = θ k` with `θ ∈ [0, π]`, `R = exp([ω]×)`.
///
/// Through the unit quaternion `(cos θ/2, sin θ/2 k)`, where `θ = 2 atan2(|v|, |w|)`
/// stays accurate at `θ ≈ 0` (then `ω ≈ vee(R − Rᵀ)/2`) and at `θ ≈ π` (where
/// `k` and `−k` give the same rotation: either may be returned). The inverse is
/// nalgebra's `Rotation3::new(ω)`.
///
/// ```
/// use articulate_runtime::rotation::log_map;
/// use nalgebra::{Rotation3, Vector3};
/// let w = Vector3::new(0.0, 0.0, std::f64::consts::PI); // half a turn about z
/// assert!((log_map(&Rotation3::new(w)).abs() - w).norm() < 1e-15);
/// ```
pub fn log_map<T: RealField + Copy>(r: &Rotation3<T>) -> Vector3<T> {
    UnitQuaternion::from_rotation_matrix(r).scaled_axis()
}

/// Axis and angle `(k, θ)`, `θ ∈ (0, π]`, of `R = exp(θ [k]×)`; `None` for the identity
/// (every axis fits). Accurate at `θ ≈ π`, unlike `Rotation3::axis_angle` (see [`log_map`]).
///
/// ```
/// use articulate_runtime::rotation::axis_angle;
/// use nalgebra::{Rotation3, Vector3};
/// let (k, theta) = axis_angle(&Rotation3::from_euler_angles(0.0f64, 0.0, -0.5)).unwrap();
/// assert!((k.into_inner() + Vector3::z()).norm() < 1e-15 && (theta - 0.5).abs() < 1e-15);
/// assert!(axis_angle(&Rotation3::<f64>::identity()).is_none());
/// ```
pub fn axis_angle<T: RealField + Copy>(r: &Rotation3<T>) -> Option<(nalgebra::Unit<Vector3<T>>, T)> {
    UnitQuaternion::from_rotation_matrix(r).axis_angle()
}

/// An Euler-angle sequence about the moving axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EulerSequence {
    /// `R = Rz(φ) Ry(θ) Rz(ψ)`, `θ ∈ [0, π]`; gimbal lock at `θ = 0` and `θ = π`.
    Zyz,
    /// Yaw, pitch, roll: `R = Rz(α) Ry(β) Rx(γ)`, `β ∈ [−π/2, π/2]`; gimbal lock at `β = ±π/2`.
    Zyx,
}

/// Euler angles extracted from a rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerAngles<T> {
    /// `(φ₁, φ₂, φ₃)` in the order of the sequence; `φ₁, φ₃ ∈ (−π, π]`.
    pub angles: Vector3<T>,
    /// The first and last axes coincide (to rounding): only `φ₁ ± φ₃` is defined,
    /// and `φ₁ = 0` was chosen. Set when `|sin θ|` (ZYZ) or `|cos β|` (ZYX) is at
    /// most [`gimbal_lock_tolerance`].
    pub gimbal_lock: bool,
}

/// The gimbal-lock threshold of [`EulerSequence::angles`]: `16 ε` (3.6e-15 for `f64`).
/// Choosing `φ₁ = 0` costs at most `π` times this in `R`; above it the angles are
/// regular and reproduce `R` to rounding, though near the lock `φ₁` and `φ₃`
/// separately carry errors of about `ε / |sin θ|`.
///
/// ```
/// assert_eq!(articulate_runtime::rotation::gimbal_lock_tolerance::<f64>(), 16.0 * f64::EPSILON);
/// ```
pub fn gimbal_lock_tolerance<T: RealField + Copy>() -> T {
    T::default_epsilon() * nalgebra::convert(16.0)
}

/// The threshold of [`EulerSequence::analytical_jacobian`]: `|det T(φ)| < √ε`
/// (1.5e-8 for `f64`), where the entries of `T⁻¹` pass `1/√ε`.
///
/// ```
/// assert_eq!(articulate_runtime::rotation::representation_tolerance::<f64>(), f64::EPSILON.sqrt());
/// ```
pub fn representation_tolerance<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

/// The Euler angles are at a representation singularity: `det T(φ) ≈ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepresentationSingular<T> {
    /// `det T(φ)`: `−sin θ` (ZYZ) or `−cos β` (ZYX).
    pub det: T,
}

impl<T: core::fmt::Display> core::fmt::Display for RepresentationSingular<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "Euler angles at a representation singularity: det T(φ) = {}", self.det)
    }
}

#[cfg(feature = "std")]
impl<T: core::fmt::Debug + core::fmt::Display> std::error::Error for RepresentationSingular<T> {}

impl EulerSequence {
    /// The rotation of the angles `φ`: `Rz(φ₁) Ry(φ₂) Rz(φ₃)` or `Rz(φ₁) Ry(φ₂) Rx(φ₃)`.
    ///
    /// ```
    /// use articulate_runtime::rotation::EulerSequence;
    /// use nalgebra::{Rotation3, Vector3};
    /// let r = EulerSequence::Zyx.rotation(&Vector3::new(0.3, -0.2, 0.1));
    /// assert!((r.matrix() - Rotation3::from_euler_angles(0.1, -0.2, 0.3).matrix()).norm() < 1e-15);
    /// ```
    pub fn rotation<T: RealField + Copy>(self, angles: &Vector3<T>) -> Rotation3<T> {
        let about = |axis, a| Rotation3::from_axis_angle(&axis, a);
        let last = match self {
            EulerSequence::Zyz => Vector3::z_axis(),
            EulerSequence::Zyx => Vector3::x_axis(),
        };
        about(Vector3::z_axis(), angles.x) * about(Vector3::y_axis(), angles.y) * about(last, angles.z)
    }

    /// The angles of `R`, the inverse of [`EulerSequence::rotation`].
    ///
    /// The middle angle is an `atan2` of the rotation's third row or column (accurate
    /// at the lock, where `asin`/`acos` are not); `φ₁` from the other entries of that
    /// row or column; `φ₃` from the combination `φ₁ ± φ₃` that is well conditioned on
    /// that side of the lock, so `R` is reproduced to rounding right up to it. At the
    /// lock ([`EulerAngles::gimbal_lock`]) `φ₁ = 0` and `φ₃` carries the whole turn
    /// about the coinciding axes.
    ///
    /// ```
    /// use articulate_runtime::rotation::EulerSequence;
    /// use nalgebra::Vector3;
    /// let zyz = EulerSequence::Zyz;
    /// let e = zyz.angles(&zyz.rotation(&Vector3::new(0.4, 0.0, 0.3)));
    /// assert!(e.gimbal_lock);
    /// assert!((e.angles - Vector3::new(0.0, 0.0, 0.7)).norm() < 1e-15);
    /// ```
    pub fn angles<T: RealField + Copy>(self, r: &Rotation3<T>) -> EulerAngles<T> {
        let m = r.matrix();
        let e = |i: usize, j: usize| m[(i - 1, j - 1)];
        let tol = gimbal_lock_tolerance::<T>();
        match self {
            EulerSequence::Zyz => {
                // (1 + cos θ) sin(φ + ψ), (1 + cos θ) cos(φ + ψ); (1 − cos θ) sin(φ − ψ), (1 − cos θ) cos(φ − ψ)
                let sin_theta = (e(1, 3) * e(1, 3) + e(2, 3) * e(2, 3)).sqrt();
                let theta = sin_theta.atan2(e(3, 3));
                let near_zero = e(3, 3) >= T::zero();
                let gimbal_lock = sin_theta <= tol;
                let phi = if gimbal_lock { T::zero() } else { wrap_angle(e(2, 3).atan2(e(1, 3))) }; // atan2(−0, x < 0) = −π
                let psi = if near_zero {
                    (e(2, 1) - e(1, 2)).atan2(e(1, 1) + e(2, 2)) - phi // φ + ψ
                } else {
                    phi - (-(e(2, 1) + e(1, 2))).atan2(e(2, 2) - e(1, 1)) // φ − ψ
                };
                EulerAngles { angles: Vector3::new(phi, theta, wrap_angle(psi)), gimbal_lock }
            }
            EulerSequence::Zyx => {
                // (1 + sin β) sin(γ − α), (1 + sin β) cos(γ − α); (1 − sin β) sin(α + γ), (1 − sin β) cos(α + γ)
                let cos_beta = (e(1, 1) * e(1, 1) + e(2, 1) * e(2, 1)).sqrt();
                let beta = (-e(3, 1)).atan2(cos_beta);
                let pitch_up = e(3, 1) <= T::zero();
                let gimbal_lock = cos_beta <= tol;
                let alpha = if gimbal_lock { T::zero() } else { wrap_angle(e(2, 1).atan2(e(1, 1))) };
                let gamma = if pitch_up {
                    alpha + (e(1, 2) - e(2, 3)).atan2(e(2, 2) + e(1, 3)) // γ − α
                } else {
                    (-(e(1, 2) + e(2, 3))).atan2(e(2, 2) - e(1, 3)) - alpha // α + γ
                };
                EulerAngles { angles: Vector3::new(alpha, beta, wrap_angle(gamma)), gimbal_lock }
            }
        }
    }

    /// The Euler-rate matrix `T(φ)` with `ω = T(φ) φ̇` (angular velocity in the base frame):
    /// ZYZ `[[0, −sφ, cφ sθ], [0, cφ, sφ sθ], [1, 0, cθ]]` (`det = −sin θ`),
    /// ZYX `[[0, −sα, cα cβ], [0, cα, sα cβ], [1, 0, −sβ]]` (`det = −cos β`).
    ///
    /// ```
    /// use articulate_runtime::rotation::EulerSequence;
    /// use nalgebra::Vector3;
    /// let t = EulerSequence::Zyx.rate_matrix(&Vector3::new(0.0, 0.0, 0.0));
    /// assert_eq!(t * Vector3::new(0.0, 0.0, 1.0), Vector3::x()); // a roll rate turns about x
    /// ```
    pub fn rate_matrix<T: RealField + Copy>(self, angles: &Vector3<T>) -> Matrix3<T> {
        let (s1, c1) = angles.x.sin_cos();
        let (s2, c2) = angles.y.sin_cos();
        let (o, l) = (T::zero(), T::one());
        match self {
            EulerSequence::Zyz => Matrix3::new(o, -s1, c1 * s2, o, c1, s1 * s2, l, o, c2),
            EulerSequence::Zyx => Matrix3::new(o, -s1, c1 * c2, o, c1, s1 * c2, l, o, -s2),
        }
    }

    /// The analytical Jacobian `J_a = diag(I, T(φ)⁻¹) J_g`, with `[ṗ; φ̇] = J_a q̇`, from the
    /// geometric Jacobian `J_g` (rows: linear then angular velocity) and the tip's angles `φ`.
    /// `Err` when `|det T(φ)| <` [`representation_tolerance`] (the gimbal lock of the sequence).
    ///
    /// ```
    /// use articulate_runtime::rotation::EulerSequence;
    /// use nalgebra::{SMatrix, Vector3};
    /// let jg = SMatrix::<f64, 6, 1>::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0); // spins about z
    /// let ja = EulerSequence::Zyz.analytical_jacobian(&Vector3::new(0.2, 0.5, 0.1), &jg).unwrap();
    /// assert!((ja[3] - 1.0).abs() < 1e-15 && ja[4].abs() < 1e-15 && ja[5].abs() < 1e-15); // φ̇ = ω_z
    /// assert!(EulerSequence::Zyz.analytical_jacobian(&Vector3::new(0.2, 0.0, 0.1), &jg).is_err());
    /// ```
    pub fn analytical_jacobian<T: RealField + Copy, const N: usize>(
        self,
        angles: &Vector3<T>,
        geometric: &SMatrix<T, 6, N>,
    ) -> Result<SMatrix<T, 6, N>, RepresentationSingular<T>> {
        let t = self.rate_matrix(angles);
        let det = t.determinant();
        let t_inv = match t.try_inverse() {
            Some(t_inv) if det.abs() >= representation_tolerance::<T>() => t_inv,
            _ => return Err(RepresentationSingular { det }),
        };
        let mut ja = *geometric;
        let angular = t_inv * geometric.fixed_rows::<3>(3);
        ja.fixed_rows_mut::<3>(3).copy_from(&angular);
        Ok(ja)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};
    use nalgebra::Unit;
    use proptest::prelude::RngExt;
    use proptest::test_runner::{RngAlgorithm, TestRng};

    const SEQUENCES: [EulerSequence; 2] = [EulerSequence::Zyz, EulerSequence::Zyx];

    fn rng() -> TestRng {
        TestRng::from_seed(RngAlgorithm::ChaCha, &[42; 32])
    }

    fn random_rotation(rng: &mut TestRng) -> Rotation3<f64> {
        let axis = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        Rotation3::from_axis_angle(&Unit::new_normalize(axis), rng.random_range(0.0..PI))
    }

    /// The middle angle at the sequence's lock: `θ = 0, π` (ZYZ) or `β = ±π/2` (ZYX).
    fn locks(sequence: EulerSequence) -> [f64; 2] {
        match sequence {
            EulerSequence::Zyz => [0.0, PI],
            EulerSequence::Zyx => [FRAC_PI_2, -FRAC_PI_2],
        }
    }

    fn distance(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
        (a.matrix() - b.matrix()).norm()
    }

    fn assert_round_trip(sequence: EulerSequence, r: &Rotation3<f64>) -> EulerAngles<f64> {
        let e = sequence.angles(r);
        let back = sequence.rotation(&e.angles);
        assert!(distance(&back, r) < 1e-14, "{sequence:?} {:?}: error {}", e, distance(&back, r));
        assert!(e.angles.iter().all(|a| a.abs() <= PI));
        e
    }

    #[test]
    fn wrap_angle_lands_in_the_half_open_interval() {
        for (x, expected) in
            [(PI, PI), (-PI, PI), (3.0 * PI, PI), (0.5, 0.5), (-7.0, -7.0 + 2.0 * PI), (7.0, 7.0 - 2.0 * PI)]
        {
            assert!((wrap_angle(x) - expected).abs() < 1e-14, "{x} -> {}", wrap_angle(x));
        }
    }

    #[test]
    fn euler_angles_round_trip_on_random_rotations() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            for _ in 0..1000 {
                let r = random_rotation(&mut rng);
                assert!(!assert_round_trip(sequence, &r).gimbal_lock);
            }
        }
    }

    #[test]
    fn euler_angles_round_trip_on_half_turns_and_the_identity() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            for _ in 0..200 {
                let k = Unit::new_normalize(random_rotation(&mut rng).scaled_axis());
                assert_round_trip(sequence, &Rotation3::from_axis_angle(&k, PI));
            }
            for k in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
                assert_round_trip(sequence, &Rotation3::from_axis_angle(&k, PI));
            }
            let identity = assert_round_trip(sequence, &Rotation3::identity());
            assert_eq!(identity.gimbal_lock, sequence == EulerSequence::Zyz, "θ = 0 is ZYZ's lock");
        }
    }

    #[test]
    fn regular_angles_are_recovered() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            let [lo, hi] = match sequence {
                EulerSequence::Zyz => [0.01, PI - 0.01],
                EulerSequence::Zyx => [-FRAC_PI_2 + 0.01, FRAC_PI_2 - 0.01],
            };
            for _ in 0..500 {
                let angles =
                    Vector3::new(rng.random_range(-3.1..3.1), rng.random_range(lo..hi), rng.random_range(-3.1..3.1));
                let e = sequence.angles(&sequence.rotation(&angles));
                assert!((e.angles - angles).norm() < 1e-12, "{sequence:?}: {angles} -> {}", e.angles);
            }
        }
    }

    #[test]
    fn gimbal_lock_sets_the_flag_and_the_first_angle_to_zero() {
        for sequence in SEQUENCES {
            for middle in locks(sequence) {
                for (first, last) in [(0.3, -1.2), (2.9, 2.9), (-3.0, 0.0)] {
                    let r = sequence.rotation(&Vector3::new(first, middle, last));
                    let e = assert_round_trip(sequence, &r);
                    assert!(e.gimbal_lock, "{sequence:?} at {middle}");
                    assert_eq!(e.angles.x, 0.0);
                    assert!((e.angles.y - middle).abs() < 1e-15);
                }
            }
        }
    }

    #[test]
    fn angles_within_1e_12_of_the_lock_reproduce_the_rotation() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            for lock in locks(sequence) {
                for offset in [1e-12, -1e-12, 1e-14, 1e-9] {
                    let angles = Vector3::new(rng.random_range(-3.1..3.1), lock + offset, rng.random_range(-3.1..3.1));
                    let e = assert_round_trip(sequence, &sequence.rotation(&angles));
                    assert!(!e.gimbal_lock, "{sequence:?} at {} is regular", lock + offset);
                }
            }
        }
    }

    #[test]
    fn nalgebra_euler_angles_lose_accuracy_next_to_the_lock() {
        // What the module docs claim: nalgebra's RPY extraction 1e-9 from pitch = π/2
        // reproduces R to about 1e-9 only (its pitch comes from asin).
        let r = Rotation3::from_euler_angles(0.7, FRAC_PI_2 - 1e-9, -1.1);
        let (roll, pitch, yaw) = r.euler_angles();
        let lost = distance(&Rotation3::from_euler_angles(roll, pitch, yaw), &r);
        assert!((1e-10..1e-8).contains(&lost), "{lost:e}");
        assert_round_trip(EulerSequence::Zyx, &r);
    }

    #[test]
    fn log_map_is_accurate_at_zero_and_pi() {
        let mut rng = rng();
        for _ in 0..200 {
            let k = Unit::new_normalize(random_rotation(&mut rng).scaled_axis());
            for theta in [0.0, 1e-12, 1e-8, 0.3, PI - 1e-8, PI - 1e-12, PI] {
                let r = Rotation3::from_axis_angle(&k, theta);
                let w = log_map(&r);
                assert!(distance(&Rotation3::new(w), &r) < 1e-14, "θ = {theta}");
                assert!((w.norm() - theta).abs() < 1e-14, "θ = {theta}: |ω| = {}", w.norm());
                if theta > 0.0 {
                    let (axis, angle) = axis_angle(&r).unwrap();
                    assert!(distance(&Rotation3::from_axis_angle(&axis, angle), &r) < 1e-14);
                }
            }
        }
        assert_eq!(log_map(&Rotation3::<f64>::identity()), Vector3::zeros());
    }

    #[test]
    fn nalgebra_rotation_scaled_axis_is_inaccurate_at_zero_and_pi() {
        // Why log_map goes through the quaternion: Rotation3's angle is an acos of the trace.
        let k = Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5));
        for theta in [1e-8, PI - 1e-12, PI] {
            let r = Rotation3::from_axis_angle(&k, theta);
            // off by 0.6 in R at θ = π
            let off = distance(&Rotation3::new(r.scaled_axis()), &r);
            assert!(off > if theta == PI { 0.5 } else { 1e-9 }, "θ = {theta}: {off:e}");
            assert!(distance(&Rotation3::new(log_map(&r)), &r) < 1e-15, "θ = {theta}");
        }
    }

    /// `ω ≈ log(R(φ + h φ̇) R(φ − h φ̇)ᵀ) / 2h`.
    fn finite_difference_rate(sequence: EulerSequence, angles: &Vector3<f64>, rates: &Vector3<f64>) -> Vector3<f64> {
        let h = 1e-6;
        let ahead = sequence.rotation(&(angles + rates * h));
        let behind = sequence.rotation(&(angles - rates * h));
        log_map(&(ahead * behind.inverse())) / (2.0 * h)
    }

    #[test]
    fn rate_matrix_matches_finite_differences() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            for _ in 0..200 {
                let angles =
                    Vector3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
                let rates: Vector3<f64> =
                    Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                let omega = sequence.rate_matrix(&angles) * rates;
                let fd = finite_difference_rate(sequence, &angles, &rates);
                assert!((omega - fd).norm() < 1e-8, "{sequence:?}: {omega} vs {fd}");
            }
        }
    }

    #[test]
    fn analytical_jacobian_maps_joint_rates_to_euler_rates() {
        let mut rng = rng();
        for sequence in SEQUENCES {
            let angles = Vector3::new(0.4, 1.1, -0.7);
            let jg = SMatrix::<f64, 6, 4>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let ja = sequence.analytical_jacobian(&angles, &jg).unwrap();
            let qd = nalgebra::Vector4::new(0.3, -0.1, 0.8, 0.2);
            let v = ja * qd;
            let omega = sequence.rate_matrix(&angles) * v.fixed_rows::<3>(3);
            assert!((omega - (jg * qd).fixed_rows::<3>(3)).norm() < 1e-14);
            assert_eq!(v.fixed_rows::<3>(0), (jg * qd).fixed_rows::<3>(0));
        }
    }

    #[test]
    fn analytical_jacobian_fails_at_the_representation_singularity() {
        let jg = SMatrix::<f64, 6, 2>::from_element(1.0);
        for sequence in SEQUENCES {
            for lock in locks(sequence) {
                for offset in [0.0, 1e-10] {
                    let err = sequence.analytical_jacobian(&Vector3::new(0.3, lock + offset, 0.2), &jg).unwrap_err();
                    assert!(err.det.abs() < 1e-9);
                    assert!(err.to_string().contains("representation singularity"));
                }
                assert!(sequence.analytical_jacobian(&Vector3::new(0.3, lock + 1e-6, 0.2), &jg).is_ok());
            }
        }
    }

    #[test]
    fn works_in_f32() {
        let r = EulerSequence::Zyz.rotation(&Vector3::new(0.3f32, 1.2, -0.4));
        let e = EulerSequence::Zyz.angles(&r);
        assert!((e.angles - Vector3::new(0.3, 1.2, -0.4)).norm() < 1e-5);
        assert!(log_map(&r).norm() > 0.0);
    }
}
