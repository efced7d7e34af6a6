//! The command line, declared with clap.

use articulate_codegen::{Kind, Scalar};
use articulate_runtime::model::urdf::UrdfOptions;
use articulate_runtime::model::{Snapping, SNAP_TOLERANCE};
use articulate_runtime::Model;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// Kinematics and dynamics of a robot model
///
/// FILE is a URDF (any extension but .toml), or a DH or PoE table (.toml).
/// Each command has its own help: `articulate eval --help`.
#[derive(Debug, Parser)]
#[command(name = "articulate", version, verbatim_doc_comment)]
#[command(after_help = "\
Options take their value as the next argument or after `=` (--q=0,0,0).
Errors print `error: <message>` on stderr and exit with code 2.")]
pub struct Cli {
    /// What to do (without one, this help).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// A command and its arguments.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the model: frames, kinematic tree, masses and warnings
    ///
    /// Prints the model: name, base and tip frames, degrees of freedom, the
    /// kinematic tree (each joint under its parent, with its type, axis,
    /// limits and the mass it carries), the frames, total mass, gravity and
    /// the loader's warnings.
    #[command(verbatim_doc_comment)]
    Inspect(ModelArgs),
    /// Evaluate the kinematics and dynamics at one state (q, qd, qdd)
    ///
    /// Computes, at the state (q, qd, qdd): the pose of the tip frame (or of
    /// --frame) in the base frame, its geometric Jacobian (6 x n, rows linear
    /// then angular velocity, base frame), the mass matrix M(q), the inverse
    /// dynamics tau = M qdd + C qd + g (RNEA) and the gravity torques g(q).
    /// With --batch STATES.csv: one --function at every state of a CSV file,
    /// one row of results per state, as CSV.
    #[command(verbatim_doc_comment)]
    Eval(EvalArgs),
    /// Print the code `robot!` generates for the model
    ///
    /// Prints the code `robot!` generates for the model (what
    /// `robot!(NAME, urdf = FILE, ...)` expands to), formatted, after a
    /// table of each function's operation counts.
    #[command(verbatim_doc_comment)]
    Expand(ExpandArgs),
    /// Print the model as a product of exponentials (a PoE table)
    ///
    /// Prints the model at its home pose (q = 0) as a PoE table in TOML: the
    /// tip's home pose M and each joint's screw axis (w, v) in the space frame,
    /// with the links' masses, centres of mass and inertias in the space
    /// frame; `robot!(NAME, poe = FILE)` and every command read it back. The
    /// joints must form one chain to the tip (for a URDF tree, choose it with
    /// --tip).
    #[command(verbatim_doc_comment)]
    Poe(ModelArgs),
}

/// Which model to load: the file and how to read it.
#[derive(Debug, Args)]
#[command(next_help_heading = "Model options")]
pub struct ModelArgs {
    /// The robot: a URDF (any extension but .toml), or a DH or PoE table (.toml)
    #[arg(value_name = "FILE", help_heading = None)]
    pub file: PathBuf,
    /// The base link (default: the URDF's root link); URDF files only
    #[arg(long, value_name = "LINK")]
    pub root: Option<String>,
    /// The tip frame. URDF: a link; only the chain root -> tip moves, other
    /// moving joints are locked at 0 (default: the whole tree).
    /// DH table: one of its frames, e.g. link3 (default: the last).
    #[arg(long, value_name = "FRAME", verbatim_doc_comment)]
    pub tip: Option<String>,
    /// Hold JOINT fixed at VALUE (repeatable); URDF files only
    #[arg(long, value_name = "JOINT=VALUE", value_parser = lock)]
    pub lock: Vec<(String, f64)>,
    /// The root link flies free (a free-flyer root joint, Pinocchio's
    /// conventions): `eval`'s q is [base x y z, quaternion x y z w, joints],
    /// qd and qdd [base linear, angular (base axes), joints]; URDF files,
    /// `inspect`, `eval` and `expand` only
    #[arg(long, verbatim_doc_comment)]
    pub floating: bool,
}

