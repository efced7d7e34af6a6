//! Symbolic evaluation: each algorithm of the generic engine, run over [`Expr`]
//! on one model, becomes a [`Function`] — its arguments, the recorded graph and
//! the outputs. Only the nodes the outputs need are kept (dead values dropped).

use crate::expr::{record, Expr, Graph, Node, Unnegated};
use articulate_model::algorithms as alg;
use articulate_model::algorithms::ldlt;
pub use articulate_model::algorithms::Formulation;
use articulate_model::floating::{self as fl, FloatingData};
use articulate_model::model::{Model, Problem};
use articulate_model::spatial::Transform;
use articulate_model::{Data, Error, Real};

/// What a function computes; also its name in generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// `fk`: the tip frame's pose in the base frame.
    Fk,
    /// `frame_poses`: every frame's pose in the base frame.
    FramePoses,
    /// `jacobian`: the tip's geometric Jacobian, 6 × DoF.
    Jacobian,
    /// `jacobian_dot_times_qd`: the tip's acceleration bias `J̇ q̇`.
    JacobianDotTimesQd,
    /// `mass_matrix`: the joint-space inertia matrix `M(q)`.
    MassMatrix,
    /// `rnea`: inverse dynamics, the joint torques (forces) `τ`.
    Rnea,
    /// `gravity`: the gravity torques `g(q)`.
    Gravity,
    /// `coriolis`: the Coriolis matrix `C(q, q̇)`.
    Coriolis,
    /// `forward_dynamics`: the joint accelerations `q̈`.
    ForwardDynamics,
    /// `kinetic_energy`, J.
    KineticEnergy,
    /// `potential_energy` (gravity's), J.
    PotentialEnergy,
    /// `christoffel`: the Christoffel symbols `Γ_k = [c_ijk]_ij`, `n³` outputs
    /// (not in the default set).
    Christoffel,
    /// `rnea_derivatives`: `∂τ/∂q` and `∂τ/∂q̇` of RNEA (not in the default set;
    /// [`Kind::DERIVATIVES`]).
    RneaDerivatives,
    /// `forward_dynamics_derivatives`: `q̈`, `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ = M⁻¹`.
    ForwardDynamicsDerivatives,
    /// `gravity_derivatives`: `∂g/∂q`.
    GravityDerivatives,
    /// `inverse_mass_matrix`: `M(q)⁻¹`.
    InverseMassMatrix,
    /// `nonlinear_effects`: `C(q, v) v + g(q)` (floating base).
    NonlinearEffects,
    /// `frame_jacobians`: the Jacobians of the contact frames (floating base).
    FrameJacobians,
    /// `frame_jacobians_dot_times_v`: `J̇ v` of the contact frames (floating base).
    FrameJacobiansDotTimesV,
    /// `center_of_mass`: the centre of mass in the world (floating base).
    CenterOfMass,
    /// `center_of_mass_jacobian`: `ċ = J_c v` (floating base).
    CenterOfMassJacobian,
    /// `centroidal_momentum_matrix`: `A_g(q)` (floating base).
    CentroidalMomentumMatrix,
    /// `centroidal_momentum`: `h_g = A_g v` (floating base).
    CentroidalMomentum,
    /// `solve_mass_matrix`: `M⁻¹ b` for `M` as `mass_matrix` returns it (floating base).
    SolveMassMatrix,
}

impl Kind {
    /// What `robot!` generates by default, and what the `Robot` trait needs.
    pub const DEFAULT: [Kind; 11] = [
        Kind::Fk,
        Kind::FramePoses,
        Kind::Jacobian,
        Kind::JacobianDotTimesQd,
        Kind::MassMatrix,
        Kind::Rnea,
        Kind::Gravity,
        Kind::Coriolis,
        Kind::ForwardDynamics,
        Kind::KineticEnergy,
        Kind::PotentialEnergy,
    ];

    /// The derivatives of the dynamics (the runtime's `Derivatives` trait,
    /// implemented when these and the default ones are all generated): what
    /// `derivatives = true` adds.
    pub const DERIVATIVES: [Kind; 4] =
        [Kind::RneaDerivatives, Kind::ForwardDynamicsDerivatives, Kind::GravityDerivatives, Kind::InverseMassMatrix];

    /// What `robot!(.., floating = true)` generates: the runtime's
    /// `FloatingRobot` trait, traced by [`trace_floating`].
    pub const FLOATING: [Kind; 15] = [
        Kind::FramePoses,
        Kind::FrameJacobians,
        Kind::FrameJacobiansDotTimesV,
        Kind::MassMatrix,
        Kind::Rnea,
        Kind::Gravity,
        Kind::NonlinearEffects,
        Kind::ForwardDynamics,
        Kind::CenterOfMass,
        Kind::CenterOfMassJacobian,
        Kind::CentroidalMomentumMatrix,
        Kind::CentroidalMomentum,
        Kind::KineticEnergy,
        Kind::PotentialEnergy,
        Kind::SolveMassMatrix,
    ];

    /// What `derivatives = true` adds on a floating base (the runtime's
    /// `FloatingDerivatives` trait): RNEA's derivatives by the analytical
    /// recursions, `M⁻¹` by `Lᵀ D L`, and forward dynamics' derivatives of them.
    pub const FLOATING_DERIVATIVES: [Kind; 3] =
        [Kind::RneaDerivatives, Kind::ForwardDynamicsDerivatives, Kind::InverseMassMatrix];

    /// Every fixed-base kind: the default ones, then those generated only when asked for.
    pub const ALL: [Kind; 16] = {
        let mut all = [Kind::Christoffel; 16];
        let mut i = 0;
        while i < Kind::DEFAULT.len() {
            all[i] = Kind::DEFAULT[i];
            i += 1;
        }
        let mut j = 0;
        while j < Kind::DERIVATIVES.len() {
            all[Kind::DEFAULT.len() + 1 + j] = Kind::DERIVATIVES[j];
            j += 1;
        }
        all
    };

