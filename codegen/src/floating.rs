//! The expansion for a floating-base robot: the functions of
//! [`Kind::FLOATING`] in Pinocchio's state layout, and the runtime's
//! `FloatingRobot` trait over them.

use crate::{declaration, joint_constants, tracked, Function, Kind, Spec, Target};
use articulate_model::floating::total_mass;
use articulate_model::model::Model;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// The type, its constants, its functions and `impl FloatingRobot`.
pub(crate) fn expand(model: &Model, spec: &Spec, frames: &[String], functions: &[Function]) -> TokenStream {
    let target = Target { scalar: spec.scalar, krate: spec.krate.clone() };
    let (name, t) = (Ident::new(&spec.name, Span::call_site()), spec.scalar.tokens());
    let (n, nq, nv, k) = (model.dof(), model.dof() + 7, model.dof() + 6, frames.len());
    let joints = joint_constants(model, spec);
    let mass = spec.scalar.literal(total_mass(model).expect("a floating-base model"));
    let bodies = functions.iter().map(|f| target.function(f));
    let tracked = tracked(spec);
    let robot_impl = floating_robot_impl(&name, n, k, &t, &spec.krate);
    let derivatives_impl = functions
        .iter()
        .any(|f| f.kind == Kind::RneaDerivatives)
        .then(|| floating_derivatives_impl(&name, n, &t, &spec.krate));
    let doc = format!(
        " The robot `{}` on a floating base ({n} joints, `q` of {nq} entries, `v` of {nv}; contact frames {}), \
         compiled by `robot!`: every function is straight-line code for this model alone. States in Pinocchio's layout: \
         `q = [p; (x, y, z, w); q_joints]`, `v = [v_base; ω_base; q̇_joints]` with the base's velocity in base axes.",
        model.name,
        frames.iter().map(|f| format!("`{f}`")).collect::<Vec<_>>().join(", "),
    );
    let declaration = declaration(&name, &doc, tracked);
    quote! {
        #declaration

        #[allow(clippy::all)]
        impl #name {
            /// Joints (the base's six degrees of freedom not counted).
            pub const DOF: usize = #n;
            /// The length of a configuration `q`: the base's position and quaternion, then the joints.
            pub const NQ: usize = #nq;
            /// The length of a velocity, an acceleration or a force vector: the base's six entries, then the joints.
            pub const NV: usize = #nv;
            #joints
            /// The contact frames, in the order of `frame_poses`, `frame_jacobians` and `frame_jacobians_dot_times_v`.
            pub const FRAME_NAMES: [&'static str; #k] = [#(#frames),*];
            /// The whole robot's mass, kg.
            pub const TOTAL_MASS: #t = #mass;

            #(#bodies)*
        }

        #robot_impl
        #derivatives_impl
    }
}

