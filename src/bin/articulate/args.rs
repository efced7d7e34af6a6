//! Command-line parsing, by hand.

use articulate::runtime::model::urdf::UrdfOptions;
use std::path::PathBuf;

/// A parsed command line.
#[derive(Debug)]
pub enum Command {
    Help,
    Inspect(ModelArgs),
    Eval(EvalArgs),
    Expand(ExpandArgs),
}

/// `expand`'s arguments.
#[derive(Debug)]
pub struct ExpandArgs {
    pub model: ModelArgs,
    pub name: Option<String>,
    pub scalar: Option<String>,
    pub functions: Option<Vec<String>>,
    pub snap: Option<f64>,
}

/// Which model to load: the file and the URDF options.
#[derive(Debug)]
pub struct ModelArgs {
    pub file: PathBuf,
    pub options: UrdfOptions,
}

/// `eval`'s arguments.
#[derive(Debug)]
pub struct EvalArgs {
    pub model: ModelArgs,
    pub q: Vec<f64>,
    pub qd: Option<Vec<f64>>,
    pub qdd: Option<Vec<f64>>,
    pub frame: Option<String>,
    pub json: bool,
}

const HINT: &str = "(see `articulate --help`)";

/// Parses the arguments after the program name.
pub fn parse(args: &[String]) -> Result<Command, String> {
    let Some((command, rest)) = args.split_first() else {
        return Ok(Command::Help);
    };
    if rest.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(Command::Help);
    }
    match command.as_str() {
        "--help" | "-h" | "help" => Ok(Command::Help),
        "inspect" => {
            let p = Parsed::new("inspect", rest, &[])?;
            Ok(Command::Inspect(p.model_args()?))
        }
        "eval" => {
            let mut p = Parsed::new("eval", rest, &["--q", "--qd", "--qdd", "--frame"])?;
            let q = p.take("--q").ok_or_else(|| format!("`eval` needs the joint positions: --q Q1,Q2,... {HINT}"))?;
            let q = numbers("--q", &q)?;
            let qd = p.take("--qd").map(|v| numbers("--qd", &v)).transpose()?;
            let qdd = p.take("--qdd").map(|v| numbers("--qdd", &v)).transpose()?;
            let frame = p.take("--frame");
            let json = p.json;
            Ok(Command::Eval(EvalArgs { model: p.model_args()?, q, qd, qdd, frame, json }))
        }
        "expand" => {
            let mut p = Parsed::new("expand", rest, &["--name", "--scalar", "--functions", "--snap"])?;
            let name = p.take("--name");
            let scalar = p.take("--scalar");
            let functions = p.take("--functions").map(|f| f.split(',').map(|s| s.trim().to_string()).collect());
            let snap = p.take("--snap").map(|s| number("--snap", &s)).transpose()?;
            Ok(Command::Expand(ExpandArgs { model: p.model_args()?, name, scalar, functions, snap }))
        }
        other if other.starts_with('-') => Err(format!("unknown option `{other}`: expected a command {HINT}")),
        other => Err(format!("unknown command `{other}`: the commands are `inspect`, `eval` and `expand` {HINT}")),
    }
}

/// The options of one command, checked against the ones it takes.
struct Parsed {
    command: &'static str,
    file: Option<String>,
    root: Option<String>,
    tip: Option<String>,
    lock: Vec<(String, f64)>,
    json: bool,
    /// Single-valued options of the command, by flag.
    values: Vec<(&'static str, String)>,
}

impl Parsed {
    fn new(command: &'static str, args: &[String], flags: &[&'static str]) -> Result<Self, String> {
        let mut p = Parsed { command, file: None, root: None, tip: None, lock: vec![], json: false, values: vec![] };
        let mut args = args.iter().peekable();
        let mut positional_only = false;
        while let Some(arg) = args.next() {
            if positional_only || !arg.starts_with('-') || arg == "-" {
                if let Some(file) = &p.file {
                    return Err(format!("unexpected argument `{arg}`: `{command}` takes one FILE (already `{file}`)"));
                }
                p.file = Some(arg.clone());
                continue;
            }
            if arg == "--" {
                positional_only = true;
                continue;
            }
            let (flag, inline) = match arg.split_once('=') {
                Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
                _ => (arg.as_str(), None),
            };
            if flag == "--json" && command == "eval" {
                if inline.is_some() {
                    return Err("`--json` takes no value".into());
                }
                p.json = true;
                continue;
            }
            let known = ["--root", "--tip", "--lock"].contains(&flag) || flags.contains(&flag);
            if !known {
                return Err(format!("unknown option `{flag}` for `{command}` {HINT}"));
            }
            let value = match inline {
                Some(v) => v,
                // A value never starts with `--` (negative numbers start with one dash).
                None => match args.next_if(|v| !v.starts_with("--")) {
                    Some(v) => v.clone(),
                    None => return Err(format!("option `{flag}` needs a value {HINT}")),
                },
            };
            match flag {
                "--root" => set_once(&mut p.root, flag, value)?,
                "--tip" => set_once(&mut p.tip, flag, value)?,
                "--lock" => p.lock.push(lock(&value)?),
                _ => {
                    let flag = flags.iter().copied().find(|f| *f == flag).unwrap_or("");
                    if p.values.iter().any(|(f, _)| *f == flag) {
                        return Err(format!("option `{flag}` is given twice"));
                    }
                    p.values.push((flag, value));
                }
            }
        }
        Ok(p)
    }

