//! `articulate inspect`: the model, for people.

use crate::args::ModelArgs;
use crate::format::{list, num};
use crate::Output;
use articulate_runtime::model::{Base, Joint, JointKind};
use articulate_runtime::Model;
use std::fmt::Write;

pub fn run(args: &ModelArgs) -> Result<Output, String> {
    let model = args.load(0.0)?;
    Ok(Output { stdout: describe(&model, args), notes: vec![] })
}

/// The report `inspect` prints.
pub fn describe(model: &Model, args: &ModelArgs) -> String {
    let mut out = String::new();
    let tip = model.tip_frame();
    let _ = writeln!(out, "robot: {}", model.name);
    let _ = writeln!(out, "file: {}", args.file.display());
    let n = model.dof();
    match &model.base {
        Base::Fixed => {
            let _ = writeln!(out, "base frame: {}", model.base_frame().name);
        }
        Base::Floating(body) => {
            let (mass, com) = (num(body.mass), list(body.com().as_slice()));
            let _ = writeln!(out, "base frame: {} (floating: carries {mass} kg, COM {com} m)", model.base_frame().name);
        }
    }
    let _ = writeln!(out, "tip frame: {} ({})", tip.name, rides_on(model, tip.joint));
    match model.base {
        Base::Fixed => writeln!(out, "DoF: {n}"),
        Base::Floating(_) => {
            writeln!(out, "DoF: {} ({n} joints, 6 of the floating base; q has {} entries)", n + 6, n + 7)
        }
    }
    .unwrap_or(());
    if !args.lock.is_empty() {
        let locks: Vec<String> = args.lock.iter().map(|(j, q)| format!("{j} = {}", num(*q))).collect();
        let _ = writeln!(out, "locked joints: {}", locks.join(", "));
    }

    let _ = writeln!(out, "\nkinematic tree (q[i]: index in joint vectors; mass carried, COM in the joint frame):");
    let _ = writeln!(out, "  {} (base)", model.base_frame().name);
    let mut depths = vec![0; model.dof()];
    for (i, joint) in model.joints.iter().enumerate() {
        depths[i] = joint.parent.map_or(0, |p| depths[p] + 1);
        let _ = writeln!(out, "  {}{}", indent(depths[i]), joint_line(i, joint));
    }

    let _ = writeln!(out, "\nframes ({}), each with the joint it rides on:", model.frames.len());
    let width = model.frames.iter().map(|f| f.name.chars().count()).max().unwrap_or(0);
    for (k, frame) in model.frames.iter().enumerate() {
        let role = match k {
            0 => " (base)",
            _ if k == model.tip => " (tip)",
            _ => "",
        };
        let _ = writeln!(out, "  {:<width$}  {}{role}", frame.name, rides_on(model, frame.joint));
    }

    let gravity = list(model.gravity.as_slice());
    match &model.base {
        Base::Fixed => {
            let _ =
                writeln!(out, "\ntotal mass: {} kg (moved by the joints, the base excluded)", num(model.total_mass()));
            let _ = writeln!(out, "gravity: {gravity} m/s² (base frame)");
        }
        Base::Floating(body) => {
            let total = num(model.total_mass() + body.mass);
            let _ = writeln!(out, "\ntotal mass: {total} kg (the base's {} kg included)", num(body.mass));
            let _ = writeln!(out, "gravity: {gravity} m/s² (world frame)");
        }
    }
    for w in &model.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    out
}

fn rides_on(model: &Model, joint: Option<usize>) -> String {
    match joint {
        Some(j) => format!("on {}", model.joints[j].name),
        None => "fixed to the base".into(),
    }
}

/// The deepest level of the tree drawn by indentation.
const MAX_INDENT: usize = 24;

/// The indentation of a joint with `depth` moving joints above it; deeper
/// than `MAX_INDENT`, the depth is written instead (a chain thousands of
/// joints deep prints in linear size).
fn indent(depth: usize) -> String {
    if depth < MAX_INDENT {
        "  ".repeat(depth + 1)
    } else {
        format!("{}[depth {depth}] ", "  ".repeat(MAX_INDENT + 1))
    }
}

fn joint_line(i: usize, joint: &Joint) -> String {
    let (unit, rate, effort) = if joint.kind.is_rotational() { ("rad", "rad/s", "N m") } else { ("m", "m/s", "N") };
    let mut line = format!("{} (q[{i}]): {}, axis {}", joint.name, joint.kind.name(), list(joint.axis.as_slice()));
    match (&joint.limits, joint.kind) {
        (Some(l), _) => {
            let _ = write!(line, ", limits [{}, {}] {unit}", num(l.lower), num(l.upper));
            if let Some(v) = l.velocity {
                let _ = write!(line, ", max speed {} {rate}", num(v));
            }
            if let Some(e) = l.effort {
                let _ = write!(line, ", max effort {} {effort}", num(e));
            }
        }
        (None, JointKind::Continuous) => {}
        (None, _) => line.push_str(", no limits"),
    }
    let inertia = &joint.inertia;
    if inertia.mass > 0.0 {
        let _ = write!(line, "; carries {} kg, COM {} m", num(inertia.mass), list(inertia.com().as_slice()));
    } else {
        line.push_str("; carries 0 kg");
    }
    line
}