    /// The generated function's name (and the `functions = [...]` option's).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Fk => "fk",
            Kind::FramePoses => "frame_poses",
            Kind::Jacobian => "jacobian",
            Kind::JacobianDotTimesQd => "jacobian_dot_times_qd",
            Kind::MassMatrix => "mass_matrix",
            Kind::Rnea => "rnea",
            Kind::Gravity => "gravity",
            Kind::Coriolis => "coriolis",
            Kind::ForwardDynamics => "forward_dynamics",
            Kind::KineticEnergy => "kinetic_energy",
            Kind::PotentialEnergy => "potential_energy",
            Kind::Christoffel => "christoffel",
            Kind::RneaDerivatives => "rnea_derivatives",
            Kind::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Kind::GravityDerivatives => "gravity_derivatives",
            Kind::InverseMassMatrix => "inverse_mass_matrix",
            Kind::NonlinearEffects => "nonlinear_effects",
            Kind::FrameJacobians => "frame_jacobians",
            Kind::FrameJacobiansDotTimesV => "frame_jacobians_dot_times_v",
            Kind::CenterOfMass => "center_of_mass",
            Kind::CenterOfMassJacobian => "center_of_mass_jacobian",
            Kind::CentroidalMomentumMatrix => "centroidal_momentum_matrix",
            Kind::CentroidalMomentum => "centroidal_momentum",
            Kind::SolveMassMatrix => "solve_mass_matrix",
        }
    }

    /// The fixed-base kind whose generated function is called `name`.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The generated functions this one calls instead of unrolling them again
    /// (they are generated with it): forward dynamics' derivatives are
    /// `q̈ = M⁻¹ (τ − h)` from `M⁻¹` and `rnea` at `q̈ = 0`, RNEA's derivatives
    /// at that `q̈`, multiplied by `M⁻¹`; one straight-line function of all of
    /// it would cost as much to run and twice as much to compile.
    pub fn calls(self) -> &'static [Kind] {
        match self {
            Kind::ForwardDynamicsDerivatives => &[Kind::Rnea, Kind::RneaDerivatives, Kind::InverseMassMatrix],
            _ => &[],
        }
    }

    /// The joint-space arguments of the fixed-base function, in order.
    pub fn args(self) -> &'static [&'static str] {
        match self {
            Kind::CenterOfMass | Kind::CenterOfMassJacobian | Kind::CentroidalMomentumMatrix | Kind::FrameJacobians => {
                &["q"]
            }
            Kind::NonlinearEffects | Kind::FrameJacobiansDotTimesV | Kind::CentroidalMomentum => &["q", "qd"],
            Kind::SolveMassMatrix => &["m", "b"],
            Kind::Fk
            | Kind::FramePoses
            | Kind::Jacobian
            | Kind::MassMatrix
            | Kind::Gravity
            | Kind::PotentialEnergy
            | Kind::Christoffel
            | Kind::GravityDerivatives
            | Kind::InverseMassMatrix => &["q"],
            Kind::JacobianDotTimesQd | Kind::Coriolis | Kind::KineticEnergy => &["q", "qd"],
            Kind::Rnea | Kind::RneaDerivatives => &["q", "qd", "qdd"],
            Kind::ForwardDynamics | Kind::ForwardDynamicsDerivatives => &["q", "qd", "tau"],
        }
    }

    /// The arguments of the function generated for `model`: `q`, `qd`, `qdd`
    /// or `tau` of `dof` entries on a fixed base; on a floating one (Pinocchio's
    /// layout) `q` of `nq`, then `v`, `a` or `tau` of `nv`.
    pub fn arguments(self, model: &Model) -> Vec<Argument> {
        let floating = model.is_floating();
        let (n, nq, nv) = (model.dof(), model.dof() + 7, model.dof() + 6);
        self.args()
            .iter()
            .map(|&name| match (floating, name) {
                (false, _) => Argument { name, len: n },
                (true, "q") => Argument { name, len: nq },
                (true, "m") => Argument { name, len: nv * nv },
                (true, "qd") => Argument { name: "v", len: nv },
                (true, "qdd") => Argument { name: "a", len: nv },
                (true, _) => Argument { name, len: nv },
            })
            .collect()
    }

    /// Whether its outputs read the inertias only through the Lagrangian, so
    /// that it may be traced on the [regrouped](Model::regrouped) model.
    pub fn joint_space_dynamics(self) -> bool {
        matches!(
            self,
            Kind::MassMatrix
                | Kind::NonlinearEffects
                | Kind::Rnea
                | Kind::Gravity
                | Kind::Coriolis
                | Kind::ForwardDynamics
                | Kind::KineticEnergy
                | Kind::Christoffel
                | Kind::RneaDerivatives
                | Kind::ForwardDynamicsDerivatives
                | Kind::GravityDerivatives
                | Kind::InverseMassMatrix
        )
    }

    /// The equation, for the doc comment.
    pub fn doc(self) -> &'static str {
        match self {
            Kind::Fk => "Pose of the tip frame in the base frame, `⁰T_tip(q)`.",
            Kind::FramePoses => "Poses of every frame in the base frame, in the model's frame order, stored into `out`.",
            Kind::Jacobian => {
                "Geometric Jacobian of the tip, `[v; ω] = J(q) q̇` (linear velocity of the tip's origin, then angular velocity, in the base frame)."
            }
            Kind::JacobianDotTimesQd => "`J̇(q, q̇) q̇`: the tip's acceleration `[a; ω̇]` at `q̈ = 0`.",
            Kind::MassMatrix => "Joint-space inertia matrix `M(q)` (composite-rigid-body algorithm).",
            Kind::Rnea => "Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` (recursive Newton–Euler).",
            Kind::Gravity => "Gravity torques `g(q)`.",
            Kind::Coriolis => "Coriolis matrix `C(q, q̇)` of the Christoffel symbols, with `Ṁ = C + Cᵀ`.",
            Kind::ForwardDynamics => {
                "Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` (an unrolled `Lᵀ D L` solve of the mass matrix)."
            }
            Kind::KineticEnergy => "Kinetic energy `½ q̇ᵀ M(q) q̇`.",
            Kind::PotentialEnergy => "Potential energy `−Σᵢ mᵢ gᵀ cᵢ(q)`.",
            Kind::Christoffel => {
                "Christoffel symbols of the first kind, `Γ_k = [c_ijk]_ij` with `c_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)` and `C(q, q̇) = Σ_k q̇_k Γ_k`."
            }
            Kind::RneaDerivatives => {
                "`∂τ/∂q` and `∂τ/∂q̇` of inverse dynamics `τ = RNEA(q, q̇, q̈)` (`∂τ/∂q̈ = M(q)`; analytical, Carpentier & Mansard 2018)."
            }
            Kind::ForwardDynamicsDerivatives => {
                "Forward dynamics `q̈` and its derivatives `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇` (RNEA's at `q̈`), `∂q̈/∂τ = M⁻¹`: `q̈ = M⁻¹ (τ − h)` from `inverse_mass_matrix` and `rnea` at `q̈ = 0`, `rnea_derivatives` at `q̈`, and the two products."
            }
            Kind::GravityDerivatives => "`∂g/∂q` of the gravity torques.",
            Kind::InverseMassMatrix => "The inverse of the joint-space inertia matrix, `M(q)⁻¹` (an unrolled `Lᵀ D L`).",
            Kind::NonlinearEffects => "Nonlinear effects `C(q, v) v + g(q)`: RNEA at `a = 0`.",
            Kind::FrameJacobians => {
                "Jacobians of the contact frames, `[ṗ; ω] = J(q) v` (linear velocity of each frame's origin, then angular velocity, world axes), in `FRAME_NAMES` order."
            }
            Kind::FrameJacobiansDotTimesV => {
                "`J̇(q, v) v` of each contact frame: its acceleration `[a; ω̇]` at `a = 0`, without gravity."
            }
            Kind::CenterOfMass => "Centre of mass in the world, `c = Σᵢ mᵢ cᵢ / Σᵢ mᵢ`.",
            Kind::CenterOfMassJacobian => "Jacobian of the centre of mass, `ċ = J_c(q) v`.",
            Kind::CentroidalMomentumMatrix => {
                "Centroidal momentum matrix `A_g(q)`: `h_g = A_g v`, rows linear then angular momentum about the centre of mass, world axes."
            }
            Kind::CentroidalMomentum => "Centroidal momentum `h_g = A_g(q) v` (`centroidal_momentum_matrix` times `v`).",
            Kind::SolveMassMatrix => {
                "`M⁻¹ b` for a mass matrix `m` of this robot (column-major, as `mass_matrix` returns it): an unrolled `Lᵀ D L` factorisation that eliminates from the leaves to the base, so that the zeros between branches stay zeros (the lower triangle is read)."
            }
        }
    }

    /// The equation on a floating base, where it differs from [`Kind::doc`].
    pub fn floating_doc(self) -> &'static str {
        match self {
            Kind::FramePoses => "Poses of the contact frames in the world, in `FRAME_NAMES` order, stored into `out`.",
            Kind::MassMatrix => "Mass matrix `M(q)`, `nv × nv`, the base's six rows and columns first (composite-rigid-body algorithm).",
            Kind::Rnea => "Inverse dynamics `τ = M(q) a + C(q, v) v + g(q)`: the spatial force on the base (base axes), then the joint torques (recursive Newton–Euler).",
            Kind::Gravity => "Gravity `g(q)`: the force on the base and the joint torques that hold the robot still.",
            Kind::ForwardDynamics => "Forward dynamics `a = M(q)⁻¹ (τ − C(q, v) v − g(q))`: `mass_matrix`, `nonlinear_effects` and `solve_mass_matrix` (`Lᵀ D L`, from the leaves to the base).",
            Kind::KineticEnergy => "Kinetic energy `½ vᵀ M(q) v`.",
            Kind::RneaDerivatives => "`∂τ/∂q` and `∂τ/∂v` of inverse dynamics `τ = RNEA(q, v, a)`, `q` in its tangent (column `c` along `q ⊕ ε e_c`: the base's displacement and rotation in base axes, then the joints; Pinocchio's convention); `∂τ/∂a = M(q)` (analytical, Carpentier & Mansard 2018).",
            Kind::ForwardDynamicsDerivatives => "Forward dynamics `a` and its derivatives `∂a/∂q = −M⁻¹ ∂τ/∂q` (`q` in its tangent), `∂a/∂v = −M⁻¹ ∂τ/∂v` (RNEA's at `a`), `∂a/∂τ = M⁻¹`: `a = M⁻¹ (τ − h)` from `inverse_mass_matrix` and `nonlinear_effects`, `rnea_derivatives` at `a`, and the two products.",
            Kind::InverseMassMatrix => "The inverse of the mass matrix, `M(q)⁻¹` (`Lᵀ D L` from the leaves to the base, on unit right-hand sides).",
            Kind::PotentialEnergy => "Potential energy `−m gᵀ c(q)`.",
            k => k.doc(),
        }
    }
}

