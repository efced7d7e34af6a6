//! `robot!`: compiles a robot description into straight-line Rust at compile time.
//! The guide: `docs/compiler.md` of the repository.
//!
//! ```ignore
//! articulate::robot!(Panda, urdf = "robots/panda.urdf", root = "panda_link0", tip = "panda_hand_tcp",
//!     lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 });
//! articulate::robot!(Puma560, dh = "robots/puma560.toml");
//! articulate::robot!(Planar2R, dh = standard [
//!     { a: 1.0, alpha: 0.0, d: 0.0, mass: 1.2, com: [-0.5, 0.0, 0.0], inertia: [0.0, 0.1, 0.1] },
//!     { a: 0.8, alpha: 0.0, d: 0.0, mass: 0.9, com: [-0.4, 0.0, 0.0], inertia: [0.0, 0.048, 0.048] },
//! ], gravity = [0.0, -9.81, 0.0]);
//! ```
//! Paths are relative to the calling crate's `CARGO_MANIFEST_DIR` (for the
//! crate being built, `ARTICULATE_MANIFEST_DIR` replaces it when set: the
//! compile-fail tests use it, trybuild building elsewhere). Options:
//! `root`, `tip`, `lock` (URDF); `gravity`; `tool = { xyz: [..], rpy: [..], name: "flange" }`
//! (inline DH); `scalar = f32 | f64`; `functions = [fk, jacobian, ...]` (default: the
//! `Robot` trait's eleven); `derivatives = true` (adds `rnea_derivatives`,
//! `forward_dynamics_derivatives`, `gravity_derivatives`, `inverse_mass_matrix`: the
//! `Derivatives` trait); `floating = true` with `frames = ["LF_FOOT", ...]` (URDF: the
//! tree on a free-flying base, Pinocchio's state layout, the `FloatingRobot` trait over
//! those contact frames);
//! `snap = 1e-9` (the angle-snapping tolerance, at most 1e-6: angles closer than it
//! to a multiple of π/2 are read as exact; lengths and inertias never move); `runtime = path` (the
//! runtime crate's path in the generated code, default `::articulate::runtime`).
//!
//! The stages live in `articulate-codegen`; this crate parses the call
//! (module `call`), loads the model (module `load`) and turns problems into compile errors.

mod call;
mod load;

use proc_macro::TokenStream;

/// Compiles a robot description; see the crate docs.
#[proc_macro]
pub fn robot(input: TokenStream) -> TokenStream {
    let input = proc_macro2::TokenStream::from(input);
    let expanded = std::panic::catch_unwind(move || expand(input)).unwrap_or_else(|panic| {
        let message = internal_error(panic.as_ref());
        Err(syn::Error::new(proc_macro2::Span::call_site(), message))
    });
    match expanded {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// The message of a panic caught during expansion.
fn internal_error(panic: &(dyn std::any::Any + Send)) -> String {
    let what = panic.downcast_ref::<&str>().copied().or_else(|| panic.downcast_ref::<String>().map(String::as_str));
    format!("robot!: internal error (please report it): {}", what.unwrap_or("a panic"))
}

fn expand(input: proc_macro2::TokenStream) -> syn::Result<proc_macro2::TokenStream> {
    let call: call::Call = syn::parse2(input)?;
    let (model, spec) = load::model(&call)?;
    articulate_codegen::expand(&model, &spec).map_err(|e| syn::Error::new(call.name.span(), e))
}
