//! Closed-form inverse kinematics from a standard DH table
//! (`A_i = Rz(q_i + θ_offset,i) Tz(d_i) Tx(a_i) Rx(α_i)`): the planar 2R (both
//! elbows), the planar 3R with the tip's orientation, the 6R arm with a
//! spherical wrist (PUMA type), and the 6R arm with three parallel axes and an
//! offset wrist (UR type, read from any [`Model`](crate::Model)), every solution.
//!
//! Each DH solver is built from the DH parameters ([`DhRow`]s, or a
//! [`DhTable`](crate::model::dh::DhTable) through `from_dh`), which are checked
//! for the structure it needs: an `Err` names the row and the parameter that does
//! not fit (a NaN or an infinity fits nothing); [`UrIk`] reads the joint axes of a
//! model and names the axes that do not fit. A target out of reach is an `Err`
//! naming the distance that fails, a non-finite target an `Err` too: never a NaN.
//!
//! Joint angles are wrapped into `(−π, π]`; when that value lies outside the
//! joint's limits but `q ± 2π` lies inside, the latter is returned. Every
//! solution is returned, with [`Solution::within_limits`] saying whether all its
//! joints are inside their limits (filter on it to keep the feasible ones), and
//! [`Solution::singular`] whether it lies on a singularity (within
//! [`SINGULARITY_TOLERANCE`]), where branches coincide or a joint is free.

mod ur;

pub use ur::{UrGeometry, UrIk, UrJoint};

use crate::rotation::{wrap_angle, EulerSequence};
use core::f64::consts::PI;
use nalgebra::{Isometry3, Matrix3, Rotation3, Vector2, Vector3};

// f64's sin, sqrt and atan2 without std (libm)
#[cfg(not(feature = "std"))]
use nalgebra::{ComplexField, RealField};

/// Relative slack on reach: a target beyond reach by less than this (as a cosine
/// or a squared distance, relative) is put on the boundary instead of failing.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// A solution is flagged [`Solution::singular`] when the sine of the elbow angle, the
/// wrist's `sin θ5`, or the shoulder's discriminant (m: `√(r² − (d2 + d3)²)` of the PUMA
/// type, `√(r² − d4²)` of the UR type) is below this.
/// (At an exact singularity, rounding leaves the square roots `√(1 − c²)` at about 2e-8.)
pub const SINGULARITY_TOLERANCE: f64 = 1e-7;

/// The DH parameters a structural check compares with 0 or ±π/2, to this tolerance.
const STRUCTURE_TOLERANCE: f64 = 1e-9;

/// One row of a standard DH table and its joint's limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DhRow {
    /// Link length `a`, m.
    pub a: f64,
    /// Link twist `α`, rad.
    pub alpha: f64,
    /// Link offset `d`, m.
    pub d: f64,
    /// Joint angle offset, rad: `θ = q + θ_offset`.
    pub theta_offset: f64,
    /// `[lower, upper]`, rad; `None`: unlimited.
    pub limits: Option<[f64; 2]>,
}

impl DhRow {
    /// A row without offset or limits: `A = Rz(q) Tz(d) Tx(a) Rx(α)`.
    ///
    /// ```
    /// let row = articulate_runtime::ik::closed_form::DhRow::new(0.4318, 0.0, 0.0);
    /// assert_eq!((row.theta_offset, row.limits), (0.0, None));
    /// ```
    pub fn new(a: f64, alpha: f64, d: f64) -> Self {
        DhRow { a, alpha, d, theta_offset: 0.0, limits: None }
    }
}

/// `q` (in `(−π, π]`), or `q ± 2π` if that lies within `limits` and `q` does not; and whether the
/// value returned is within them.
fn fit_limits(q: f64, limits: Option<[f64; 2]>) -> (f64, bool) {
    let Some([lower, upper]) = limits else { return (q, true) };
    [q, q - 2.0 * PI, q + 2.0 * PI].into_iter().find(|q| (lower..=upper).contains(q)).map_or((q, false), |q| (q, true))
}

/// A joint's map from the solver's angle `θ` to its position `q` within its limits.
trait FitAngle {
    /// `q` in `(−π, π]`, or shifted by `±2π` into the limits if that fits; and whether it is within them.
    fn fit(&self, theta: f64) -> (f64, bool);
}

impl FitAngle for DhRow {
    fn fit(&self, theta: f64) -> (f64, bool) {
        fit_limits(wrap_angle(theta - self.theta_offset), self.limits)
    }
}

/// Why a closed-form solver cannot be built or cannot reach a target.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum IkError {
    /// An input holds a NaN or an infinity (`what` names it, e.g. "the target").
    NonFinite {
        /// The input, in words.
        what: &'static str,
    },
    /// The target is out of reach: which distance fails, and by how much (m).
    Unreachable {
        /// Which distance fails, in words.
        reason: &'static str,
        /// How far beyond reach the target is, m.
        by: f64,
    },
    /// DH row `row` (from 1) has a parameter the solver cannot take.
    Parameter {
        /// The DH row, from 1.
        row: usize,
        /// What the solver needs there, in words (e.g. "d = 0 (spherical wrist)").
        required: &'static str,
        /// The parameter's value in the table.
        found: f64,
    },
    /// The table as a whole does not fit the solver (`joints`: its number of joints).
    Shape {
        /// What the solver needs, in words (e.g. its number of joints, the convention).
        required: &'static str,
        /// The table's number of joints.
        joints: usize,
    },
    /// A model's kinematic structure does not fit the solver.
    Structure {
        /// What does not match, in words ending with what `found` is (e.g. "joints 2, 3 and
        /// 4 are not parallel: the sine of their largest angle is").
        problem: &'static str,
        /// The value: an angle's sine or cosine, a distance (m), a count, a joint's number.
        found: f64,
    },
}