/// An argument of a generated function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Argument {
    /// Its name in the generated code.
    pub name: &'static str,
    /// How many entries it has.
    pub len: usize,
}

/// How the outputs are laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One number.
    Scalar,
    /// A column vector of this length.
    Vector(usize),
    /// A matrix, outputs in column-major order.
    Matrix(usize, usize),
    /// One pose: the rotation row-major, then the translation.
    Pose,
    /// Poses, each laid out as [`Shape::Pose`].
    Poses(usize),
    /// `k` matrices of `r × c`, one after the other, each column-major: `(k, r, c)`.
    Matrices(usize, usize, usize),
    /// The runtime's `RneaDerivatives` of `n` joints: `∂τ/∂q`, then `∂τ/∂q̇`, each column-major.
    RneaDerivatives(usize),
    /// The runtime's `ForwardDynamicsDerivatives` of `n` joints: `q̈`, then
    /// `∂q̈/∂q`, `∂q̈/∂q̇`, `M⁻¹`, each column-major.
    ForwardDynamicsDerivatives(usize),
}

/// One algorithm on one model, as an expression graph.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which algorithm.
    pub kind: Kind,
    /// The model's degrees of freedom (its joints; a floating base adds six).
    pub dof: usize,
    /// The arguments, in order ([`Kind::arguments`]).
    pub args: Vec<Argument>,
    /// Whether it is a floating-base function (traced by [`trace_floating`]).
    pub floating: bool,
    /// The expression graph, only the nodes the outputs need.
    pub graph: Graph,
    /// The output nodes, laid out as `shape` says.
    pub outputs: Vec<Expr>,
    /// How the outputs form the return value.
    pub shape: Shape,
    /// The Newton–Euler formulation traced, for the functions built on RNEA:
    /// the cheaper of the two ([`trace`]).
    pub formulation: Option<Formulation>,
    /// Derivatives by [`forward_mode`] differentiation of the traced function
    /// (else by the engine's analytical recursions): the cheaper ([`trace`]).
    pub forward_mode: bool,
    /// What the emitted function costs when it is not the graph itself but
    /// calls other generated functions ([`Kind::calls`]): their counts and its own.
    pub composed: Option<Counts>,
}

