//! Lie brackets of a control-affine system's vector fields, and the Lie
//! algebra rank condition.
//!
//! Sign convention: `[a, b](x) = Db(x) a(x) − Da(x) b(x)` (Murray, Li and
//! Sastry; Isidori), so for the unicycle `g₁ = (cos θ, sin θ, 0)`,
//! `g₂ = (0, 0, 1)`: `[g₁, g₂] = (sin θ, −cos θ, 0)`.
//!
//! Derivatives are exact: forward-mode dual numbers (`num-dual`) evaluate the
//! fields, through [`ControlAffine`]'s generic scalar, with the directions
//! the bracket needs. A bracket word of length `k` needs the fields'
//! derivatives up to order `k − 1`; num-dual's hyper-hyper-dual numbers give
//! third derivatives, so words are at most [`MAX_LENGTH`] = 4 letters long.
//! Higher derivatives of a nested bracket follow from the Leibniz rule
//! `Dᵏ[a, b][d₁..dₖ] = Σ_{S ⊆ {1..k}} Dᵏ⁻ˡ⁺¹b[Dˡa[d_S], d_{S̄}] − Dᵏ⁻ˡ⁺¹a[Dˡb[d_S], d_{S̄}]`
//! (`l = |S|`), with constant directions throughout.
//!
//! Chow–Rashevskii: a driftless system `ẋ = G(x) u` whose input fields and
//! their iterated brackets span `ℝⁿ` at every state (the Lie algebra rank
//! condition, LARC) is controllable. With a drift, the same rank (the drift
//! among the generators) gives accessibility only.
//!
//! ```
//! use articulate_runtime::affine::lie::{lie_algebra_rank, Bracket, Generators};
//! use articulate_runtime::mobile::Unicycle;
//! use nalgebra::Vector3;
//!
//! let x = Vector3::new(0.3, -1.0, 0.7);
//! let bracket = Bracket::lie(Bracket::Input(0), Bracket::Input(1)).evaluate(&Unicycle, &x)?;
//! assert!((bracket - Vector3::new(0.7f64.sin(), -0.7f64.cos(), 0.0)).norm() < 1e-15);
//! let rank = lie_algebra_rank(&Unicycle, &x, Generators::Inputs, 2)?;
//! assert_eq!(rank.rank, 3);
//! assert_eq!(rank.basis[2].to_string(), "[g1,g2]");
//! # Ok::<(), articulate_runtime::affine::lie::Error>(())
//! ```

use super::ControlAffine;
use core::fmt;
use nalgebra::{DMatrix, RealField, SVector};
use num_dual::{Dual64, HyperDual64, HyperHyperDual64};

/// The longest bracket word (third derivatives of the fields).
pub const MAX_LENGTH: usize = 4;

/// Relative tolerance of the rank: a singular value below `RANK_TOLERANCE ·
/// max(σ_max, 1)` counts as zero.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// A vector field of the system's Lie algebra, as a bracket word.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Bracket {
    /// The drift `f`, written `f`.
    Drift,
    /// The input field `gᵢ₊₁`, column `i` of `G` (0-based), written `g1`, `g2`, …
    Input(usize),
    /// `[a, b] = Db a − Da b`.
    Lie(Box<Bracket>, Box<Bracket>),
}

impl Bracket {
    /// The bracket `[a, b]`.
    pub fn lie(a: Bracket, b: Bracket) -> Bracket {
        Bracket::Lie(Box::new(a), Box::new(b))
    }

    /// The number of letters (fields) in the word: `[g1,[g1,g2]]` has 3.
    pub fn length(&self) -> usize {
        match self {
            Bracket::Lie(a, b) => a.length() + b.length(),
            _ => 1,
        }
    }

    /// The field's value at `x`.
    pub fn evaluate<S, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        x: &SVector<f64, NX>,
    ) -> Result<SVector<f64, NX>, Error>
    where
        S: ControlAffine<NX, NU>,
    {
        self.check::<NU>()?;
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::NotFinite);
        }
        derivative(system, self, x, &[])
    }

    fn check<const NU: usize>(&self) -> Result<(), Error> {
        if self.length() > MAX_LENGTH {
            return Err(Error::TooLong { length: self.length() });
        }
        self.check_inputs::<NU>()
    }

    fn check_inputs<const NU: usize>(&self) -> Result<(), Error> {
        match self {
            Bracket::Input(i) if *i >= NU => Err(Error::NoSuchInput { index: *i, inputs: NU }),
            Bracket::Lie(a, b) => a.check_inputs::<NU>().and(b.check_inputs::<NU>()),
            _ => Ok(()),
        }
    }
}

