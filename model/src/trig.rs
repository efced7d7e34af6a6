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

/// Angles computed together: four lanes, straight-line code that the
/// compiler turns into SIMD (two SSE2 or one AVX operation per step).
const LANES: usize = 4;
type Lanes = [f64; LANES];

#[inline(always)]
fn map(f: impl Fn(f64) -> f64, a: Lanes) -> Lanes {
    [f(a[0]), f(a[1]), f(a[2]), f(a[3])]
}

#[inline(always)]
fn zip(f: impl Fn(f64, f64) -> f64, a: Lanes, b: Lanes) -> Lanes {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])]
}

/// Horner's rule `((c₀ z + c₁) z + …) + c₅`.
#[inline(always)]
fn polynomial(z: Lanes, c: &[f64; 6]) -> Lanes {
    let mut p = [c[0]; LANES];
    for &k in &c[1..] {
        p = zip(|p, z| p * z + k, p, z);
    }
    p
}

/// `(sin x, cos x)` for |x| ≤ [`REDUCTION_LIMIT`], without branches: x = kπ/2 + r
/// with |r| ≤ π/4, the polynomials at r, then the quadrant k mod 4 swaps the pair
/// (k odd) and flips signs (sin for k = 2, 3; cos for k = 1, 2) by bit masks.
#[inline(always)]
fn reduced(x: Lanes) -> (Lanes, Lanes) {
    let shifted = map(|x| x * FRAC_2_PI + ROUND, x);
    let k = map(|s| s - ROUND, shifted);
    let r = zip(|x, k| ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3, x, k);
    let z = zip(|r, r2| r * r2, r, r);
    let ps = polynomial(z, &SIN);
    let pc = polynomial(z, &COS);
    let mut sin = [0.0; LANES];
    let mut cos = [0.0; LANES];
    for i in 0..LANES {
        let s = r[i] + r[i] * z[i] * ps[i];
        let c = 1.0 - 0.5 * z[i] + z[i] * z[i] * pc[i];
        let q = shifted[i].to_bits();
        let swap = (q & 1).wrapping_neg(); // all ones when k is odd
        let (s, c) = (s.to_bits(), c.to_bits());
        let (s, c) = ((s & !swap) | (c & swap), (c & !swap) | (s & swap));
        sin[i] = f64::from_bits(s ^ ((q & 2) << 62));
        cos[i] = f64::from_bits(c ^ (((q + 1) & 2) << 62));
    }
    (sin, cos)
}

/// `(sin xᵢ, cos xᵢ)` for every `xᵢ`.
pub fn sin_cos_f64<const N: usize>(x: [f64; N], scalar: impl Fn(f64) -> (f64, f64)) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    if x.iter().fold(0.0f64, |m, x| m.max(x.abs())) <= REDUCTION_LIMIT {
        for start in (0..N).step_by(LANES) {
            let lanes: Lanes = core::array::from_fn(|i| x.get(start + i).copied().unwrap_or(0.0));
            let (ls, lc) = reduced(lanes);
            let n = LANES.min(N - start);
            s[start..start + n].copy_from_slice(&ls[..n]);
            c[start..start + n].copy_from_slice(&lc[..n]);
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
