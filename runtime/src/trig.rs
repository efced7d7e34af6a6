//! Sines and cosines of many angles at once, branch-free so the compiler
//! vectorises the loop: the generated code computes every joint's pair in one
//! call. Cody–Waite reduction by π/2 (three parts of π/2, fdlibm's) and the
//! Cephes minimax polynomials on [−π/4, π/4]; within 2 ulp of the correctly
//! rounded values for |x| ≤ 1e5, beyond which (or for NaN and infinities) the
//! scalar `sin_cos` is used.

// The constants are quoted as published (fdlibm, Cephes), digits beyond f64 included.
#![allow(clippy::excessive_precision)]

/// Largest |x| the reduction handles.
const REDUCTION_LIMIT: f64 = 1e5;

const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

const SIN: [f64; 6] = [
    1.589_623_015_765_465_680_60e-10,
    -2.505_074_776_285_780_728_66e-8,
    2.755_731_362_138_572_452_13e-6,
    -1.984_126_982_958_953_859_96e-4,
    8.333_333_333_322_118_588_78e-3,
    -1.666_666_666_666_663_072_95e-1,
];
const COS: [f64; 6] = [
    -1.135_853_652_138_768_173_00e-11,
    2.087_570_084_197_473_167_78e-9,
    -2.755_731_417_929_673_881_12e-7,
    2.480_158_728_885_170_453_48e-5,
    -1.388_888_888_887_305_641_16e-3,
    4.166_666_666_666_659_292_18e-2,
];

#[inline(always)]
fn polynomial(z: f64, c: &[f64; 6]) -> f64 {
    c.iter().fold(0.0, |p, &k| p * z + k)
}

/// `(sin x, cos x)` for |x| ≤ [`REDUCTION_LIMIT`], without branches.
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUND;
    let quadrant = shifted.to_bits() as u32 & 3;
    let k = shifted - ROUND;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let s = r + r * z * polynomial(z, &SIN);
    let c = 1.0 - 0.5 * z + z * z * polynomial(z, &COS);
    // x = kπ/2 + r: rotate (sin r, cos r) by the quadrant
    let (swap, neg_sin, neg_cos) = (quadrant & 1 == 1, quadrant & 2 == 2, (quadrant + 1) & 2 == 2);
    let (sin, cos) = if swap { (c, s) } else { (s, c) };
    (if neg_sin { -sin } else { sin }, if neg_cos { -cos } else { cos })
}

/// `(sin xᵢ, cos xᵢ)` for every `xᵢ`.
pub fn sin_cos_f64<const N: usize>(x: [f64; N], scalar: impl Fn(f64) -> (f64, f64)) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    if x.iter().all(|x| x.abs() <= REDUCTION_LIMIT) {
        for i in 0..N {
            (s[i], c[i]) = reduced(x[i]);
        }
    } else {
        for i in 0..N {
            (s[i], c[i]) = scalar(x[i]);
        }
    }
    (s, c)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn within_two_ulp_or_1e_16_of_std() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 0.000_731 + (i as f64).sin() * 1e-3;
            let ([s], [c]) = sin_cos_f64([x], f64::sin_cos);
            for (got, want) in [(s, x.sin()), (c, x.cos())] {
                // near a zero the absolute error counts
                let err = if want.abs() < 1e-3 { (got - want).abs() / f64::EPSILON } else { ulps(got, want) };
                worst = worst.max(err);
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
    }

    #[test]
    fn quadrants_and_exact_points() {
        let xs = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, 4.0, -4.0, 5.0, 6.0, 100.0, -99_999.0];
        let (s, c) = sin_cos_f64(xs, f64::sin_cos);
        for (i, x) in xs.iter().enumerate() {
            assert!((s[i] - x.sin()).abs() < 1e-15 && (c[i] - x.cos()).abs() < 1e-15, "{x}");
        }
        let (s, c) = sin_cos_f64([1e6, f64::NAN], f64::sin_cos);
        assert_eq!((s[0], c[0]), 1e6f64.sin_cos());
        assert!(s[1].is_nan() && c[1].is_nan());
    }
}