impl fmt::Display for Bracket {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bracket::Drift => write!(f, "f"),
            Bracket::Input(i) => write!(f, "g{}", i + 1),
            Bracket::Lie(a, b) => write!(f, "[{a},{b}]"),
        }
    }
}

/// What a bracket computation refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// A word longer than [`MAX_LENGTH`].
    TooLong {
        /// Its length.
        length: usize,
    },
    /// An input field the system does not have.
    NoSuchInput {
        /// The 0-based index asked for.
        index: usize,
        /// The system's number of inputs.
        inputs: usize,
    },
    /// A state with a NaN or infinite coordinate.
    NotFinite,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::TooLong { length } => write!(
                f,
                "bracket words of length {length} need derivatives of order {}; at most {MAX_LENGTH} letters \
                 (third derivatives) are supported",
                length - 1
            ),
            Error::NoSuchInput { index, inputs } => {
                write!(f, "input field g{} does not exist: the system has {inputs} inputs", index + 1)
            }
            Error::NotFinite => write!(f, "the state has a NaN or infinite coordinate"),
        }
    }
}

impl std::error::Error for Error {}

/// The fields the Lie algebra is generated by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Generators {
    /// The input fields `g₁ … gₘ` (Chow: controllability of a driftless system).
    Inputs,
    /// The drift and the input fields (accessibility of a system with drift).
    DriftAndInputs,
}

/// The rank of the Lie algebra at a state, and the brackets that span it.
#[derive(Clone, Debug, PartialEq)]
pub struct LieRank<const NX: usize> {
    /// The dimension of the span at the state.
    pub rank: usize,
    /// Brackets whose values at the state are a basis of the span, shortest first.
    pub basis: Vec<Bracket>,
    /// Their values at the state.
    pub values: Vec<SVector<f64, NX>>,
}

impl<const NX: usize> LieRank<NX> {
    /// Whether the rank condition holds: the brackets span `ℝᴺˣ`.
    pub fn is_full(&self) -> bool {
        self.rank == NX
    }
}

/// The rank at `x` of the Lie algebra generated by `generators`, from
/// right-normed brackets `[a₁,[a₂,[…,aₖ]]]` (which span the generated Lie
/// algebra) of length up to `max_length`, shortest first; stops at rank `NX`.
/// A bracket joins the basis when it raises the rank (tolerance [`RANK_TOLERANCE`]).
pub fn lie_algebra_rank<S, const NX: usize, const NU: usize>(
    system: &S,
    x: &SVector<f64, NX>,
    generators: Generators,
    max_length: usize,
) -> Result<LieRank<NX>, Error>
where
    S: ControlAffine<NX, NU>,
{
    if max_length > MAX_LENGTH {
        return Err(Error::TooLong { length: max_length });
    }
    let letters: Vec<Bracket> = match generators {
        Generators::Inputs => (0..NU).map(Bracket::Input).collect(),
        Generators::DriftAndInputs => core::iter::once(Bracket::Drift).chain((0..NU).map(Bracket::Input)).collect(),
    };
    let mut span = LieRank { rank: 0, basis: Vec::new(), values: Vec::new() };
    let mut level = letters.clone();
    for _ in 0..max_length {
        for word in &level {
            let value = word.evaluate(system, x)?;
            if raises_rank(&span.values, &value) {
                span.rank += 1;
                span.basis.push(word.clone());
                span.values.push(value);
            }
            if span.is_full() {
                return Ok(span);
            }
        }
        level = letters
            .iter()
            .flat_map(|a| level.iter().filter(move |w| *w != a).map(move |w| Bracket::lie(a.clone(), w.clone())))
            .collect();
    }
    Ok(span)
}

