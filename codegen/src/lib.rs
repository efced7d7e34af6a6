//! The compiler behind `robot!`: from a [`Model`] to straight-line Rust.
//! Its options, what it folds and what it costs: `docs/compiler.md` of the repository.
//!
//! Its stages, each testable on its own:
//! 1. the model (loaded and validated by the runtime, the same types the
//!    generic engine reads; `robot!` loads it with its angles snapped, see
//!    [`articulate_model::model::Snapping`]);
//! 2. symbolic evaluation ([`function::trace`]): the engine's algorithms run
//!    over the symbolic scalar [`expr::Expr`], recording a hash-consed,
//!    constant-folded expression graph;
//! 3. simplification: folding and sharing as nodes are made, then dead values
//!    dropped;
//! 4. emission ([`emit`]): `let` statements in dependency order, packed into
//!    nalgebra types, inside a type that implements the runtime's `Robot` trait.
//!
//! [`function::Function::eval`] interprets a graph, so tests can check the
//! compiler on thousands of random models without compiling each.
#![warn(missing_docs)]

pub mod emit;
pub mod expr;
mod floating;
pub mod function;

use articulate_model::model::Model;
pub use emit::{Scalar, Target};
pub use function::{forward_mode, trace, trace_floating, Argument, Counts, Formulation, Function, Kind};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::path::PathBuf;

/// What to generate.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The name of the generated type.
    pub name: String,
    /// The scalar the generated code computes in (`f64` by default).
    pub scalar: Scalar,
    /// The functions to emit ([`Kind::DEFAULT`] by default); the `Robot` trait
    /// is implemented when the default ones are all among them.
    pub functions: Vec<Kind>,
    /// Whether to emit, besides each function, its lane-parallel version
    /// (`rnea_lanes`, ...: [`emit::LANES`] states per call in SIMD lanes; `f64` only).
    pub lanes: bool,
    /// A floating-base robot with these contact frames (by name), or `None`
    /// for a fixed base: the functions of [`Kind::FLOATING`] and the runtime's
    /// `FloatingRobot` trait instead of `functions`.
    pub floating: Option<Vec<String>>,
    /// The path of the runtime crate in the generated code.
    pub krate: TokenStream,
    /// Description files: the expansion includes them so that editing one recompiles.
    pub tracked: Vec<PathBuf>,
}

impl Spec {
    /// The type `name`: the default functions, in `f64`, for `::articulate::runtime`.
    pub fn new(name: &str) -> Self {
        Spec {
            name: name.into(),
            scalar: Scalar::F64,
            functions: Kind::DEFAULT.to_vec(),
            lanes: false,
            floating: None,
            krate: quote!(::articulate::runtime),
            tracked: vec![],
        }
    }
}

/// The most degrees of freedom `robot!` unrolls: the mass matrix has n²
/// entries and the Coriolis matrix n³ terms, so beyond this the generated code
/// is too large to compile (the generic engine takes any model).
pub const MAX_DOF: usize = 64;

