//! Sines and cosines of many angles at once, branch-free so the compiler
//! vectorises the loop: the generated code computes every joint's pair in one
//! call. Cody–Waite reduction by π/2 and the Cephes minimax polynomials on
//! [−π/4, π/4], evaluated by Estrin's scheme (three dependent steps where
//! Horner's rule takes five: the sines and cosines start every function). The
//! steps `a · b + c` are [`Real::mul_add`]. Where the build fuses them (FMA),
//! π/2 is split in two parts (107 bits: `x − k·c₁` is exact in one fused step),
//! else in fdlibm's three (33 + 33 + 53 bits, each product exact). For |x| ≤ 1e5
//! the error is below 2.3 ulp of the correctly rounded value (1.6 fused; 2.26
//! and 1.54 seen) plus a multiple of |x|: the π/2 the parts leave out (8.5e-32
//! in three parts, 1.5e-33 in two) times the quadrant count, which shows only
//! within about 1e-11 of a zero of sin or cos, at the doubles nearest the
//! multiples of π/2 (there the relative error reaches 1e5 ulp in three parts). Beyond 1e5 (or for NaN and
//! infinities) the scalar `sin_cos` is used. The tests below check the bound in
//! both builds (run them with `-C target-cpu=native` for the fused one).

// The constants are quoted as published (fdlibm, Cephes), digits beyond f64 included.
#![allow(clippy::excessive_precision)]

use crate::scalar::FUSED;
use crate::Real;

/// Largest |x| the reduction handles.
const REDUCTION_LIMIT: f64 = 1e5;

const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
/// π/2 in two parts, for fused steps: the nearest `f64` and the nearest to the rest.
const HALF_PI_HI: f64 = core::f64::consts::FRAC_PI_2;
const HALF_PI_LO: f64 = 6.123_233_995_736_766e-17;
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

/// The constants of [`reduced`], each repeated in the four lanes, so that
/// every step reads its constant as one full-width memory operand: LLVM
/// lowers a splat constant with AVX2 to a broadcast, an instruction of its
/// own each time it is reloaded (85 broadcasts a call in the Panda's RNEA
/// across lanes).
#[repr(C, align(32))]
struct Table {
    frac_2_pi: Lanes,
    round: Lanes,
    pio2: [Lanes; 3],
    half_pi: [Lanes; 2],
    sin: [Lanes; 6],
    cos: [Lanes; 6],
    minus_half: Lanes,
    one: Lanes,
}

const fn splat(x: f64) -> Lanes {
    [x; LANES]
}

const fn splat6(c: [f64; 6]) -> [Lanes; 6] {
    [splat(c[0]), splat(c[1]), splat(c[2]), splat(c[3]), splat(c[4]), splat(c[5])]
}

const TABLE: Table = Table {
    frac_2_pi: splat(FRAC_2_PI),
    round: splat(ROUND),
    pio2: [splat(PIO2_1), splat(PIO2_2), splat(PIO2_3)],
    half_pi: [splat(HALF_PI_HI), splat(HALF_PI_LO)],
    sin: splat6(SIN),
    cos: splat6(COS),
    minus_half: splat(-0.5),
    one: splat(1.0),
};

/// [`TABLE`] in memory, for the lanes.
static LANE_TABLE: Table = TABLE;

/// [`LANE_TABLE`], its address hidden from the optimiser (which would
/// otherwise fold the constants back into broadcasts).
#[inline(always)]
fn lane_table() -> &'static Table {
    core::hint::black_box(&LANE_TABLE)
}

/// `c₀ z⁵ + c₁ z⁴ + … + c₅` by Estrin's scheme, from `z`, `z²` and `z⁴`:
/// `(c₀ z + c₁) z⁴ + ((c₂ z + c₃) z² + (c₄ z + c₅))`.
#[inline(always)]
fn polynomial(z: Lanes, z2: Lanes, z4: Lanes, c: &[Lanes; 6]) -> Lanes {
    let lane = |i: usize| {
        let pair = |a: &Lanes, b: &Lanes| Real::mul_add(a[i], z[i], b[i]);
        let low = Real::mul_add(pair(&c[2], &c[3]), z2[i], pair(&c[4], &c[5]));
        Real::mul_add(pair(&c[0], &c[1]), z4[i], low)
    };
    [lane(0), lane(1), lane(2), lane(3)]
}

