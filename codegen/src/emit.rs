//! Emission: a [`Function`] becomes straight-line Rust — one `let` per node in
//! dependency order, constants inline, the sines and cosines of all joints in
//! one call, the outputs packed into nalgebra types. The same statements over
//! `f64x4` give the lane-parallel version: [`LANES`] states per call, one per
//! SIMD lane, every operation in the same order as the one-state function's.

use crate::expr::{Expr, Node};
use crate::function::{Formulation, Function, Kind, Shape};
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

/// How many states a lane-parallel function evaluates per call: the lanes of
/// `f64x4` (one AVX register, or two SSE2 ones).
pub const LANES: usize = 4;

/// How many states one generated call evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Width {
    /// One state, in the scalar.
    One,
    /// [`LANES`] states, one per lane of `f64x4` (`V` in the function body).
    Lanes,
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

/// The products rounded together with the sum or difference that reads them
/// (`Real::mul_add`, one fused operation where the build targets FMA): those
/// that sum or difference is the only use of. `fused[i]`: product `i` is.
fn fused_products(nodes: &[Node], outputs: &[Expr]) -> Vec<bool> {
    let mut uses = vec![0u32; nodes.len()];
    for e in nodes.iter().flat_map(Node::operands).chain(outputs.iter().copied()) {
        uses[e.0 as usize] += 1;
    }
    let single_product = |e: Expr| matches!(nodes[e.0 as usize], Node::Mul(..)) && uses[e.0 as usize] == 1;
    let mut fused = vec![false; nodes.len()];
    for n in nodes {
        if let Node::Add(a, b) | Node::Sub(a, b) = *n {
            if let Some(p) = [a, b].into_iter().find(|&e| single_product(e)) {
                fused[p.0 as usize] = true;
            }
        }
    }
    fused
}