impl core::fmt::Display for IkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IkError::NonFinite { what } => write!(f, "{what} is not finite"),
            IkError::Unreachable { reason, by } => write!(f, "target out of reach: {reason} (by {by:.3e} m)"),
            IkError::Parameter { row, required, found } => {
                write!(f, "DH row {row} does not fit the solver: {required}, found {found}")
            }
            IkError::Shape { required, joints } => {
                write!(f, "DH table with {joints} joints does not fit the solver: {required}")
            }
            IkError::Structure { problem, found } if found.fract() == 0.0 => {
                write!(f, "the model does not fit the solver: {problem} {found}")
            }
            IkError::Structure { problem, found } => {
                write!(f, "the model does not fit the solver: {problem} {found:.3e}")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for IkError {}

/// One inverse-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<const N: usize> {
    /// Joint positions, each in `(−π, π]` or shifted by `2π` into its limits.
    pub q: [f64; N],
    /// Every joint is within its limits.
    pub within_limits: bool,
    /// On a singularity: a joint is free there (the solver set it by its documented
    /// convention) or two branches coincide.
    pub singular: bool,
}

/// Up to eight solutions, without allocation; derefs to a slice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solutions<const N: usize> {
    items: [Solution<N>; 8],
    len: usize,
}

impl<const N: usize> Solutions<N> {
    fn new() -> Self {
        Solutions { items: [Solution { q: [0.0; N], within_limits: false, singular: false }; 8], len: 0 }
    }

    /// Adds the solution of the solver's angles `theta`, mapped by `joints`.
    fn push(&mut self, joints: &[impl FitAngle; N], theta: [f64; N], singular: bool) {
        let mut within_limits = true;
        let q = core::array::from_fn(|i| {
            let (q, fits) = joints[i].fit(theta[i]);
            within_limits &= fits;
            q
        });
        self.items[self.len] = Solution { q, within_limits, singular };
        self.len += 1;
    }

    /// The solution within the limits nearest `q` modulo whole turns: least
    /// `Σ wrap(sᵢ − qᵢ)²`, `wrap` into `(−π, π]` (so `q` may be any representative of
    /// the joint angles, `q + wrap(s − q)` is the solution's nearest one); `None` if
    /// no solution is within the limits.
    ///
    /// ```
    /// use articulate_runtime::ik::closed_form::{DhRow, Planar2RIk};
    /// use nalgebra::Vector2;
    /// let ik = Planar2RIk::new([DhRow::new(1.0, 0.0, 0.0), DhRow::new(0.8, 0.0, 0.0)])?;
    /// let solutions = ik.solve(&Vector2::new(1.2, 0.6))?;
    /// let elbow_down = solutions.closest_to(&[0.9, -1.0]).unwrap();
    /// assert!(elbow_down.q[1] < 0.0);
    /// # Ok::<(), articulate_runtime::ik::closed_form::IkError>(())
    /// ```
    pub fn closest_to(&self, q: &[f64; N]) -> Option<&Solution<N>> {
        let distance = |s: &Solution<N>| s.q.iter().zip(q).map(|(s, q)| wrap_angle(s - q).powi(2)).sum::<f64>();
        self.iter().filter(|s| s.within_limits).min_by(|a, b| distance(a).total_cmp(&distance(b)))
    }
}

impl<const N: usize> core::ops::Deref for Solutions<N> {
    type Target = [Solution<N>];
    fn deref(&self) -> &[Solution<N>] {
        &self.items[..self.len]
    }
}

/// The angle from `b` to `a`, `atan2(a_y, a_x) − atan2(b_y, b_x)`, as one `atan2(b × a, b · a)`.
fn angle_between(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] * a[1] - b[1] * a[0]).atan2(b[0] * a[0] + b[1] * a[1])
}

/// The two elbows of a planar two-link chain of signed lengths (DH `a`) reaching `(x, y)`:
/// `c₂ = (x² + y² − l₁² − l₂²) / 2 l₁ l₂`, `θ₂ = ±atan2(√(1 − c₂²), c₂)`,
/// `θ₁ = atan2(y, x) − atan2(l₂ sin θ₂, l₁ + l₂ cos θ₂)`; positive elbow first.
/// The returned flag: the elbows coincide (`|sin θ₂|` below [`SINGULARITY_TOLERANCE`]).
/// At `(x, y) = 0` with `|l₁| = |l₂|`, `θ₁` is free and set to 0.
fn two_link(l1: f64, l2: f64, x: f64, y: f64) -> Result<([[f64; 2]; 2], bool), IkError> {
    let r2 = x * x + y * y;
    let c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if c2 > 1.0 + REACH_TOLERANCE {
        let by = r2.sqrt() - (l1.abs() + l2.abs());
        return Err(IkError::Unreachable { reason: "farther than the two links stretched", by });
    }
    if c2 < -1.0 - REACH_TOLERANCE {
        let by = (l1.abs() - l2.abs()).abs() - r2.sqrt();
        return Err(IkError::Unreachable { reason: "nearer than the two links folded", by });
    }
    let c2 = c2.clamp(-1.0, 1.0);
    let s2 = (1.0 - c2 * c2).sqrt();
    let t2 = s2.atan2(c2);
    let t1 = |s2: f64| angle_between([x, y], [l1 + l2 * c2, l2 * s2]);
    Ok(([[t1(s2), t2], [t1(-s2), -t2]], s2 < SINGULARITY_TOLERANCE))
}