fn pose_entries(x: &Transform<Expr>, out: &mut Vec<Expr>) {
    for r in 0..3 {
        for c in 0..3 {
            out.push(x.rot[(r, c)]);
        }
    }
    out.extend(x.trans.iter().copied());
}

/// Traces `kind` on `model` (the joint-space dynamics on its regrouped
/// inertial parameters, see [`Kind::joint_space_dynamics`]), keeping the
/// alternative of fewer operations where there are two: RNEA, gravity and
/// forward dynamics in either Newton–Euler formulation; the derivatives of
/// RNEA and gravity by the analytical recursions or by [`forward_mode`] over
/// the traced function; the Coriolis matrix by Echeandia & Wensing's sums or
/// as `½ ∂h/∂q̇`, the forward mode of `h = C q̇ + g` (on the UR5 629
/// operations against 1390, on the Panda 3044 against 2775). An `Err` where
/// the engine finds the model singular (a pivot of `M` that is the constant 0).
pub fn trace(model: &Model, kind: Kind) -> Result<Function, Error> {
    if kind.joint_space_dynamics() {
        cheapest(&model.regrouped(), kind)
    } else {
        trace_in(model, kind, None)
    }
}

/// [`trace`]'s choice among the alternatives of `kind`.
fn cheapest(model: &Model, kind: Kind) -> Result<Function, Error> {
    let cheaper = |a: Function, b: Function| if b.counts().operations() < a.counts().operations() { b } else { a };
    let differentiated = |model: &Model, of: Kind, args: &[usize]| -> Result<Function, Error> {
        Ok(Function { kind, forward_mode: true, ..forward_mode(&cheapest(model, of)?, args) })
    };
    Ok(match kind {
        Kind::Rnea | Kind::NonlinearEffects | Kind::Gravity | Kind::ForwardDynamics => cheaper(
            trace_in(model, kind, Some(Formulation::Spatial))?,
            trace_in(model, kind, Some(Formulation::Classical))?,
        ),
        Kind::RneaDerivatives => cheaper(trace_in(model, kind, None)?, differentiated(model, Kind::Rnea, &[0, 1])?),
        Kind::GravityDerivatives => cheaper(trace_in(model, kind, None)?, differentiated(model, Kind::Gravity, &[0])?),
        Kind::Coriolis => {
            let c = differentiated(&half_inertias(model), Kind::NonlinearEffects, &[1])?;
            cheaper(trace_in(model, kind, None)?, Function { shape: Shape::Matrix(model.dof(), model.dof()), ..c })
        }
        _ => trace_in(model, kind, None)?,
    })
}

/// `model` with every body's inertia halved (exactly, in binary): its
/// `h = C q̇ + g` is half the model's, so `∂h/∂q̇` on it is the Christoffel
/// `C` (`hᵢ = Σⱼₖ Γᵢⱼₖ q̇ⱼ q̇ₖ` with `Γᵢⱼₖ = Γᵢₖⱼ`, so `∂hᵢ/∂q̇ⱼ = 2 Cᵢⱼ`), with
/// the ½ folded into the constants.
fn half_inertias(model: &Model) -> Model {
    let mut half = model.clone();
    for inertia in half.joints.iter_mut().map(|j| &mut j.inertia) {
        inertia.mass *= 0.5;
        inertia.first_moment *= 0.5;
        inertia.rot *= 0.5;
    }
    half
}

/// Traces `kind`, by RNEA in `formulation` where it reads RNEA.
fn trace_in(model: &Model, kind: Kind, formulation: Option<Formulation>) -> Result<Function, Error> {
    let args = kind.arguments(model);
    let (graph, result) = record(|| {
        let mut data = if kind == Kind::Christoffel { Data::with_christoffel(model) } else { Data::new(model) };
        evaluate(model, kind, formulation.unwrap_or(Formulation::Spatial), &mut data, &inputs(&args))
    });
    let (outputs, shape) = result?;
    Ok(Function::new(kind, model.dof(), args, false, graph, outputs, shape, formulation))
}

/// The symbolic inputs of `args`: entry `i` of argument `a` is `Expr::input(a, i)`.
fn inputs(args: &[Argument]) -> Vec<Vec<Expr>> {
    args.iter().enumerate().map(|(a, arg)| (0..arg.len).map(|i| Expr::input(a, i)).collect()).collect()
}

impl Function {
    /// A traced function, its graph cut down to what `outputs` need.
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: Kind,
        dof: usize,
        args: Vec<Argument>,
        floating: bool,
        graph: Graph,
        mut outputs: Vec<Expr>,
        shape: Shape,
        formulation: Option<Formulation>,
    ) -> Self {
        let graph = live(&graph, &mut outputs);
        Function { kind, dof, args, floating, graph, outputs, shape, formulation, forward_mode: false, composed: None }
    }
}