fn raises_rank<const NX: usize>(basis: &[SVector<f64, NX>], candidate: &SVector<f64, NX>) -> bool {
    let columns = basis.iter().chain(core::iter::once(candidate)).flat_map(|c| c.iter().copied());
    let singular = DMatrix::from_iterator(NX, basis.len() + 1, columns).singular_values();
    let tolerance = RANK_TOLERANCE * singular.max().max(1.0);
    singular.iter().filter(|&&s| s > tolerance).count() > basis.len()
}

/// `Dᵏw(x)[d₁, …, dₖ]`, the k-th derivative of the word's field in the given directions.
fn derivative<S, const NX: usize, const NU: usize>(
    system: &S,
    word: &Bracket,
    x: &SVector<f64, NX>,
    directions: &[SVector<f64, NX>],
) -> Result<SVector<f64, NX>, Error>
where
    S: ControlAffine<NX, NU>,
{
    let (a, b) = match word {
        Bracket::Lie(a, b) => (a, b),
        Bracket::Drift => return field_derivative(system, None, x, directions),
        Bracket::Input(i) => return field_derivative(system, Some(*i), x, directions),
    };
    let mut sum = SVector::zeros();
    for subset in 0..1usize << directions.len() {
        let (inside, outside): (Vec<_>, Vec<_>) =
            directions.iter().enumerate().partition(|(j, _)| subset & (1 << j) != 0);
        let inside: Vec<_> = inside.into_iter().map(|(_, d)| *d).collect();
        let along = |first: SVector<f64, NX>| -> Vec<_> {
            core::iter::once(first).chain(outside.iter().map(|(_, d)| **d)).collect()
        };
        let da = derivative(system, a, x, &inside)?;
        let db = derivative(system, b, x, &inside)?;
        sum += derivative(system, b, x, &along(da))? - derivative(system, a, x, &along(db))?;
    }
    Ok(sum)
}

/// `Dᵏg(x)[d₁, …, dₖ]` of the drift (`input` `None`) or an input field, `k ≤ 3`,
/// from dual numbers `x + Σ εᵢ dᵢ`: the coefficient of `ε₁…εₖ`.
fn field_derivative<S, const NX: usize, const NU: usize>(
    system: &S,
    input: Option<usize>,
    x: &SVector<f64, NX>,
    d: &[SVector<f64, NX>],
) -> Result<SVector<f64, NX>, Error>
where
    S: ControlAffine<NX, NU>,
{
    let at = |j: usize, k: usize| d[k][j];
    Ok(match d.len() {
        0 => field(system, input, x),
        1 => field(system, input, &SVector::from_fn(|j, _| Dual64::new(x[j], at(j, 0)))).map(|v| v.eps),
        2 => field(system, input, &SVector::from_fn(|j, _| HyperDual64::new(x[j], at(j, 0), at(j, 1), 0.0)))
            .map(|v| v.eps1eps2),
        3 => field(
            system,
            input,
            &SVector::from_fn(|j, _| HyperHyperDual64::new(x[j], at(j, 0), at(j, 1), at(j, 2), 0.0, 0.0, 0.0, 0.0)),
        )
        .map(|v| v.eps1eps2eps3),
        order => return Err(Error::TooLong { length: order + 1 }),
    })
}

