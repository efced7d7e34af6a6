//! The min-norm CLF controller (Freeman and Kokotović, 1996).

use nalgebra::{RealField, SVector};

/// `argmin ‖u‖² s.t. L_f V + L_g V u + γ V ≤ 0`:
///
/// ```text
/// u = −max(0, L_f V + γ V) / ‖L_g V‖² · L_g Vᵀ
/// ```
///
/// `None` where `L_g V = 0` and `L_f V + γ V > 0`: no input makes `V̇ ≤ −γ V`
/// there (`V` is not a CLF at that state for this `γ`).
pub fn min_norm<T: RealField + Copy, const U: usize>(
    v: T,
    lf_v: T,
    lg_v: &SVector<T, U>,
    gamma: T,
) -> Option<SVector<T, U>> {
    let excess = lf_v + gamma * v;
    if excess <= T::zero() {
        return Some(SVector::zeros());
    }
    let b2 = lg_v.norm_squared();
    (b2 > T::zero()).then(|| lg_v * (-excess / b2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn the_min_norm_input_meets_the_decay_rate_with_equality() {
        let (v, lf_v, lg_v, gamma) = (2.0_f64, 1.0, Vector2::new(0.5, -1.0), 0.5);
        let u = min_norm(v, lf_v, &lg_v, gamma).unwrap();
        assert!((lf_v + lg_v.dot(&u) + gamma * v).abs() < 1e-12);
        // any other input meeting the constraint is longer: u is parallel to L_g V
        assert!((u.normalize() + lg_v.normalize()).norm() < 1e-12);
        assert_eq!(min_norm(2.0, -3.0, &lg_v, 0.5), Some(Vector2::zeros()));
        assert_eq!(min_norm(2.0, 1.0, &Vector2::zeros(), 0.5), None);
    }
}