/// `r = x − k π/2` in lane `i` (the parts of π/2 from `t`): two fused steps,
/// or three exact products (see the module docs).
#[inline(always)]
fn remainder(x: f64, k: f64, t: &Table, i: usize) -> f64 {
    if FUSED {
        Real::mul_add(-k, t.half_pi[1][i], Real::mul_add(-k, t.half_pi[0][i], x))
    } else {
        Real::mul_add(-k, t.pio2[2][i], Real::mul_add(-k, t.pio2[1][i], Real::mul_add(-k, t.pio2[0][i], x)))
    }
}

/// `(sin x, cos x)` for |x| ≤ [`REDUCTION_LIMIT`], without branches: x = kπ/2 + r
/// with |r| ≤ π/4, the polynomials at r, then the quadrant k mod 4 swaps the pair
/// (k odd, a select) and flips signs (sin for k = 2, 3; cos for k = 1, 2) by bit masks.
#[inline(always)]
fn reduced(x: Lanes, t: &Table) -> (Lanes, Lanes) {
    let shifted: Lanes = core::array::from_fn(|i| Real::mul_add(x[i], t.frac_2_pi[i], t.round[i]));
    let k: Lanes = core::array::from_fn(|i| shifted[i] - t.round[i]);
    let r: Lanes = core::array::from_fn(|i| remainder(x[i], k[i], t, i));
    let z = map(|r| r * r, r);
    let z2 = map(|z| z * z, z);
    let z4 = map(|z2| z2 * z2, z2);
    let ps = polynomial(z, z2, z4, &t.sin);
    let pc = polynomial(z, z2, z4, &t.cos);
    let mut sin = [0.0; LANES];
    let mut cos = [0.0; LANES];
    for i in 0..LANES {
        let s = Real::mul_add(r[i] * z[i], ps[i], r[i]);
        let c = Real::mul_add(z2[i], pc[i], Real::mul_add(t.minus_half[i], z[i], t.one[i]));
        let q = shifted[i].to_bits();
        let (s, c) = if q & 1 == 1 { (c, s) } else { (s, c) };
        let (s, c) = (s.to_bits(), c.to_bits());
        sin[i] = f64::from_bits(s ^ ((q & 2) << 62));
        cos[i] = f64::from_bits(c ^ (((q + 1) & 2) << 62));
    }
    (sin, cos)
}

/// The largest |x| so far, `m`, with `x` folded in (NaN does not count: it is
/// not greater: one `max` instruction, where `f64::max`'s NaN rule costs three).
fn largest(m: f64, x: f64) -> f64 {
    let a = x.abs();
    if a > m {
        a
    } else {
        m
    }
}

/// Whether the reduction takes angles whose largest |x| is `largest` (from 0).
fn reducible(largest: f64) -> bool {
    largest <= REDUCTION_LIMIT
}