impl Target {
    /// The constant `c` as an operand (splat across lanes).
    fn constant(&self, c: f64, w: Width) -> TokenStream {
        let c = self.scalar.literal(c);
        match w {
            Width::One => c,
            Width::Lanes => quote!(V::splat(#c)),
        }
    }

    /// `-e` as an operand (a constant negated in place).
    fn negated(&self, f: &Function, e: Expr, w: Width) -> TokenStream {
        match f.graph.node(e).constant() {
            Some(c) => self.constant(-c, w),
            None => {
                let v = var(e);
                quote!((-#v))
            }
        }
    }

    /// `a · b + c`, rounded as `Real::mul_add` rounds.
    fn mul_add(&self, a: TokenStream, b: TokenStream, c: TokenStream, w: Width) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        match w {
            Width::One => quote!(<#t as #krate::Real>::mul_add(#a, #b, #c)),
            Width::Lanes => quote!(#krate::lanes::mul_add(#a, #b, #c)),
        }
    }

    fn operand(&self, f: &Function, e: Expr, w: Width) -> TokenStream {
        match f.graph.node(e).constant() {
            Some(c) => self.constant(c, w),
            None => {
                let v = var(e);
                quote!(#v)
            }
        }
    }

    /// The value of node `i` and the name that binds it (`None`: a constant,
    /// inline, or a sine or cosine, bound by [`Target::trig_statement`]).
    fn binding(&self, f: &Function, i: usize, w: Width, fused: &[bool]) -> Option<(TokenStream, TokenStream)> {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let v = var(Expr(i as u32));
        let o = |e: &Expr| self.operand(f, *e, w);
        let product = |e: Expr| match f.graph.node(e) {
            Node::Mul(a, b) if fused[e.0 as usize] => Some((a, b)),
            _ => None,
        };
        let value = match f.graph.nodes()[i] {
            Node::Const(_) => return None,
            Node::Mul(..) if fused[i] => return None, // bound with the sum that reads it
            Node::Add(a, b) if product(a).is_some() => {
                let (x, y) = product(a).unwrap();
                self.mul_add(o(&x), o(&y), o(&b), w)
            }
            Node::Add(a, b) if product(b).is_some() => {
                let (x, y) = product(b).unwrap();
                self.mul_add(o(&x), o(&y), o(&a), w)
            }
            Node::Sub(a, b) if product(a).is_some() => {
                let (x, y) = product(a).unwrap();
                self.mul_add(o(&x), o(&y), self.negated(f, b, w), w)
            }
            Node::Sub(a, b) if product(b).is_some() => {
                let (x, y) = product(b).unwrap();
                self.mul_add(self.negated(f, x, w), o(&y), o(&a), w)
            }
            Node::Input { arg, index } => {
                let (a, k) = (format_ident!("{}", f.args[arg as usize].name), index as usize);
                match w {
                    Width::One => quote!(#a[#k]),
                    Width::Lanes => {
                        let lanes = (0..LANES).map(|l| quote!(#a[#l][#k]));
                        quote!(V::from([#(#lanes),*]))
                    }
                }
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
                match w {
                    Width::One => quote!(<#t as #krate::Real>::sqrt(#a)),
                    Width::Lanes => quote!(V::sqrt(#a)),
                }
            }
            Node::Sin(_) | Node::Cos(_) => return None, // bound together by `trig_statements`
        };
        Some((quote!(#v), value))
    }

    /// One call for the sines and cosines of `args`:
    /// `let ([s…], [c…]) = Real::sin_cos_all([a…]);` (`_` for an unused one;
    /// across lanes, `lanes::sin_cos`).
    fn trig_statement(&self, f: &Function, args: &[TrigPair], w: Width) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let name = |e: &Option<Expr>| match e {
            Some(e) => {
                let v = var(*e);
                quote!(#v)
            }
            None => quote!(_),
        };
        let a = args.iter().map(|(a, _, _)| self.operand(f, *a, w));
        let s = args.iter().map(|(_, s, _)| name(s));
        let c = args.iter().map(|(_, _, c)| name(c));
        let call = match w {
            Width::One => quote!(<#t as #krate::Real>::sin_cos_all),
            Width::Lanes => quote!(#krate::lanes::sin_cos),
        };
        quote!(let ([#(#s),*], [#(#c),*]) = #call([#(#a),*]);)
    }

    /// The statements of `f`'s graph: nodes grouped by level ([`latest_levels`]:
    /// each as late as its users allow), one array `let [x…] = […];` per level,
    /// so that the number of nested scopes is the graph's depth, not its size
    /// (thousands of sequential `let`s overflow rustc's stack); and one call
    /// for all the sines and cosines (every joint's, at once). Arrays, not
    /// tuples: rustc's MIR pass that splits tuples (`ScalarReplacementOfAggregates`)
    /// costs superlinearly in their size, 28 of the 50 s the G1 with its
    /// derivatives took to build, and leaves arrays alone.
    fn statements(&self, f: &Function, w: Width) -> TokenStream {
        let nodes = f.graph.nodes();
        let mut trig: BTreeMap<Expr, (Option<Expr>, Option<Expr>)> = BTreeMap::new();
        for (i, n) in nodes.iter().enumerate() {
            match n {
                Node::Sin(a) => trig.entry(*a).or_default().0 = Some(Expr(i as u32)),
                Node::Cos(a) => trig.entry(*a).or_default().1 = Some(Expr(i as u32)),
                _ => {}
            }
        }
        let stores = self.lane_stores(f, w);
        let early = if stored_as_computed(f, w) { &f.outputs[..] } else { &[] };
        let fused = fused_products(nodes, &f.outputs);
        // the Coriolis matrix entry by entry: each of its n² entries reads a few
        // of the vectors every joint contributes, all live at once level by
        // level (the Panda's: 4.6 % fewer instructions, 7–10 % faster natively)
        let level = match (w, f.kind) {
            (Width::One, Kind::Coriolis) => {
                depth_first_levels(nodes, &f.outputs, &fused).unwrap_or_else(|| latest_levels(nodes, early))
            }
            _ => latest_levels(nodes, early),
        };
        let levels = level.iter().copied().max().unwrap_or(0);
        let mut groups: Vec<Vec<(TokenStream, TokenStream)>> = vec![vec![]; levels + 1];
        for (i, l) in level.iter().enumerate() {
            if let Some(b) = self.binding(f, i, w, &fused) {
                groups[*l].push(b);
            }
        }
        let mut trig_groups: Vec<Vec<TrigPair>> = vec![vec![]; levels + 1];
        for (a, (s, c)) in trig {
            let l = level[s.or(c).expect("a sine or a cosine").0 as usize];
            trig_groups[l].push((a, s, c));
        }
        // each group of four outputs stored once its last is computed
        let mut stored: Vec<Vec<TokenStream>> = vec![vec![]; levels + 1];
        for (outputs, store) in f.outputs.chunks(LANES).zip(stores.into_iter().flatten()) {
            stored[outputs.iter().map(|e| level[e.0 as usize]).max().unwrap_or(0)].push(store);
        }
        let mut out = TokenStream::new();
        for ((group, trig), stores) in groups.into_iter().zip(trig_groups).zip(stored) {
            if !trig.is_empty() {
                out.extend(self.trig_statement(f, &trig, w));
            }
            match group.len() {
                0 => {}
                1 => {
                    let (p, v) = &group[0];
                    out.extend(quote!(let #p = #v;));
                }
                _ => {
                    let (p, v): (Vec<_>, Vec<_>) = group.into_iter().unzip();
                    out.extend(quote!(let [#(#p),*] = [#(#v),*];));
                }
            }
            out.extend(stores);
        }
        out
    }

    /// Across lanes, for a matrix, the statement that stores each group of four
    /// outputs (column-major: adjacent in a state's matrix), transposed (a vector
    /// per lane), each lane's in one store. With these, [`Target::statements`]
    /// computes each entry as early as it can be and stores each group as it
    /// completes (a Jacobian's first columns need the first joints only): fewer
    /// values live at once. `None` for one state or another shape (stored by
    /// [`Target::result`]).
    fn lane_stores(&self, f: &Function, w: Width) -> Option<Vec<TokenStream>> {
        if !stored_as_computed(f, w) {
            return None;
        }
        let outs: Vec<TokenStream> = f.outputs.iter().map(|e| self.operand(f, *e, w)).collect();
        let stores = outs.chunks(LANES).enumerate().map(|(g, group)| {
            let transposed = self.transposed(group);
            let (start, n) = (g * LANES, group.len());
            let end = start + n;
            let l = 0..LANES;
            quote!({
                let o = #transposed;
                #(out[#l].as_mut_slice()[#start..#end].copy_from_slice(&o[#l][..#n]);)*
            })
        });
        Some(stores.collect())
    }

    /// Up to four outputs across lanes, transposed: `[l][i]`, output `i` of lane `l`.
    fn transposed(&self, group: &[TokenStream]) -> TokenStream {
        let krate = &self.krate;
        let padding = (group.len()..LANES).map(|_| quote!(V::ZERO));
        quote!(#krate::lanes::transpose([#(#group,)* #(#padding),*]))
    }

    /// The body of a function that calls others ([`Function::calls`]), binding `fd`
    /// (for lanes: one per lane, from the lane-parallel functions it calls).
    fn composed_statements(&self, f: &Function, w: Width) -> TokenStream {
        let (t, n, krate) = (self.scalar.tokens(), f.args[1].len, &self.krate);
        let v = Ident::new(f.args[1].name, Span::call_site());
        // `M⁻¹ (τ − h)`, as `−M⁻¹ (h − τ)`
        let accelerate = |minv: TokenStream, h: TokenStream, tau: TokenStream| {
            quote!({
                let b: [#t; #n] = core::array::from_fn(|i| #h[i] - #tau[i]);
                let mut qdd = #krate::nalgebra::SVector::<#t, #n>::zeros();
                #krate::linalg::negated_product(#n, #minv.as_slice(), &b, qdd.as_mut_slice());
                qdd
            })
        };
        // `∂q̈/∂q = −M⁻¹ ∂τ/∂q`, `∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇` into `fd`, from RNEA's `r`
        let products = |fd: TokenStream, r: TokenStream| {
            quote! {
                #krate::linalg::negated_product(#n, #fd.minv.as_slice(), #r.dtau_dq.as_slice(), #fd.dqdd_dq.as_mut_slice());
                #krate::linalg::negated_product(#n, #fd.minv.as_slice(), #r.dtau_dqd.as_slice(), #fd.dqdd_dqd.as_mut_slice());
            }
        };
        match (f.kind, w) {
            // `q̈ = M⁻¹ (τ − h)` from the `M⁻¹` it returns (forward dynamics
            // builds and factors `M` again: 3.3 µs of the G1's 25), then
            // `−M⁻¹ B` (`B`'s zeros skipped) straight into the result, built
            // in place (the G1's 35 × 35 matrices copied: about 0.5 µs)
            (Kind::ForwardDynamicsDerivatives, Width::One) => {
                let h = match f.floating {
                    true => quote!(Self::nonlinear_effects(q, #v)),
                    false => {
                        let zero = self.scalar.literal(0.0);
                        quote!(Self::rnea(q, #v, &[#zero; #n]))
                    }
                };
                let (qdd, products) =
                    (accelerate(quote!(minv), quote!(h), quote!(tau)), products(quote!(fd), quote!(r)));
                quote! {
                    let h = #h;
                    let minv = Self::inverse_mass_matrix(q);
                    let qdd = #qdd;
                    let q_ddot: [#t; #n] = qdd.into();
                    let r = Self::rnea_derivatives(q, #v, &q_ddot);
                    let zero = #krate::nalgebra::SMatrix::<#t, #n, #n>::zeros();
                    let mut fd = #krate::ForwardDynamicsDerivatives { qdd, dqdd_dq: zero, dqdd_dqd: zero, minv };
                    #products
                }
            }
            // the same, each step across the lanes
            (Kind::ForwardDynamicsDerivatives, Width::Lanes) => {
                let qdd = accelerate(quote!(minv[l]), quote!(h[l]), quote!(tau[l]));
                let products = products(quote!(o), quote!(r[l]));
                quote! {
                    let zero = #krate::nalgebra::SMatrix::<#t, #n, #n>::zeros();
                    let (mut h, mut minv) = ([#krate::nalgebra::SVector::<#t, #n>::zeros(); #LANES], [zero; #LANES]);
                    let mut r = [#krate::RneaDerivatives { dtau_dq: zero, dtau_dqd: zero }; #LANES];
                    Self::rnea_lanes(q, qd, &[[0.0; #n]; #LANES], &mut h);
                    Self::inverse_mass_matrix_lanes(q, &mut minv);
                    let qdd: [#krate::nalgebra::SVector<#t, #n>; #LANES] = core::array::from_fn(|l| #qdd);
                    let q_ddot: [[#t; #n]; #LANES] = core::array::from_fn(|l| qdd[l].into());
                    Self::rnea_derivatives_lanes(q, qd, &q_ddot, &mut r);
                    for (l, o) in out.iter_mut().enumerate() {
                        *o = #krate::ForwardDynamicsDerivatives { qdd: qdd[l], dqdd_dq: zero, dqdd_dqd: zero, minv: minv[l] };
                        #products
                    }
                }
            }
            (Kind::ForwardDynamics, Width::One) => {
                let (nv, nn) = (f.args[1].len, f.args[1].len * f.args[1].len);
                quote! {
                    let m = Self::mass_matrix(q);
                    let h = Self::nonlinear_effects(q, v);
                    let m: [#t; #nn] = core::array::from_fn(|k| m[k]);
                    let b: [#t; #nv] = core::array::from_fn(|i| tau[i] - h[i]);
                    let fd = Self::solve_mass_matrix(&m, &b);
                }
            }
            (Kind::CentroidalMomentum, Width::One) => {
                let nv = f.args[1].len;
                quote! {
                    let ag = Self::centroidal_momentum_matrix(q);
                    let fd = ag * #krate::nalgebra::SVector::<#t, #nv>::from(*v);
                }
            }
            _ => unreachable!("{:?} calls no function", f.kind),
        }
    }

    /// The expression that packs the outputs `outs` (for frame poses: the
    /// statements that store them into `out`).
    fn pack(&self, f: &Function, outs: &[TokenStream], out: TokenStream) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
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
                        quote!(#(#out[#i] = #poses;)*)
                    }
                }
            }
        }
    }

    /// The expression that packs the outputs (one state); across lanes, the
    /// statements that store them (a matrix's: none, stored by
    /// [`Target::statements`]): the outputs in groups of four transposed
    /// (`o[g][l]`: outputs `4g … 4g + 3` of lane `l`), then packed per lane
    /// into `out[l]`.
    fn result(&self, f: &Function, w: Width) -> TokenStream {
        if stored_as_computed(f, w) {
            return quote!(); // stored by the statements
        }
        let outs: Vec<TokenStream> = f.outputs.iter().map(|e| self.operand(f, *e, w)).collect();
        if w == Width::One {
            return self.pack(f, &outs, quote!(out));
        }
        let groups = outs.chunks(LANES).map(|g| self.transposed(g));
        let per_lane = (0..LANES).map(|l| {
            let entries: Vec<TokenStream> = (0..outs.len())
                .map(|k| {
                    let (g, i) = (k / LANES, k % LANES);
                    quote!(o[#g][#l][#i])
                })
                .collect();
            self.pack(f, &entries, quote!(out[#l]))
        });
        let packed = match f.shape {
            Shape::Poses(_) => quote!(#(#per_lane)*),
            _ => {
                let l = 0..LANES;
                quote!(#(out[#l] = #per_lane;)*)
            }
        };
        quote!({
            let o = [#(#groups),*];
            #packed
        })
    }

    /// For a floating-base function: every output NaN unless the quaternion
    /// `q[3..7]` is a unit one within `QUATERNION_TOLERANCE` (`q` is read
    /// normalised, as the engine reads it).
    fn quaternion_check(&self, f: &Function) -> TokenStream {
        let (t, krate) = (self.scalar.tokens(), &self.krate);
        let na = quote!(#krate::nalgebra);
        let tol = self.scalar.literal(articulate_model::floating::QUATERNION_TOLERANCE);
        let one = self.scalar.literal(1.0);
        let nan = quote!(#t::NAN);
        let pose =
            quote!(#krate::spatial::Transform::new(#na::Matrix3::from_element(#nan), #na::Vector3::from_element(#nan)));
        let result = match f.shape {
            Shape::Scalar => nan,
            Shape::Vector(n) => quote!(#na::SVector::<#t, #n>::from_element(#nan)),
            Shape::Matrix(r, c) => quote!(#na::SMatrix::<#t, #r, #c>::from_element(#nan)),
            Shape::Matrices(k, r, c) => quote!([#na::SMatrix::<#t, #r, #c>::from_element(#nan); #k]),
            Shape::Pose => pose,
            Shape::Poses(_) => quote!({
                for o in out.iter_mut() {
                    *o = #pose;
                }
            }),
            Shape::RneaDerivatives(n) => {
                let m = quote!(#na::SMatrix::<#t, #n, #n>::from_element(#nan));
                quote!(#krate::RneaDerivatives { dtau_dq: #m, dtau_dqd: #m })
            }
            Shape::ForwardDynamicsDerivatives(n) => {
                let m = quote!(#na::SMatrix::<#t, #n, #n>::from_element(#nan));
                let qdd = quote!(#na::SVector::<#t, #n>::from_element(#nan));
                quote!(#krate::ForwardDynamicsDerivatives { qdd: #qdd, dqdd_dq: #m, dqdd_dqd: #m, minv: #m })
            }
        };
        quote! {
            let n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
            if !(n2 - #one <= #tol && #one - n2 <= #tol) {
                return #result;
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
        self.emit(f, Width::One)
    }

    /// `pub fn name_lanes(q: &[[f64; N]; LANES], ..., out: &mut [R; LANES])`:
    /// `f` for [`LANES`] states at once, state `l` in lane `l`, its result
    /// stored in `out[l]` (for `f64` only).
    pub fn lane_function(&self, f: &Function) -> TokenStream {
        self.emit(f, Width::Lanes)
    }

    fn emit(&self, f: &Function, w: Width) -> TokenStream {
        let t = self.scalar.tokens();
        let (name, ret, prelude) = match w {
            Width::One => {
                let ret = self.return_type(f);
                (f.kind.name().to_string(), quote!(-> #ret), None)
            }
            Width::Lanes => {
                let krate = &self.krate;
                let prelude = quote!(type V = #krate::lanes::f64x4;);
                (format!("{}_lanes", f.kind.name()), quote!(), Some(prelude))
            }
        };
        let name = Ident::new(&name, Span::call_site());
        let args = f.args.iter().map(|a| {
            let (name, len) = (format_ident!("{}", a.name), a.len);
            match w {
                Width::One => quote!(#name: &[#t; #len]),
                Width::Lanes => quote!(#name: &[[#t; #len]; #LANES]),
            }
        });
        let reads_q = f.args.first().is_some_and(|a| a.name == "q");
        let check = (f.floating && reads_q && w == Width::One).then(|| self.quaternion_check(f));
        let c = f.counts();
        let doc = format!(
            " {}{}\n\n Generated: {} multiplications, {} additions/subtractions, {} negations, {} divisions, {} sin/cos pairs{}{}{}.",
            if f.floating { f.kind.floating_doc() } else { f.kind.doc() },
            match w {
                Width::One => "",
                Width::Lanes => " For four states at once: state `l` is entry `l` of each argument and of `out`, computed in lane `l` of `f64x4` by the same operations, in the same order, as the one-state function's.",
            },
            c.mul,
            c.add,
            c.neg,
            c.div,
            c.sin_cos,
            if c.sqrt > 0 { format!(", {} square roots", c.sqrt) } else { String::new() },
            if w == Width::Lanes { ", each on four lanes" } else { "" },
            match (f.forward_mode, f.formulation) {
                (true, _) => "; forward-mode derivatives of the traced function, the cheaper here",
                (false, Some(Formulation::Classical)) => "; classical Newton–Euler (Luh, Walker & Paul), the cheaper here",
                (false, Some(Formulation::Spatial)) => "; spatial Newton–Euler (Featherstone), the cheaper here",
                (false, None) => "",
            },
        );
        let (body, result) = match f.calls().is_empty() {
            false => (self.composed_statements(f, w), if w == Width::Lanes { quote!() } else { quote!(fd) }),
            true => (self.statements(f, w), self.result(f, w)),
        };
        let out = match (f.shape, w) {
            (Shape::Poses(k), Width::One) => {
                let krate = &self.krate;
                Some(quote!(out: &mut [#krate::spatial::Transform<#t>; #k]))
            }
            (Shape::Poses(k), Width::Lanes) => {
                let krate = &self.krate;
                Some(quote!(out: &mut [[#krate::spatial::Transform<#t>; #k]; #LANES]))
            }
            // every lane's result stored straight into the caller's array
            (_, Width::Lanes) => {
                let r = self.return_type(f);
                Some(quote!(out: &mut [#r; #LANES]))
            }
            _ => None,
        };
        let args = args.chain(out);
        quote! {
            #[doc = #doc]
            #[allow(unused_variables, clippy::all)]
            pub fn #name(#(#args),*) #ret {
                #prelude
                #check
                #body
                #result
            }
        }
    }
}

/// Whether the statements store `f`'s outputs as they complete ([`Target::lane_stores`]).
fn stored_as_computed(f: &Function, w: Width) -> bool {
    w == Width::Lanes && matches!(f.shape, Shape::Matrix(..))
}

/// The level of each node's statement: as late as possible, one level before
/// its earliest user (the outputs at the graph's depth, those in `early` at
/// their own depth: as early as their operands allow), which keeps values
/// live for the shortest span; the sines and cosines all at one level, so
/// that one call computes them together: the earliest any of them is needed,
/// or later if an angle is computed deeper than that (then the users of the
/// sines and cosines, and theirs, move on: more levels than the graph's depth,
/// at most twice as many).
fn latest_levels(nodes: &[Node], early: &[Expr]) -> Vec<usize> {
    let mut depth = vec![0usize; nodes.len()];
    for (i, n) in nodes.iter().enumerate() {
        depth[i] = n.operands().map(|e| depth[e.0 as usize] + 1).max().unwrap_or(0);
    }
    let deepest = depth.iter().copied().max().unwrap_or(0);
    let is_trig = |i: usize| nodes[i].is_trig();
    let latest = |trig_level: Option<usize>| {
        let mut level = vec![deepest; nodes.len()];
        for e in early {
            level[e.0 as usize] = depth[e.0 as usize];
        }
        for i in (0..nodes.len()).rev() {
            if let (Some(l), true) = (trig_level, is_trig(i)) {
                level[i] = l;
            }
            for e in nodes[i].operands() {
                let e = e.0 as usize;
                level[e] = level[e].min(level[i].saturating_sub(1));
            }
        }
        level
    };
    let unconstrained = latest(None);
    let trig = || (0..nodes.len()).filter(|&i| is_trig(i));
    let needed = trig().map(|i| unconstrained[i]).min();
    let mut level = latest(needed.map(|l| trig().map(|i| depth[i]).fold(l, usize::max)));
    for i in 0..nodes.len() {
        if let Some(after) = nodes[i].operands().map(|e| level[e.0 as usize] + 1).max() {
            level[i] = level[i].max(after);
        }
    }
    level
}

/// The level of each node's statement in depth-first order from the outputs
/// (each output's operands just before it, the outputs in order), so that
/// each output is computed in turn; consecutive statements share a level while
/// none reads another's value; the sines and cosines all at one level, after
/// every angle, when the first is needed. Constants at level 0; a product
/// fused into its sum (`fused`) at its operands' level (it is bound with the
/// sum). `None` if an angle depends on a sine or cosine (then they cannot be
/// one call). Many more levels than [`latest_levels`] (the Panda's Coriolis
/// matrix: 1445 against 38), each a nested scope for rustc.
fn depth_first_levels(nodes: &[Node], outputs: &[Expr], fused: &[bool]) -> Option<Vec<usize>> {
    const UNSET: usize = usize::MAX;
    let is_trig = |i: usize| nodes[i].is_trig();
    let mut reads_trig = vec![false; nodes.len()];
    for (i, n) in nodes.iter().enumerate() {
        reads_trig[i] = n.operands().any(|e| is_trig(e.0 as usize) || reads_trig[e.0 as usize]);
    }
    if (0..nodes.len()).any(|i| is_trig(i) && reads_trig[i]) {
        return None;
    }
    let mut level = vec![UNSET; nodes.len()];
    let mut current = 0;
    // the level after the operands of `i`, constants aside
    let after = |level: &[usize], i: usize| {
        nodes[i].operands().filter(|e| nodes[e.0 as usize].constant().is_none()).map(|e| level[e.0 as usize] + 1).max()
    };
    let trig: Vec<usize> = (0..nodes.len()).filter(|&i| is_trig(i)).collect();
    let mut stack: Vec<(usize, bool)> = Vec::new();
    let roots = outputs.iter().map(|e| e.0 as usize).chain(0..nodes.len());
    for root in roots {
        stack.push((root, false));
        while let Some((i, operands_placed)) = stack.pop() {
            if level[i] != UNSET {
                continue;
            }
            if !operands_placed {
                stack.push((i, true));
                // a sine or cosine waits for every angle
                let needed = if is_trig(i) { &trig[..] } else { core::slice::from_ref(&i) };
                for &n in needed.iter().rev() {
                    let ops: Vec<usize> = nodes[n].operands().map(|e| e.0 as usize).collect();
                    stack.extend(ops.into_iter().rev().filter(|&e| level[e] == UNSET).map(|e| (e, false)));
                }
            } else if is_trig(i) {
                let l = trig.iter().filter_map(|&t| after(&level, t)).max().unwrap_or(0).max(current);
                for &t in &trig {
                    level[t] = l;
                }
                current = l;
            } else {
                level[i] = match nodes[i] {
                    Node::Const(_) => 0,
                    _ if fused[i] => after(&level, i).map_or(0, |l| l - 1),
                    _ => {
                        current = after(&level, i).unwrap_or(0).max(current);
                        current
                    }
                };
            }
        }
    }
    Some(level)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::record;
    use articulate_model::Real;

    /// [`latest_levels`] of `nodes`, checked: every node after its operands,
    /// every sine and cosine at one level (returned).
    fn checked_levels(nodes: &[Node], early: &[Expr]) -> (Vec<usize>, usize) {
        let level = latest_levels(nodes, early);
        for (i, n) in nodes.iter().enumerate() {
            assert!(n.operands().all(|e| level[e.0 as usize] < level[i]), "node {i} before its operands");
        }
        trig_level(nodes, &level)
    }

    /// The one level of the sines and cosines, checked.
    fn trig_level(nodes: &[Node], level: &[usize]) -> (Vec<usize>, usize) {
        let mut trig = (0..nodes.len()).filter(|&i| nodes[i].is_trig()).map(|i| level[i]);
        let first = trig.next().expect("a sine or a cosine");
        assert!(trig.all(|l| l == first), "one level for the sines and cosines");
        (level.to_vec(), first)
    }

    /// [`depth_first_levels`] of `nodes` with `outputs`, checked: every node
    /// bound after its operands (a fused product with its sum), constants aside.
    fn checked_depth_first(nodes: &[Node], outputs: &[Expr]) -> (Vec<usize>, usize) {
        let fused = fused_products(nodes, outputs);
        let level = depth_first_levels(nodes, outputs, &fused).expect("no angle reads a sine");
        for (i, n) in nodes.iter().enumerate() {
            for e in n.operands().filter(|e| nodes[e.0 as usize].constant().is_none()) {
                let (before, after) = (level[e.0 as usize], level[i]);
                assert!(before < after || fused[i] && before <= after, "node {i} before its operand {}", e.0);
            }
        }
        trig_level(nodes, &level)
    }

    #[test]
    fn values_bound_as_late_as_their_users_allow() {
        let (g, product) = record(|| {
            let (x, y) = (Expr::input(0, 0), Expr::input(0, 1));
            let product = x * y; // read only by the last sum
            let (s, _) = (x + y).sin_cos();
            let (_, c) = x.sin_cos(); // read only by the last sum
            let mut chain = s;
            for k in 2..6 {
                chain = chain * Expr::constant(k as f64) + x;
            }
            let _ = chain + product + c;
            product
        });
        let (level, trig) = checked_levels(g.nodes(), &[]);
        let deepest = level.iter().copied().max().unwrap();
        assert_eq!(level[product.0 as usize], deepest - 2, "the product just before the sums that read it");
        assert_eq!(trig, 2, "the sines and cosines where the first is needed, after x + y");
    }

    #[test]
    fn early_outputs_as_soon_as_their_operands_are_computed() {
        let (g, (first, last)) = record(|| {
            let (x, y) = (Expr::input(0, 0), Expr::input(0, 1));
            let first = x * y; // an output ready at once
            let mut chain = x;
            for k in 2..6 {
                chain = chain * Expr::constant(k as f64) + y;
            }
            let (s, c) = chain.sin_cos();
            (first, s * c)
        });
        let (late, _) = checked_levels(g.nodes(), &[]);
        let (early, _) = checked_levels(g.nodes(), &[first, last]);
        let deepest = late.iter().copied().max().unwrap();
        assert_eq!(late[first.0 as usize], deepest, "an output without users at the end");
        assert_eq!(early[first.0 as usize], 1, "an early one right after its inputs");
        assert_eq!(early[last.0 as usize], deepest, "the deepest output stays last");
    }

    #[test]
    fn depth_first_each_output_in_turn() {
        let (g, (first, chain, last)) = record(|| {
            let (x, y) = (Expr::input(0, 0), Expr::input(0, 1));
            let first = x * y + x; // an output ready at once (a fused product)
            let mut chain = x;
            for k in 2..6 {
                chain = chain * Expr::constant(k as f64) + y;
            }
            let (s, c) = chain.sin_cos();
            (first, chain, s * c)
        });
        let (level, trig) = checked_depth_first(g.nodes(), &[first, last]);
        assert_eq!(level[first.0 as usize], 1, "the first output right after its inputs");
        assert_eq!(trig, level[chain.0 as usize] + 1, "the sines and cosines right after their angle");
        assert_eq!(level[last.0 as usize], trig + 1);
        let (reversed, _) = checked_depth_first(g.nodes(), &[last, first]);
        assert_eq!(reversed[first.0 as usize], reversed[last.0 as usize], "after the other, in its level");
    }

    #[test]
    fn one_level_for_the_sines_and_cosines_of_a_deep_angle() {
        let (g, ()) = record(|| {
            let (x, y) = (Expr::input(0, 0), Expr::input(0, 1));
            let (s, _) = x.sin_cos(); // needed at once
            let mut angle = y;
            for k in 2..6 {
                angle = angle * Expr::constant(k as f64) + x; // computed late
            }
            let (_, c) = angle.sin_cos();
            let _ = (s * y + c) * x;
        });
        let (_, trig) = checked_levels(g.nodes(), &[]);
        assert!(trig > 8, "after the angle's eight operations");
        let output = Expr(g.nodes().len() as u32 - 1);
        let (level, trig) = checked_depth_first(g.nodes(), &[output]);
        assert!(trig > 4 && level[output.0 as usize] > trig, "depth first too: after the angle's four sums");
    }

    #[test]
    fn no_depth_first_order_where_an_angle_reads_a_sine() {
        let (g, out) = record(|| {
            let (s, _) = Expr::input(0, 0).sin_cos();
            let (s2, _) = s.sin_cos();
            s2
        });
        let fused = fused_products(g.nodes(), &[out]);
        assert!(depth_first_levels(g.nodes(), &[out], &fused).is_none());
    }
}
