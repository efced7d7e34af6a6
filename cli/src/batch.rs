//! `articulate eval --batch STATES.csv`: one function at every state of a CSV
//! file, on the generic engine, over every core (rayon: one scratch per
//! thread's block of states), the results as CSV, one row per state, with a
//! progress bar on stderr for long runs.

use crate::args::EvalArgs;
use crate::Output;
use articulate_codegen::Kind;
use articulate_runtime::algorithms::{aba, crba, forward_kinematics, frame_jacobian, gravity, rnea};
use articulate_runtime::{Data, Model};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::path::Path;

/// Runs with at least this many states show a progress bar.
const PROGRESS_FROM: usize = 100_000;

/// States evaluated between updates of the progress bar.
const BLOCK: usize = 4096;

pub fn run(model: &Model, args: &EvalArgs, path: &Path) -> Result<Output, String> {
    let kind = args.function;
    let frame = crate::eval::frame(model, args)?;
    let inputs = columns(model, kind.args());
    let states = read(path, &inputs)?;
    let outputs = output_columns(model, kind);
    let results = evaluate(model, kind, frame, &states, inputs.len(), outputs.len())?;
    let mut stdout = String::new();
    match &args.output {
        Some(file) => {
            let w = csv::Writer::from_path(file).map_err(|e| format!("cannot write `{}`: {e}", file.display()))?;
            write(w, &outputs, &results).map_err(|e| format!("cannot write `{}`: {e}", file.display()))?
        }
        None => {
            let mut bytes = vec![];
            write(csv::Writer::from_writer(&mut bytes), &outputs, &results).map_err(|e| e.to_string())?;
            stdout = String::from_utf8(bytes).map_err(|e| e.to_string())?;
        }
    }
    let mut notes: Vec<String> = model.warnings.iter().map(|w| format!("warning: {w}")).collect();
    if let Some(file) = &args.output {
        let n = states.len() / inputs.len().max(1);
        notes.push(format!("{} at {n} states written to `{}`", kind.name(), file.display()));
    }
    Ok(Output { stdout, notes })
}

/// `q_<joint>`, … for each argument, one column per joint.
fn columns(model: &Model, args: &[&str]) -> Vec<String> {
    args.iter().flat_map(|a| model.joint_names().map(move |j| format!("{a}_{j}"))).collect()
}

/// The result's columns: a pose's position then rotation row by row, a
/// Jacobian's rows `v_x … ω_z` per joint, `M` row by row, torques or accelerations per joint.
fn output_columns(model: &Model, kind: Kind) -> Vec<String> {
    let joints: Vec<&str> = model.joint_names().collect();
    match kind {
        Kind::Fk => {
            ["x", "y", "z", "r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33"].map(String::from).into()
        }
        Kind::Jacobian => ["vx", "vy", "vz", "wx", "wy", "wz"]
            .iter()
            .flat_map(|r| joints.iter().map(move |j| format!("J_{r}_{j}")))
            .collect(),
        Kind::MassMatrix => joints.iter().flat_map(|i| joints.iter().map(move |j| format!("M_{i}_{j}"))).collect(),
        Kind::Rnea | Kind::Gravity => columns(model, &["tau"]),
        _ => columns(model, &["qdd"]),
    }
}

/// The states of `path`, row after row (`columns.len()` numbers each); an error
/// names the file, the line and the column.
fn read(path: &Path, columns: &[String]) -> Result<Vec<f64>, String> {
    let file = path.display();
    let mut reader = csv::Reader::from_path(path).map_err(|e| format!("cannot read `{file}`: {e}"))?;
    let header = reader.headers().map_err(|e| format!("`{file}`: {e}"))?.clone();
    if header.iter().map(str::trim).ne(columns.iter().map(String::as_str)) {
        return Err(format!(
            "`{file}`: the header is `{}`; expected one column per joint and argument:\n{}",
            header.iter().collect::<Vec<_>>().join(","),
            columns.join(",")
        ));
    }
    let mut states = vec![];
    for record in reader.records() {
        let record = record.map_err(|e| format!("`{file}`: {e}"))?;
        let line = record.position().map_or(0, |p| p.line());
        for (x, column) in record.iter().zip(columns) {
            match x.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => states.push(v),
                _ => return Err(format!("`{file}` line {line}, column `{column}`: `{x}` is not a finite number")),
            }
        }
    }
    Ok(states)
}

/// `kind` at every state (`width` numbers each), `out_width` numbers per result,
/// in blocks over rayon's threads.
fn evaluate(
    model: &Model,
    kind: Kind,
    frame: usize,
    states: &[f64],
    width: usize,
    out_width: usize,
) -> Result<Vec<f64>, String> {
    let n = states.len() / width.max(1);
    let mut results = vec![0.0; n * out_width];
    let bar = if n >= PROGRESS_FROM { ProgressBar::new(n as u64) } else { ProgressBar::hidden() };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} states, {eta} left").map_err(|e| e.to_string())?);
    results.par_chunks_mut(BLOCK * out_width).enumerate().try_for_each_init(
        || model.data(),
        |data, (b, out)| {
            for (i, o) in out.chunks_mut(out_width).enumerate() {
                let state = b * BLOCK + i;
                let x = &states[state * width..][..width];
                one(model, data, kind, frame, x, o)
                    .map_err(|e| format!("state {} (line {}): {e}", state + 1, state + 2))?;
            }
            bar.inc((out.len() / out_width) as u64);
            Ok::<(), String>(())
        },
    )?;
    bar.finish_and_clear();
    Ok(results)
}

/// `kind` at one state `x` (its arguments one after the other) into `out`.
fn one(
    model: &Model,
    d: &mut Data<f64>,
    kind: Kind,
    frame: usize,
    x: &[f64],
    out: &mut [f64],
) -> Result<(), articulate_runtime::Error> {
    let n = model.dof();
    let (q, qd, u) = (&x[..n], x.get(n..2 * n), x.get(2 * n..));
    let (qd, u) = (qd.unwrap_or_default(), u.unwrap_or_default());
    match kind {
        Kind::Fk => {
            let p = forward_kinematics(model, d, q)?[frame];
            out[..3].copy_from_slice(p.trans.as_slice());
            for (k, o) in out[3..].iter_mut().enumerate() {
                *o = p.rot[(k / 3, k % 3)];
            }
        }
        Kind::Jacobian => {
            let j = frame_jacobian(model, d, q, frame)?;
            for (k, o) in out.iter_mut().enumerate() {
                *o = j[(k / n, k % n)];
            }
        }
        Kind::MassMatrix => {
            let m = crba(model, d, q)?;
            for (k, o) in out.iter_mut().enumerate() {
                *o = m[(k / n, k % n)];
            }
        }
        Kind::Rnea => out.copy_from_slice(rnea(model, d, q, qd, u)?.as_slice()),
        Kind::Gravity => out.copy_from_slice(gravity(model, d, q)?.as_slice()),
        _ => out.copy_from_slice(aba(model, d, q, qd, u)?.as_slice()),
    }
    Ok(())
}

/// The header, then one row per result, full precision (shortest round trip).
fn write<W: std::io::Write>(mut w: csv::Writer<W>, columns: &[String], results: &[f64]) -> Result<(), csv::Error> {
    w.write_record(columns)?;
    for row in results.chunks(columns.len()) {
        w.write_record(row.iter().map(|x| x.to_string()))?;
    }
    w.flush()?;
    Ok(())
}