/// Why a model cannot be compiled.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// More degrees of freedom than [`MAX_DOF`].
    TooManyJoints {
        /// The model's degrees of freedom.
        dof: usize,
    },
    /// Forward dynamics (or `M⁻¹`) asked for, but the mass matrix is singular everywhere.
    SingularMassMatrix {
        /// The joint whose pivot vanishes.
        joint: String,
        /// The function asked for that needs `M⁻¹`.
        function: &'static str,
    },
    /// Lane-parallel functions asked for in a scalar other than `f64`.
    LanesNeedF64,
    /// Lane-parallel functions asked for on a floating base.
    LanesNeedFixedBase,
    /// A contact frame the model does not have.
    UnknownFrame {
        /// The name asked for.
        name: String,
    },
    /// The engine failed while being traced.
    Engine(articulate_model::Error),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::TooManyJoints { dof } => write!(
                f,
                "the robot has {dof} degrees of freedom: robot! unrolls at most {MAX_DOF} \
                 (use the generic engine, `GenericRobot` or `articulate::runtime::algorithms`, for larger models)"
            ),
            Error::SingularMassMatrix { joint, function } => {
                let leave = match Kind::from_name(function) {
                    Some(k) if Kind::DERIVATIVES.contains(&k) => {
                        format!("leave `{function}` out (of `functions`; `derivatives = true` asks for it)")
                    }
                    _ => format!("leave `{function}` out of `functions`"),
                };
                write!(
                    f,
                    "`{function}` needs M(q)⁻¹, but the mass matrix is singular at every state: nothing that joint \
                     `{joint}` moves has inertia about its axis; give its links mass and inertia, or {leave}"
                )
            }
            Error::LanesNeedF64 => {
                write!(f, "`lanes = 4` computes four `f64` states per call (f64x4): leave out `scalar = f32`")
            }
            Error::LanesNeedFixedBase => {
                write!(f, "`lanes = 4` is for fixed-base robots: a floating-base robot is generated one state per call")
            }
            Error::UnknownFrame { name } => {
                write!(f, "no frame `{name}` in the model: contact frames are its links' and joints' names")
            }
            Error::Engine(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

/// The traced functions of `spec` on `model`.
pub fn functions(model: &Model, spec: &Spec) -> Result<Vec<Function>, Error> {
    if model.dof() > MAX_DOF {
        return Err(Error::TooManyJoints { dof: model.dof() });
    }
    if spec.lanes && spec.scalar != Scalar::F64 {
        return Err(Error::LanesNeedF64);
    }
    if let Some(frames) = &spec.floating {
        if spec.lanes {
            return Err(Error::LanesNeedFixedBase);
        }
        let ids = frames
            .iter()
            .map(|name| model.frame_id(name).ok_or_else(|| Error::UnknownFrame { name: name.clone() }))
            .collect::<Result<Vec<_>, _>>()?;
        let derivatives = match spec.functions.contains(&Kind::RneaDerivatives) {
            true => &Kind::FLOATING_DERIVATIVES[..],
            false => &[],
        };
        let mut traced: Vec<Function> = Kind::FLOATING
            .iter()
            .chain(derivatives)
            .map(|&k| trace_floating(model, k, &ids))
            .collect::<Result<_, _>>()
            .map_err(Error::Engine)?;
        compose(&mut traced);
        return Ok(traced);
    }
    let inverts = [Kind::ForwardDynamics, Kind::ForwardDynamicsDerivatives, Kind::InverseMassMatrix];
    if let Some(kind) = spec.functions.iter().find(|k| inverts.contains(k)) {
        for w in &model.warnings {
            if let articulate_model::model::Warning::SingularMassMatrix { joint } = w {
                return Err(Error::SingularMassMatrix { joint: joint.clone(), function: kind.name() });
            }
        }
    }
    // what the functions asked for call, generated with them
    let mut kinds = spec.functions.clone();
    for k in spec.functions.iter().flat_map(|k| k.calls()) {
        if !kinds.contains(k) {
            kinds.push(*k);
        }
    }
    let mut traced: Vec<Function> =
        kinds.iter().map(|&k| trace(model, k).map_err(Error::Engine)).collect::<Result<_, _>>()?;
    compose(&mut traced);
    Ok(traced)
}

/// Sets what each function that calls others costs: theirs and its own
/// ([`Function::composed`]).
fn compose(traced: &mut [Function]) {
    fn emitted(traced: &[Function], kind: Kind) -> Counts {
        let f = traced.iter().find(|f| f.kind == kind).expect("called functions are traced");
        match f.calls() {
            [] => f.graph_counts(),
            calls => calls.iter().fold(products(traced, f), |c, &called| c + emitted(traced, called)),
        }
    }
    let composed: Vec<Option<Counts>> =
        traced.iter().map(|f| (!f.calls().is_empty()).then(|| emitted(traced, f.kind))).collect();
    for (f, c) in traced.iter_mut().zip(composed) {
        f.composed = c;
    }
}

/// The operations a composed function adds to those it calls: for forward
/// dynamics' derivatives, `q̈ = M⁻¹ (τ − h)` (`n` subtractions, `n²`
/// multiplications and additions) and `−M⁻¹ ∂τ/∂q`, `−M⁻¹ ∂τ/∂q̇`, `n`
/// multiplications and subtractions for each entry of `∂τ/∂q` and `∂τ/∂q̇` not
/// structurally zero (`linalg::negated_product` skips the zeros); on a
/// floating base, forward dynamics' `τ − h` and the centroidal momentum's `A_g v`.
fn products(traced: &[Function], f: &Function) -> Counts {
    let n = f.args.last().map_or(f.dof, |a| a.len);
    match f.kind {
        Kind::ForwardDynamicsDerivatives => {
            let r = traced.iter().find(|r| r.kind == Kind::RneaDerivatives).expect("called functions are traced");
            let nonzero = r.outputs.iter().filter(|&&o| r.graph.node(o).constant() != Some(0.0)).count();
            Counts { mul: n * nonzero + n * n, add: n * nonzero + n * n + n, ..Counts::default() }
        }
        Kind::ForwardDynamics => Counts { add: n, ..Counts::default() },
        Kind::CentroidalMomentum => Counts { mul: 6 * n, add: 6 * (n - 1), ..Counts::default() },
        _ => Counts::default(),
    }
}

/// The whole expansion: the type, its constants, its functions, the trait impl.
pub fn expand(model: &Model, spec: &Spec) -> Result<TokenStream, Error> {
    Ok(expand_functions(model, spec, &functions(model, spec)?))
}

/// The expansion of functions already traced from `model` by [`functions`].
pub fn expand_functions(model: &Model, spec: &Spec, functions: &[Function]) -> TokenStream {
    if let Some(frames) = &spec.floating {
        return floating::expand(model, spec, frames, functions);
    }
    let target = Target { scalar: spec.scalar, krate: spec.krate.clone() };
    let (name, t, krate) = (Ident::new(&spec.name, Span::call_site()), spec.scalar.tokens(), &spec.krate);
    let n = model.dof();
    let frame_names = model.frames.iter().map(|f| f.name.as_str());
    let frames = model.frames.len();
    let tip = model.tip;
    let joints = joint_constants(model, spec);
    let bodies = functions.iter().map(|f| target.function(f));
    let lane_bodies = functions.iter().filter(|_| spec.lanes).map(|f| target.lane_function(f));
    let tracked = tracked(spec);
    let all = Kind::DEFAULT.iter().all(|k| spec.functions.contains(k));
    let robot_impl = all.then(|| robot_impl(&name, n, model.frames.len(), &t, krate));
    let derivatives = all && Kind::DERIVATIVES.iter().all(|k| spec.functions.contains(k));
    let derivatives_impl = derivatives.then(|| derivatives_impl(&name, n, &t, krate));
    let lanes_impl = (all && spec.lanes).then(|| lanes_impl(&name, n, krate));
    let doc = format!(
        " The robot `{}` ({} DoF, tip frame `{}`), compiled by `robot!`: every function is straight-line code for this model alone.",
        model.name,
        n,
        model.tip_frame().name
    );
    let declaration = declaration(&name, &doc, tracked);
    quote! {
        #declaration

        #[allow(clippy::all)]
        impl #name {
            /// Degrees of freedom.
            pub const DOF: usize = #n;
            #joints
            /// Frame names, in the order of `frame_poses`.
            pub const FRAME_NAMES: [&'static str; #frames] = [#(#frame_names),*];
            /// Index of the tip frame in `FRAME_NAMES`.
            pub const TIP: usize = #tip;

            #(#bodies)*

            #(#lane_bodies)*
        }

        #robot_impl
        #derivatives_impl

        #lanes_impl
    }
}

/// `JOINT_NAMES`, `JOINT_LIMITS` and `GRAVITY`.
fn joint_constants(model: &Model, spec: &Spec) -> TokenStream {
    let (n, t) = (model.dof(), spec.scalar.tokens());
    let joint_names = model.joints.iter().map(|j| j.name.as_str());
    let limits = model.joints.iter().map(|j| {
        let (lo, hi) = j.limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
        let (lo, hi) = (spec.scalar.literal(lo), spec.scalar.literal(hi));
        quote!([#lo, #hi])
    });
    let gravity = model.gravity.iter().map(|g| spec.scalar.literal(*g));
    let frame = if model.is_floating() { "world" } else { "base" };
    let gravity_doc = format!(" Gravity in the {frame} frame, m/s².");
    quote! {
        /// Joint names, in joint order.
        pub const JOINT_NAMES: [&'static str; #n] = [#(#joint_names),*];
        /// Joint limits `[lower, upper]` (infinite for continuous joints).
        pub const JOINT_LIMITS: [[#t; 2]; #n] = [#(#limits),*];
        #[doc = #gravity_doc]
        pub const GRAVITY: [#t; 3] = [#(#gravity),*];
    }
}

/// The generated type, its doc comment, and the `tracked` files.
fn declaration(name: &Ident, doc: &str, tracked: TokenStream) -> TokenStream {
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #name;

        #tracked
    }
}

/// The description files, included so that editing one recompiles.
fn tracked(spec: &Spec) -> TokenStream {
    let files = spec.tracked.iter().map(|p| {
        let p = p.display().to_string();
        quote!(
            const _: &[u8] = include_bytes!(#p);
        )
    });
    quote!(#(#files)*)
}

fn derivatives_impl(name: &Ident, n: usize, t: &TokenStream, krate: &TokenStream) -> TokenStream {
    let v = quote!(&[#t; #n]);
    let m = quote!(#krate::nalgebra::SMatrix<#t, #n, #n>);
    quote! {
        impl #krate::Derivatives<#n> for #name {
            fn rnea_derivatives(&self, q: #v, qd: #v, qdd: #v) -> #krate::RneaDerivatives<#t, #n> {
                Self::rnea_derivatives(q, qd, qdd)
            }
            fn forward_dynamics_derivatives(&self, q: #v, qd: #v, tau: #v) -> #krate::ForwardDynamicsDerivatives<#t, #n> {
                Self::forward_dynamics_derivatives(q, qd, tau)
            }
            fn gravity_derivatives(&self, q: #v) -> #m {
                Self::gravity_derivatives(q)
            }
            fn inverse_mass_matrix(&self, q: #v) -> #m {
                Self::inverse_mass_matrix(q)
            }
        }
    }
}

/// `impl Lanes<N>`: the lane-parallel functions a batch evaluates.
fn lanes_impl(name: &Ident, n: usize, krate: &TokenStream) -> TokenStream {
    let lanes = emit::LANES;
    let v = quote!(&[[f64; #n]; #lanes]);
    let na = quote!(#krate::nalgebra);
    let out = |r: TokenStream| quote!(out: &mut [#r; #lanes]);
    let (out_pose, out_jacobian, out_matrix, out_vector) = (
        out(quote!(#krate::spatial::Transform<f64>)),
        out(quote!(#na::SMatrix<f64, 6, #n>)),
        out(quote!(#na::SMatrix<f64, #n, #n>)),
        out(quote!(#na::SVector<f64, #n>)),
    );
    quote! {
        impl #krate::batch::Lanes<#n> for #name {
            fn fk_lanes(&self, q: #v, #out_pose) {
                Self::fk_lanes(q, out)
            }
            fn jacobian_lanes(&self, q: #v, #out_jacobian) {
                Self::jacobian_lanes(q, out)
            }
            fn mass_matrix_lanes(&self, q: #v, #out_matrix) {
                Self::mass_matrix_lanes(q, out)
            }
            fn rnea_lanes(&self, q: #v, qd: #v, qdd: #v, #out_vector) {
                Self::rnea_lanes(q, qd, qdd, out)
            }
            fn gravity_lanes(&self, q: #v, #out_vector) {
                Self::gravity_lanes(q, out)
            }
            fn forward_dynamics_lanes(&self, q: #v, qd: #v, tau: #v, #out_vector) {
                Self::forward_dynamics_lanes(q, qd, tau, out)
            }
        }
    }
}

fn robot_impl(name: &Ident, n: usize, frames: usize, t: &TokenStream, krate: &TokenStream) -> TokenStream {
    let v = quote!(&[#t; #n]);
    quote! {
        impl #krate::Robot<#n> for #name {
            type Scalar = #t;
            fn joint_names(&self) -> [&str; #n] {
                Self::JOINT_NAMES
            }
            fn fk(&self, q: #v) -> #krate::spatial::Transform<#t> {
                Self::fk(q)
            }
            fn frame_poses(&self, q: #v, out: &mut [#krate::spatial::Transform<#t>]) {
                match <&mut [#krate::spatial::Transform<#t>; #frames]>::try_from(&mut *out) {
                    Ok(all) => Self::frame_poses(q, all),
                    Err(_) => {
                        let mut all = [#krate::spatial::Transform::identity(); #frames];
                        Self::frame_poses(q, &mut all);
                        for (o, p) in out.iter_mut().zip(all) {
                            *o = p;
                        }
                    }
                }
            }
            fn jacobian(&self, q: #v) -> #krate::nalgebra::SMatrix<#t, 6, #n> {
                Self::jacobian(q)
            }
            fn jacobian_dot_times_qd(&self, q: #v, qd: #v) -> #krate::nalgebra::SVector<#t, 6> {
                Self::jacobian_dot_times_qd(q, qd)
            }
            fn mass_matrix(&self, q: #v) -> #krate::nalgebra::SMatrix<#t, #n, #n> {
                Self::mass_matrix(q)
            }
            fn rnea(&self, q: #v, qd: #v, qdd: #v) -> #krate::nalgebra::SVector<#t, #n> {
                Self::rnea(q, qd, qdd)
            }
            fn gravity(&self, q: #v) -> #krate::nalgebra::SVector<#t, #n> {
                Self::gravity(q)
            }
            fn coriolis(&self, q: #v, qd: #v) -> #krate::nalgebra::SMatrix<#t, #n, #n> {
                Self::coriolis(q, qd)
            }
            fn forward_dynamics(&self, q: #v, qd: #v, tau: #v) -> #krate::nalgebra::SVector<#t, #n> {
                Self::forward_dynamics(q, qd, tau)
            }
            fn kinetic_energy(&self, q: #v, qd: #v) -> #t {
                Self::kinetic_energy(q, qd)
            }
            fn potential_energy(&self, q: #v) -> #t {
                Self::potential_energy(q)
            }
        }
    }
}
