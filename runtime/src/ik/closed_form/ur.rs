//! The UR-type 6R arm: a shoulder offset, three parallel axes (joints 2, 3, 4) and an
//! offset wrist (axes 4 ⟂ 5 and 5 ⟂ 6 meet pairwise, not all three at one point).

use super::{finite, fit_limits, isometry_coordinates, two_link, FitAngle, IkError, Solutions};
use super::{REACH_TOLERANCE, SINGULARITY_TOLERANCE, STRUCTURE_TOLERANCE};
use crate::rotation::wrap_angle;
use core::f64::consts::PI;
use nalgebra::Isometry3;

// f64's sqrt and atan2 without std (libm)
#[cfg(not(feature = "std"))]
use nalgebra::{ComplexField, RealField};

/// How a model's joint position `q` gives the DH angle: `θ = q + offset`, or
/// `θ = −q + offset` when the joint turns the other way about the DH axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrJoint {
    /// The joint turns about `−z` of the DH frame.
    pub reversed: bool,
    /// The DH angle at `q = 0`, rad.
    pub offset: f64,
    /// `[lower, upper]` of `q`, rad; `None`: unlimited.
    pub limits: Option<[f64; 2]>,
}

impl FitAngle for UrJoint {
    fn fit(&self, theta: f64) -> (f64, bool) {
        let q = theta - self.offset;
        fit_limits(wrap_angle(if self.reversed { -q } else { q }), self.limits)
    }
}

/// A UR-type arm in the standard-DH form of Universal Robots' tables,
/// `A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)` with `α = (π/2, 0, 0, π/2, −π/2, 0)`,
/// `a = (a₁, a₂, a₃, 0, 0, 0)` and `d = (d₁, 0, 0, d₄, d₅, d₆)` (lengths signed), placed
/// in a model: tip pose `base · A₁ ⋯ A₆ · tool`, `θ_i` given by [`UrJoint`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrGeometry {
    /// Height of joint 2's axis above frame {0}, along joint 1's axis, m.
    pub d1: f64,
    /// Distance between the axes of joints 1 and 2, m (0 on UR arms).
    pub a1: f64,
    /// Upper arm: from joint 2's axis to joint 3's, m.
    pub a2: f64,
    /// Forearm: from joint 3's axis to joint 4's, m.
    pub a3: f64,
    /// Shoulder offset: the distance along the parallel axes from joint 2's common normal
    /// with joint 1 to joint 5's axis, m.
    pub d4: f64,
    /// From joint 4's axis to joint 6's, along joint 5's axis, m.
    pub d5: f64,
    /// From joint 5's axis to the flange (frame {6}), along joint 6's axis, m.
    pub d6: f64,
    /// DH frame {0} in the model's base frame.
    pub base: Isometry3<f64>,
    /// The model's tip in DH frame {6}.
    pub tool: Isometry3<f64>,
    /// The model's joint conventions and limits.
    pub joints: [UrJoint; 6],
}