/// `Err` naming `what` unless every value is finite.
fn finite(what: &'static str, values: &[f64]) -> Result<(), IkError> {
    match values.iter().all(|v| v.is_finite()) {
        true => Ok(()),
        false => Err(IkError::NonFinite { what }),
    }
}

/// Checks that every row's `a`, `α`, `d` and offset are finite.
fn check_finite<const N: usize>(rows: &[DhRow; N]) -> Result<(), IkError> {
    for (i, row) in rows.iter().enumerate() {
        if let Some(&found) = [row.a, row.alpha, row.d, row.theta_offset].iter().find(|v| !v.is_finite()) {
            return Err(IkError::Parameter { row: i + 1, required: "finite a, alpha, d and offset", found });
        }
    }
    Ok(())
}

/// Checks the rows of a planar chain: finite, revolute joints about parallel axes (`α = 0`)
/// and nonzero first two lengths.
fn check_planar<const N: usize>(rows: &[DhRow; N]) -> Result<(), IkError> {
    check_finite(rows)?;
    for (i, row) in rows.iter().enumerate() {
        if row.alpha.sin().abs() > STRUCTURE_TOLERANCE || row.alpha.cos() < 0.0 {
            return Err(IkError::Parameter {
                row: i + 1,
                required: "alpha = 0 (parallel joint axes)",
                found: row.alpha,
            });
        }
    }
    for (i, row) in rows.iter().enumerate().take(2) {
        if row.a.abs() < STRUCTURE_TOLERANCE {
            return Err(IkError::Parameter { row: i + 1, required: "a link length a ≠ 0", found: row.a });
        }
    }
    Ok(())
}

/// Planar 2R: `p = a₁ (c₁, s₁) + a₂ (c₁₂, s₁₂)` in the base's x-y plane.
///
/// ```
/// use articulate_runtime::ik::closed_form::{DhRow, Planar2RIk};
/// use nalgebra::Vector2;
/// let ik = Planar2RIk::new([DhRow::new(1.0, 0.0, 0.0), DhRow::new(0.8, 0.0, 0.0)])?;
/// let solutions = ik.solve(&Vector2::new(1.2, 0.6))?;
/// assert_eq!(solutions.len(), 2); // both elbows
/// for s in solutions.iter() {
///     let [q1, q2] = s.q;
///     let p = Vector2::new(q1.cos() + 0.8 * (q1 + q2).cos(), q1.sin() + 0.8 * (q1 + q2).sin());
///     assert!((p - Vector2::new(1.2, 0.6)).norm() < 1e-12);
/// }
/// assert!(ik.solve(&Vector2::new(2.0, 0.0)).is_err()); // beyond 1.8 m
/// # Ok::<(), articulate_runtime::ik::closed_form::IkError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar2RIk {
    rows: [DhRow; 2],
}

impl Planar2RIk {
    /// The solver of two rows with `α = 0` and `a ≠ 0` (any `d`, offsets and limits).
    pub fn new(rows: [DhRow; 2]) -> Result<Self, IkError> {
        check_planar(&rows)?;
        Ok(Planar2RIk { rows })
    }

    /// Both elbows for the tip position `(x, y)` (positive `sin θ₂` first); `Err` for a
    /// non-finite target.
    pub fn solve(&self, target: &Vector2<f64>) -> Result<Solutions<2>, IkError> {
        finite("the target", target.as_slice())?;
        let [r1, r2] = &self.rows;
        let (elbows, singular) = two_link(r1.a, r2.a, target.x, target.y)?;
        let mut solutions = Solutions::new();
        for theta in elbows {
            solutions.push(&self.rows, theta, singular);
        }
        Ok(solutions)
    }
}

/// Planar 3R with the tip's orientation `φ = θ₁ + θ₂ + θ₃` (the angle of its x axis in
/// the plane): the wrist `w = p − a₃ (cos φ, sin φ)` by the 2R, then `θ₃ = φ − θ₁ − θ₂`.
///
/// ```
/// use articulate_runtime::ik::closed_form::{DhRow, Planar3RIk};
/// use nalgebra::Vector2;
/// let rows = [DhRow::new(1.0, 0.0, 0.0), DhRow::new(0.8, 0.0, 0.0), DhRow::new(0.5, 0.0, 0.0)];
/// let solutions = Planar3RIk::new(rows)?.solve(&Vector2::new(1.0, 1.0), 0.5)?;
/// for s in solutions.iter() {
///     assert!((s.q.iter().sum::<f64>() - 0.5).abs() < 1e-12);
/// }
/// # Ok::<(), articulate_runtime::ik::closed_form::IkError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Planar3RIk {
    rows: [DhRow; 3],
}

