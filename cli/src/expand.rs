//! `articulate expand`: the code `robot!` generates, formatted, with the
//! operation counts of each function.

use crate::args::ExpandArgs;
use crate::Output;
use articulate_codegen::{functions, Formulation, Spec};
use std::fmt::Write;

/// `puma560` → `Puma560`, `lbr-iiwa_7` → `LbrIiwa7`.
fn camel_case(name: &str) -> String {
    let words = name.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty());
    let mut s: String = words.map(|w| w[..1].to_ascii_uppercase() + &w[1..]).collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert_str(0, "Robot");
    }
    s
}

fn spec(a: &ExpandArgs, model_name: &str) -> Result<Spec, String> {
    let name = a.name.clone().unwrap_or_else(|| camel_case(model_name));
    if syn::parse_str::<syn::Ident>(&name).is_err() {
        return Err(format!("`--name {name}` is not a Rust identifier"));
    }
    let mut spec = Spec::new(&name);
    spec.scalar = a.scalar;
    if a.model.floating {
        if a.functions.is_some() {
            return Err("`--functions` applies to fixed-base models: `--floating` generates the FloatingRobot \
                        trait's functions (and with `--derivatives` the FloatingDerivatives trait's)"
                .into());
        }
        spec.floating = Some(a.frames.clone());
    }
    if let Some(functions) = &a.functions {
        spec.functions.clone_from(functions);
    }
    if a.derivatives {
        for k in articulate_codegen::Kind::DERIVATIVES {
            if !spec.functions.contains(&k) {
                spec.functions.push(k);
            }
        }
    }
    Ok(spec)
}

pub fn run(a: &ExpandArgs) -> Result<Output, String> {
    let model = a.model.load(a.snap)?;
    let spec = spec(a, &model.name)?;
    let traced = functions(&model, &spec).map_err(|e| e.to_string())?;
    let dof = match a.model.floating {
        true => {
            format!("{} joints on a floating base, nq = {}, nv = {}", model.dof(), model.dof() + 7, model.dof() + 6)
        }
        false => format!("{} DoF", model.dof()),
    };
    let mut out = format!("// `robot!` expansion of {} ({dof})\n//\n", a.model.file.display());
    let _ = writeln!(
        out,
        "// {:28} {:>7} {:>7} {:>5} {:>5} {:>8}  Newton–Euler",
        "function", "mul", "add", "neg", "div", "sin/cos"
    );
    for f in &traced {
        let c = f.counts();
        let formulation = match (f.forward_mode, f.formulation) {
            (true, Some(Formulation::Classical)) => "forward mode of classical",
            (true, _) => "forward mode of spatial",
            (false, Some(Formulation::Classical)) => "classical",
            (false, Some(Formulation::Spatial)) => "spatial",
            (false, None) => "",
        };
        let _ = writeln!(
            out,
            "// {:28} {:>7} {:>7} {:>5} {:>5} {:>8}  {}",
            f.kind.name(),
            c.mul,
            c.add,
            c.neg,
            c.div,
            c.sin_cos,
            formulation
        );
    }
    let tokens = articulate_codegen::expand_functions(&model, &spec, &traced);
    let file: syn::File =
        syn::parse2(tokens).map_err(|e| format!("internal error: the expansion does not parse: {e}"))?;
    out.push('\n');
    out.push_str(&prettyplease::unparse(&file));
    let notes = model.warnings.iter().map(|w| format!("warning: {w}")).collect();
    Ok(Output { stdout: out, notes })
}

#[cfg(test)]
mod tests {
    use super::camel_case;

    #[test]
    fn names() {
        assert_eq!(camel_case("puma560"), "Puma560");
        assert_eq!(camel_case("lbr-iiwa_7"), "LbrIiwa7");
        assert_eq!(camel_case("7dof"), "Robot7dof");
    }
}
