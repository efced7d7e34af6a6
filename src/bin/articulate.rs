//! The `articulate` command line: look at a robot model (`inspect`),
//! evaluate its kinematics and dynamics at one state (`eval`), and print the
//! code `robot!` generates for it (`expand`).
//!
//! Every failure (bad arguments, a model that does not load) prints
//! `error: <message>` on stderr and exits with code 2.

#[path = "articulate/args.rs"]
mod args;
#[path = "articulate/eval.rs"]
mod eval;
#[path = "articulate/expand.rs"]
mod expand;
#[path = "articulate/format.rs"]
mod format;
#[path = "articulate/inspect.rs"]
mod inspect;

use args::Command;
use std::io::Write;
use std::process::ExitCode;

const USAGE: &str = "\
articulate: kinematics and dynamics of a robot model

usage:
  articulate inspect FILE [MODEL OPTIONS]
  articulate eval FILE --q Q1,Q2,... [--qd ...] [--qdd ...] [--frame NAME] [--json] [MODEL OPTIONS]
  articulate expand FILE [--name NAME] [--scalar f32|f64] [--functions F1,F2,...] [--snap TOL] [MODEL OPTIONS]
  articulate --help

FILE is a URDF (any extension but .toml) or a DH table (.toml).

inspect   prints the model: name, base and tip frames, degrees of freedom, the
          kinematic tree (each joint under its parent, with its type, axis,
          limits and the mass it carries), the frames, total mass, gravity and
          the loader's warnings.
eval      computes, at the state (q, qd, qdd): the pose of the tip frame (or of
          --frame) in the base frame, its geometric Jacobian (6 x n, rows linear
          then angular velocity, base frame), the mass matrix M(q), the inverse
          dynamics tau = M qdd + C qd + g (RNEA) and the gravity torques g(q).
expand    prints the code `robot!` generates for the model (what
          `robot!(NAME, urdf = FILE, ...)` expands to), formatted, after a
          table of each function's operation counts.

eval options:
  --q Q1,Q2,...     joint positions, one per degree of freedom, in joint order
                    (rad for revolute joints, m for prismatic ones); required
  --qd QD1,...      joint velocities (default: zeros)
  --qdd QDD1,...    joint accelerations (default: zeros)
  --frame NAME      the frame to evaluate (default: the model's tip frame)
  --json            one JSON object, full precision, with the keys joint_names,
                    q, qd, qdd, frame, pose, jacobian, mass_matrix, rnea, gravity
                    (matrices as lists of rows, like tests/oracle/*.json)

expand options:
  --name NAME       the generated type's name (default: the robot's name in CamelCase)
  --scalar f32|f64  the scalar of the generated code (default: f64)
  --functions F,..  the functions to generate (default: all): fk, frame_poses,
                    jacobian, jacobian_dot_times_qd, mass_matrix, rnea, gravity,
                    coriolis, forward_dynamics, kinetic_energy, potential_energy
  --snap TOL        the angle-snapping tolerance (default: 1e-9)

model options (URDF files only):
  --root LINK       the base link (default: the URDF's root link)
  --tip LINK        the tip link: only the chain root -> tip moves; other moving
                    joints are locked at 0 (default: the whole tree)
  --lock JOINT=VALUE
                    holds JOINT fixed at VALUE (repeatable)

Options take their value as the next argument or after `=` (--q=0,0,0).
Errors print `error: <message>` on stderr and exit with code 2.
";

/// What a successful command prints: `stdout` on stdout, `notes` on stderr.
pub struct Output {
    pub stdout: String,
    pub notes: Vec<String>,
}

/// Loads the model `args` names; the error is the loader's message (with the file).
pub fn load(args: &args::ModelArgs) -> Result<articulate::runtime::Model, String> {
    articulate::runtime::Model::from_file(&args.file, &args.options).map_err(|e| e.to_string())
}

fn run(args: &[String]) -> Result<Output, String> {
    match args::parse(args)? {
        Command::Help => Ok(Output { stdout: USAGE.to_string(), notes: vec![] }),
        Command::Inspect(a) => inspect::run(&a),
        Command::Eval(a) => eval::run(&a),
        Command::Expand(a) => expand::run(&a),
    }
}

fn main() -> ExitCode {
    let args: Result<Vec<String>, _> = std::env::args_os().skip(1).map(|a| a.into_string()).collect();
    let result = match args {
        Ok(args) => run(&args),
        Err(bad) => Err(format!("argument `{}` is not valid UTF-8", bad.to_string_lossy())),
    };
    match result {
        Ok(out) => {
            let mut stderr = std::io::stderr().lock();
            for note in &out.notes {
                let _ = writeln!(stderr, "{note}");
            }
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(out.stdout.as_bytes()).and_then(|()| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                // `articulate inspect robot.urdf | head`: not an error of ours.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    let _ = writeln!(stderr, "error: cannot write the output: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Err(message) => {
            let _ = writeln!(std::io::stderr(), "error: {message}");
            ExitCode::from(2)
        }
    }
}
