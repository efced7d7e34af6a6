//! From a parsed call to the model and the generation spec: resolves paths,
//! loads with the runtime's loaders (the engine's own model types), and turns
//! every problem into a compile error at the offending token.

use crate::call::{At, Call, Source};
use articulate_codegen::{Kind, Scalar, Spec};
use articulate_model::model::dh::{self, Convention, DhJoint, DhTable};
use articulate_model::model::poe;
use articulate_model::model::urdf::UrdfOptions;
use articulate_model::model::{Error, Model, Problem, SNAP_TOLERANCE};
use nalgebra::Vector3;
use proc_macro2::Span;
use quote::quote;
use std::ffi::OsString;
use std::path::PathBuf;
use syn::LitStr;

/// `path` relative to the calling crate's `CARGO_MANIFEST_DIR`.
fn resolve(path: &LitStr) -> PathBuf {
    let p = PathBuf::from(path.value());
    match base_dir() {
        Some(dir) if p.is_relative() => PathBuf::from(dir).join(p),
        _ => p,
    }
}

/// The calling crate's `CARGO_MANIFEST_DIR`; or, for the crate cargo was asked
/// to build (its primary package, not a dependency), `ARTICULATE_MANIFEST_DIR`
/// when that is set: the compile-fail tests set it, as trybuild builds each
/// case in a crate of its own under `target/`, away from the test data.
fn base_dir() -> Option<OsString> {
    let primary = std::env::var_os("CARGO_PRIMARY_PACKAGE").is_some();
    std::env::var_os("ARTICULATE_MANIFEST_DIR").filter(|_| primary).or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"))
}

fn error(span: Span, message: impl std::fmt::Display) -> syn::Error {
    syn::Error::new(span, message)
}

/// Rejects `option` (given at `span`) for this kind of description.
fn reject(span: Option<Span>, message: &str) -> syn::Result<()> {
    match span {
        Some(s) => Err(error(s, message)),
        None => Ok(()),
    }
}

fn span_of<T>(o: &Option<At<T>>) -> Option<Span> {
    o.as_ref().map(|a| a.span)
}

/// A loader's error as a compile error at `span`, naming the file as written
/// (`path`), and, when it cannot be read, where it was looked for; `urdf`: the
/// URDF loader read it, else the DH one.
fn file_error(e: Error, path: &LitStr, span: Span, urdf: bool) -> syn::Error {
    let written = path.value();
    match (&e.problem, &e.file) {
        (Problem::Io { path: resolved, message }, _) => error(
            span,
            format!("cannot read `{written}`: {message}; looked at `{resolved}` (paths are relative to the calling crate's CARGO_MANIFEST_DIR)"),
        ),
        (problem @ Problem::Parse(_), Some(_)) => error(span, format!("{written}{}: {problem}", kind_hint(&written, urdf))),
        (problem, Some(_)) => error(span, format!("{written}: {problem}")),
        (_, None) => error(span, e),
    }
}

/// A hint when a file that does not parse has the other loader's extension.
fn kind_hint(written: &str, urdf: bool) -> &'static str {
    if urdf && written.ends_with(".toml") {
        " (a `.toml` file: for a DH table, write `dh = \"...\"`)"
    } else if !urdf && written.ends_with(".urdf") {
        " (a `.urdf` file: write `urdf = \"...\"`)"
    } else {
        ""
    }
}

/// Where a URDF problem was written: the `root`, `tip` or `lock` entry it is
/// about, else the file path.
fn urdf_span(call: &Call, path: &LitStr, problem: &Problem) -> Span {
    let root = call.root.as_ref().map(LitStr::span);
    let tip = call.tip.as_ref().map(LitStr::span);
    let lock = |joint: &str| Some(call.lock.as_ref()?.value.iter().find(|l| l.value.0 == joint)?.span);
    match problem {
        Problem::UnknownLink { role, .. } if role == "root" => root,
        Problem::UnknownLink { role, .. } if role == "tip" => tip,
        Problem::TipNotBelowRoot { .. } => tip,
        Problem::UnknownJoint { name, .. } => lock(name),
        Problem::NoDof => span_of(&call.lock).or(tip).or(root),
        _ => None,
    }
    .unwrap_or_else(|| path.span())
}