/// Traces `kind`, one of [`Kind::FLOATING`], on the floating-base `model`
/// (Pinocchio's layout, [`articulate_model::floating`]), for the contact
/// frames `frames` (indices into `model.frames`); the dynamics on its
/// regrouped inertial parameters, as [`trace`] does. An `Err` for a fixed-base
/// model, an unknown frame or a singular base.
///
/// # Panics
/// For a kind in neither [`Kind::FLOATING`] nor [`Kind::FLOATING_DERIVATIVES`].
pub fn trace_floating(model: &Model, kind: Kind, frames: &[usize]) -> Result<Function, Error> {
    match kind {
        Kind::Rnea | Kind::NonlinearEffects | Kind::Gravity => {
            let spatial = trace_floating_in(model, kind, frames, Formulation::Spatial)?;
            let classical = trace_floating_in(model, kind, frames, Formulation::Classical)?;
            let cheaper = classical.counts().operations() < spatial.counts().operations();
            Ok(if cheaper { classical } else { spatial })
        }
        // generated as a call of `nonlinear_effects`: in its formulation
        Kind::ForwardDynamics => {
            let h = trace_floating(model, Kind::NonlinearEffects, frames)?;
            trace_floating_in(model, kind, frames, h.formulation.unwrap_or(Formulation::Spatial))
        }
        _ => trace_floating_in(model, kind, frames, Formulation::Spatial),
    }
}

/// [`trace_floating`] with RNEA in `formulation`.
fn trace_floating_in(model: &Model, kind: Kind, frames: &[usize], formulation: Formulation) -> Result<Function, Error> {
    assert!(
        Kind::FLOATING.contains(&kind) || Kind::FLOATING_DERIVATIVES.contains(&kind),
        "{kind:?} has no floating-base form"
    );
    if !model.is_floating() {
        return Err(Problem::FixedBase.into());
    }
    if let Some(&k) = frames.iter().find(|&&k| k >= model.frames.len()) {
        return Err(Problem::UnknownFrameIndex { index: k, frames: model.frames.len() }.into());
    }
    let regrouped;
    let traced_on = if kind.joint_space_dynamics() {
        regrouped = model.regrouped();
        &regrouped
    } else {
        model
    };
    let args = kind.arguments(model);
    // M's constant entries (its zeros between branches, the base's mass) as constants, for the solve
    let constants: Vec<Option<f64>> = match kind {
        Kind::SolveMassMatrix => {
            let m = trace_floating(model, Kind::MassMatrix, frames)?;
            m.outputs
                .iter()
                .map(|&o| if let Node::Const(c) = m.graph.node(o) { Some(f64::from_bits(c)) } else { None })
                .collect()
        }
        _ => vec![],
    };
    let (graph, result) = record(|| {
        let mut inputs = inputs(&args);
        for (m, c) in inputs[0].iter_mut().zip(&constants) {
            if let Some(c) = c {
                *m = Expr::constant(*c);
            }
        }
        evaluate_floating(traced_on, kind, frames, formulation, &mut FloatingData::new(traced_on), &inputs)
    });
    let (outputs, shape) = result?;
    let newton_euler = matches!(kind, Kind::Rnea | Kind::NonlinearEffects | Kind::Gravity | Kind::ForwardDynamics);
    Ok(Function::new(kind, model.dof(), args, true, graph, outputs, shape, newton_euler.then_some(formulation)))
}

/// The outputs of the floating-base `kind`.
fn evaluate_floating(
    model: &Model,
    kind: Kind,
    frames: &[usize],
    formulation: Formulation,
    data: &mut FloatingData<Expr>,
    args: &[Vec<Expr>],
) -> Result<(Vec<Expr>, Shape), Error> {
    let nv = fl::nv(model);
    let mut out = vec![];
    let shape = match kind {
        Kind::FramePoses => {
            fl::forward_kinematics(model, data, &args[0])?;
            frames.iter().for_each(|&k| pose_entries(&data.frame_poses[k], &mut out));
            Shape::Poses(frames.len())
        }
        Kind::FrameJacobians => {
            for &k in frames {
                out.extend(fl::frame_jacobian(model, data, &args[0], k)?.iter().copied());
            }
            Shape::Matrices(frames.len(), 6, nv)
        }
        Kind::FrameJacobiansDotTimesV => {
            for &k in frames {
                out.extend(fl::frame_jacobian_dot_times_v(model, data, &args[0], &args[1], k)?.iter().copied());
            }
            Shape::Matrices(frames.len(), 6, 1)
        }
        Kind::MassMatrix => {
            out.extend(fl::crba(model, data, &args[0])?.iter().copied());
            Shape::Matrix(nv, nv)
        }
        Kind::Rnea | Kind::Gravity | Kind::NonlinearEffects | Kind::ForwardDynamics => {
            let (q, v, a) = (&args[0], args.get(1).map(|v| v.as_slice()), args.get(2).map(|a| a.as_slice()));
            let r = match kind {
                Kind::Rnea => fl::newton_euler(model, data, formulation, q, v, a),
                Kind::Gravity => fl::newton_euler(model, data, formulation, q, None, None),
                Kind::NonlinearEffects => fl::newton_euler(model, data, formulation, q, v, None),
                _ => floating_forward_dynamics(model, data, formulation, args),
            };
            out.extend(r?.iter().copied());
            Shape::Vector(nv)
        }
        Kind::SolveMassMatrix => {
            let m = nalgebra::DMatrix::from_column_slice(nv, nv, &args[0]);
            out.extend(solve_floating_mass_matrix(m, &args[1])?);
            Shape::Vector(nv)
        }
        Kind::RneaDerivatives => {
            let (dq, dv) = fl::rnea_derivatives(model, data, &args[0], &args[1], &args[2])?;
            out.extend(dq.iter().chain(dv.iter()).copied());
            Shape::RneaDerivatives(nv)
        }
        Kind::InverseMassMatrix => {
            out.extend(floating_mass_matrix_inverse(fl::crba(model, data, &args[0])?.clone())?);
            Shape::Matrix(nv, nv)
        }
        // composed of nonlinear_effects, rnea_derivatives and inverse_mass_matrix ([`Function::calls`])
        Kind::ForwardDynamicsDerivatives => Shape::ForwardDynamicsDerivatives(nv),
        Kind::CenterOfMass => {
            out.extend(fl::center_of_mass(model, data, &args[0])?.iter().copied());
            Shape::Vector(3)
        }
        Kind::CenterOfMassJacobian => {
            out.extend(fl::center_of_mass_jacobian(model, data, &args[0])?.iter().copied());
            Shape::Matrix(3, nv)
        }
        Kind::CentroidalMomentumMatrix => {
            out.extend(fl::centroidal_momentum_matrix(model, data, &args[0])?.iter().copied());
            Shape::Matrix(6, nv)
        }
        Kind::CentroidalMomentum => {
            out.extend(fl::centroidal_momentum(model, data, &args[0], &args[1])?.iter().copied());
            Shape::Vector(6)
        }
        Kind::KineticEnergy => {
            out.push(fl::kinetic_energy(model, data, &args[0], &args[1])?);
            Shape::Scalar
        }
        Kind::PotentialEnergy => {
            out.push(fl::potential_energy(model, data, &args[0])?);
            Shape::Scalar
        }
        _ => unreachable!("checked by trace_floating"),
    };
    Ok((out, shape))
}

