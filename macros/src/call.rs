//! Parsing the `robot!` call into a [`Call`]: the syntax only; what it means
//! is checked in `load`.

use articulate_codegen::{Kind, Scalar};
use articulate_model::model::dh::{Convention, DhJoint};
use articulate_model::model::JointKind;
use articulate_model::model::Snapping;
use nalgebra::Matrix3;
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{braced, bracketed, Ident, LitStr, Token};

/// Where the description comes from.
pub enum Source {
    Urdf(LitStr),
    DhFile(LitStr),
    /// A product-of-exponentials table in TOML.
    PoeFile(LitStr),
    /// The rows, each with its `{ ... }`, and the whole `[ ... ]`.
    DhInline {
        convention: Convention,
        rows: Vec<At<DhJoint>>,
        span: Span,
    },
}

/// A tool frame for an inline DH table.
pub struct Tool {
    pub name: String,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// An option's value and where it was written.
pub struct At<T> {
    pub value: T,
    pub span: Span,
}

/// Joints locked at a value, each where its name was written.
pub type Locks = Vec<At<(String, f64)>>;

/// The parsed call.
pub struct Call {
    pub name: Ident,
    pub source: Option<At<Source>>,
    pub root: Option<LitStr>,
    pub tip: Option<LitStr>,
    /// The locked joints, each at its name, and the whole `{ ... }`.
    pub lock: Option<At<Locks>>,
    pub gravity: Option<At<[f64; 3]>>,
    pub tool: Option<At<Tool>>,
    pub scalar: Option<At<Scalar>>,
    pub functions: Option<At<Vec<Kind>>>,
    /// `derivatives = true`: the derivatives of the dynamics too.
    pub derivatives: Option<At<bool>>,
    pub snap: Option<At<f64>>,
    pub runtime: Option<syn::Path>,
    /// `lanes = 4`: the lane-parallel functions too.
    pub lanes: Option<Span>,
    /// `floating = true`: a free-flying base.
    pub floating: Option<At<bool>>,
    /// `frames = ["LF_FOOT", ...]`: the contact frames of a floating-base robot.
    pub frames: Option<At<Vec<LitStr>>>,
}

const OPTIONS: &str = "urdf, dh, poe, root, tip, lock, gravity, tool, scalar, functions, derivatives, snap, runtime, \
                       lanes, floating, frames";

const STARTS_WITH_NAME: &str =
    "robot! starts with the name of the type to generate, then the options: `robot!(Panda, urdf = \"panda.urdf\")`";

fn error<T>(span: Span, message: impl std::fmt::Display) -> syn::Result<T> {
    Err(syn::Error::new(span, message))
}

/// A number literal, optionally negated: `1`, `-0.5`, `1.5707963267948966`.
fn number(input: ParseStream) -> syn::Result<f64> {
    let negative = input.parse::<Option<Token![-]>>()?.is_some();
    let lookahead = input.lookahead1();
    let (x, literal) = if lookahead.peek(syn::LitFloat) {
        let l: syn::LitFloat = input.parse()?;
        (l.base10_parse::<f64>()?, l.token())
    } else if lookahead.peek(syn::LitInt) {
        let l: syn::LitInt = input.parse()?;
        (l.base10_parse::<f64>()?, l.token())
    } else {
        return Err(lookahead.error());
    };
    if !x.is_finite() {
        return error(literal.span(), format!("`{literal}` is too large: it is not a finite f64"));
    }
    Ok(if negative { -x } else { x })
}

/// `[x, y, ...]` of exactly `N` numbers.
fn numbers<const N: usize>(input: ParseStream) -> syn::Result<At<[f64; N]>> {
    let v = number_list(input)?;
    let span = v.span;
    match v.value.try_into() {
        Ok(value) => Ok(At { value, span }),
        Err(v) => error(span, format!("expected {N} numbers, found {}", v.len())),
    }
}

fn number_list(input: ParseStream) -> syn::Result<At<Vec<f64>>> {
    let content;
    let b = bracketed!(content in input);
    let list = Punctuated::<NumberLit, Token![,]>::parse_terminated(&content)?;
    Ok(At { value: list.into_iter().map(|n| n.0).collect(), span: b.span.join() })
}

struct NumberLit(f64);

impl Parse for NumberLit {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        number(input).map(NumberLit)
    }
}