fn urdf(call: &Call, path: &LitStr, spec: &mut Spec) -> syn::Result<Model> {
    reject(span_of(&call.tool), "`tool` applies to inline DH tables only: in a URDF, name a link as `tip`")?;
    let floating = floating(call)?;
    let options = UrdfOptions {
        root: call.root.as_ref().map(LitStr::value),
        tip: call.tip.as_ref().map(LitStr::value),
        lock: call.lock.as_ref().map(|l| l.value.iter().map(|a| a.value.clone()).collect()).unwrap_or_default(),
        snap: snap(call),
        floating,
    };
    let file = resolve(path);
    let model = Model::from_urdf_file(&file, &options).map_err(|e| {
        let span = urdf_span(call, path, &e.problem);
        file_error(e, path, span, true)
    })?;
    if floating {
        let frames = call.frames.as_ref().map_or(&[][..], |f| &f.value[..]);
        for f in frames {
            if model.frame_id(&f.value()).is_none() {
                return Err(error(f.span(), unknown_frame(&model, &path.value(), &f.value())));
            }
        }
        spec.floating = Some(frames.iter().map(LitStr::value).collect());
    }
    spec.tracked.push(file);
    Ok(model)
}

/// Whether the call asks for a floating base; an error for the options a
/// floating-base robot does not take (and for `frames` without it).
fn floating(call: &Call) -> syn::Result<bool> {
    let floating = call.floating.as_ref().is_some_and(|f| f.value);
    if !floating {
        let message = "`frames` names the contact frames of a floating-base robot: add `floating = true`";
        return reject(span_of(&call.frames), message).map(|_| false);
    }
    reject(
        call.tip.as_ref().map(LitStr::span),
        "a floating-base robot has no tip: name its contact frames in `frames = [..]`",
    )?;
    let generated = "a floating-base robot! generates the FloatingRobot trait's functions";
    reject(span_of(&call.functions), &format!("`functions` applies to fixed-base robots: {generated}"))?;
    reject(call.lanes, &articulate_codegen::Error::LanesNeedFixedBase.to_string())?;
    Ok(true)
}

/// A contact frame that the URDF does not have, with the names it has.
fn unknown_frame(model: &Model, file: &str, name: &str) -> String {
    let mut names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
    names.sort_by_key(|n| edit_distance(n, name));
    let nearest: Vec<String> = names.iter().take(5).map(|n| format!("`{n}`")).collect();
    format!("{file}: no frame `{name}` (a link or joint name); the nearest: {}", nearest.join(", "))
}

/// How many single-character edits turn `a` into `b` (Levenshtein).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != *cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The model of an inline table; a problem of one row is reported at that row.
fn dh_inline(call: &Call, convention: Convention, rows: &[At<DhJoint>], span: Span) -> syn::Result<Model> {
    let mut table = DhTable::standard(&call.name.to_string()).snap(snap(call));
    table.convention = convention;
    table.joints = rows.iter().map(|r| r.value.clone()).collect();
    if let Some(t) = &call.tool {
        table = table.tool(&t.value.name, t.value.xyz, t.value.rpy);
    }
    table.gravity = call.gravity.as_ref().map_or([0.0, 0.0, -9.81], |g| g.value);
    table.build().map_err(|e| match failing_row(&table) {
        Some(k) if e.to_string().contains("DH row") => error(rows[k].span, e),
        Some(k) => error(rows[k].span, format!("DH row {}: {e}", k + 1)),
        None => error(span_of(&call.tool).unwrap_or(span), format!("invalid DH table: {e}")),
    })
}

/// The first row that the table up to it, without the tool, fails to build at.
fn failing_row(table: &DhTable) -> Option<usize> {
    (1..=table.joints.len())
        .position(|k| DhTable { joints: table.joints[..k].to_vec(), tool: None, ..table.clone() }.build().is_err())
}

/// The model and the generation spec of a call.
pub fn model(call: &Call) -> syn::Result<(Model, Spec)> {
    let Some(source) = &call.source else {
        return Err(error(
            call.name.span(),
            "robot! needs a description: `urdf = \"file.urdf\"`, `dh = \"file.toml\"`, `dh = standard [ ... ]` or `poe = \"file.toml\"`",
        ));
    };
    let mut spec = Spec::new(&call.name.to_string());
    let mut model = match &source.value {
        Source::Urdf(path) => urdf(call, path, &mut spec)?,
        Source::DhFile(path) => dh_file(call, path, &mut spec)?,
        Source::PoeFile(path) => poe_file(call, path, &mut spec)?,
        Source::DhInline { convention, rows, span } => {
            urdf_only(call)?;
            dh_inline(call, *convention, rows, *span)?
        }
    };
    if let (Some(g), Source::Urdf(_)) = (&call.gravity, &source.value) {
        model.gravity = Vector3::from(g.value);
    }
    options(call, &mut spec)?;
    representable(&model, spec.scalar, |j| description_span(call, source, j))?;
    Ok((model, spec))
}

/// Where joint `j` of the model was described: its row in an inline table,
/// else the file path; without a joint, where gravity was given.
fn description_span(call: &Call, source: &At<Source>, j: Option<usize>) -> Span {
    match (&source.value, j) {
        (_, None) if call.gravity.is_some() => span_of(&call.gravity).unwrap_or(source.span),
        (Source::Urdf(path) | Source::DhFile(path) | Source::PoeFile(path), _) => path.span(),
        (Source::DhInline { rows, span, .. }, j) => j.and_then(|j| rows.get(j)).map_or(*span, |r| r.span),
    }
}

