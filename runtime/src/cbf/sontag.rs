//! Sontag's universal formula (Sontag, "A universal construction of
//! Artstein's theorem on nonlinear stabilization", 1989).

use nalgebra::{RealField, SVector};

/// `u = −(L_f V + √((L_f V)² + ‖L_g V‖⁴)) / ‖L_g V‖² · L_g Vᵀ`, and `u = 0` where `L_g V = 0`.
///
/// Then `V̇ = L_f V + L_g V u = −√((L_f V)² + ‖L_g V‖⁴) < 0` wherever `L_g V ≠ 0`;
/// where `L_g V = 0` the CLF property requires `L_f V < 0`. The feedback is
/// smooth away from `L_g V = 0`.
pub fn sontag<T: RealField + Copy, const U: usize>(lf_v: T, lg_v: &SVector<T, U>) -> SVector<T, U> {
    let b2 = lg_v.norm_squared();
    if b2 <= T::zero() {
        return SVector::zeros();
    }
    lg_v * (-(lf_v + (lf_v * lf_v + b2 * b2).sqrt()) / b2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn sontag_makes_v_decrease_where_lg_v_is_not_zero() {
        for (lf_v, lg_v) in
            [(3.0_f64, Vector2::new(0.1, -0.2)), (-2.0, Vector2::new(1.0, 0.0)), (0.0, Vector2::new(-0.5, 2.0))]
        {
            let u = sontag(lf_v, &lg_v);
            let v_dot = lf_v + lg_v.dot(&u);
            assert!(v_dot < 0.0, "V̇ = {v_dot} at L_f V = {lf_v}, L_g V = {lg_v}");
            assert!((v_dot + (lf_v * lf_v + lg_v.norm_squared().powi(2)).sqrt()).abs() < 1e-12);
        }
        assert_eq!(sontag(-1.0, &Vector2::zeros()), Vector2::zeros());
    }
}