/// `(sin xᵢ, cos xᵢ)` for every `xᵢ`: inlined into the generated code, where
/// the call's arrays in memory cost up to a fifth of a Jacobian's time.
#[inline(always)]
pub fn sin_cos_f64<const N: usize>(x: [f64; N], scalar: impl Fn(f64) -> (f64, f64)) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    if reducible(x.iter().copied().fold(0.0, largest)) {
        let t = &TABLE;
        for start in (0..N).step_by(LANES) {
            let lanes: Lanes = core::array::from_fn(|i| x.get(start + i).copied().unwrap_or(0.0));
            let (ls, lc) = reduced(lanes, t);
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

/// `(sin xⱼ, cos xⱼ)` of `N` angles in each of four lanes (`x[j][l]`: angle `j`
/// of state `l`) into `s` and `c`, vectorised across lanes: lane `l` is bit for bit
/// [`sin_cos_f64`] of state `l`'s angles (the same reduction per angle, and
/// `scalar` for a state with an angle beyond `REDUCTION_LIMIT`). Written in
/// place: the caller's arrays, not a copy of the results.
#[inline(always)]
pub fn sin_cos_lanes<const N: usize>(
    x: &[[f64; LANES]; N],
    s: &mut [[f64; LANES]; N],
    c: &mut [[f64; LANES]; N],
    scalar: impl Fn(f64) -> (f64, f64),
) {
    // each lane's largest |xⱼ|, folded as `sin_cos_f64` folds, across lanes at once
    let mut widest = [0.0; LANES];
    let t = lane_table();
    for j in 0..N {
        (s[j], c[j]) = reduced(x[j], t);
        widest = zip(largest, widest, x[j]);
    }
    if !widest.iter().all(|&m| reducible(m)) {
        beyond_reduction(x, s, c, widest, scalar);
    }
}

/// The sines and cosines, by `scalar`, of the lanes whose largest |angle|,
/// `widest[l]`, is beyond the reduction.
#[cold]
#[inline(never)]
fn beyond_reduction<const N: usize>(
    x: &[[f64; LANES]; N],
    s: &mut [[f64; LANES]; N],
    c: &mut [[f64; LANES]; N],
    widest: Lanes,
    scalar: impl Fn(f64) -> (f64, f64),
) {
    for l in (0..LANES).filter(|&l| !reducible(widest[l])) {
        for j in 0..N {
            (s[j][l], c[j][l]) = scalar(x[j][l]);
        }
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// A double-double `hi + lo`, `|lo| ≤ ulp(hi) / 2`: about 106 bits.
    #[derive(Clone, Copy, Debug)]
    struct Dd(f64, f64);

    /// `a + b` with its rounding error, for `|a| ≥ |b|`.
    fn fast_two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        Dd(s, b - (s - a))
    }

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let v = s - a;
        Dd(s, (a - (s - v)) + (b - v))
    }

    fn two_prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd(p, a.mul_add(b, -p))
    }

    impl Dd {
        fn add(self, o: Dd) -> Dd {
            let (s, t) = (two_sum(self.0, o.0), two_sum(self.1, o.1));
            let s = fast_two_sum(s.0, s.1 + t.0);
            fast_two_sum(s.0, s.1 + t.1)
        }
        fn neg(self) -> Dd {
            Dd(-self.0, -self.1)
        }
        fn mul(self, o: Dd) -> Dd {
            let p = two_prod(self.0, o.0);
            fast_two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
        }
        fn div(self, b: f64) -> Dd {
            let q = self.0 / b;
            let p = two_prod(q, b);
            fast_two_sum(q, ((self.0 - p.0) - p.1 + self.1) / b)
        }
    }

    /// π/2 in three `f64` parts, 159 bits (the rest is 5.6e-50).
    const HALF_PI: [f64; 3] = [HALF_PI_HI, HALF_PI_LO, -1.4973849048591698e-33];

    /// The Taylor coefficients `(−1)ⁿ / (2n + 1)!` of `sin r / r` and `(−1)ⁿ / (2n)!` of `cos r` in `z = r²`,
    /// to `n = 14`: the first term left out is below 1e-36 for `|r| ≤ 0.8`.
    fn taylor() -> ([Dd; 15], [Dd; 15]) {
        let mut factorial_inverse = [Dd(1.0, 0.0); 31];
        for n in 1..31 {
            factorial_inverse[n] = factorial_inverse[n - 1].div(n as f64);
        }
        let sign = |n: usize, d: Dd| if n.is_multiple_of(2) { d } else { d.neg() };
        (
            core::array::from_fn(|n| sign(n, factorial_inverse[2 * n + 1])),
            core::array::from_fn(|n| sign(n, factorial_inverse[2 * n])),
        )
    }

    /// `(sin x, cos x)` to about 2⁻¹⁰⁰ relative: `x − k π/2` in double-double (the products
    /// `k · HALF_PI[i]` exact), then the Taylor series in double-double.
    fn reference(x: f64, (sin, cos): &([Dd; 15], [Dd; 15])) -> (Dd, Dd) {
        let k = (x * core::f64::consts::FRAC_2_PI).round();
        let r = HALF_PI.iter().fold(Dd(x, 0.0), |r, &part| r.add(two_prod(k, part).neg()));
        let z = r.mul(r);
        let series = |c: &[Dd; 15]| c.iter().rev().skip(1).fold(c[14], |p, &c| p.mul(z).add(c));
        let (s, c) = (r.mul(series(sin)), series(cos));
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, s.neg()),
            2 => (s.neg(), c.neg()),
            _ => (c.neg(), s),
        }
    }

    /// The spacing of the doubles at `|y|` (`y` normal).
    fn ulp(y: f64) -> f64 {
        let exponent = (y.to_bits() >> 52) & 0x7ff;
        assert!(exponent > 52, "{y}");
        f64::from_bits((exponent - 52) << 52)
    }

    /// What the module docs state: the error is below `ULPS` ulp of the correctly rounded value plus
    /// `PER_RADIAN · |x|`, the π/2 the split leaves out (three parts: 8.5e-32; two, fused: 1.5e-33)
    /// times the quadrant count `k ≈ 2|x|/π`, which shows only where the result is within about
    /// 1e-11 of 0.
    const ULPS: f64 = if FUSED { 1.6 } else { 2.3 };
    const PER_RADIAN: f64 = if FUSED { 0.96e-33 } else { 5.4e-32 };

    #[test]
    fn within_the_stated_error_of_the_correctly_rounded_values() {
        let mut rng = crate::random::Xorshift64::new(20261212);
        // 10⁶ seeded points: uniform on [−1e5, 1e5], and log-uniform in |x| on [1e-8, 1e5], either sign
        let mut xs: Vec<f64> = (0..1_000_000)
            .map(|i| {
                let u = rng.uniform();
                let x = if i % 2 == 0 { (2.0 * u - 1.0) * REDUCTION_LIMIT } else { 1e-8 * 1e13f64.powf(u) };
                if i % 4 == 1 {
                    -x
                } else {
                    x
                }
            })
            .collect();
        // the hard cases: the doubles nearest every multiple of π/2 up to 1e5 and their neighbours
        // (sin or cos nearly 0: all but the last bits of x cancel in the reduction), and the limit
        let step = |x: f64, ulps: i64| f64::from_bits((x.to_bits() as i64 + ulps) as u64);
        for k in 1..=(REDUCTION_LIMIT / core::f64::consts::FRAC_PI_2) as i64 {
            let nearest = two_prod(k as f64, HALF_PI[0]).add(two_prod(k as f64, HALF_PI[1])).0;
            for x in [step(nearest, -1), nearest, step(nearest, 1)] {
                xs.extend([x, -x]);
            }
        }
        for x in [REDUCTION_LIMIT, step(REDUCTION_LIMIT, -1), step(REDUCTION_LIMIT, -2)] {
            xs.extend([x, -x]);
        }
        let series = taylor();
        // the largest error in ulp where the result is at least 1e-9, and the largest beyond ULPS ulp
        let (mut worst_ulps, mut worst_beyond) = (0.0f64, 0.0f64);
        for chunk in xs.chunks(8) {
            let lanes: [f64; 8] = core::array::from_fn(|i| chunk.get(i).copied().unwrap_or(0.0));
            let (s, c) = sin_cos_f64(lanes, |_| unreachable!("|x| ≤ 1e5"));
            for (i, &x) in chunk.iter().enumerate() {
                let (sin, cos) = reference(x, &series);
                for (got, exact, what) in [(s[i], sin, "sin"), (c[i], cos, "cos")] {
                    let (error, ulp) = (((got - exact.0) - exact.1).abs(), ulp(exact.0));
                    assert!(error <= ULPS * ulp + PER_RADIAN * x.abs(), "{what} {x:e}: {got:e}, exactly {exact:?}");
                    if exact.0.abs() >= 1e-9 {
                        worst_ulps = worst_ulps.max(error / ulp);
                    }
                    worst_beyond = worst_beyond.max(error - ULPS * ulp);
                }
            }
        }
        // both parts of the bound are needed
        assert!(
            worst_ulps > 0.85 * ULPS && worst_beyond > 0.3 * PER_RADIAN * REDUCTION_LIMIT,
            "{worst_ulps} ulp, {worst_beyond:e}"
        );
    }

    #[test]
    fn lanes_equal_one_state_bit_for_bit() {
        let mut rng = crate::random::Xorshift64::new(16);
        for k in 0..1000 {
            // seven angles per state; state 3 of every tenth group has one beyond the reduction
            let mut x: [[f64; LANES]; 7] = core::array::from_fn(|_| {
                core::array::from_fn(|_| (2.0 * rng.uniform() - 1.0) * if k % 3 == 0 { 1e4 } else { 4.0 })
            });
            if k % 10 == 0 {
                x[2][3] = 2e5;
            }
            let (mut s, mut c) = ([[0.0; LANES]; 7], [[0.0; LANES]; 7]);
            sin_cos_lanes(&x, &mut s, &mut c, f64::sin_cos);
            for l in 0..LANES {
                let (s1, c1) = sin_cos_f64(core::array::from_fn::<f64, 7, _>(|j| x[j][l]), f64::sin_cos);
                for j in 0..7 {
                    assert_eq!(
                        (s[j][l].to_bits(), c[j][l].to_bits()),
                        (s1[j].to_bits(), c1[j].to_bits()),
                        "{k} {l} {j}"
                    );
                }
            }
        }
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