/// Checks that the model's constants fit the generated code's scalar: large
/// inputs, finite themselves, can overflow once combined (`m c` in the
/// inertia), and f32 holds less than f64.
fn representable(model: &Model, scalar: Scalar, span: impl Fn(Option<usize>) -> Span) -> syn::Result<()> {
    let (max, name) = match scalar {
        Scalar::F32 => (f64::from(f32::MAX), "f32"),
        Scalar::F64 => (f64::MAX, "f64"),
    };
    let fits = |x: &f64| x.abs() <= max;
    for (k, j) in model.joints.iter().enumerate() {
        let (i, p) = (&j.inertia, &j.placement);
        let limits = j.limits.iter().flat_map(|l| [l.lower, l.upper]).filter(|x| x.is_finite());
        let inertia = std::iter::once(i.mass).chain(i.first_moment.iter().copied()).chain(i.rot.iter().copied());
        let placement = p.rot.iter().chain(p.trans.iter()).copied();
        if !inertia.chain(placement).chain(limits).all(|x| fits(&x)) {
            let message = format!(
                "joint `{}`: its placement, limits or link inertia overflow {name} (numbers too large)",
                j.name
            );
            return Err(error(span(Some(k)), message));
        }
    }
    for f in &model.frames {
        let p = &f.placement;
        if !p.rot.iter().chain(p.trans.iter()).all(fits) {
            return Err(error(span(f.joint), format!("frame `{}`: its placement overflows {name}", f.name)));
        }
    }
    if !model.gravity.iter().all(fits) {
        return Err(error(span(None), format!("gravity overflows {name}")));
    }
    Ok(())
}

/// Rejects `root`, `tip`, `lock`, `floating` and `frames`, which only a URDF has.
fn urdf_only(call: &Call) -> syn::Result<()> {
    for (span, key) in [
        (call.root.as_ref().map(LitStr::span), "root"),
        (call.tip.as_ref().map(LitStr::span), "tip"),
        (span_of(&call.lock), "lock"),
        (span_of(&call.floating), "floating"),
        (span_of(&call.frames), "frames"),
    ] {
        reject(span, &format!("`{key}` applies to URDF descriptions only"))?;
    }
    Ok(())
}

fn dh_file(call: &Call, path: &LitStr, spec: &mut Spec) -> syn::Result<Model> {
    urdf_only(call)?;
    reject(span_of(&call.gravity), "the DH file sets `gravity`: change it there")?;
    reject(span_of(&call.tool), "the DH file sets `tool`: change it there")?;
    let file = resolve(path);
    let model = dh::read_file(&file)
        .and_then(|table| table.snap(snap(call)).build().map_err(|e| Error::from(e).in_file(&file)))
        .map_err(|e| file_error(e, path, path.span(), false))?;
    spec.tracked.push(file);
    Ok(model)
}

fn poe_file(call: &Call, path: &LitStr, spec: &mut Spec) -> syn::Result<Model> {
    urdf_only(call)?;
    reject(span_of(&call.gravity), "the PoE file sets `gravity`: change it there")?;
    reject(span_of(&call.tool), "the PoE file sets its tip (`M`): change it there")?;
    let file = resolve(path);
    let model = poe::read_file(&file)
        .and_then(|table| table.snap(snap(call)).build().map_err(|e| Error::from(e).in_file(&file)))
        .map_err(|e| file_error(e, path, path.span(), false))?;
    spec.tracked.push(file);
    Ok(model)
}

/// The angle-snapping tolerance the description is read with (checked when parsed).
fn snap(call: &Call) -> f64 {
    call.snap.as_ref().map_or(SNAP_TOLERANCE, |s| s.value)
}

/// The options of the generated code: `scalar`, `functions`, `derivatives`, `runtime`, `lanes`.
fn options(call: &Call, spec: &mut Spec) -> syn::Result<()> {
    if let Some(s) = &call.scalar {
        spec.scalar = s.value;
    }
    if let Some(span) = call.lanes {
        if spec.scalar != Scalar::F64 {
            return Err(error(span, articulate_codegen::Error::LanesNeedF64));
        }
        spec.lanes = true;
    }
    if let Some(f) = &call.functions {
        if f.value.is_empty() {
            return Err(error(f.span, "`functions` is empty: name at least one, or leave the option out for all"));
        }
        spec.functions = f.value.clone();
    }
    if call.derivatives.as_ref().is_some_and(|d| d.value) {
        for k in Kind::DERIVATIVES {
            if !spec.functions.contains(&k) {
                spec.functions.push(k);
            }
        }
    }
    if let Some(p) = &call.runtime {
        spec.krate = quote!(#p);
    }
    Ok(())
}