/// The outputs of `kind` (arguments are sized from the model, so only a
/// singular mass matrix can make the engine fail).
fn evaluate(
    model: &Model,
    kind: Kind,
    formulation: Formulation,
    data: &mut Data<Expr>,
    args: &[Vec<Expr>],
) -> Result<(Vec<Expr>, Shape), Error> {
    let n = model.dof();
    let mut out = vec![];
    let shape = match kind {
        Kind::Fk | Kind::FramePoses => {
            alg::forward_kinematics(model, data, &args[0])?;
            if kind == Kind::Fk {
                pose_entries(&data.frame_poses[model.tip], &mut out);
                Shape::Pose
            } else {
                data.frame_poses.iter().for_each(|x| pose_entries(x, &mut out));
                Shape::Poses(model.frames.len())
            }
        }
        Kind::Jacobian => {
            alg::frame_jacobian(model, data, &args[0], model.tip)?;
            out.extend(data.jacobian.iter().copied());
            Shape::Matrix(6, n)
        }
        Kind::JacobianDotTimesQd => {
            let a = alg::frame_jacobian_dot_times_qd(model, data, &args[0], &args[1], model.tip)?;
            out.extend(a.iter().copied());
            Shape::Vector(6)
        }
        Kind::MassMatrix => {
            alg::crba(model, data, &args[0])?;
            out.extend(data.mass_matrix.iter().copied());
            Shape::Matrix(n, n)
        }
        Kind::Rnea | Kind::Gravity | Kind::ForwardDynamics => {
            let r = match kind {
                Kind::Rnea => alg::newton_euler(model, data, formulation, &args[0], Some(&args[1]), Some(&args[2])),
                Kind::Gravity => alg::newton_euler(model, data, formulation, &args[0], None, None),
                _ => forward_dynamics(model, data, formulation, args),
            };
            out.extend(r?.iter().copied());
            Shape::Vector(n)
        }
        Kind::Coriolis => {
            alg::coriolis_matrix(model, data, &args[0], &args[1])?;
            out.extend(data.coriolis.iter().copied());
            Shape::Matrix(n, n)
        }
        Kind::KineticEnergy => {
            out.push(alg::kinetic_energy(model, data, &args[0], &args[1])?);
            Shape::Scalar
        }
        Kind::PotentialEnergy => {
            out.push(alg::potential_energy(model, data, &args[0])?);
            Shape::Scalar
        }
        Kind::Christoffel => {
            alg::christoffel(model, data, &args[0])?.iter().for_each(|g| out.extend(g.iter().copied()));
            Shape::Matrices(n, n, n)
        }
        Kind::RneaDerivatives => {
            let (dq, dqd) = alg::rnea_derivatives(model, data, &args[0], &args[1], &args[2])?;
            out.extend(dq.iter().chain(dqd.iter()).copied());
            Shape::RneaDerivatives(n)
        }
        Kind::ForwardDynamicsDerivatives => {
            let d = alg::aba_derivatives(model, data, &args[0], &args[1], &args[2])?;
            out.extend(d.qdd.iter().chain(d.dqdd_dq.iter()).chain(d.dqdd_dqd.iter()).chain(d.minv.iter()).copied());
            Shape::ForwardDynamicsDerivatives(n)
        }
        Kind::GravityDerivatives => {
            out.extend(alg::gravity_derivatives(model, data, &args[0])?.iter().copied());
            Shape::Matrix(n, n)
        }
        Kind::InverseMassMatrix => {
            out.extend(alg::mass_matrix_inverse(model, data, &args[0])?.iter().copied());
            Shape::Matrix(n, n)
        }
        Kind::NonlinearEffects => {
            out.extend(alg::newton_euler(model, data, formulation, &args[0], Some(&args[1]), None)?.iter().copied());
            Shape::Vector(n)
        }
        Kind::FrameJacobians
        | Kind::FrameJacobiansDotTimesV
        | Kind::CenterOfMass
        | Kind::CenterOfMassJacobian
        | Kind::CentroidalMomentumMatrix
        | Kind::CentroidalMomentum
        | Kind::SolveMassMatrix => return Err(Problem::FixedBase.into()),
    };
    Ok((out, shape))
}

/// `a = M⁻¹ (τ − h)` on a floating base, `M` by CRBA and `h = C v + g` by
/// RNEA, solved by Featherstone's `Lᵀ D L` factorisation (RBDA §6.5), which
/// eliminates from the leaves to the base so that `M`'s zeros between
/// branches stay zeros (they fold): one division per degree of freedom.
/// Traced, it costs fewer operations than the articulated-body algorithm
/// (`fl::aba`), mul + add: ANYmal C 2523 + 2248 against 4199 + 3543, G1
/// 6960 + 6074 against 9175 + 7646 (counts in `codegen/tests/floating.rs`).
fn floating_forward_dynamics<'d>(
    model: &Model,
    data: &'d mut FloatingData<Expr>,
    formulation: Formulation,
    args: &[Vec<Expr>],
) -> Result<&'d nalgebra::DVector<Expr>, Error> {
    let h = fl::newton_euler(model, data, formulation, &args[0], Some(&args[1]), None)?.clone();
    let m = fl::crba(model, data, &args[0])?.clone();
    let b: Vec<Expr> = args[2].iter().zip(h.iter()).map(|(t, h)| *t - *h).collect();
    let x = solve_floating_mass_matrix(m, &b)?;
    data.qdd.as_mut_slice().copy_from_slice(&x);
    Ok(&data.qdd)
}