/// A 6R arm of the UR type (UR3/5/10/16 and their e-series), all solutions; built from
/// any [`Model`](crate::Model) of that structure with [`UrIk::from_model`] (a URDF, a DH
/// table) or from its [`UrGeometry`]. After Hawkins, "Analytic inverse kinematics for the
/// Universal Robots UR-5/UR-10 arms" (2013), in the model's joint convention.
///
/// With `T = base⁻¹ · target · tool⁻¹ = [x₆ y₆ z₆ | p₆]` in frame {0}:
///
/// - Shoulder: the wrist point `p₅ = p₆ − d₆ z₆` (joints 5 and 6 meet there) lies at `d₄`
///   along `z₁ = (sin θ₁, −cos θ₁, 0)`, so `p₅ = Rz(θ₁) (±√(r² − d₄²), −d₄, ·)`,
///   `r² = p₅ₓ² + p₅ᵧ²`, `θ₁ = atan2(p₅ᵧ, p₅ₓ) − atan2(−d₄, ±√(r² − d₄²))` (`+√` first).
/// - Wrist: `z₆ · z₁ = cos θ₅`, `x₆ · z₁ = sin θ₅ cos θ₆`, `y₆ · z₁ = −sin θ₅ sin θ₆`, so
///   `θ₅ = ±atan2(√((x₆ · z₁)² + (y₆ · z₁)²), z₆ · z₁)` and `θ₆ = atan2(−y₆ · z₁, x₆ · z₁)`
///   (`+ π` for `θ₅ < 0`; `θ₅ ≥ 0` first). At `sin θ₅ = 0` joint 6's axis is parallel to
///   joints 2–4 and one of the four is free: `θ₆ = 0` (`θ₂, θ₃, θ₄` solved for it).
/// - Elbow: joint 4's point `p₄ = p₅ + d₅ (sin θ₆ x₆ + cos θ₆ y₆)` in the plane of the
///   parallel axes, `(x₁ · p₄ − a₁, p₄_z − d₁)`, is the planar 2R of lengths `a₂, a₃`
///   (`θ₂, θ₃`, positive elbow first), and `θ₄ = θ₂₃₄ − θ₂ − θ₃` with `x₄ = cos θ₅ (cos θ₆ x₆
///   − sin θ₆ y₆) − sin θ₅ z₆ = cos θ₂₃₄ x₁ + sin θ₂₃₄ z₀`.
///
/// Solutions come in the order shoulder, wrist, elbow (each branch's first choice first):
/// up to 8, branches out of reach left out, an `Err` when all are. No trigonometric
/// function but the 20 `atan2` of the angles: `sin θ₁, cos θ₁` come from `p₅` and
/// `sin θ₆, cos θ₆` from `x₆ · z₁, y₆ · z₁`.
///
/// ```
/// use articulate_runtime::ik::closed_form::UrIk;
/// use articulate_runtime::model::dh::{DhJoint, DhTable};
/// use articulate_runtime::{GenericRobot, Robot};
/// use std::f64::consts::FRAC_PI_2;
/// let ur10 = DhTable::standard("ur10")
///     .joint(DhJoint::revolute(0.0, FRAC_PI_2, 0.1273))
///     .joint(DhJoint::revolute(-0.612, 0.0, 0.0))
///     .joint(DhJoint::revolute(-0.5723, 0.0, 0.0))
///     .joint(DhJoint::revolute(0.0, FRAC_PI_2, 0.163941))
///     .joint(DhJoint::revolute(0.0, -FRAC_PI_2, 0.1157))
///     .joint(DhJoint::revolute(0.0, 0.0, 0.0922))
///     .build()
///     .map_err(articulate_runtime::Error::from)?;
/// let ik = UrIk::from_model(&ur10)?;
/// assert_eq!(ik.geometry().d4, 0.163941);
/// let robot = GenericRobot::<6>::new(ur10)?;
/// let target = robot.fk(&[0.1, -1.2, 1.5, -0.3, 0.8, -0.4]).to_isometry();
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
pub struct UrIk {
    geometry: UrGeometry,
    /// `base⁻¹` and `tool⁻¹`.
    base_inverse: Isometry3<f64>,
    tool_inverse: Isometry3<f64>,
}

impl UrIk {
    /// The solver of `geometry`: finite numbers, `a₂, a₃ ≠ 0` (an `Err` names the DH row).
    pub fn new(geometry: UrGeometry) -> Result<Self, IkError> {
        let g = &geometry;
        finite("the geometry", &[g.d1, g.a1, g.a2, g.a3, g.d4, g.d5, g.d6])?;
        finite("the geometry", &g.joints.map(|j| j.offset))?;
        finite("the base transform", &isometry_coordinates(&g.base))?;
        finite("the tool transform", &isometry_coordinates(&g.tool))?;
        for (row, a) in [(2, g.a2), (3, g.a3)] {
            if a.abs() < STRUCTURE_TOLERANCE {
                return Err(IkError::Parameter { row, required: "a link length a ≠ 0", found: a });
            }
        }
        Ok(UrIk { geometry, base_inverse: g.base.inverse(), tool_inverse: g.tool.inverse() })
    }

