//! `articulate eval`: kinematics and dynamics at one state.

use crate::args::EvalArgs;
use crate::format::{json_object, table};
use crate::Output;
use articulate_runtime::algorithms::{crba, forward_kinematics, frame_jacobian, gravity, rnea};
use articulate_runtime::floating::{self, FloatingData};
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
    let results = if args.model.floating { compute_floating(&model, args)? } else { compute(&model, args)? };
    let stdout = if args.json { json(&model, &results) } else { text(&model, &results, args.model.floating) };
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

/// `values` (from `flag`, `None`: zeros), checked to have one entry per
/// name (`of`: what the names are).
fn state(flag: &str, values: Option<&Vec<f64>>, names: &[String], of: &str) -> Result<Vec<f64>, String> {
    let n = names.len();
    let Some(values) = values else {
        return Ok(vec![0.0; n]);
    };
    if values.len() != n {
        let s = if values.len() == 1 { "" } else { "s" };
        return Err(format!(
            "`{flag}` has {} value{s}, but the robot has {n} {of} ({})",
            values.len(),
            names.join(", ")
        ));
    }
    Ok(values.clone())
}

/// The names of the entries of `q` (`floating`: the base's pose first).
fn q_names(model: &Model, floating: bool) -> Vec<String> {
    let base: &[&str] =
        if floating { &["base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"] } else { &[] };
    base.iter().copied().chain(model.joint_names()).map(String::from).collect()
}

/// The names of the entries of `qd`, `qdd` and `tau` (`floating`: the base's first).
fn v_names(model: &Model, floating: bool) -> Vec<String> {
    let base: &[&str] =
        if floating { &["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"] } else { &[] };
    base.iter().copied().chain(model.joint_names()).map(String::from).collect()
}

/// The frame, `q`, `qd` and `qdd` of the command.
type State = (usize, Vec<f64>, Vec<f64>, Vec<f64>);

/// The state of `args`, checked against the model (its frame too).
fn read_state(model: &Model, args: &EvalArgs) -> Result<State, String> {
    let floating = args.model.floating;
    let of = if floating { "configuration entries" } else { "degrees of freedom" };
    let q = state("--q", args.q.as_ref(), &q_names(model, floating), of)?;
    let of = if floating { "velocity entries" } else { "degrees of freedom" };
    let qd = state("--qd", args.qd.as_ref(), &v_names(model, floating), of)?;
    let qdd = state("--qdd", args.qdd.as_ref(), &v_names(model, floating), of)?;
    Ok((frame(model, args)?, q, qd, qdd))
}

fn compute(model: &Model, args: &EvalArgs) -> Result<Results, String> {
    let (frame, q, qd, qdd) = read_state(model, args)?;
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

/// [`compute`] on a floating base: poses in the world, `nv` columns.
fn compute_floating(model: &Model, args: &EvalArgs) -> Result<Results, String> {
    let (frame, q, qd, qdd) = read_state(model, args)?;
    let nv = floating::nv(model);
    let e = |e: articulate_runtime::Error| e.to_string();
    let mut data = FloatingData::new(model);
    let pose = floating::forward_kinematics(model, &mut data, &q).map_err(e)?[frame].to_homogeneous();
    let pose = (0..4).map(|r| (0..4).map(|c| pose[(r, c)]).collect()).collect();
    let j = floating::frame_jacobian(model, &mut data, &q, frame).map_err(e)?;
    let jacobian = (0..6).map(|r| (0..nv).map(|c| j[(r, c)]).collect()).collect();
    let m = floating::crba(model, &mut data, &q).map_err(e)?;
    let mass_matrix = (0..nv).map(|r| (0..nv).map(|c| m[(r, c)]).collect()).collect();
    let tau = floating::rnea(model, &mut data, &q, &qd, &qdd).map_err(e)?.as_slice().to_vec();
    let g = floating::gravity(model, &mut data, &q).map_err(e)?.as_slice().to_vec();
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

fn text(model: &Model, r: &Results, floating: bool) -> String {
    let v_names = v_names(model, floating);
    let names: Vec<&str> = v_names.iter().map(String::as_str).collect();
    let frame = &model.frames[r.frame].name;
    let base = if floating { "the world".to_string() } else { format!("`{}`", model.base_frame().name) };
    let mut out = String::new();
    let dof =
        if floating { format!("{} joints on a floating base", model.dof()) } else { format!("{} DoF", model.dof()) };
    let _ = writeln!(out, "robot: {} ({dof}), frame `{frame}`, base frame {base}", model.name);
    let _ = writeln!(out, "(6 decimals; --json for full precision)\n");
    let mut vectors = vec![
        ("q", r.q.clone()),
        ("qd", r.qd.clone()),
        ("qdd", r.qdd.clone()),
        ("rnea: M qdd + C qd + g", r.rnea.clone()),
        ("gravity: g(q)", r.gravity.clone()),
    ];
    if floating {
        let _ = writeln!(out, "configuration (base position in the world, orientation quaternion, joints):");
        let q_names = q_names(model, true);
        let q_names: Vec<&str> = q_names.iter().map(String::as_str).collect();
        table(&mut out, "  ", &q_names, &vectors[..1]);
        vectors.remove(0);
        let _ = writeln!(
            out,
            "\nvelocities (the base's in base axes) and forces (the base's: force, moment; joints: N m, or N):"
        );
    } else {
        let _ = writeln!(out, "joint state and torques (N m, or N for prismatic joints):");
    }
    table(&mut out, "  ", &names, &vectors);

    let _ = writeln!(out, "\npose of `{frame}` in {base} (4×4):");
    let pose: Vec<(&str, Vec<f64>)> = r.pose.iter().map(|row| ("", row.clone())).collect();
    table(&mut out, "  ", &[], &pose);

    let axes = if floating { "world axes" } else { "base frame" };
    let _ = writeln!(out, "\nJacobian of `{frame}` (linear velocity of its origin, then angular velocity; {axes}):");
    let labels = ["vx", "vy", "vz", "wx", "wy", "wz"];
    let jacobian: Vec<(&str, Vec<f64>)> = labels.iter().zip(&r.jacobian).map(|(l, row)| (*l, row.clone())).collect();
    table(&mut out, "  ", &names, &jacobian);

    let _ = writeln!(out, "\nmass matrix M(q):");
    let m: Vec<(&str, Vec<f64>)> = names.iter().zip(&r.mass_matrix).map(|(l, row)| (*l, row.clone())).collect();
    table(&mut out, "  ", &names, &m);
    out
}