/// `M⁻¹ b` by `M = Lᵀ D L` ([`ldlt`]).
fn solve_floating_mass_matrix(m: nalgebra::DMatrix<Expr>, b: &[Expr]) -> Result<Vec<Expr>, Error> {
    let (l, inv_d) = factor_floating_mass_matrix(m)?;
    let mut x = b.to_vec();
    ldlt::solve_in_place(&l, &inv_d, &mut x);
    Ok(x)
}

/// `M = Lᵀ D L` ([`ldlt::factor_into`]): its factors and `D⁻¹`; an `Err`
/// where a pivot is the constant 0.
fn factor_floating_mass_matrix(m: nalgebra::DMatrix<Expr>) -> Result<(nalgebra::DMatrix<Expr>, Vec<Expr>), Error> {
    let n = m.nrows();
    let (mut l, mut inv_d) = (nalgebra::DMatrix::from_element(n, n, Expr::constant(0.0)), vec![Expr::constant(0.0); n]);
    ldlt::factor_into(&m, &mut l, &mut inv_d, |_, d: Expr, _| match d.value() {
        Some(0.0) => Err(Problem::SingularBase { pivot: 0.0 }.into()),
        _ => Ok(()),
    })?;
    Ok((l, inv_d))
}

/// `M⁻¹` from `M = Lᵀ D L` ([`ldlt::inverse_in_place`]), column-major.
fn floating_mass_matrix_inverse(m: nalgebra::DMatrix<Expr>) -> Result<Vec<Expr>, Error> {
    let (l, inv_d) = factor_floating_mass_matrix(m)?;
    let mut inverse = l.clone();
    ldlt::inverse_in_place(&l, &inv_d, &mut inverse);
    Ok(inverse.as_slice().to_vec())
}

/// `q̈ = M⁻¹ (τ − h)` by an unrolled `Lᵀ D L` of the generated `M` (CRBA) and
/// `h = C q̇ + g` (RNEA at `q̈ = 0`). Measured against the symbolic ABA on the
/// Panda: 246 ns against 375 ns a call when `L D Lᵀ` took 7 divisions to ABA's
/// 38 (6 since `Lᵀ D L`).
fn forward_dynamics<'d>(
    model: &Model,
    data: &'d mut Data<Expr>,
    formulation: Formulation,
    args: &[Vec<Expr>],
) -> Result<&'d nalgebra::DVector<Expr>, articulate_model::Error> {
    let h = alg::newton_euler(model, data, formulation, &args[0], Some(&args[1]), None)?.clone();
    let b: Vec<Expr> = args[2].iter().zip(h.iter()).map(|(t, h)| *t - *h).collect();
    alg::solve_mass_matrix(model, data, &args[0], &b)
}

/// The part of `graph` the outputs read, renumbered in the same order;
/// `outputs` are renumbered too, and a negated output is computed without
/// its negation ([`Unnegated`]).
fn live(graph: &Graph, outputs: &mut [Expr]) -> Graph {
    let nodes = graph.nodes();
    let unnegated: Vec<Option<Unnegated>> = outputs.iter().map(|o| Unnegated::of(graph, *o)).collect();
    let mut needed = vec![false; nodes.len()];
    for (o, u) in outputs.iter().zip(&unnegated) {
        match u {
            Some(u) => u.operands().for_each(|e| needed[e.0 as usize] = true),
            None => needed[o.0 as usize] = true,
        }
    }
    for i in (0..nodes.len()).rev() {
        if needed[i] {
            nodes[i].operands().for_each(|e| needed[e.0 as usize] = true);
        }
    }
    let mut renumber = vec![Expr(u32::MAX); nodes.len()];
    let (kept, ()) = record(|| {
        for (i, node) in nodes.iter().enumerate() {
            if needed[i] {
                renumber[i] = crate::expr::rebuild(node, &renumber);
            }
        }
        for (o, u) in outputs.iter_mut().zip(&unnegated) {
            *o = match u {
                Some(u) => u.record(&renumber),
                None => renumber[o.0 as usize],
            };
        }
    });
    kept
}