    /// The geometry the solver reads.
    pub fn geometry(&self) -> &UrGeometry {
        &self.geometry
    }

    /// Every solution reaching the tip pose `target` (the model's base frame): up to 8;
    /// `Err` for a non-finite target or one out of reach.
    pub fn solve(&self, target: &Isometry3<f64>) -> Result<Solutions<6>, IkError> {
        finite("the target", &isometry_coordinates(target))?;
        let g = &self.geometry;
        let flange = self.base_inverse * target * self.tool_inverse;
        let r = flange.rotation.to_rotation_matrix().into_inner();
        let (x6, y6, z6) = (r.column(0).into_owned(), r.column(1).into_owned(), r.column(2).into_owned());
        let p5 = flange.translation.vector - z6 * g.d6;
        let r2 = p5.x * p5.x + p5.y * p5.y;
        let discriminant = r2 - g.d4 * g.d4;
        if discriminant < -REACH_TOLERANCE * r2.max(g.d4 * g.d4) {
            return Err(IkError::Unreachable {
                reason: "wrist (joints 5 and 6) nearer the joint 1 axis than the shoulder offset |d4|",
                by: g.d4.abs() - r2.sqrt(),
            });
        }
        let u = discriminant.max(0.0).sqrt();
        let shoulder_singular = u < SINGULARITY_TOLERANCE;
        let mut solutions = Solutions::new();
        let mut unreachable = None;
        for u in [u, -u] {
            let b = [u, -g.d4];
            // θ₁ from b × p and b · p; |b| = r (to the reach slack): sin θ₁, cos θ₁ = b × p / r², b · p / r², no trig
            let (cross, dot) = (b[0] * p5.y - b[1] * p5.x, b[0] * p5.x + b[1] * p5.y);
            let t1 = cross.atan2(dot);
            let (s1, c1) = match r2 > 0.0 {
                true => (cross / r2, dot / r2),
                false => (0.0, 1.0),
            };
            let along_z1 = |v: &nalgebra::Vector3<f64>| v.x * s1 - v.y * c1;
            // cos θ₅ and sin θ₅ (cos θ₆, sin θ₆) for θ₅ ≥ 0
            let (c5, a, b) = (along_z1(&z6), along_z1(&x6), -along_z1(&y6));
            let s5 = (a * a + b * b).sqrt();
            let (c6, s6) = match s5 > 0.0 {
                true => (a / s5, b / s5),
                false => (1.0, 0.0),
            };
            let (t5, t6) = (s5.atan2(c5), s6.atan2(c6));
            let wrist_singular = s5 < SINGULARITY_TOLERANCE;
            // the flipped wrist (−θ₅, θ₆ + π) turns x₄ into −x₄: θ₂₃₄ + π
            let x4 = (x6 * c6 - y6 * s6) * c5 - z6 * s5;
            let t234 = x4.z.atan2(x4.x * c1 + x4.y * s1);
            let y5 = x6 * s6 + y6 * c6;
            for (sign, turn) in [(1.0, 0.0), (-1.0, PI)] {
                let p4 = p5 + y5 * (sign * g.d5);
                match two_link(g.a2, g.a3, p4.x * c1 + p4.y * s1 - g.a1, p4.z - g.d1) {
                    Ok((elbows, elbow_singular)) => {
                        let singular = shoulder_singular || wrist_singular || elbow_singular;
                        for [t2, t3] in elbows {
                            let theta = [t1, t2, t3, t234 + turn - t2 - t3, sign * t5, t6 + turn];
                            solutions.push(&g.joints, theta, singular);
                        }
                    }
                    Err(e) => unreachable = Some(e),
                }
            }
        }
        match (solutions.len, unreachable) {
            (0, Some(e)) => Err(e),
            _ => Ok(solutions),
        }
    }
}

#[cfg(feature = "std")]
mod from_model {
    use super::*;
    use crate::model::Model;
    use crate::spatial::Transform;
    use nalgebra::{Matrix3, Vector3};

    fn mismatch(problem: &'static str, found: f64) -> IkError {
        IkError::Structure { problem, found }
    }

