//! `articulate eval`: kinematics and dynamics at one state.

use crate::args::EvalArgs;
use crate::format::{json_object, table};
use crate::Output;
use articulate_runtime::algorithms::{crba, forward_kinematics, frame_jacobian, gravity, rnea};
use articulate_runtime::Model;
use serde_json::Value;
use std::fmt::Write;

/// Everything `eval` computes.
struct Results {
    frame: usize,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    /// Rows of the 4×4 pose.
    pose: Vec<Vec<f64>>,
    /// 6 rows of n.
    jacobian: Vec<Vec<f64>>,
    mass_matrix: Vec<Vec<f64>>,
    rnea: Vec<f64>,
    gravity: Vec<f64>,
}

/// The most degrees of freedom `eval` prints the n × n mass matrix of (its
/// scratch holds n × n matrices: 32 MB each at this size).
const MAX_DOF: usize = 2000;

pub fn run(args: &EvalArgs) -> Result<Output, String> {
    let model = args.model.load(0.0)?;
    if let Some(states) = &args.batch {
        return crate::batch::run(&model, args, states);
    }
    if model.dof() > MAX_DOF {
        return Err(format!(
            "the robot has {} degrees of freedom: `eval` prints n × n matrices for at most {MAX_DOF} \
             (the engine, `articulate_runtime::algorithms`, takes any model)",
            model.dof()
        ));
    }
    let results = compute(&model, args)?;
    let stdout = if args.json { json(&model, &results) } else { text(&model, &results) };
    let notes = model.warnings.iter().map(|w| format!("warning: {w}")).collect();
    Ok(Output { stdout, notes })
}

/// The frame `--frame` names (default: the tip).
pub fn frame(model: &Model, args: &EvalArgs) -> Result<usize, String> {
    match &args.frame {
        None => Ok(model.tip),
        Some(name) => model.frame_id(name).ok_or_else(|| {
            let names: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
            format!("unknown frame `{name}`; the frames are: {}", names.join(", "))
        }),
    }
}

/// `values` (from `flag`, `None`: zeros), checked to have one entry per DoF.
fn state(model: &Model, flag: &str, values: Option<&Vec<f64>>) -> Result<Vec<f64>, String> {
    let n = model.dof();
    let Some(values) = values else {
        return Ok(vec![0.0; n]);
    };
    if values.len() != n {
        let names: Vec<&str> = model.joint_names().collect();
        let s = if values.len() == 1 { "" } else { "s" };
        return Err(format!(
            "`{flag}` has {} value{s}, but the robot has {n} degrees of freedom ({})",
            values.len(),
            names.join(", ")
        ));
    }
    Ok(values.clone())
}

fn compute(model: &Model, args: &EvalArgs) -> Result<Results, String> {
    let q = state(model, "--q", args.q.as_ref())?;
    let qd = state(model, "--qd", args.qd.as_ref())?;
    let qdd = state(model, "--qdd", args.qdd.as_ref())?;
    let frame = frame(model, args)?;
    let n = model.dof();
    let e = |e: articulate_runtime::Error| e.to_string();
    let mut data = model.data();
    let pose = forward_kinematics(model, &mut data, &q).map_err(e)?[frame].to_homogeneous();
    let pose = (0..4).map(|r| (0..4).map(|c| pose[(r, c)]).collect()).collect();
    let j = frame_jacobian(model, &mut data, &q, frame).map_err(e)?;
    let jacobian = (0..6).map(|r| (0..n).map(|c| j[(r, c)]).collect()).collect();
    let m = crba(model, &mut data, &q).map_err(e)?;
    let mass_matrix = (0..n).map(|r| (0..n).map(|c| m[(r, c)]).collect()).collect();
    let tau = rnea(model, &mut data, &q, &qd, &qdd).map_err(e)?.as_slice().to_vec();
    let g = gravity(model, &mut data, &q).map_err(e)?.as_slice().to_vec();
    Ok(Results { frame, q, qd, qdd, pose, jacobian, mass_matrix, rnea: tau, gravity: g })
}

fn json(model: &Model, r: &Results) -> String {
    let names: Vec<&str> = model.joint_names().collect();
    json_object(&[
        ("joint_names", names.into()),
        ("q", r.q.clone().into()),
        ("qd", r.qd.clone().into()),
        ("qdd", r.qdd.clone().into()),
        ("frame", model.frames[r.frame].name.clone().into()),
        ("pose", rows(&r.pose)),
        ("jacobian", rows(&r.jacobian)),
        ("mass_matrix", rows(&r.mass_matrix)),
        ("rnea", r.rnea.clone().into()),
        ("gravity", r.gravity.clone().into()),
    ])
}

fn rows(m: &[Vec<f64>]) -> Value {
    Value::Array(m.iter().map(|r| r.clone().into()).collect())
}

fn text(model: &Model, r: &Results) -> String {
    let names: Vec<&str> = model.joint_names().collect();
    let frame = &model.frames[r.frame].name;
    let base = &model.base_frame().name;
    let mut out = String::new();
    let _ = writeln!(out, "robot: {} ({} DoF), frame `{frame}`, base frame `{base}`", model.name, model.dof());
    let _ = writeln!(out, "(6 decimals; --json for full precision)\n");
    let _ = writeln!(out, "joint state and torques (N m, or N for prismatic joints):");
    let vectors = [
        ("q", r.q.clone()),
        ("qd", r.qd.clone()),
        ("qdd", r.qdd.clone()),
        ("rnea: M qdd + C qd + g", r.rnea.clone()),
        ("gravity: g(q)", r.gravity.clone()),
    ];
    table(&mut out, "  ", &names, &vectors);

    let _ = writeln!(out, "\npose of `{frame}` in `{base}` (4×4):");
    let pose: Vec<(&str, Vec<f64>)> = r.pose.iter().map(|row| ("", row.clone())).collect();
    table(&mut out, "  ", &[], &pose);

    let _ =
        writeln!(out, "\nJacobian of `{frame}` (linear velocity of its origin, then angular velocity; base frame):");
    let labels = ["vx", "vy", "vz", "wx", "wy", "wz"];
    let jacobian: Vec<(&str, Vec<f64>)> = labels.iter().zip(&r.jacobian).map(|(l, row)| (*l, row.clone())).collect();
    table(&mut out, "  ", &names, &jacobian);

    let _ = writeln!(out, "\nmass matrix M(q):");
    let m: Vec<(&str, Vec<f64>)> = names.iter().zip(&r.mass_matrix).map(|(l, row)| (*l, row.clone())).collect();
    table(&mut out, "  ", &names, &m);
    out
}