    fn take(&mut self, flag: &str) -> Option<String> {
        let i = self.values.iter().position(|(f, _)| *f == flag)?;
        Some(self.values.swap_remove(i).1)
    }

    fn model_args(self) -> Result<ModelArgs, String> {
        let file = self.file.ok_or_else(|| format!("`{}` needs a FILE (URDF or DH TOML) {HINT}", self.command))?;
        Ok(ModelArgs {
            file: file.into(),
            options: UrdfOptions { root: self.root, tip: self.tip, lock: self.lock, ..Default::default() },
        })
    }
}

fn set_once(slot: &mut Option<String>, flag: &str, value: String) -> Result<(), String> {
    if slot.is_some() {
        return Err(format!("option `{flag}` is given twice"));
    }
    *slot = Some(value);
    Ok(())
}

/// `JOINT=VALUE`.
fn lock(spec: &str) -> Result<(String, f64), String> {
    match spec.split_once('=') {
        Some((joint, value)) if !joint.trim().is_empty() => {
            Ok((joint.trim().to_string(), number(&format!("`--lock {spec}`"), value)?))
        }
        _ => Err(format!("`--lock {spec}`: expected JOINT=VALUE, e.g. --lock panda_finger_joint1=0")),
    }
}

fn number(what: &str, text: &str) -> Result<f64, String> {
    let text = text.trim();
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("{what}: `{text}` is not a finite number")),
        Err(_) if text.is_empty() => Err(format!("{what}: a value is missing")),
        Err(_) => Err(format!("{what}: `{text}` is not a number")),
    }
}

/// A comma-separated list of numbers.
fn numbers(flag: &str, text: &str) -> Result<Vec<f64>, String> {
    if text.trim().is_empty() {
        return Ok(vec![]);
    }
    text.split(',').enumerate().map(|(i, x)| number(&format!("`{flag}` value {}", i + 1), x)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(line: &str) -> Vec<String> {
        line.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn eval_arguments() {
        let Command::Eval(e) =
            parse(&args("eval r.urdf --q=-1,2.5e-1 --qd -0.5,1 --json --lock a=1 --lock=b=-2 --tip t")).unwrap()
        else {
            panic!("not eval")
        };
        assert_eq!(e.q, [-1.0, 0.25]);
        assert_eq!(e.qd, Some(vec![-0.5, 1.0]));
        assert_eq!(e.qdd, None);
        assert!(e.json);
        assert_eq!(e.model.file, PathBuf::from("r.urdf"));
        assert_eq!(e.model.options, UrdfOptions::tip("t").lock("a", 1.0).lock("b", -2.0));
    }

    #[test]
    fn help() {
        assert!(matches!(parse(&[]), Ok(Command::Help)));
        assert!(matches!(parse(&args("--help")), Ok(Command::Help)));
        assert!(matches!(parse(&args("eval x --help")), Ok(Command::Help)));
    }

    #[test]
    fn errors() {
        let err = |line: &str| parse(&args(line)).unwrap_err();
        assert!(err("frobnicate x").contains("unknown command `frobnicate`"));
        assert!(err("inspect x --q 1").contains("unknown option `--q` for `inspect`"));
        assert!(err("inspect x --json").contains("unknown option `--json`"));
        assert!(err("eval x --q 1,zz").contains("`--q` value 2: `zz` is not a number"));
        assert!(err("eval x --q 1,,2").contains("`--q` value 2: a value is missing"));
        assert!(err("eval x --q 1,nan").contains("not a finite number"));
        assert!(err("eval x --q").contains("option `--q` needs a value"));
        assert!(err("eval x --q --json").contains("option `--q` needs a value"));
        assert!(err("eval x").contains("needs the joint positions"));
        assert!(err("eval --q 1").contains("needs a FILE"));
        assert!(err("eval x y --q 1").contains("unexpected argument `y`"));
        assert!(err("eval x --q 1 --q 2").contains("given twice"));
        assert!(err("inspect x --lock j").contains("expected JOINT=VALUE"));
        assert!(err("inspect x --lock j=abc").contains("`abc` is not a number"));
    }
}
