//! Parsing the `robot!` call into a [`Call`]: the syntax only; what it means
//! is checked in `load`.

use articulate_codegen::{Kind, Scalar};
use articulate_runtime::model::dh::{Convention, DhJoint};
use articulate_runtime::model::JointKind;
use nalgebra::Matrix3;
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{braced, bracketed, Ident, LitStr, Token};

/// Where the description comes from.
pub enum Source {
    Urdf(LitStr),
    DhFile(LitStr),
    DhInline { convention: Convention, rows: Vec<DhJoint>, span: Span },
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

/// The parsed call.
pub struct Call {
    pub name: Ident,
    pub source: Option<At<Source>>,
    pub root: Option<LitStr>,
    pub tip: Option<LitStr>,
    pub lock: Option<At<Vec<(String, f64)>>>,
    pub gravity: Option<At<[f64; 3]>>,
    pub tool: Option<At<Tool>>,
    pub scalar: Option<At<Scalar>>,
    pub functions: Option<At<Vec<Kind>>>,
    pub snap: Option<At<f64>>,
    pub runtime: Option<syn::Path>,
}

const OPTIONS: &str = "urdf, dh, root, tip, lock, gravity, tool, scalar, functions, snap, runtime";

fn error<T>(span: Span, message: impl std::fmt::Display) -> syn::Result<T> {
    Err(syn::Error::new(span, message))
}

/// A number literal, optionally negated: `1`, `-0.5`, `1.5707963267948966`.
fn number(input: ParseStream) -> syn::Result<f64> {
    let negative = input.parse::<Option<Token![-]>>()?.is_some();
    let lookahead = input.lookahead1();
    let (x, span) = if lookahead.peek(syn::LitFloat) {
        let l: syn::LitFloat = input.parse()?;
        (l.base10_parse::<f64>()?, l.span())
    } else if lookahead.peek(syn::LitInt) {
        let l: syn::LitInt = input.parse()?;
        (l.base10_parse::<f64>()?, l.span())
    } else {
        return Err(lookahead.error());
    };
    if !x.is_finite() {
        return error(span, format!("{x} is not a finite number"));
    }
    Ok(if negative { -x } else { x })
}

/// `[x, y, ...]` of exactly `N` numbers.
fn numbers<const N: usize>(input: ParseStream) -> syn::Result<[f64; N]> {
    let v = number_list(input)?;
    let span = v.span;
    v.value.try_into().or_else(|v: Vec<f64>| error(span, format!("expected {N} numbers, found {}", v.len())))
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
fn dh_row(input: ParseStream, index: usize) -> syn::Result<DhJoint> {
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
            "qlim" => row.qlim = Some(numbers::<2>(v)?),
            "mass" => row.mass = number(v)?,
            "com" => row.com = numbers::<3>(v)?,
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
    Ok(row)
}

fn dh_inline(input: ParseStream) -> syn::Result<Source> {
    let convention: Ident = input.parse()?;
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
    Ok(Source::DhInline { convention, rows, span: b.span.join() })
}

fn lock(input: ParseStream) -> syn::Result<Vec<(String, f64)>> {
    let content;
    braced!(content in input);
    let mut locks = vec![];
    while !content.is_empty() {
        let name = if content.peek(LitStr) {
            content.parse::<LitStr>()?.value()
        } else {
            Ident::parse_any_key(&content)?.to_string()
        };
        content.parse::<Token![:]>()?;
        locks.push((name, number(&content)?));
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(locks)
}

fn tool(input: ParseStream) -> syn::Result<Tool> {
    let (mut name, mut xyz, mut rpy) = (None, None, None);
    let span = fields(input, |key, v| {
        match key.to_string().as_str() {
            "name" => name = Some(v.parse::<LitStr>()?.value()),
            "xyz" => xyz = Some(numbers::<3>(v)?),
            "rpy" => rpy = Some(numbers::<3>(v)?),
            _ => return error(key.span(), format!("unknown key `{key}` in tool: expected name, xyz, rpy")),
        }
        Ok(())
    })?;
    Ok(Tool {
        name: name.unwrap_or_else(|| "tool".into()),
        xyz: xyz.ok_or_else(|| syn::Error::new(span, "tool misses `xyz`"))?,
        rpy: rpy.ok_or_else(|| syn::Error::new(span, "tool misses `rpy`"))?,
    })
}

fn functions(input: ParseStream) -> syn::Result<Vec<Kind>> {
    let content;
    bracketed!(content in input);
    let names = Punctuated::<Ident, Token![,]>::parse_terminated(&content)?;
    names
        .iter()
        .map(|n| {
            Kind::from_name(&n.to_string()).ok_or_else(|| {
                let all: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
                syn::Error::new(n.span(), format!("unknown function `{n}`: expected one of {}", all.join(", ")))
            })
        })
        .collect()
}

fn set<T>(slot: &mut Option<T>, value: T, key: &Ident) -> syn::Result<()> {
    if slot.is_some() {
        return error(key.span(), format!("option `{key}` given twice"));
    }
    *slot = Some(value);
    Ok(())
}

impl Parse for Call {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let name: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "robot! starts with the name of the type to generate, e.g. `robot!(Panda, urdf = \"panda.urdf\")`",
            )
        })?;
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
            snap: None,
            runtime: None,
        };
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key = Ident::parse_any_key(input)?;
            input.parse::<Token![=]>()?;
            let span = input.span();
            match key.to_string().as_str() {
                "urdf" => set(&mut call.source, At { value: Source::Urdf(input.parse()?), span }, &key)?,
                "dh" if input.peek(LitStr) => {
                    set(&mut call.source, At { value: Source::DhFile(input.parse()?), span }, &key)?
                }
                "dh" => set(&mut call.source, At { value: dh_inline(input)?, span }, &key)?,
                "root" => set(&mut call.root, input.parse()?, &key)?,
                "tip" => set(&mut call.tip, input.parse()?, &key)?,
                "lock" => set(&mut call.lock, At { value: lock(input)?, span }, &key)?,
                "gravity" => set(&mut call.gravity, At { value: numbers::<3>(input)?, span }, &key)?,
                "tool" => set(&mut call.tool, At { value: tool(input)?, span }, &key)?,
                "scalar" => {
                    let s: Ident = input.parse()?;
                    let scalar = match s.to_string().as_str() {
                        "f32" => Scalar::F32,
                        "f64" => Scalar::F64,
                        _ => return error(s.span(), format!("unknown scalar `{s}`: expected `f32` or `f64`")),
                    };
                    set(&mut call.scalar, At { value: scalar, span }, &key)?
                }
                "functions" => set(&mut call.functions, At { value: functions(input)?, span }, &key)?,
                "snap" => {
                    let x = number(input)?;
                    if x < 0.0 {
                        return error(span, format!("snap is a tolerance: {x} must be ≥ 0"));
                    }
                    set(&mut call.snap, At { value: x, span }, &key)?
                }
                "runtime" => set(&mut call.runtime, input.parse()?, &key)?,
                _ => return error(key.span(), format!("unknown option `{key}`: expected one of {OPTIONS}")),
            }
        }
        Ok(call)
    }
}
