//! Box limits `lower ≤ u ≤ upper` on a control.

use super::Error;
use nalgebra::{RealField, SVector};

/// The box `lowerᵢ ≤ uᵢ ≤ upperᵢ` (infinite bounds allowed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds<T: RealField + Copy, const M: usize> {
    lower: SVector<T, M>,
    upper: SVector<T, M>,
}

impl<T: RealField + Copy, const M: usize> Bounds<T, M> {
    /// `[lower, upper]`; `Err` unless `lowerᵢ ≤ upperᵢ` for every `i` (NaN is not).
    pub fn new(lower: [T; M], upper: [T; M]) -> Result<Self, Error> {
        match (0..M).find(|&i| lower[i].partial_cmp(&upper[i]).is_none_or(|o| o.is_gt())) {
            Some(i) => Err(Error::Parameter {
                name: "bounds",
                value: super::to_f64(lower[i]),
                requirement: "a lower bound ≤ its upper bound",
            }),
            None => Ok(Bounds { lower: lower.into(), upper: upper.into() }),
        }
    }

    /// `|uᵢ| ≤ limitᵢ`; `Err` unless every `limitᵢ ≥ 0`.
    pub fn symmetric(limit: [T; M]) -> Result<Self, Error> {
        Self::new(limit.map(|l| -l), limit)
    }

    /// No limits: every bound infinite.
    pub fn unbounded() -> Self {
        let inf = T::one() / T::zero();
        Bounds { lower: SVector::repeat(-inf), upper: SVector::repeat(inf) }
    }

    /// The lower bounds.
    pub fn lower(&self) -> &SVector<T, M> {
        &self.lower
    }

    /// The upper bounds.
    pub fn upper(&self) -> &SVector<T, M> {
        &self.upper
    }

    /// The projection onto the box, `uᵢ ← min(max(uᵢ, lowerᵢ), upperᵢ)`.
    pub fn clamp(&self, u: &SVector<T, M>) -> SVector<T, M> {
        u.zip_zip_map(&self.lower, &self.upper, |u, lo, hi| u.clamp(lo, hi))
    }

    /// Whether `u` is in the box.
    pub fn contains(&self, u: &SVector<T, M>) -> bool {
        (0..M).all(|i| self.lower[i] <= u[i] && u[i] <= self.upper[i])
    }

    /// The box shifted by `−u`: the limits on a step `δu` from `u`.
    pub(crate) fn about(&self, u: &SVector<T, M>) -> Self {
        Bounds { lower: self.lower - u, upper: self.upper - u }
    }
}
