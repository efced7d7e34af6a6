//! Emission: a [`Function`] becomes straight-line Rust — one `let` per node in
//! dependency order, constants inline, the sines and cosines of all joints in
//! one call, the outputs packed into nalgebra types.

use crate::expr::{Expr, Node};
use crate::function::{Function, Kind, Shape};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The scalar the generated code computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    /// `f32`.
    F32,
    /// `f64`.
    F64,
}

impl Scalar {
    /// The scalar's type, `f32` or `f64`.
    pub fn tokens(self) -> TokenStream {
        match self {
            Scalar::F32 => quote!(f32),
            Scalar::F64 => quote!(f64),
        }
    }

    /// The constant `x` as a literal of this scalar (negative ones
    /// parenthesised; one that this scalar cannot hold as a finite number, as
    /// `INFINITY` or `NAN`).
    pub fn literal(self, x: f64) -> TokenStream {
        let t = self.tokens();
        let held = match self {
            Scalar::F32 => x as f32 as f64,
            Scalar::F64 => x,
        };
        if held.is_nan() {
            return quote!(#t::NAN);
        }
        if held.is_infinite() {
            return if held > 0.0 { quote!(#t::INFINITY) } else { quote!(#t::NEG_INFINITY) };
        }
        let lit = match self {
            Scalar::F32 => Literal::f32_suffixed(x.abs() as f32),
            Scalar::F64 => Literal::f64_suffixed(x.abs()),
        };
        if x < 0.0 {
            quote!((-#lit))
        } else {
            quote!(#lit)
        }
    }
}

/// What the emitted code refers to: the scalar and the runtime crate's path.
pub struct Target {
    /// The scalar of every value.
    pub scalar: Scalar,
    /// The path of the runtime crate (e.g. `::articulate::runtime`).
    pub krate: TokenStream,
}

/// An angle and its sine and cosine nodes (either may be unused).
type TrigPair = (Expr, Option<Expr>, Option<Expr>);

fn var(e: Expr) -> Ident {
    format_ident!("x{}", e.0)
}

impl Target {
    fn operand(&self, f: &Function, e: Expr) -> TokenStream {
        match f.graph.node(e) {
            Node::Const(bits) => self.scalar.literal(f64::from_bits(bits)),
            _ => {
                let v = var(e);
                quote!(#v)
            }
        }
    }

    /// The value of node `i` and the name that binds it (`None`: a constant,
    /// inline, or a sine or cosine, bound by [`Target::trig_statement`]).
    fn binding(&self, f: &Function, i: usize) -> Option<(TokenStream, TokenStream)> {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let v = var(Expr(i as u32));
        let o = |e: &Expr| self.operand(f, *e);
        let value = match f.graph.nodes()[i] {
            Node::Const(_) => return None,
            Node::Input { arg, index } => {
                let (a, k) = (format_ident!("{}", f.kind.args()[arg as usize]), index as usize);
                quote!(#a[#k])
            }
            Node::Add(a, b) => {
                let (a, b) = (o(&a), o(&b));
                quote!(#a + #b)
            }
            Node::Sub(a, b) => {
                let (a, b) = (o(&a), o(&b));
                quote!(#a - #b)
            }
            Node::Mul(a, b) => {
                let (a, b) = (o(&a), o(&b));
                quote!(#a * #b)
            }
            Node::Div(a, b) => {
                let (a, b) = (o(&a), o(&b));
                quote!(#a / #b)
            }
            Node::Neg(a) => {
                let a = o(&a);
                quote!(-#a)
            }
            Node::Sqrt(a) => {
                let a = o(&a);
                quote!(<#t as #krate::Real>::sqrt(#a))
            }
            Node::Sin(_) | Node::Cos(_) => return None, // bound together by `trig_statements`
        };
        Some((quote!(#v), value))
    }

    /// One call for the sines and cosines of `args`:
    /// `let ([s…], [c…]) = Real::sin_cos_all([a…]);` (`_` for an unused one).
    fn trig_statement(&self, f: &Function, args: &[TrigPair]) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let name = |e: &Option<Expr>| match e {
            Some(e) => {
                let v = var(*e);
                quote!(#v)
            }
            None => quote!(_),
        };
        let a = args.iter().map(|(a, _, _)| self.operand(f, *a));
        let s = args.iter().map(|(_, s, _)| name(s));
        let c = args.iter().map(|(_, _, c)| name(c));
        quote!(let ([#(#s),*], [#(#c),*]) = <#t as #krate::Real>::sin_cos_all([#(#a),*]);)
    }

    /// The statements of `f`'s graph: nodes grouped by depth (a node's depth is
    /// one more than its operands'), one tuple `let` per depth, so that the
    /// number of nested scopes is the graph's depth, not its size (thousands of
    /// sequential `let`s overflow rustc's stack); and per depth one call for
    /// all the sines and cosines there (in practice: every joint's, at once).
    fn statements(&self, f: &Function) -> TokenStream {
        let nodes = f.graph.nodes();
        let mut depth = vec![0usize; nodes.len()];
        let mut trig: BTreeMap<Expr, (Option<Expr>, Option<Expr>)> = BTreeMap::new();
        for (i, n) in nodes.iter().enumerate() {
            match n {
                Node::Sin(a) => trig.entry(*a).or_default().0 = Some(Expr(i as u32)),
                Node::Cos(a) => trig.entry(*a).or_default().1 = Some(Expr(i as u32)),
                _ => {}
            }
            depth[i] = match n {
                Node::Const(_) => 0,
                _ => 1 + n.operands().map(|e| depth[e.0 as usize]).max().unwrap_or(0),
            };
        }
        let levels = depth.iter().copied().max().unwrap_or(0);
        let mut groups: Vec<Vec<(TokenStream, TokenStream)>> = vec![vec![]; levels + 1];
        for (i, d) in depth.iter().enumerate() {
            if let Some(b) = self.binding(f, i) {
                groups[*d].push(b);
            }
        }
        let mut trig_groups: Vec<Vec<TrigPair>> = vec![vec![]; levels + 2];
        for (a, (s, c)) in trig {
            trig_groups[depth[a.0 as usize] + 1].push((a, s, c));
        }
        let mut out = TokenStream::new();
        for (group, trig) in groups.into_iter().zip(trig_groups) {
            if !trig.is_empty() {
                out.extend(self.trig_statement(f, &trig));
            }
            let stmt = match group.len() {
                0 => continue,
                1 => {
                    let (p, v) = &group[0];
                    quote!(let #p = #v;)
                }
                _ => {
                    let (p, v): (Vec<_>, Vec<_>) = group.into_iter().unzip();
                    quote!(let (#(#p),*) = (#(#v),*);)
                }
            };
            out.extend(stmt);
        }
        out
    }

    /// The body of a function that calls others ([`Kind::calls`]), binding `fd`.
    fn composed_statements(&self, f: &Function) -> TokenStream {
        let (t, n, krate) = (self.scalar.tokens(), f.dof, &self.krate);
        match f.kind {
            Kind::ForwardDynamicsDerivatives => quote! {
                let qdd = Self::forward_dynamics(q, qd, tau);
                let q_ddot: [#t; #n] = qdd.into();
                let r = Self::rnea_derivatives(q, qd, &q_ddot);
                let minv = Self::inverse_mass_matrix(q);
                let fd = #krate::ForwardDynamicsDerivatives {
                    qdd,
                    dqdd_dq: -(minv * r.dtau_dq),
                    dqdd_dqd: -(minv * r.dtau_dqd),
                    minv,
                };
            },
            _ => unreachable!("{:?} calls no function", f.kind),
        }
    }

    /// The expression that packs the outputs.
    fn result(&self, f: &Function) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let outs: Vec<TokenStream> = f.outputs.iter().map(|e| self.operand(f, *e)).collect();
        match f.shape {
            Shape::Scalar => outs[0].clone(),
            Shape::Vector(n) => quote!(#krate::nalgebra::SVector::<#t, #n>::from_column_slice(&[#(#outs),*])),
            Shape::Matrix(r, c) => quote!(#krate::nalgebra::SMatrix::<#t, #r, #c>::from_column_slice(&[#(#outs),*])),
            Shape::RneaDerivatives(n) => {
                let (dq, dqd) = (&outs[..n * n], &outs[n * n..]);
                let m = quote!(#krate::nalgebra::SMatrix::<#t, #n, #n>);
                quote!(#krate::RneaDerivatives {
                    dtau_dq: #m::from_column_slice(&[#(#dq),*]),
                    dtau_dqd: #m::from_column_slice(&[#(#dqd),*]),
                })
            }
            Shape::ForwardDynamicsDerivatives(n) => {
                let (qdd, rest) = outs.split_at(n);
                let (dq, rest) = rest.split_at(n * n);
                let (dqd, minv) = rest.split_at(n * n);
                let m = quote!(#krate::nalgebra::SMatrix::<#t, #n, #n>);
                quote!(#krate::ForwardDynamicsDerivatives {
                    qdd: #krate::nalgebra::SVector::<#t, #n>::from_column_slice(&[#(#qdd),*]),
                    dqdd_dq: #m::from_column_slice(&[#(#dq),*]),
                    dqdd_dqd: #m::from_column_slice(&[#(#dqd),*]),
                    minv: #m::from_column_slice(&[#(#minv),*]),
                })
            }
            Shape::Matrices(_, r, c) => {
                let matrices = outs
                    .chunks(r * c)
                    .map(|m| quote!(#krate::nalgebra::SMatrix::<#t, #r, #c>::from_column_slice(&[#(#m),*])));
                quote!([#(#matrices),*])
            }
            Shape::Pose | Shape::Poses(_) => {
                let poses: Vec<TokenStream> = outs
                    .chunks(12)
                    .map(|p| {
                        let (r, x) = (&p[..9], &p[9..]);
                        quote!(#krate::spatial::Transform::new(
                            #krate::nalgebra::Matrix3::new(#(#r),*),
                            #krate::nalgebra::Vector3::new(#(#x),*)
                        ))
                    })
                    .collect();
                match f.shape {
                    Shape::Pose => poses[0].clone(),
                    // each frame stored straight into the caller's array
                    _ => {
                        let i = 0..poses.len();
                        quote!(#(out[#i] = #poses;)*)
                    }
                }
            }
        }
    }

    /// The return type of `f`.
    pub fn return_type(&self, f: &Function) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        match f.shape {
            Shape::Scalar => t,
            Shape::Vector(n) => quote!(#krate::nalgebra::SVector<#t, #n>),
            Shape::Matrix(r, c) => quote!(#krate::nalgebra::SMatrix<#t, #r, #c>),
            Shape::Matrices(k, r, c) => quote!([#krate::nalgebra::SMatrix<#t, #r, #c>; #k]),
            Shape::RneaDerivatives(n) => quote!(#krate::RneaDerivatives<#t, #n>),
            Shape::ForwardDynamicsDerivatives(n) => quote!(#krate::ForwardDynamicsDerivatives<#t, #n>),
            Shape::Pose => quote!(#krate::spatial::Transform<#t>),
            Shape::Poses(_) => quote!(()),
        }
    }

    /// `pub fn name(q: &[T; N], ...) -> R { ... }` with its doc comment.
    pub fn function(&self, f: &Function) -> TokenStream {
        let (t, n) = (self.scalar.tokens(), f.dof);
        let name = Ident::new(f.kind.name(), Span::call_site());
        let args = f.kind.args().iter().map(|a| {
            let a = format_ident!("{}", a);
            quote!(#a: &[#t; #n])
        });
        let c = f.counts();
        let doc = format!(
            " {}\n\n Generated: {} multiplications, {} additions/subtractions, {} negations, {} divisions, {} sin/cos pairs{}.",
            f.kind.doc(),
            c.mul,
            c.add,
            c.neg,
            c.div,
            c.sin_cos,
            if c.sqrt > 0 { format!(", {} square roots", c.sqrt) } else { String::new() }
        );
        let (body, result, ret) = match f.kind {
            Kind::ForwardDynamicsDerivatives => (self.composed_statements(f), quote!(fd), self.return_type(f)),
            _ => (self.statements(f), self.result(f), self.return_type(f)),
        };
        let out = match f.shape {
            Shape::Poses(k) => {
                let krate = &self.krate;
                Some(quote!(out: &mut [#krate::spatial::Transform<#t>; #k]))
            }
            _ => None,
        };
        let args = args.chain(out);
        quote! {
            #[doc = #doc]
            #[allow(unused_variables, clippy::all)]
            pub fn #name(#(#args),*) -> #ret {
                #body
                #result
            }
        }
    }
}
