//! What the code `robot!(.., lanes = 4)` generates computes in: four `f64`
//! states side by side in one SIMD value, `wide`'s [`f64x4`] (one AVX register
//! when the build targets AVX, e.g. `-C target-cpu=native`; two SSE2 registers
//! otherwise), and the joints' sines and cosines across those lanes.

use crate::Real;
pub use wide::f64x4;

/// `(sin xⱼ, cos xⱼ)` of every angle, vectorised across lanes: lane `l` is
/// bit for bit [`Real::sin_cos_all`] of state `l`'s angles, what the one-state
/// functions compute.
#[inline]
pub fn sin_cos<const N: usize>(x: [f64x4; N]) -> ([f64x4; N], [f64x4; N]) {
    let (mut s, mut c) = ([f64x4::ZERO; N], [f64x4::ZERO; N]);
    let (x, lanes_s, lanes_c) = (bytemuck::cast_ref(&x), bytemuck::cast_mut(&mut s), bytemuck::cast_mut(&mut c));
    articulate_model::trig::sin_cos_lanes::<N>(x, lanes_s, lanes_c, <f64 as Real>::sin_cos);
    (s, c)
}

/// `a · b + c` in every lane, rounded as [`Real::mul_add`] of `f64` rounds
/// (fused where the build targets FMA), so that lanes and one-state
/// functions agree bit for bit.
#[inline]
pub fn mul_add(a: f64x4, b: f64x4, c: f64x4) -> f64x4 {
    if articulate_model::scalar::FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}