    /// `Ok` when `|value|` is within the structure tolerance of 0 (a NaN is not).
    fn near_zero(value: f64, problem: &'static str) -> Result<(), IkError> {
        match value.abs() <= STRUCTURE_TOLERANCE {
            true => Ok(()),
            false => Err(mismatch(problem, value.abs())),
        }
    }

    /// `v` less its component along the unit `k`, normalised.
    fn perpendicular(v: Vector3<f64>, k: Vector3<f64>) -> Vector3<f64> {
        (v - k * v.dot(&k)).normalize()
    }

    /// The frame of the orthonormal `x`, `z` at `origin`.
    fn frame(x: Vector3<f64>, z: Vector3<f64>, origin: Vector3<f64>) -> Transform<f64> {
        Transform::new(Matrix3::from_columns(&[x, z.cross(&x), z]), origin)
    }

    impl UrIk {
        /// The solver of a model of the UR type: 6 revolute joints in a chain, the tip on
        /// the last; joint 2 perpendicular to joint 1, joints 2, 3 and 4 parallel, joint 5
        /// perpendicular to them and meeting joint 4, joint 6 perpendicular to joint 5 and
        /// meeting it (to 1e-9 in cosines, sines and m). An `Err` names what does not match.
        ///
        /// The DH frames are those of the zero position: `z₀` along joint 1, `x₁ = z₀ × ω₂`,
        /// `z₁ = z₂ = z₃ = x₁ × z₀`, `z₄` and `z₅` along joints 5 and 6, `x₄ = z₃ × z₄`,
        /// `x₅ = x₆ = z₅ × z₄` (the axes orthogonalised in this order); frame {0} is on
        /// joint 1's axis at the foot of the base origin, `x₀` the base's x (its y if x is
        /// within 26° of `z₀`) made perpendicular to `z₀`; `x₂`, `x₃` point from axis to axis,
        /// signed so that `x₂ · x₁, x₃ · x₂ ≥ 0` (the UR tables' `a₂, a₃ < 0`). The joints'
        /// offsets are the angles from `x_{i−1}` to `x_i` about `z_{i−1}`, and
        /// [`UrJoint::reversed`] says a joint's axis is `−z_{i−1}`.
        pub fn from_model(model: &Model) -> Result<Self, IkError> {
            if model.dof() != 6 {
                return Err(mismatch("it needs 6 joints, it has", model.dof() as f64));
            }
            // each joint's axis ω and a point on it at q = 0, in the base frame
            let mut pose = Transform::identity();
            let mut axes = [(Vector3::zeros(), Vector3::zeros()); 6];
            for (i, joint) in model.joints.iter().enumerate() {
                if joint.parent != i.checked_sub(1) {
                    return Err(mismatch("a joint is not moved by the one before it: joint", (i + 1) as f64));
                }
                if !joint.kind.is_rotational() {
                    return Err(mismatch("a joint is prismatic: joint", (i + 1) as f64));
                }
                pose = pose.compose(&joint.placement);
                axes[i] = (pose.rot * joint.axis, pose.trans);
            }
            let tip = model.tip_frame();
            if tip.joint != Some(5) {
                let found = tip.joint.map_or(0.0, |j| (j + 1) as f64);
                return Err(mismatch("the tip does not move with joint 6 but with joint (0: the base)", found));
            }
            let tip = pose.compose(&tip.placement);
            let [(w1, p1), (w2, p2), (w3, p3), (w4, p4), (w5, p5), (w6, p6)] = axes;

            near_zero(w1.dot(&w2), "joints 1 and 2 are not perpendicular: the cosine of their angle is")?;
            let z0 = w1;
            let x1 = z0.cross(&w2).normalize();
            let z1 = x1.cross(&z0);
            let sine = w3.cross(&z1).norm().max(w4.cross(&z1).norm());
            near_zero(sine, "joints 2, 3 and 4 are not parallel: the sine of their largest angle is")?;
            near_zero(w5.dot(&z1), "joints 4 and 5 are not perpendicular: the cosine of their angle is")?;
            let z4 = perpendicular(w5, z1);
            near_zero(w6.dot(&z4), "joints 5 and 6 are not perpendicular: the cosine of their angle is")?;
            let z5 = perpendicular(w6, z4);
            let (x4, x5) = (z1.cross(&z4), z5.cross(&z4));

            let o0 = p1 - z0 * p1.dot(&z0);
            let x0 = perpendicular(if z0.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() }, z0);
            let (d1, a1) = ((p2 - o0).dot(&z0), (p2 - o0).dot(&x1));
            let o1 = o0 + z0 * d1 + x1 * a1;
            // between parallel axes: the signed length a and its x, from `origin` to the axis through `point`
            let link = |origin: Vector3<f64>, point: Vector3<f64>, x_before: Vector3<f64>, problem| {
                let v = point - origin;
                let v = v - z1 * v.dot(&z1);
                match v.norm() > STRUCTURE_TOLERANCE {
                    true => {
                        Ok(if v.dot(&x_before) < 0.0 { (-v.norm(), -v.normalize()) } else { (v.norm(), v.normalize()) })
                    }
                    false => Err(mismatch(problem, v.norm())),
                }
            };
            let (a2, x2) = link(o1, p3, x1, "the axes of joints 2 and 3 coincide: their distance (m) is")?;
            let o2 = o1 + x2 * a2;
            let (a3, x3) = link(o2, p4, x2, "the axes of joints 3 and 4 coincide: their distance (m) is")?;
            let o3 = o2 + x3 * a3;
            near_zero((p5 - o3).dot(&x4), "the axes of joints 4 and 5 do not meet: their distance (m) is")?;
            let d4 = (p5 - o3).dot(&z1);
            let o4 = o3 + z1 * d4;
            near_zero((p6 - o4).dot(&x5), "the axes of joints 5 and 6 do not meet: their distance (m) is")?;
            let d5 = (p6 - o4).dot(&z4);
            let o5 = o4 + z4 * d5;
            let d6 = (tip.trans - o5).dot(&z5);
            let flange = frame(x5, z5, o5 + z5 * d6);