/// `{ key: value, ... }`, each value parsed by `field`.
fn fields(input: ParseStream, mut field: impl FnMut(&Ident, ParseStream) -> syn::Result<()>) -> syn::Result<Span> {
    let content;
    let b = braced!(content in input);
    let mut seen: Vec<String> = vec![];
    while !content.is_empty() {
        let key = Ident::parse_any_key(&content)?;
        if seen.contains(&key.to_string()) {
            return error(key.span(), format!("`{key}` given twice"));
        }
        seen.push(key.to_string());
        content.parse::<Token![:]>()?;
        field(&key, &content)?;
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(b.span.join())
}

trait AnyKey {
    fn parse_any_key(input: ParseStream) -> syn::Result<Ident>;
}

impl AnyKey for Ident {
    /// A key, which may be a keyword (`type`).
    fn parse_any_key(input: ParseStream) -> syn::Result<Ident> {
        use syn::ext::IdentExt;
        Ident::parse_any(input)
    }
}

/// One row of an inline DH table.
fn dh_row(input: ParseStream, index: usize) -> syn::Result<At<DhJoint>> {
    let mut row = DhJoint::revolute(0.0, 0.0, 0.0);
    let mut given = (false, false, false);
    let span = fields(input, |key, v| {
        match key.to_string().as_str() {
            "name" => row.name = Some(v.parse::<LitStr>()?.value()),
            "type" => {
                let t: Ident = v.parse()?;
                row.kind = match t.to_string().as_str() {
                    "revolute" => JointKind::Revolute,
                    "prismatic" => JointKind::Prismatic,
                    _ => return error(t.span(), format!("unknown joint type `{t}`: expected `revolute` or `prismatic`")),
                }
            }
            "a" => (row.a, given.0) = (number(v)?, true),
            "alpha" => (row.alpha, given.1) = (number(v)?, true),
            "d" => (row.d, given.2) = (number(v)?, true),
            "theta_offset" => row.theta_offset = number(v)?,
            "qlim" => row.qlim = Some(numbers::<2>(v)?.value),
            "mass" => row.mass = number(v)?,
            "com" => row.com = numbers::<3>(v)?.value,
            "inertia" => {
                let list = number_list(v)?;
                row.inertia = match list.value[..] {
                    [xx, yy, zz] => Matrix3::from_diagonal(&[xx, yy, zz].into()),
                    [xx, yy, zz, xy, xz, yz] => Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
                    _ => {
                        return error(
                            list.span,
                            format!("inertia takes [ixx, iyy, izz] or [ixx, iyy, izz, ixy, ixz, iyz], not {} numbers", list.value.len()),
                        )
                    }
                }
            }
            _ => {
                return error(
                    key.span(),
                    format!("unknown key `{key}` in DH row {index}: expected name, type, a, alpha, d, theta_offset, qlim, mass, com, inertia"),
                )
            }
        }
        Ok(())
    })?;
    let missing: Vec<&str> =
        [("a", given.0), ("alpha", given.1), ("d", given.2)].into_iter().filter(|(_, g)| !g).map(|(k, _)| k).collect();
    if !missing.is_empty() {
        return error(span, format!("DH row {index} misses `{}`", missing.join("`, `")));
    }
    Ok(At { value: row, span })
}

fn dh_inline(input: ParseStream) -> syn::Result<Source> {
    let convention: Ident = input.parse().map_err(|e| {
        syn::Error::new(e.span(), "`dh` takes a file path, `dh = \"file.toml\"`, or a table, `dh = standard [ ... ]`")
    })?;
    let convention = match convention.to_string().as_str() {
        "standard" => Convention::Standard,
        "modified" => Convention::Modified,
        _ => {
            return error(
                convention.span(),
                format!("unknown DH convention `{convention}`: expected `standard` or `modified` (or a file path)"),
            )
        }
    };
    let content;
    let b = bracketed!(content in input);
    let mut rows = vec![];
    while !content.is_empty() {
        rows.push(dh_row(&content, rows.len() + 1)?);
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    let span = b.span.join();
    if rows.is_empty() {
        return error(span, "the DH table has no rows: write one `{ a: .., alpha: .., d: .. }` per joint");
    }
    Ok(Source::DhInline { convention, rows, span })
}

/// `{ joint: q, "joint-name": q, ... }`, each joint once.
fn lock(input: ParseStream) -> syn::Result<At<Locks>> {
    let content;
    let b = braced!(content in input);
    let mut locks: Locks = vec![];
    while !content.is_empty() {
        let (name, span) = if content.peek(LitStr) {
            let l = content.parse::<LitStr>()?;
            (l.value(), l.span())
        } else {
            let i = Ident::parse_any_key(&content)?;
            (i.to_string(), i.span())
        };
        if locks.iter().any(|l| l.value.0 == name) {
            return error(span, format!("joint `{name}` locked twice"));
        }
        content.parse::<Token![:]>()?;
        locks.push(At { value: (name, number(&content)?), span });
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(At { value: locks, span: b.span.join() })
}

fn tool(input: ParseStream) -> syn::Result<At<Tool>> {
    let (mut name, mut xyz, mut rpy) = (None, None, None);
    let span = fields(input, |key, v| {
        match key.to_string().as_str() {
            "name" => name = Some(v.parse::<LitStr>()?.value()),
            "xyz" => xyz = Some(numbers::<3>(v)?.value),
            "rpy" => rpy = Some(numbers::<3>(v)?.value),
            _ => return error(key.span(), format!("unknown key `{key}` in tool: expected name, xyz, rpy")),
        }
        Ok(())
    })?;
    let value = Tool {
        name: name.unwrap_or_else(|| "tool".into()),
        xyz: xyz.ok_or_else(|| syn::Error::new(span, "tool misses `xyz`"))?,
        rpy: rpy.ok_or_else(|| syn::Error::new(span, "tool misses `rpy`"))?,
    };
    Ok(At { value, span })
}

/// `[fk, jacobian, ...]`, each function once.
fn functions(input: ParseStream) -> syn::Result<At<Vec<Kind>>> {
    let content;
    let b = bracketed!(content in input);
    let mut kinds = vec![];
    for n in Punctuated::<Ident, Token![,]>::parse_terminated(&content)? {
        let kind = function(&n)?;
        if kinds.contains(&kind) {
            return error(n.span(), format!("function `{n}` listed twice"));
        }
        kinds.push(kind);
    }
    Ok(At { value: kinds, span: b.span.join() })
}

fn function(name: &Ident) -> syn::Result<Kind> {
    Kind::from_name(&name.to_string()).ok_or_else(|| {
        let all: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
        syn::Error::new(name.span(), format!("unknown function `{name}`: expected one of {}", all.join(", ")))
    })
}

/// `["name", ...]`, each name once.
fn frame_names(input: ParseStream) -> syn::Result<At<Vec<LitStr>>> {
    let content;
    let b = bracketed!(content in input);
    let mut names: Vec<LitStr> = vec![];
    for n in Punctuated::<LitStr, Token![,]>::parse_terminated(&content).map_err(|e| {
        syn::Error::new(e.span(), "`frames` takes a list of frame names: `frames = [\"LF_FOOT\", \"RF_FOOT\"]`")
    })? {
        if names.iter().any(|m| m.value() == n.value()) {
            return error(n.span(), format!("frame `{}` listed twice", n.value()));
        }
        names.push(n);
    }
    Ok(At { value: names, span: b.span.join() })
}

/// `true` or `false`, for option `key`.
fn boolean(input: ParseStream, key: &Ident) -> syn::Result<bool> {
    let b: syn::LitBool = input
        .parse()
        .map_err(|e| syn::Error::new(e.span(), format!("`{key}` takes `true` or `false`: `{key} = true`")))?;
    Ok(b.value)
}

/// The string literal value of option `key`.
fn string(input: ParseStream, key: &Ident) -> syn::Result<LitStr> {
    input.parse().map_err(|e| syn::Error::new(e.span(), format!("`{key}` takes a string literal: `{key} = \"...\"`")))
}

fn set<T>(slot: &mut Option<T>, value: T, key: &Ident) -> syn::Result<()> {
    if slot.is_some() {
        return error(key.span(), format!("option `{key}` given twice"));
    }
    *slot = Some(value);
    Ok(())
}

/// Sets the description: `urdf`, `dh` or `poe`, once.
fn set_source(slot: &mut Option<At<Source>>, value: At<Source>, key: &Ident) -> syn::Result<()> {
    let first = match slot.as_ref().map(|s| &s.value) {
        Some(Source::Urdf(_)) => "urdf",
        Some(Source::PoeFile(_)) => "poe",
        Some(_) => "dh",
        None => return set(slot, value, key),
    };
    if key != first {
        return error(key.span(), format!("`{first}` and `{key}` both given: a robot! has one description, keep one"));
    }
    set(slot, value, key)
}

impl Parse for Call {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let name: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), STARTS_WITH_NAME))?;
        if input.peek(Token![=]) {
            return error(name.span(), STARTS_WITH_NAME);
        }
        let mut call = Call {
            name,
            source: None,
            root: None,
            tip: None,
            lock: None,
            gravity: None,
            tool: None,
            scalar: None,
            functions: None,
            derivatives: None,
            snap: None,
            runtime: None,
            lanes: None,
            floating: None,
            frames: None,
        };
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key = Ident::parse_any_key(input).map_err(|e| {
                syn::Error::new(e.span(), format!("expected an option `key = value`: one of {OPTIONS}"))
            })?;
            input.parse::<Token![=]>()?;
            let span = input.span();
            match key.to_string().as_str() {
                "urdf" => set_source(&mut call.source, At { value: Source::Urdf(string(input, &key)?), span }, &key)?,
                "dh" if input.peek(LitStr) => {
                    set_source(&mut call.source, At { value: Source::DhFile(input.parse()?), span }, &key)?
                }
                "dh" => set_source(&mut call.source, At { value: dh_inline(input)?, span }, &key)?,
                "poe" => set_source(&mut call.source, At { value: Source::PoeFile(string(input, &key)?), span }, &key)?,
                "root" => set(&mut call.root, string(input, &key)?, &key)?,
                "tip" => set(&mut call.tip, string(input, &key)?, &key)?,
                "lock" => set(&mut call.lock, lock(input)?, &key)?,
                "gravity" => set(&mut call.gravity, numbers::<3>(input)?, &key)?,
                "tool" => set(&mut call.tool, tool(input)?, &key)?,
                "scalar" => {
                    let s: Ident = input.parse()?;
                    let scalar = match s.to_string().as_str() {
                        "f32" => Scalar::F32,
                        "f64" => Scalar::F64,
                        _ => return error(s.span(), format!("unknown scalar `{s}`: expected `f32` or `f64`")),
                    };
                    set(&mut call.scalar, At { value: scalar, span }, &key)?
                }
                "functions" => set(&mut call.functions, functions(input)?, &key)?,
                "derivatives" => set(&mut call.derivatives, At { value: boolean(input, &key)?, span }, &key)?,
                "floating" => set(&mut call.floating, At { value: boolean(input, &key)?, span }, &key)?,
                "frames" => set(&mut call.frames, frame_names(input)?, &key)?,
                "snap" => {
                    let x = number(input)?;
                    if let Err(e) = Snapping::new(x) {
                        return error(span, e);
                    }
                    set(&mut call.snap, At { value: x, span }, &key)?
                }
                "runtime" => set(&mut call.runtime, input.parse()?, &key)?,
                "lanes" => {
                    let l: syn::LitInt = input.parse()?;
                    if l.base10_digits() != "4" {
                        return error(l.span(), "`lanes` takes 4: four f64 states per call, in the lanes of f64x4");
                    }
                    set(&mut call.lanes, span, &key)?
                }
                _ => return error(key.span(), format!("unknown option `{key}`: expected one of {OPTIONS}")),
            }
        }
        Ok(call)
    }
}
