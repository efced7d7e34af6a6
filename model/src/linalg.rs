//! Column-major kernels shared by the engine and the generated code (no `std`).

use crate::Real;

/// `out = −M⁻¹ B` for `M⁻¹` of `n × n` and `B` of `n × k`, all column-major:
/// column `j` of `out` is `−Σₖ (M⁻¹)ₖ Bₖⱼ`, columns of `M⁻¹` added in turn
/// (contiguous: the inner loop vectorises), skipping `Bₖⱼ = 0` (forward
/// dynamics' derivatives from RNEA's: `∂τ/∂q` vanishes for the joints on
/// other branches of a tree, about half of a humanoid's entries). Bit for
/// bit the dense product's sums, but for the signs of zeros.
pub fn negated_product<T: Real>(n: usize, minv: &[T], b: &[T], out: &mut [T]) {
    assert!(minv.len() == n * n && b.len() == out.len() && b.len().is_multiple_of(n.max(1)), "sizes of −M⁻¹ B");
    out.fill(T::zero());
    for (b_j, out_j) in b.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        for (&b_kj, minv_k) in b_j.iter().zip(minv.chunks_exact(n)) {
            if b_kj == T::zero() {
                continue;
            }
            for (o, &m) in out_j.iter_mut().zip(minv_k) {
                *o -= m * b_kj;
            }
        }
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn negated_product_is_the_dense_product_negated() {
        let minv = DMatrix::from_fn(5, 5, |i, j| ((i * 5 + j) as f64 * 0.7).sin());
        // zeros on other branches, and a column of zeros
        let b =
            DMatrix::from_fn(
                5,
                3,
                |i, j| if (i + j) % 3 == 0 || j == 2 { 0.0 } else { (i as f64 - j as f64) * 0.3 + 0.1 },
            );
        let mut out = DMatrix::from_element(5, 3, f64::NAN);
        negated_product(5, minv.as_slice(), b.as_slice(), out.as_mut_slice());
        assert!((&out + &minv * &b).amax() < 1e-15, "{out} vs {}", -(&minv * &b));
        assert!(out.column(2).iter().all(|x| *x == 0.0));
    }
}