impl Planar3RIk {
    /// The solver of three rows with `α = 0`, `a₁, a₂ ≠ 0` (any `a₃`, `d`, offsets and limits).
    pub fn new(rows: [DhRow; 3]) -> Result<Self, IkError> {
        check_planar(&rows)?;
        Ok(Planar3RIk { rows })
    }

    /// Both elbows for the tip position `(x, y)` and orientation `φ`; `Err` for a
    /// non-finite target.
    pub fn solve(&self, target: &Vector2<f64>, phi: f64) -> Result<Solutions<3>, IkError> {
        finite("the target", &[target.x, target.y, phi])?;
        let [r1, r2, r3] = &self.rows;
        let wrist = target - Vector2::new(phi.cos(), phi.sin()) * r3.a;
        let (elbows, singular) = two_link(r1.a, r2.a, wrist.x, wrist.y)?;
        let mut solutions = Solutions::new();
        for [t1, t2] in elbows {
            solutions.push(&self.rows, [t1, t2, phi - t1 - t2], singular);
        }
        Ok(solutions)
    }
}

/// A 6R arm with a spherical wrist (PUMA type), all solutions by decoupling.
///
/// Structure (checked): `α₁ = ±π/2`, `α₂ = 0` (joints 2 and 3 parallel), `α₃ = ±π/2`,
/// `a₄ = a₅ = d₅ = a₆ = 0` and `α₄, α₅ = ±π/2` (axes 4, 5, 6 meet at the wrist centre,
/// the origin of frame {4}); `a₁, d₁, a₂ ≠ 0, d₂, a₃, d₃, d₄, α₆, d₆`, the offsets and
/// a tool transform are free.
///
/// - Wrist centre: `p_w = p₆ − d₆ R₆ (0, sin α₆, cos α₆)`.
/// - Shoulder: `p_w = Rz(θ₁) (x₁, −sin α₁ (d₂ + d₃), ·)`, so
///   `θ₁ = atan2(p_y, p_x) − atan2(−sin α₁ (d₂ + d₃), x₁)` with `x₁ = ±√(r² − (d₂ + d₃)²)`,
///   `r² = p_x² + p_y²` (front, `x₁ ≥ 0`, first). On the z₀ axis (`r = 0`, `d₂ + d₃ = 0`),
///   `θ₁` is free and set to 0.
/// - Elbow: the planar 2R of lengths `a₂` and `√(a₃² + d₄²)` reaching
///   `(x₁ − a₁, sin α₁ (p_z − d₁))` gives `θ₂` and `θ₃ + atan2(−sin α₃ d₄, a₃)`.
/// - Wrist: `R₃₆ Rx(α₄ + α₅ + α₆)ᵀ = Rz(θ₄) Ry(−sin α₄ θ₅) Rz(cos(α₄ + α₅) θ₆)`, a ZYZ
///   Euler extraction ([`EulerSequence::Zyz`]), and its flip `(θ₄ + π, −θ₅, θ₆ + π)`
///   (unflipped first). At `θ₅ = 0` only `θ₄ + θ₆` is defined: `θ₄ = 0` (ZYZ's convention).
///
/// Solutions come in the order shoulder, elbow, wrist (each branch's first choice first);
/// branches out of reach are left out, and the target is an `Err` when all are.
///
/// ```
/// use articulate_runtime::ik::closed_form::SphericalWristIk;
/// use articulate_runtime::model::dh::{DhJoint, DhTable};
/// use articulate_runtime::{GenericRobot, Robot};
/// use std::f64::consts::FRAC_PI_2;
/// let puma = DhTable::standard("puma560")
///     .joint(DhJoint::revolute(0.0, FRAC_PI_2, 0.0))
///     .joint(DhJoint::revolute(0.4318, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.0203, -FRAC_PI_2, 0.15005))
///     .joint(DhJoint::revolute(0.0, FRAC_PI_2, 0.4318))
///     .joint(DhJoint::revolute(0.0, -FRAC_PI_2, 0.0))
///     .joint(DhJoint::revolute(0.0, 0.0, 0.0));
/// let ik = SphericalWristIk::from_dh(&puma)?;
/// let robot = GenericRobot::<6>::new(puma.build().map_err(articulate_runtime::Error::from)?)?;
/// let target = robot.fk(&[0.1, 0.5, -0.3, 0.2, 0.8, -0.4]).to_isometry();
/// let solutions = ik.solve(&target)?;
/// assert_eq!(solutions.len(), 8);
/// for s in solutions.iter() {
///     let reached = robot.fk(&s.q).to_isometry();
///     assert!((reached.translation.vector - target.translation.vector).norm() < 1e-12);
///     assert!(reached.rotation.angle_to(&target.rotation) < 1e-12);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalWristIk {
    rows: [DhRow; 6],
    /// Frame {6} in the tip frame: the inverse of the tool transform.
    tool_inverse: Isometry3<f64>,
    /// Length from the elbow axis to the wrist centre, `√(a₃² + d₄²)`, and its angle
    /// `atan2(−sin α₃ d₄, a₃)` from `x₃` at `θ₃ = 0`.
    forearm: (f64, f64),
    /// `Rx(α₁)`, `Rx(α₃)` and `Rx(α₄ + α₅ + α₆)ᵀ`.
    twists: [Rotation3<f64>; 3],
    /// The wrist centre from the flange in frame {6}: `−d₆ (0, sin α₆, cos α₆)`.
    flange_to_wrist: Vector3<f64>,
    /// `sin α₁`, `sin α₄` (each ±1) and the sign of `cos(α₄ + α₅)`.
    signs: [f64; 3],
}