            let (xs, zs, ws) = ([x0, x1, x2, x3, x4, x5, x5], [z0, z1, z1, z1, z4, z5], [w1, w2, w3, w4, w5, w6]);
            let joints = core::array::from_fn(|i| UrJoint {
                reversed: ws[i].dot(&zs[i]) < 0.0,
                offset: xs[i].cross(&xs[i + 1]).dot(&zs[i]).atan2(xs[i].dot(&xs[i + 1])),
                limits: model.joints[i].limits.map(|l| [l.lower, l.upper]),
            });
            let base = frame(x0, z0, o0).to_isometry();
            Self::new(UrGeometry {
                d1,
                a1,
                a2,
                a3,
                d4,
                d5,
                d6,
                base,
                tool: flange.inverse().compose(&tip).to_isometry(),
                joints,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_checks_the_geometry() {
        let joint = UrJoint { reversed: false, offset: 0.0, limits: None };
        let ur5 = UrGeometry {
            d1: 0.089159,
            a1: 0.0,
            a2: -0.425,
            a3: -0.39225,
            d4: 0.10915,
            d5: 0.09465,
            d6: 0.0823,
            base: Isometry3::identity(),
            tool: Isometry3::identity(),
            joints: [joint; 6],
        };
        assert!(UrIk::new(ur5).is_ok());
        let e = UrIk::new(UrGeometry { a3: 0.0, ..ur5 }).unwrap_err();
        assert_eq!(e.to_string(), "DH row 3 does not fit the solver: a link length a ≠ 0, found 0");
        let e = UrIk::new(UrGeometry { d5: f64::NAN, ..ur5 }).unwrap_err();
        assert_eq!(e, IkError::NonFinite { what: "the geometry" });
        let e = UrIk::new(UrGeometry { tool: Isometry3::translation(f64::INFINITY, 0.0, 0.0), ..ur5 }).unwrap_err();
        assert_eq!(e, IkError::NonFinite { what: "the tool transform" });
    }
}