impl ModelArgs {
    /// `Ok` unless `--floating` is given to `command`, which reads fixed-base models only.
    pub fn fixed_base(&self, command: &str) -> Result<(), String> {
        match self.floating {
            true => Err(format!(
                "`--floating` applies to `inspect`, `eval` and `expand`; `{command}` reads fixed-base models only"
            )),
            false => Ok(()),
        }
    }

    /// Loads the model, snapping angles within `snap` rad of a multiple of π/2
    /// (0: as written); the error is the loader's message (with the file).
    pub fn load(&self, snap: f64) -> Result<Model, String> {
        let options = UrdfOptions {
            root: self.root.clone(),
            tip: self.tip.clone(),
            lock: self.lock.clone(),
            snap,
            floating: self.floating,
        };
        Model::from_file(&self.file, &options).map_err(|e| e.to_string())
    }
}

/// `eval`'s arguments.
#[derive(Debug, Args)]
pub struct EvalArgs {
    // `::std::vec::Vec`: one value, split by `numbers` (a plain `Vec` would be one value per flag).
    /// Joint positions, one per degree of freedom, in joint order
    /// (rad for revolute joints, m for prismatic ones)
    #[arg(long, value_name = "Q1,Q2,...", value_parser = numbers, allow_hyphen_values = true, verbatim_doc_comment)]
    #[arg(required_unless_present = "batch")]
    pub q: Option<::std::vec::Vec<f64>>,
    /// Joint velocities (default: zeros)
    #[arg(long, value_name = "QD1,...", value_parser = numbers, allow_hyphen_values = true)]
    pub qd: Option<::std::vec::Vec<f64>>,
    /// Joint accelerations (default: zeros)
    #[arg(long, value_name = "QDD1,...", value_parser = numbers, allow_hyphen_values = true)]
    pub qdd: Option<::std::vec::Vec<f64>>,
    /// The frame to evaluate (default: the model's tip frame)
    #[arg(long, value_name = "NAME")]
    pub frame: Option<String>,
    /// Print one JSON object, full precision, with the keys joint_names,
    /// q, qd, qdd, frame, pose, jacobian, mass_matrix, rnea, gravity
    /// (matrices as lists of rows, like tests/oracle/*.json)
    #[arg(long, verbatim_doc_comment)]
    pub json: bool,
    /// Evaluate --function at every state of this CSV file instead: a header
    /// row naming the columns, then one state per row (the columns: the
    /// function's arguments, one per joint, e.g. q_JOINT, qd_JOINT, qdd_JOINT
    /// for rnea; a wrong header is an error that lists them)
    #[arg(long, value_name = "STATES.csv", conflicts_with_all = ["q", "qd", "qdd", "json"], verbatim_doc_comment)]
    pub batch: Option<PathBuf>,
    /// What --batch computes: fk, jacobian (of --frame, or the tip), mass_matrix,
    /// rnea, gravity or forward_dynamics
    #[arg(long, value_name = "NAME", value_parser = batch_function, default_value = "rnea", requires = "batch")]
    #[arg(verbatim_doc_comment)]
    pub function: Kind,
    /// Where --batch writes its CSV (default: standard output)
    #[arg(long, value_name = "FILE", requires = "batch")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// `expand`'s arguments.
#[derive(Debug, Args)]
pub struct ExpandArgs {
    /// The generated type's name (default: the robot's name in CamelCase)
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// The scalar of the generated code
    #[arg(long, value_name = "f32|f64", value_parser = scalar, default_value = "f64")]
    pub scalar: Scalar,
    /// The functions to generate (default: the Robot trait's eleven): fk,
    /// frame_poses, jacobian, jacobian_dot_times_qd, mass_matrix, rnea,
    /// gravity, coriolis, forward_dynamics, kinetic_energy, potential_energy;
    /// christoffel, rnea_derivatives, forward_dynamics_derivatives,
    /// gravity_derivatives, inverse_mass_matrix
    #[arg(long, value_name = "F1,F2,...", value_parser = function, value_delimiter = ',', verbatim_doc_comment)]
    pub functions: Option<Vec<Kind>>,
    /// Add the derivatives of the dynamics (rnea_derivatives,
    /// forward_dynamics_derivatives, gravity_derivatives, inverse_mass_matrix),
    /// as `robot!(..., derivatives = true)`
    #[arg(long, verbatim_doc_comment)]
    pub derivatives: bool,
    /// With --floating: the contact frames, as `robot!(..., floating = true,
    /// frames = [..])` (links or joints of the URDF)
    #[arg(long, value_name = "F1,F2,...", value_delimiter = ',', requires = "floating", verbatim_doc_comment)]
    pub frames: Vec<String>,
    /// The angle-snapping tolerance: angles within TOL rad of a multiple of π/2
    /// are read as exact
    #[arg(long, value_name = "TOL", value_parser = snap, default_value_t = SNAP_TOLERANCE, allow_negative_numbers = true)]
    #[arg(verbatim_doc_comment)]
    pub snap: f64,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// `JOINT=VALUE`.
fn lock(spec: &str) -> Result<(String, f64), String> {
    match spec.split_once('=') {
        Some((joint, value)) if !joint.trim().is_empty() => Ok((joint.trim().to_string(), number(value)?)),
        _ => Err("expected JOINT=VALUE, e.g. --lock panda_finger_joint1=0".into()),
    }
}

/// A finite number.
fn number(text: &str) -> Result<f64, String> {
    let text = text.trim();
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("`{text}` is not a finite number")),
        Err(_) if text.is_empty() => Err("a value is missing".into()),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// A comma-separated list of numbers (empty: none); an error names the entry.
fn numbers(text: &str) -> Result<Vec<f64>, String> {
    if text.trim().is_empty() {
        return Ok(vec![]);
    }
    // Values may start with `-`, so `--q --json` reads `--json` as the list.
    if text.starts_with("--") {
        return Err(format!("expected numbers, not `{text}`"));
    }
    text.split(',').enumerate().map(|(i, x)| number(x).map_err(|e| format!("value {}: {e}", i + 1))).collect()
}

fn scalar(text: &str) -> Result<Scalar, String> {
    match text {
        "f64" => Ok(Scalar::F64),
        "f32" => Ok(Scalar::F32),
        _ => Err("expected f32 or f64".into()),
    }
}

fn function(name: &str) -> Result<Kind, String> {
    let name = name.trim();
    Kind::from_name(name).ok_or_else(|| {
        let all: Vec<&str> = Kind::ALL.iter().map(|k| k.name()).collect();
        format!("unknown function `{name}`: expected one of {}", all.join(", "))
    })
}

/// The functions `eval --batch` computes.
pub const BATCH_FUNCTIONS: [Kind; 6] =
    [Kind::Fk, Kind::Jacobian, Kind::MassMatrix, Kind::Rnea, Kind::Gravity, Kind::ForwardDynamics];

fn batch_function(name: &str) -> Result<Kind, String> {
    let kind = function(name)?;
    if BATCH_FUNCTIONS.contains(&kind) {
        return Ok(kind);
    }
    let names: Vec<&str> = BATCH_FUNCTIONS.iter().map(|k| k.name()).collect();
    Err(format!("`--batch` computes one of {}, not `{name}`", names.join(", ")))
}

/// A tolerance [`Snapping::new`] accepts.
fn snap(text: &str) -> Result<f64, String> {
    let tolerance = text.trim().parse::<f64>().map_err(|_| format!("`{text}` is not a number"))?;
    Snapping::new(tolerance).map_err(|e| e.to_string())?;
    Ok(tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn parse(line: &str) -> Result<Option<Command>, String> {
        let args = std::iter::once("articulate").chain(line.split_whitespace());
        Cli::try_parse_from(args).map(|cli| cli.command).map_err(|e| e.to_string())
    }

    #[test]
    fn the_declaration_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn eval_arguments() {
        let Ok(Some(Command::Eval(e))) =
            parse("eval r.urdf --q=-1,2.5e-1 --qd -0.5,1 --json --lock a=1 --lock=b=-2 --tip t")
        else {
            panic!("not eval")
        };
        assert_eq!(e.q, Some(vec![-1.0, 0.25]));
        assert_eq!(e.qd, Some(vec![-0.5, 1.0]));
        assert_eq!(e.qdd, None);
        assert!(e.json);
        assert_eq!(e.model.file, PathBuf::from("r.urdf"));
        assert_eq!(e.model.tip.as_deref(), Some("t"));
        assert_eq!(e.model.lock, [("a".to_string(), 1.0), ("b".to_string(), -2.0)]);
    }

    #[test]
    fn eval_batch_arguments() {
        let Ok(Some(Command::Eval(e))) = parse("eval r.urdf --batch s.csv --function mass_matrix --output m.csv")
        else {
            panic!("not eval")
        };
        assert_eq!((e.q, e.batch, e.function), (None, Some(PathBuf::from("s.csv")), Kind::MassMatrix));
        assert_eq!(e.output, Some(PathBuf::from("m.csv")));
        let Ok(Some(Command::Eval(e))) = parse("eval r.urdf --batch s.csv") else { panic!("not eval") };
        assert_eq!(e.function, Kind::Rnea);
    }

    #[test]
    fn expand_arguments() {
        let Ok(Some(Command::Expand(e))) = parse("expand r.toml --functions fk,rnea --scalar f32") else {
            panic!("not expand")
        };
        assert_eq!(e.functions, Some(vec![Kind::Fk, Kind::Rnea]));
        assert_eq!(e.scalar, Scalar::F32);
        assert_eq!(e.snap, SNAP_TOLERANCE);
        assert!(matches!(parse("expand r.toml"), Ok(Some(Command::Expand(ExpandArgs { functions: None, .. })))));
    }

    #[test]
    fn errors() {
        let err = |line: &str| parse(line).unwrap_err();
        assert!(err("frobnicate x").contains("unrecognized subcommand 'frobnicate'"));
        assert!(err("inspect x --q 1").contains("unexpected argument '--q'"));
        assert!(err("inspect x --json").contains("unexpected argument '--json'"));
        assert!(err("eval x --q 1,zz").contains("'--q <Q1,Q2,...>': value 2: `zz` is not a number"));
        assert!(err("eval x --q 1,,2").contains("value 2: a value is missing"));
        assert!(err("eval x --q 1,nan").contains("`nan` is not a finite number"));
        assert!(err("eval x --q").contains("a value is required for '--q <Q1,Q2,...>'"));
        assert!(err("eval x --q --json").contains("'--q <Q1,Q2,...>': expected numbers, not `--json`"));
        assert!(err("eval x").contains("--q <Q1,Q2,...>"));
        assert!(err("eval --q 1").contains("<FILE>"));
        assert!(err("eval x y --q 1").contains("unexpected argument 'y'"));
        assert!(err("eval x --q 1 --q 2").contains("cannot be used multiple times"));
        assert!(err("inspect x --lock j").contains("expected JOINT=VALUE"));
        assert!(err("inspect x --lock j=abc").contains("`abc` is not a number"));
        assert!(err("expand x --scalar f16").contains("expected f32 or f64"));
        assert!(err("expand x --functions fk,fly").contains("unknown function `fly`"));
        assert!(err("expand x --snap nan").contains("must be ≥ 0"));
        assert!(err("expand x --snap -1").contains("must be ≥ 0"));
        assert!(err("expand x --snap 1e-3").contains("too large"));
        assert!(err("eval x --batch s.csv --q 1").contains("cannot be used with"));
        assert!(err("eval x --function fk").contains("--batch"));
        assert!(err("eval x --batch s.csv --function coriolis").contains("computes one of fk, jacobian"));
        assert!(err("eval x --batch s.csv --function fly").contains("unknown function `fly`"));
    }
}