/// The translation and the quaternion's coordinates.
fn isometry_coordinates(x: &Isometry3<f64>) -> [f64; 7] {
    let (t, q) = (x.translation.vector, x.rotation.coords);
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
}

/// `Rz(θ)` of `(sin θ, cos θ)`.
fn rot_z((s, c): (f64, f64)) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

impl SphericalWristIk {
    /// The solver of six rows with the structure above, the tip at `tool` in frame {6}.
    pub fn new(rows: [DhRow; 6], tool: Isometry3<f64>) -> Result<Self, IkError> {
        check_finite(&rows)?;
        finite("the tool transform", &isometry_coordinates(&tool))?;
        let right_angle = |row: usize, required| {
            let alpha = rows[row - 1].alpha;
            match alpha.cos().abs() < STRUCTURE_TOLERANCE {
                true => Ok(()),
                false => Err(IkError::Parameter { row, required, found: alpha }),
            }
        };
        let zero = |row: usize, value: f64, required| match value.abs() < STRUCTURE_TOLERANCE {
            true => Ok(()),
            false => Err(IkError::Parameter { row, required, found: value }),
        };
        right_angle(1, "alpha = ±π/2 (joint 2 perpendicular to joint 1)")?;
        if rows[1].alpha.sin().abs() > STRUCTURE_TOLERANCE || rows[1].alpha.cos() < 0.0 {
            return Err(IkError::Parameter {
                row: 2,
                required: "alpha = 0 (joints 2 and 3 parallel)",
                found: rows[1].alpha,
            });
        }
        right_angle(3, "alpha = ±π/2 (joint 4 perpendicular to joint 3)")?;
        right_angle(4, "alpha = ±π/2 (spherical wrist)")?;
        right_angle(5, "alpha = ±π/2 (spherical wrist)")?;
        zero(4, rows[3].a, "a = 0 (spherical wrist)")?;
        zero(5, rows[4].a, "a = 0 (spherical wrist)")?;
        zero(5, rows[4].d, "d = 0 (spherical wrist)")?;
        zero(6, rows[5].a, "a = 0 (spherical wrist)")?;
        if rows[1].a.abs() < STRUCTURE_TOLERANCE {
            return Err(IkError::Parameter { row: 2, required: "an upper arm a ≠ 0", found: rows[1].a });
        }
        let (a3, d4) = (rows[2].a, rows[3].d);
        let forearm = (a3.hypot(d4), (-rows[2].alpha.sin() * d4).atan2(a3));
        if forearm.0 < STRUCTURE_TOLERANCE {
            return Err(IkError::Parameter {
                row: 4, required: "a forearm √(a₃² + d₄²) > 0", found: forearm.0
            });
        }
        let rot_x = |alpha| Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
        let twists =
            [rot_x(rows[0].alpha), rot_x(rows[2].alpha), rot_x(-(rows[3].alpha + rows[4].alpha + rows[5].alpha))];
        let r6 = rows[5];
        let flange_to_wrist = -Vector3::new(0.0, r6.alpha.sin(), r6.alpha.cos()) * r6.d;
        let signs = [rows[0].alpha.sin(), rows[3].alpha.sin(), (rows[3].alpha + rows[4].alpha).cos().signum()];
        Ok(SphericalWristIk { rows, tool_inverse: tool.inverse(), forearm, twists, flange_to_wrist, signs })
    }

