//! From a parsed call to the model and the generation spec: resolves paths,
//! loads with the runtime's loaders (the engine's own model types), and turns
//! every problem into a compile error at the offending token.

use crate::call::{At, Call, Source};
use articulate_codegen::Spec;
use articulate_runtime::model::dh::DhTable;
use articulate_runtime::model::urdf::UrdfOptions;
use articulate_runtime::model::Model;
use nalgebra::Vector3;
use proc_macro2::Span;
use quote::quote;
use std::path::PathBuf;
use syn::LitStr;

/// `path` relative to the calling crate's `CARGO_MANIFEST_DIR`.
fn resolve(path: &LitStr) -> PathBuf {
    let p = PathBuf::from(path.value());
    match std::env::var_os("CARGO_MANIFEST_DIR") {
        Some(dir) if p.is_relative() => PathBuf::from(dir).join(p),
        _ => p,
    }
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

pub fn model(call: &Call) -> syn::Result<(Model, Spec)> {
    let Some(source) = &call.source else {
        return Err(error(
            call.name.span(),
            "robot! needs a description: `urdf = \"file.urdf\"`, `dh = \"file.toml\"` or `dh = standard [ ... ]`",
        ));
    };
    let urdf_only = "applies to URDF descriptions only";
    let mut spec = Spec::new(&call.name.to_string());
    let mut model = match &source.value {
        Source::Urdf(path) => {
            reject(span_of(&call.tool), "`tool` applies to inline DH tables only: in a URDF, name a link as `tip`")?;
            let options = UrdfOptions {
                root: call.root.as_ref().map(LitStr::value),
                tip: call.tip.as_ref().map(LitStr::value),
                lock: call.lock.as_ref().map(|l| l.value.clone()).unwrap_or_default(),
            };
            let file = resolve(path);
            let model = Model::from_urdf_file(&file, &options).map_err(|e| error(path.span(), e))?;
            spec.tracked.push(file);
            model
        }
        Source::DhFile(path) => {
            for (span, key) in [
                (call.root.as_ref().map(LitStr::span), "root"),
                (call.tip.as_ref().map(LitStr::span), "tip"),
                (span_of(&call.lock), "lock"),
            ] {
                reject(span, &format!("`{key}` {urdf_only}"))?;
            }
            reject(span_of(&call.gravity), "the DH file sets `gravity`: change it there")?;
            reject(span_of(&call.tool), "the DH file sets `tool`: change it there")?;
            let file = resolve(path);
            let model = Model::from_dh_file(&file).map_err(|e| error(path.span(), e))?;
            spec.tracked.push(file);
            model
        }
        Source::DhInline { convention, rows, span } => {
            for (s, key) in [
                (call.root.as_ref().map(LitStr::span), "root"),
                (call.tip.as_ref().map(LitStr::span), "tip"),
                (span_of(&call.lock), "lock"),
            ] {
                reject(s, &format!("`{key}` {urdf_only}"))?;
            }
            let mut table = DhTable::standard(&call.name.to_string());
            table.convention = *convention;
            table.joints = rows.clone();
            if let Some(t) = &call.tool {
                table = table.tool(&t.value.name, t.value.xyz, t.value.rpy);
            }
            table.gravity = call.gravity.as_ref().map_or([0.0, 0.0, -9.81], |g| g.value);
            table.build().map_err(|e| error(*span, format!("invalid DH table: {e}")))?
        }
    };
    if let (Some(g), Source::Urdf(_)) = (&call.gravity, &source.value) {
        model.gravity = Vector3::from(g.value);
    }
    if let Some(s) = &call.scalar {
        spec.scalar = s.value;
    }
    if let Some(f) = &call.functions {
        if f.value.is_empty() {
            return Err(error(f.span, "`functions` is empty: name at least one, or leave the option out for all"));
        }
        spec.functions = f.value.clone();
    }
    if let Some(s) = &call.snap {
        spec.snap = s.value;
    }
    if let Some(p) = &call.runtime {
        spec.krate = quote!(#p);
    }
    Ok((model, spec))
}