/// Forward-mode differentiation of a traced function's graph: the
/// derivatives of its outputs with respect to every entry of the arguments
/// `args` (positions in [`Kind::args`]), one pass per entry, each tangent
/// folded and shared with the values as the graph is rebuilt. The outputs are
/// laid out as one column-major `outputs × dof` Jacobian per argument, in the
/// order of `args` (for RNEA and `args = [0, 1]`: `∂τ/∂q`, then `∂τ/∂q̇`, as
/// [`Kind::RneaDerivatives`] lays them out); the result keeps `f`'s kind.
///
/// The alternative to tracing the analytical recursions: [`trace`] keeps the
/// cheaper (on the regrouped RNEA of the bundled robots, forward mode but on
/// the Panda; `codegen/tests/interpreter.rs`).
pub fn forward_mode(f: &Function, args: &[usize]) -> Function {
    use articulate_model::Real;
    let nodes = f.graph.nodes();
    let directions: Vec<(u16, u16)> =
        args.iter().flat_map(|&a| (0..f.args[a].len).map(move |i| (a as u16, i as u16))).collect();
    let (graph, mut outputs) = record(|| {
        let mut value: Vec<Expr> = Vec::with_capacity(nodes.len());
        let mut tangent: Vec<Vec<Option<Expr>>> = vec![Vec::with_capacity(nodes.len()); directions.len()];
        for node in nodes {
            let x = crate::expr::rebuild(node, &value);
            value.push(x);
            let v = |e: &Expr| value[e.0 as usize];
            for (d, direction) in directions.iter().enumerate() {
                let t = |e: &Expr| tangent[d][e.0 as usize];
                let dx = match *node {
                    Node::Const(_) => None,
                    Node::Input { arg, index } => ((arg, index) == *direction).then(|| Expr::constant(1.0)),
                    Node::Add(a, b) => match (t(&a), t(&b)) {
                        (Some(p), Some(q)) => Some(p + q),
                        (p, q) => p.or(q),
                    },
                    Node::Sub(a, b) => match (t(&a), t(&b)) {
                        (Some(p), Some(q)) => Some(p - q),
                        (p, None) => p,
                        (None, q) => q.map(|q| -q),
                    },
                    Node::Mul(a, b) => match (t(&a), t(&b)) {
                        (Some(p), Some(q)) => Some(p * v(&b) + v(&a) * q),
                        (Some(p), None) => Some(p * v(&b)),
                        (None, Some(q)) => Some(v(&a) * q),
                        (None, None) => None,
                    },
                    Node::Div(a, b) => match (t(&a), t(&b)) {
                        (None, None) => None,
                        (p, q) => {
                            let num = match (p, q) {
                                (Some(p), Some(q)) => p - x * q,
                                (Some(p), None) => p,
                                (None, Some(q)) => -(x * q),
                                (None, None) => unreachable!(),
                            };
                            Some(num / v(&b))
                        }
                    },
                    Node::Neg(a) => t(&a).map(|p| -p),
                    Node::Sin(a) => t(&a).map(|p| v(&a).sin_cos().1 * p),
                    Node::Cos(a) => t(&a).map(|p| -(v(&a).sin_cos().0 * p)),
                    Node::Sqrt(a) => t(&a).map(|p| p / (x + x)),
                };
                tangent[d].push(dx);
            }
        }
        let zero = Expr::constant(0.0);
        let mut out = vec![];
        for t in &tangent {
            // direction (argument, joint j): column j of that argument's Jacobian
            out.extend(f.outputs.iter().map(|o| t[o.0 as usize].unwrap_or(zero)));
        }
        out
    });
    let shape = match (f.kind, args, f.floating) {
        (Kind::Rnea, [0, 1], false) => Shape::RneaDerivatives(f.dof),
        _ => Shape::Matrix(f.outputs.len(), directions.len()),
    };
    let graph = live(&graph, &mut outputs);
    Function {
        kind: f.kind,
        dof: f.dof,
        args: f.args.clone(),
        floating: f.floating,
        graph,
        outputs,
        shape,
        formulation: f.formulation,
        forward_mode: true,
        composed: None,
    }
}

/// Operation counts of a function, as emitted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// sin/cos pairs (one call each).
    pub sin_cos: usize,
    /// Square roots.
    pub sqrt: usize,
}

impl core::ops::Add for Counts {
    type Output = Counts;
    fn add(self, o: Counts) -> Counts {
        Counts {
            add: self.add + o.add,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            neg: self.neg + o.neg,
            sin_cos: self.sin_cos + o.sin_cos,
            sqrt: self.sqrt + o.sqrt,
        }
    }
}

impl Counts {
    /// Arithmetic operations: multiplications, additions, negations and divisions.
    pub fn operations(&self) -> usize {
        self.mul + self.add + self.neg + self.div
    }
}

impl Function {
    /// The generated functions it calls instead of unrolling them again
    /// ([`Kind::calls`]; on a floating base, forward dynamics calls
    /// `mass_matrix`, `nonlinear_effects` and `solve_mass_matrix`: unrolled in
    /// one function, the G1's took half the robot's compile time; the
    /// centroidal momentum is `A_g v`).
    pub fn calls(&self) -> &'static [Kind] {
        match (self.floating, self.kind) {
            (true, Kind::ForwardDynamics) => &[Kind::MassMatrix, Kind::NonlinearEffects, Kind::SolveMassMatrix],
            (true, Kind::CentroidalMomentum) => &[Kind::CentroidalMomentumMatrix],
            (true, Kind::ForwardDynamicsDerivatives) => {
                &[Kind::NonlinearEffects, Kind::RneaDerivatives, Kind::InverseMassMatrix]
            }
            (true, _) => &[],
            (false, k) => k.calls(),
        }
    }

    /// Its operations as emitted: counted over the graph's nodes, or, for a
    /// function that calls others, theirs and its own ([`Function::composed`]).
    pub fn counts(&self) -> Counts {
        self.composed.unwrap_or_else(|| self.graph_counts())
    }

    /// The operations of its graph (for a function that calls others: of the
    /// whole computation, inlined).
    pub fn graph_counts(&self) -> Counts {
        let mut c = Counts::default();
        let mut trig = std::collections::HashSet::new();
        for node in self.graph.nodes() {
            match node {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(_) => c.neg += 1,
                Node::Sin(x) | Node::Cos(x) => {
                    trig.insert(*x);
                }
                Node::Sqrt(_) => c.sqrt += 1,
                Node::Const(_) | Node::Input { .. } => {}
            }
        }
        c.sin_cos = trig.len();
        c
    }

    /// Evaluates the graph on numbers: the interpreter the tests check
    /// generated code and the engine against.
    pub fn eval(&self, args: &[&[f64]]) -> Vec<f64> {
        let mut v: Vec<f64> = Vec::with_capacity(self.graph.len());
        for node in self.graph.nodes() {
            let x = |e: &Expr| v[e.0 as usize];
            let r = match node {
                Node::Const(bits) => f64::from_bits(*bits),
                Node::Input { arg, index } => args[*arg as usize][*index as usize],
                Node::Add(a, b) => x(a) + x(b),
                Node::Sub(a, b) => x(a) - x(b),
                Node::Mul(a, b) => x(a) * x(b),
                Node::Div(a, b) => x(a) / x(b),
                Node::Neg(a) => -x(a),
                Node::Sin(a) => x(a).sin(),
                Node::Cos(a) => x(a).cos(),
                Node::Sqrt(a) => x(a).sqrt(),
            };
            v.push(r);
        }
        self.outputs.iter().map(|o| v[o.0 as usize]).collect()
    }
}