    /// Every solution reaching the tip pose `target` (base frame): up to 8; `Err` for a
    /// non-finite target.
    pub fn solve(&self, target: &Isometry3<f64>) -> Result<Solutions<6>, IkError> {
        finite("the target", &isometry_coordinates(target))?;
        let [r1, r2, r3, ..] = &self.rows;
        let [rx1, rx3, wrist_rest] = &self.twists;
        let [s1, s4, sixth_sign] = self.signs;
        let flange = target * self.tool_inverse;
        let r06 = flange.rotation.to_rotation_matrix();
        let wrist = flange.translation.vector + r06 * self.flange_to_wrist;
        let shoulder_offset = r2.d + r3.d;
        let r2_xy = wrist.x * wrist.x + wrist.y * wrist.y;
        let discriminant = r2_xy - shoulder_offset * shoulder_offset;
        if discriminant < -REACH_TOLERANCE * r2_xy.max(shoulder_offset * shoulder_offset) {
            return Err(IkError::Unreachable {
                reason: "wrist centre nearer the z0 axis than the shoulder offset |d2 + d3|",
                by: shoulder_offset.abs() - r2_xy.sqrt(),
            });
        }
        let x1 = discriminant.max(0.0).sqrt();
        let shoulder_singular = x1 < SINGULARITY_TOLERANCE;
        // each reachable shoulder: θ₁, (sin θ₁, cos θ₁) and its elbows
        let mut arms = [None; 2];
        let mut unreachable = None;
        for (arm, x1) in arms.iter_mut().zip([x1, -x1]) {
            let b = [x1, -s1 * shoulder_offset];
            let t1 = angle_between([wrist.x, wrist.y], b);
            // |b| = |(p_x, p_y)| = r (to the reach slack): cos θ₁, sin θ₁ = b · p / r², b × p / r², no trig
            let sin_cos_t1 = match r2_xy > 0.0 {
                true => ((b[0] * wrist.y - b[1] * wrist.x) / r2_xy, (b[0] * wrist.x + b[1] * wrist.y) / r2_xy),
                false => (0.0, 1.0),
            };
            match two_link(r2.a, self.forearm.0, x1 - r1.a, s1 * (wrist.z - r1.d)) {
                Ok(elbows) => *arm = Some((t1, sin_cos_t1, elbows)),
                Err(e) => unreachable = Some(e),
            }
        }
        // θ₂ + θ₃ of the four shoulder-elbow branches, their sines and cosines in one vectorised call
        let branch = |k: usize| arms[k / 2].map(|(_, _, (elbows, _))| elbows[k % 2]);
        let t3 = |[_, gamma]: [f64; 2]| gamma - self.forearm.1;
        let t23: [f64; 4] = core::array::from_fn(|k| branch(k).map_or(0.0, |e| e[0] + t3(e)));
        let (sin23, cos23) = <f64 as crate::Real>::sin_cos_all(t23);
        let mut solutions = Solutions::new();
        for k in 0..4 {
            let Some((t1, sin_cos_t1, (elbows, elbow_singular))) = arms[k / 2] else { continue };
            let elbow = elbows[k % 2];
            let r01 = rot_z(sin_cos_t1) * rx1;
            let r03 = r01 * rot_z((sin23[k], cos23[k])) * rx3;
            let euler = EulerSequence::Zyz.angles(&(r03.inverse() * r06 * wrist_rest));
            let [phi, theta, psi] = euler.angles.into();
            let wrist_singular = theta.min(PI - theta) < SINGULARITY_TOLERANCE; // θ ∈ [0, π]
            let singular = shoulder_singular || elbow_singular || wrist_singular;
            for (t4, t5, t6) in [(phi, theta, psi), (phi + PI, -theta, psi + PI)] {
                solutions.push(&self.rows, [t1, elbow[0], t3(elbow), t4, -s4 * t5, sixth_sign * t6], singular);
            }
        }
        match (solutions.len, unreachable) {
            (0, Some(e)) => Err(e),
            _ => Ok(solutions),
        }
    }
}

#[cfg(feature = "std")]
mod from_dh {
    use super::*;
    use crate::model::dh::{Convention, DhJoint, DhTable};
    use crate::model::JointKind;

    /// The rows of a standard-DH table of `N` revolute joints (`count` says so in an error).
    fn rows<const N: usize>(table: &DhTable, count: &'static str) -> Result<[DhRow; N], IkError> {
        let joints = table.joints.len();
        if table.convention != Convention::Standard {
            return Err(IkError::Shape { required: "the standard (distal) DH convention", joints });
        }
        if joints != N {
            return Err(IkError::Shape { required: count, joints });
        }
        let row = |(i, j): (usize, &DhJoint)| match j.kind {
            JointKind::Prismatic => Err(IkError::Parameter { row: i + 1, required: "a revolute joint", found: j.d }),
            JointKind::Revolute | JointKind::Continuous => {
                Ok(DhRow { a: j.a, alpha: j.alpha, d: j.d, theta_offset: j.theta_offset, limits: j.qlim })
            }
        };
        let rows: Result<Vec<DhRow>, IkError> = table.joints.iter().enumerate().map(row).collect();
        Ok(rows?.try_into().expect("N rows"))
    }

    fn no_tool(table: &DhTable) -> Result<(), IkError> {
        match table.tool {
            None => Ok(()),
            Some(_) => Err(IkError::Shape {
                required: "no tool transform (the planar solvers put the tip at frame {n})",
                joints: table.joints.len(),
            }),
        }
    }

    impl Planar2RIk {
        /// The solver of a standard-DH table of two revolute joints with `α = 0`, no tool.
        ///
        /// ```
        /// use articulate_runtime::ik::closed_form::Planar2RIk;
        /// use articulate_runtime::model::dh::{DhJoint, DhTable};
        /// let table = DhTable::standard("2r")
        ///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
        ///     .joint(DhJoint::revolute(0.8, 0.0, 0.0));
        /// assert!(Planar2RIk::from_dh(&table).is_ok());
        /// let e = Planar2RIk::from_dh(&table.joint(DhJoint::revolute(0.5, 0.0, 0.0))).unwrap_err();
        /// assert_eq!(e.to_string(), "DH table with 3 joints does not fit the solver: exactly 2 joints");
        /// ```
        pub fn from_dh(table: &DhTable) -> Result<Self, IkError> {
            no_tool(table)?;
            Self::new(rows(table, "exactly 2 joints")?)
        }
    }