/// `impl FloatingDerivatives<N, NQ, NV>` over the generated derivatives.
fn floating_derivatives_impl(name: &Ident, n: usize, t: &TokenStream, krate: &TokenStream) -> TokenStream {
    let (nq, nv) = (n + 7, n + 6);
    let (q, v) = (quote!(&[#t; #nq]), quote!(&[#t; #nv]));
    quote! {
        impl #krate::FloatingDerivatives<#n, #nq, #nv> for #name {
            fn rnea_derivatives(&self, q: #q, v: #v, a: #v) -> #krate::RneaDerivatives<#t, #nv> {
                Self::rnea_derivatives(q, v, a)
            }
            fn forward_dynamics_derivatives(&self, q: #q, v: #v, tau: #v) -> #krate::ForwardDynamicsDerivatives<#t, #nv> {
                Self::forward_dynamics_derivatives(q, v, tau)
            }
            fn inverse_mass_matrix(&self, q: #q) -> #krate::nalgebra::SMatrix<#t, #nv, #nv> {
                Self::inverse_mass_matrix(q)
            }
        }
    }
}

/// `impl FloatingRobot<N, NQ, NV>`: several contact frames' poses, Jacobians
/// or `J̇ v` are read off the function of all of them (NaN for an index out
/// of range), one frame's as a list of one.
fn floating_robot_impl(name: &Ident, n: usize, k: usize, t: &TokenStream, krate: &TokenStream) -> TokenStream {
    let (nq, nv) = (n + 7, n + 6);
    let (q, v) = (quote!(&[#t; #nq]), quote!(&[#t; #nv]));
    let na = quote!(#krate::nalgebra);
    let pose = quote!(#krate::spatial::Transform<#t>);
    let nan = quote!(#t::NAN);
    let robot = quote!(<Self as #krate::FloatingRobot<#n, #nq, #nv>>);
    let methods = [
        (Kind::MassMatrix, quote!(q: #q), quote!(#na::SMatrix<#t, #nv, #nv>), quote!(q)),
        (Kind::Rnea, quote!(q: #q, v: #v, a: #v), quote!(#na::SVector<#t, #nv>), quote!(q, v, a)),
        (Kind::Gravity, quote!(q: #q), quote!(#na::SVector<#t, #nv>), quote!(q)),
        (Kind::NonlinearEffects, quote!(q: #q, v: #v), quote!(#na::SVector<#t, #nv>), quote!(q, v)),
        (Kind::ForwardDynamics, quote!(q: #q, v: #v, tau: #v), quote!(#na::SVector<#t, #nv>), quote!(q, v, tau)),
        (Kind::CenterOfMass, quote!(q: #q), quote!(#na::Vector3<#t>), quote!(q)),
        (Kind::CenterOfMassJacobian, quote!(q: #q), quote!(#na::SMatrix<#t, 3, #nv>), quote!(q)),
        (Kind::CentroidalMomentumMatrix, quote!(q: #q), quote!(#na::SMatrix<#t, 6, #nv>), quote!(q)),
        (Kind::CentroidalMomentum, quote!(q: #q, v: #v), quote!(#na::SVector<#t, 6>), quote!(q, v)),
        (Kind::KineticEnergy, quote!(q: #q, v: #v), quote!(#t), quote!(q, v)),
        (Kind::PotentialEnergy, quote!(q: #q), quote!(#t), quote!(q)),
    ]
    .into_iter()
    .map(|(kind, params, ret, args)| {
        let f = Ident::new(kind.name(), Span::call_site());
        quote! {
            fn #f(&self, #params) -> #ret {
                Self::#f(#args)
            }
        }
    });
    quote! {
        impl #krate::FloatingRobot<#n, #nq, #nv> for #name {
            type Scalar = #t;
            fn joint_names(&self) -> [&str; #n] {
                Self::JOINT_NAMES
            }
            fn frame_count(&self) -> usize {
                #k
            }
            fn frame_name(&self, k: usize) -> Option<&str> {
                Self::FRAME_NAMES.get(k).copied()
            }
            fn frame_poses(&self, q: #q, frames: &[usize], out: &mut [#pose]) {
                let mut all = [#krate::spatial::Transform::identity(); #k];
                Self::frame_poses(q, &mut all);
                for (o, &k) in out.iter_mut().zip(frames) {
                    *o = all.get(k).copied().unwrap_or_else(|| {
                        #krate::spatial::Transform::new(#na::Matrix3::from_element(#nan), #na::Vector3::from_element(#nan))
                    });
                }
            }
            fn frame_jacobians(&self, q: #q, frames: &[usize], out: &mut [#na::SMatrix<#t, 6, #nv>]) {
                let all = Self::frame_jacobians(q);
                for (o, &k) in out.iter_mut().zip(frames) {
                    *o = all.get(k).copied().unwrap_or_else(|| #na::SMatrix::from_element(#nan));
                }
            }
            fn frame_jacobians_dot_times_v(&self, q: #q, v: #v, frames: &[usize], out: &mut [#na::SVector<#t, 6>]) {
                let all = Self::frame_jacobians_dot_times_v(q, v);
                for (o, &k) in out.iter_mut().zip(frames) {
                    *o = all.get(k).copied().unwrap_or_else(|| #na::SVector::from_element(#nan));
                }
            }
            fn frame_pose(&self, q: #q, k: usize) -> #pose {
                let mut out = [#krate::spatial::Transform::identity()];
                #robot::frame_poses(self, q, &[k], &mut out);
                out[0]
            }
            fn frame_jacobian(&self, q: #q, k: usize) -> #na::SMatrix<#t, 6, #nv> {
                let mut out = [#na::SMatrix::zeros()];
                #robot::frame_jacobians(self, q, &[k], &mut out);
                out[0]
            }
            fn frame_jacobian_dot_times_v(&self, q: #q, v: #v, k: usize) -> #na::SVector<#t, 6> {
                let mut out = [#na::SVector::zeros()];
                #robot::frame_jacobians_dot_times_v(self, q, v, &[k], &mut out);
                out[0]
            }
            #(#methods)*
        }
    }
}