/// The drift (`input` `None`) or input field `g_{i+1}` (`Some(i)`) at `x`.
fn field<S, T, const NX: usize, const NU: usize>(system: &S, input: Option<usize>, x: &SVector<T, NX>) -> SVector<T, NX>
where
    S: ControlAffine<NX, NU>,
    T: RealField + Copy,
{
    match input {
        Some(i) => system.input_matrix(x).column(i).into_owned(),
        None => system.drift(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mobile::flatness::ExtendedUnicycle;
    use crate::mobile::{Bicycle, Unicycle};
    use nalgebra::{Matrix3x2, Vector3, Vector4};

    fn g(i: usize) -> Bracket {
        Bracket::Input(i)
    }

    fn lie(a: Bracket, b: Bracket) -> Bracket {
        Bracket::lie(a, b)
    }

    /// States spread over a box, angles over several turns.
    fn states<const N: usize>(count: usize) -> impl Iterator<Item = SVector<f64, N>> {
        (0..count).map(|k| SVector::from_fn(|i, _| 2.5 * ((k * (i + 3)) as f64 * 0.7 + i as f64).sin()))
    }

    #[test]
    fn unicycle_bracket_and_rank() {
        for x in states::<3>(50) {
            let bracket = lie(g(0), g(1)).evaluate(&Unicycle, &x).unwrap();
            assert!((bracket - Vector3::new(x[2].sin(), -x[2].cos(), 0.0)).norm() < 1e-15);
            let rank = lie_algebra_rank(&Unicycle, &x, Generators::Inputs, 4).unwrap();
            assert_eq!(rank.rank, 3);
            assert!(rank.is_full());
            assert_eq!(rank.basis, [g(0), g(1), lie(g(0), g(1))]);
        }
    }

    #[test]
    fn bicycle_needs_second_order_brackets() {
        let car = Bicycle::new(2.5, 0.6).unwrap();
        for mut x in states::<4>(50) {
            x[3] *= 0.5;
            let (s, c, k) = (x[2].sin(), x[2].cos(), 1.0 / (x[3].cos().powi(2) * 2.5));
            let second = lie(g(0), lie(g(0), g(1))).evaluate(&car, &x).unwrap();
            assert!((second - Vector4::new(-s, c, 0.0, 0.0) * k).norm() < 1e-14);
            assert_eq!(lie_algebra_rank(&car, &x, Generators::Inputs, 2).unwrap().rank, 3);
            let rank = lie_algebra_rank(&car, &x, Generators::Inputs, 3).unwrap();
            assert_eq!(rank.rank, 4);
            assert_eq!(rank.basis[3].length(), 3, "{}", rank.basis[3]);
        }
    }

    #[test]
    fn third_derivatives_through_a_length_four_word() {
        // [g1,g2] = (0, 0, −k(φ), 0) with k = sec²φ / L, so [g2,[g2,[g1,g2]]] = (0, 0, −k''(φ), 0)
        let car = Bicycle::new(2.5, 0.6).unwrap();
        let word = lie(g(1), lie(g(1), lie(g(0), g(1))));
        assert_eq!(word.to_string(), "[g2,[g2,[g1,g2]]]");
        for phi in [-0.5f64, -0.1, 0.0, 0.3, 0.55] {
            let (sec2, tan) = (1.0 / phi.cos().powi(2), phi.tan());
            let k2 = (4.0 * sec2 * tan * tan + 2.0 * sec2 * sec2) / 2.5;
            let value = word.evaluate(&car, &Vector4::new(1.0, 2.0, 0.4, phi)).unwrap();
            assert!((value - Vector4::new(0.0, 0.0, -k2, 0.0)).norm() < 1e-13, "{value}");
        }
    }

    /// Rotations about the x and y axes: every bracket is tangent to the
    /// sphere `|x|² = r²`, a holonomic constraint.
    struct SphereRotations;

    impl ControlAffine<3, 2> for SphereRotations {
        fn drift<T: RealField + Copy>(&self, _x: &Vector3<T>) -> Vector3<T> {
            Vector3::zeros()
        }

        fn input_matrix<T: RealField + Copy>(&self, x: &Vector3<T>) -> Matrix3x2<T> {
            let zero = T::zero();
            Matrix3x2::new(zero, x[2], -x[2], zero, x[1], -x[0])
        }
    }

    #[test]
    fn holonomic_system_is_not_controllable() {
        for x in states::<3>(50).filter(|x| x[2].abs() > 0.1) {
            let rank = lie_algebra_rank(&SphereRotations, &x, Generators::Inputs, 4).unwrap();
            assert_eq!(rank.rank, 2);
            assert!(!rank.is_full());
            let bracket = lie(g(0), g(1)).evaluate(&SphereRotations, &x).unwrap();
            assert!(bracket.dot(&x).abs() < 1e-14, "tangent to the sphere");
        }
    }

    #[test]
    fn drift_gives_accessibility_at_rest() {
        // (x, y, θ, v) at v = 0: [g1, f] = (cos θ, sin θ, 0, 0), [g2,[g1,f]] = (−sin θ, cos θ, 0, 0)
        let x = Vector4::new(0.5, -0.2, 0.9, 0.0);
        assert_eq!(lie_algebra_rank(&ExtendedUnicycle, &x, Generators::Inputs, 4).unwrap().rank, 2);
        let rank = lie_algebra_rank(&ExtendedUnicycle, &x, Generators::DriftAndInputs, 3).unwrap();
        assert_eq!(rank.rank, 4);
        let value = lie(g(0), Bracket::Drift).evaluate(&ExtendedUnicycle, &x).unwrap();
        assert!((value - Vector4::new(0.9f64.cos(), 0.9f64.sin(), 0.0, 0.0)).norm() < 1e-15);
    }

    /// The net motion of [`Manoeuvre::lie_bracket`](crate::mobile::steering::Manoeuvre::lie_bracket)
    /// from `x` for `ε` = 0.1, 0.05, 0.025 (RK4, steps of 1e-4): the errors of `Δx / ε²`
    /// against `[g₁, g₂]` alone and with the third-order term `ε/2 ([g₁,[g₁,g₂]] + [g₂,[g₁,g₂]])`.
    fn commutator_errors<S, const NX: usize>(system: &S, x: &SVector<f64, NX>) -> [(f64, f64); 3]
    where
        S: ControlAffine<NX, 2>,
    {
        let bracket = lie(g(0), g(1));
        let value = bracket.evaluate(system, x).unwrap();
        let third =
            lie(g(0), bracket.clone()).evaluate(system, x).unwrap() + lie(g(1), bracket).evaluate(system, x).unwrap();
        [0.1, 0.05, 0.025].map(|eps| {
            let plan = crate::mobile::steering::Manoeuvre::lie_bracket(eps).unwrap();
            let end = *plan.simulate(system, x, 1e-4).unwrap().last().unwrap();
            let ratio = (end - x) / (eps * eps);
            ((ratio - value).norm(), (ratio - value - third * (eps / 2.0)).norm())
        })
    }

    #[test]
    fn the_bracket_is_the_net_motion_of_the_commutator_manoeuvre() {
        let car = Bicycle::new(2.5, 0.6).unwrap();
        let mut worst = [0.0f64; 4]; // first-order error / ε, its halving ratios, second-order error / ε²
        let mut check = |errors: [(f64, f64); 3]| {
            for (k, eps) in [0.1, 0.05, 0.025].into_iter().enumerate() {
                worst[0] = worst[0].max(errors[k].0 / eps);
                worst[3] = worst[3].max(errors[k].1 / (eps * eps));
            }
            for k in 0..2 {
                worst[1] = worst[1].max((errors[k + 1].0 / errors[k].0 - 0.5).abs());
                worst[2] = worst[2].max((errors[k + 1].1 / errors[k].1 - 0.25).abs());
            }
        };
        for x in states::<3>(10) {
            check(commutator_errors(&Unicycle, &x));
        }
        for mut x in states::<4>(10) {
            x[3] *= 0.2;
            check(commutator_errors(&car, &x));
        }
        eprintln!(
            "first-order error / ε ≤ {:.4}, halving ratios within {:.4} of ½; with the ε³ term: ratios \
             within {:.4} of ¼, error / ε² ≤ {:.4}",
            worst[0], worst[1], worst[2], worst[3]
        );
        // seen: 0.49999 (the unicycle's ½ ‖[g₂,[g₁,g₂]]‖ = ½), 0.021, 0.0104, 0.307
        assert!(worst[0] < 0.55 && worst[1] < 0.05, "{worst:?}");
        assert!(worst[2] < 0.03 && worst[3] < 3.1, "{worst:?}");
    }

    #[test]
    fn bad_requests_are_errors() {
        let x = Vector3::new(0.0, 0.0, 0.0);
        let long = lie(g(0), lie(g(0), lie(g(0), lie(g(0), g(1)))));
        assert_eq!(long.evaluate(&Unicycle, &x), Err(Error::TooLong { length: 5 }));
        assert_eq!(lie_algebra_rank(&Unicycle, &x, Generators::Inputs, 5), Err(Error::TooLong { length: 5 }));
        let missing = lie(g(0), g(2)).evaluate(&Unicycle, &x).unwrap_err();
        assert_eq!(missing.to_string(), "input field g3 does not exist: the system has 2 inputs");
        assert_eq!(g(0).evaluate(&Unicycle, &Vector3::new(f64::NAN, 0.0, 0.0)), Err(Error::NotFinite));
    }
}
