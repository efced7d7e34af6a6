//! Column-major kernels shared by the engine and the generated code (no `std`).

use crate::Real;

/// `out = −M⁻¹ B` for `M⁻¹` of `n × n` and `B` of `n × k`, all column-major:
/// column `j` of `out` is `−Σₖ (M⁻¹)ₖ Bₖⱼ`, the columns of `M⁻¹` added in
/// turn, skipping `Bₖⱼ = 0` (forward dynamics' derivatives from RNEA's:
/// `∂τ/∂q` vanishes for the joints on other branches of a tree, about half of
/// a humanoid's entries). The rows go in blocks of 32, 16 and 4 (eight, four
/// and one AVX register of `f64`; the last block of four overlaps the rows
/// before it, recomputed equal; below four rows, one by one), each block's
/// sums held in registers over the whole of `k`: the humanoid's products 2.0 µs each, natively, against
/// 4.1 when every step loaded and stored `out`. Bit for
/// bit the dense product's sums, but for the signs of zeros.
pub fn negated_product<T: Real>(n: usize, minv: &[T], b: &[T], out: &mut [T]) {
    assert!(minv.len() == n * n && b.len() == out.len() && b.len().is_multiple_of(n.max(1)), "sizes of −M⁻¹ B");
    for (b_j, out_j) in b.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        let mut start = 0;
        while start + 32 <= n {
            block::<T, 32>(n, minv, b_j, start, out_j);
            start += 32;
        }
        if start + 16 <= n {
            block::<T, 16>(n, minv, b_j, start, out_j);
            start += 16;
        }
        while start < n {
            if n < 4 {
                block::<T, 1>(n, minv, b_j, start, out_j);
                start += 1;
            } else {
                // the last block of four ends at row n (rows recomputed equal)
                let first = start.min(n - 4);
                block::<T, 4>(n, minv, b_j, first, out_j);
                start = first + 4;
            }
        }
    }
}

/// Rows `start .. start + B` of [`negated_product`]'s column `b_j`.
#[inline(always)]
fn block<T: Real, const B: usize>(n: usize, minv: &[T], b_j: &[T], start: usize, out_j: &mut [T]) {
    let mut sum = [T::zero(); B];
    for (&b_kj, minv_k) in b_j.iter().zip(minv.chunks_exact(n)) {
        if b_kj == T::zero() {
            continue;
        }
        let m: &[T; B] = minv_k[start..start + B].try_into().expect("a block of rows");
        for (s, &m) in sum.iter_mut().zip(m) {
            *s -= m * b_kj;
        }
    }
    out_j[start..start + B].copy_from_slice(&sum);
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

    /// Every row block and tail (blocks of 32, 16 and 4, the last of four
    /// overlapping, single rows below 4), bit for bit the sums in the order of
    /// `k`; a column of zeros gives zeros.
    #[test]
    fn every_size_equals_the_sums_in_order() {
        for n in 1..=70 {
            let minv = DMatrix::from_fn(n, n, |i, j| ((i * n + j) as f64 * 0.7).sin());
            let b = DMatrix::from_fn(n, 3, |i, j| {
                if (i + j) % 3 == 0 || j == 2 {
                    0.0
                } else {
                    (i as f64 - j as f64) * 0.3 + 0.1
                }
            });
            let mut out = DMatrix::from_element(n, 3, f64::NAN);
            negated_product(n, minv.as_slice(), b.as_slice(), out.as_mut_slice());
            assert!(out.column(2).iter().all(|x| x.to_bits() == 0), "n = {n}: a column of zeros");
            for j in 0..2 {
                for i in 0..n {
                    let sum = (0..n).filter(|&k| b[(k, j)] != 0.0).fold(0.0, |s, k| s - minv[(i, k)] * b[(k, j)]);
                    assert_eq!(out[(i, j)].to_bits(), sum.to_bits(), "n = {n}, ({i}, {j})");
                }
            }
        }
    }
}