    impl Planar3RIk {
        /// The solver of a standard-DH table of three revolute joints with `α = 0`, no tool.
        ///
        /// ```
        /// use articulate_runtime::ik::closed_form::Planar3RIk;
        /// use articulate_runtime::model::dh::{DhJoint, DhTable};
        /// let table = DhTable::standard("3r")
        ///     .joint(DhJoint::revolute(1.0, 0.0, 0.0))
        ///     .joint(DhJoint::revolute(0.8, 0.0, 0.0))
        ///     .joint(DhJoint::revolute(0.5, 0.0, 0.0));
        /// assert!(Planar3RIk::from_dh(&table).is_ok());
        /// ```
        pub fn from_dh(table: &DhTable) -> Result<Self, IkError> {
            no_tool(table)?;
            Self::new(rows(table, "exactly 3 joints")?)
        }
    }

    impl SphericalWristIk {
        /// The solver of a standard-DH table of six revolute joints with a spherical
        /// wrist (see the type), its tool transform included.
        pub fn from_dh(table: &DhTable) -> Result<Self, IkError> {
            let tool = table
                .tool
                .as_ref()
                .map_or(Isometry3::identity(), |t| crate::spatial::Transform::from_xyz_rpy(t.xyz, t.rpy).to_isometry());
            Self::new(rows(table, "exactly 6 joints")?, tool)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_fit_the_limits_by_whole_turns() {
        let row = DhRow { limits: Some([-0.8, 3.9]), ..DhRow::new(0.0, 0.0, 0.0) };
        assert_eq!(row.fit(0.5), (0.5, true));
        let (q, ok) = row.fit(3.5);
        assert!(ok && (q - 3.5).abs() < 1e-15, "3.5 stays inside [-0.8, 3.9] instead of wrapping to {q}");
        let (q, ok) = row.fit(-2.0);
        assert!(!ok && (q + 2.0).abs() < 1e-15);
        let offset = DhRow { theta_offset: 0.3, ..DhRow::new(0.0, 0.0, 0.0) };
        assert!((offset.fit(0.3).0).abs() < 1e-15);
    }

    #[test]
    fn two_link_errors_say_why() {
        let far = two_link(1.0, 0.8, 2.0, 0.0).unwrap_err();
        assert!(far.to_string().contains("farther than the two links stretched (by 2.000e-1 m)"), "{far}");
        let near = two_link(1.0, 0.8, 0.1, 0.0).unwrap_err();
        assert!(near.to_string().contains("nearer than the two links folded"), "{near}");
        let (elbows, singular) = two_link(1.0, 0.8, 1.8, 0.0).unwrap();
        assert!(singular && elbows[0] == elbows[1]);
    }

    #[test]
    fn structure_errors_name_the_row() {
        let bad = Planar2RIk::new([DhRow::new(1.0, 0.0, 0.0), DhRow::new(0.8, 0.2, 0.0)]).unwrap_err();
        assert_eq!(bad.to_string(), "DH row 2 does not fit the solver: alpha = 0 (parallel joint axes), found 0.2");
        let h = core::f64::consts::FRAC_PI_2;
        let mut rows = [
            DhRow::new(0.0, h, 0.0),
            DhRow::new(0.4, 0.0, 0.0),
            DhRow::new(0.0, -h, 0.1),
            DhRow::new(0.0, h, 0.4),
            DhRow::new(0.0, -h, 0.0),
            DhRow::new(0.0, 0.0, 0.1),
        ];
        assert!(SphericalWristIk::new(rows, Isometry3::identity()).is_ok());
        rows[4].d = 0.05;
        let e = SphericalWristIk::new(rows, Isometry3::identity()).unwrap_err();
        assert_eq!(e, IkError::Parameter { row: 5, required: "d = 0 (spherical wrist)", found: 0.05 });
        rows[4].d = f64::NAN;
        let e = SphericalWristIk::new(rows, Isometry3::identity()).unwrap_err();
        assert!(matches!(e, IkError::Parameter { row: 5, required: "finite a, alpha, d and offset", .. }), "{e}");
        let e = Planar2RIk::new([DhRow::new(1.0, 0.0, 0.0), DhRow::new(f64::INFINITY, 0.0, 0.0)]).unwrap_err();
        assert_eq!(e, IkError::Parameter { row: 2, required: "finite a, alpha, d and offset", found: f64::INFINITY });
    }

    const H: f64 = core::f64::consts::FRAC_PI_2;

    /// The PUMA 560's table, with the shoulder offset `d₃` given.
    fn puma(d3: f64) -> [DhRow; 6] {
        [
            DhRow::new(0.0, H, 0.0),
            DhRow::new(0.4318, 0.0, 0.0),
            DhRow::new(0.0203, -H, d3),
            DhRow::new(0.0, H, 0.4318),
            DhRow::new(0.0, -H, 0.0),
            DhRow::new(0.0, 0.0, 0.0),
        ]
    }

    /// `Π Rz(qᵢ + θ_offset,i) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`.
    fn fk<const N: usize>(rows: &[DhRow; N], q: &[f64; N]) -> Isometry3<f64> {
        rows.iter().zip(q).fold(Isometry3::identity(), |pose, (row, q)| {
            pose * Isometry3::rotation(Vector3::z() * (q + row.theta_offset))
                * Isometry3::translation(row.a, 0.0, row.d)
                * Isometry3::rotation(Vector3::x() * row.alpha)
        })
    }

    #[test]
    fn non_finite_targets_are_errors() {
        let not_finite = IkError::NonFinite { what: "the target" };
        let two = Planar2RIk::new([DhRow::new(1.0, 0.0, 0.0), DhRow::new(0.8, 0.0, 0.0)]).unwrap();
        for target in [Vector2::new(f64::NAN, 0.0), Vector2::new(1.0, f64::INFINITY)] {
            assert_eq!(two.solve(&target).unwrap_err(), not_finite);
        }
        let three = Planar3RIk::new([DhRow::new(1.0, 0.0, 0.0); 3]).unwrap();
        assert_eq!(three.solve(&Vector2::new(1.0, 1.0), f64::NAN).unwrap_err(), not_finite);
        assert_eq!(three.solve(&Vector2::new(f64::NEG_INFINITY, 1.0), 0.0).unwrap_err(), not_finite);
        let wrist = SphericalWristIk::new(puma(0.15), Isometry3::identity()).unwrap();
        assert_eq!(wrist.solve(&Isometry3::translation(0.5, f64::NAN, 0.2)).unwrap_err(), not_finite);
        let nan_rotation = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
        assert_eq!(
            wrist.solve(&Isometry3::from_parts(Vector3::new(0.5, 0.1, 0.2).into(), nan_rotation)).unwrap_err(),
            not_finite
        );
        let e = SphericalWristIk::new(puma(0.15), Isometry3::translation(0.0, 0.0, f64::NAN)).unwrap_err();
        assert_eq!(e.to_string(), "the tool transform is not finite");
    }

    #[test]
    fn planar_targets_on_the_workspace_boundary_have_finite_solutions() {
        let (l1, l2) = (1.0, 0.8);
        let two = Planar2RIk::new([DhRow::new(l1, 0.0, 0.0), DhRow::new(l2, 0.0, 0.0)]).unwrap();
        let three =
            Planar3RIk::new([DhRow::new(l1, 0.0, 0.0), DhRow::new(l2, 0.0, 0.0), DhRow::new(0.5, 0.0, 0.0)]).unwrap();
        // stretched, folded, and just beyond each within the reach slack
        for radius in [l1 + l2, l1 - l2, (l1 + l2) * (1.0 + 1e-13), (l1 - l2) * (1.0 - 1e-13)] {
            for k in 0..64 {
                let angle = k as f64 * core::f64::consts::TAU / 64.0;
                let target = Vector2::new(angle.cos(), angle.sin()) * radius;
                let solutions = two.solve(&target).unwrap();
                assert!(solutions.iter().all(|s| s.singular && s.q.iter().all(|q| q.is_finite())), "{target}");
                let wrist = target + Vector2::new(0.3f64.cos(), 0.3f64.sin()) * 0.5;
                let solutions = three.solve(&wrist, 0.3).unwrap();
                assert!(solutions.iter().all(|s| s.singular && s.q.iter().all(|q| q.is_finite())), "{wrist}");
            }
        }
        // equal links reaching their base: the shoulder is free
        let equal = Planar2RIk::new([DhRow::new(0.7, 0.0, 0.0); 2]).unwrap();
        let solutions = equal.solve(&Vector2::zeros()).unwrap();
        assert!(solutions.iter().all(|s| s.q.iter().all(|q| q.is_finite())), "{solutions:?}");
    }

    #[test]
    fn puma_singular_poses_have_finite_exact_solutions() {
        let offset = SphericalWristIk::new(puma(0.15), Isometry3::identity()).unwrap();
        let no_offset = SphericalWristIk::new(puma(0.0), Isometry3::identity()).unwrap();
        let stretched = -offset.forearm.1;
        let folded = PI - offset.forearm.1;
        let cases = [
            (offset, [0.1, 0.5, -0.3, 0.2, 0.0, -0.4]),      // wrist: θ₅ = 0
            (offset, [0.1, 0.5, -0.3, 0.2, PI, -0.4]),       // wrist: θ₅ = π
            (offset, [0.3, -0.2, stretched, 0.4, 0.6, 0.1]), // elbow stretched
            (offset, [0.3, -0.2, folded, 0.4, 0.6, 0.1]),    // elbow folded
            (no_offset, [0.0, H, stretched, 0.4, 0.6, 0.1]), // wrist centre on z₀, elbow stretched
            (no_offset, [0.0, H, stretched, 0.0, 0.0, 0.0]), // and the wrist too
            (no_offset, [0.2, 0.4, 0.3 - no_offset.forearm.1, 0.5, 0.7, 0.9]), // regular
        ];
        for (ik, q) in cases {
            let target = fk(&ik.rows, &q);
            let solutions = ik.solve(&target).unwrap();
            assert!(!solutions.is_empty(), "{q:?}");
            for s in solutions.iter() {
                assert!(s.q.iter().all(|q| q.is_finite()), "{q:?}: {s:?}");
                let reached = fk(&ik.rows, &s.q);
                assert!((reached.translation.vector - target.translation.vector).norm() < 1e-6, "{q:?}: {s:?}");
                assert!(reached.rotation.angle_to(&target.rotation) < 1e-6, "{q:?}: {s:?}");
            }
        }
    }
}
