//! The `articulate` binary, run as a user would: `inspect` reports the model,
//! `eval --json` reproduces the Pinocchio oracle (`tests/oracle/`), and bad
//! arguments exit with code 2 and a message.

use serde_json::Value;
use std::process::{Command, Output};

const TOL: f64 = 1e-9;

/// A path from the repository root.
fn root(path: &str) -> String {
    format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))
}

const PANDA_OPTIONS: [&str; 6] =
    ["--tip", "panda_hand_tcp", "--lock", "panda_finger_joint1=0", "--lock", "panda_finger_joint2=0"];

fn articulate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_articulate")).args(args).output().expect("the binary runs")
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// Runs and expects success; returns stdout.
fn ok(args: &[&str]) -> String {
    let out = articulate(args);
    assert_eq!(out.status.code(), Some(0), "articulate {args:?} failed:\n{}", stderr(&out));
    stdout(&out)
}

/// Runs and expects exit code 2 with `error: ` on stderr; returns stderr.
fn fails(args: &[&str]) -> String {
    let out = articulate(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "articulate {args:?}: stdout {} stderr {err}", stdout(&out));
    assert!(err.starts_with("error: "), "articulate {args:?}: {err}");
    assert!(!err.contains("panicked"), "articulate {args:?}: {err}");
    assert!(out.stdout.is_empty(), "articulate {args:?} printed on stdout: {}", stdout(&out));
    err
}

fn oracle(robot: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(root(&format!("tests/oracle/{robot}.json"))).unwrap()).unwrap()
}

/// A JSON number, list or list of lists, flattened row by row.
fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(flat).collect(),
        x => vec![x.as_f64().unwrap_or_else(|| panic!("not a number: {x}"))],
    }
}

fn shape(v: &Value) -> Vec<usize> {
    match v {
        Value::Array(items) => {
            let mut s = vec![items.len()];
            s.extend(items.first().map(shape).unwrap_or_default());
            s
        }
        _ => vec![],
    }
}

/// `1,2,3` with every digit of every number (Rust prints f64 so that it reads back exactly).
fn arg(v: &Value) -> String {
    flat(v).iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",")
}

fn names(v: &Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|n| n.as_str().unwrap().to_string()).collect()
}

/// `eval --json` at the first oracle sample equals the oracle to `TOL`.
fn eval_matches_oracle(robot: &str, file: &str, options: &[&str]) {
    let o = oracle(robot);
    let s = &o["samples"][0];
    let (q, qd, qdd) = (arg(&s["q"]), arg(&s["qd"]), arg(&s["qdd"]));
    let mut args = vec!["eval", file, "--q", &q, "--qd", &qd, "--qdd", &qdd, "--json"];
    args.extend(options);
    let out: Value = serde_json::from_str(&ok(&args)).expect("--json prints one JSON object");
    assert_eq!(names(&out["joint_names"]), names(&o["joint_names"]), "{robot}: joint order");
    assert_eq!(out["frame"], o["tip_frame"], "{robot}: frame");
    for key in ["q", "qd", "qdd"] {
        assert_eq!(flat(&out[key]), flat(&s[key]), "{robot}: {key} is echoed exactly");
    }
    let n = flat(&s["q"]).len();
    for (key, expected, dims) in [
        ("pose", "tip_pose", vec![4, 4]),
        ("jacobian", "jacobian", vec![6, n]),
        ("mass_matrix", "mass_matrix", vec![n, n]),
        ("rnea", "rnea_tau", vec![n]),
        ("gravity", "gravity_tau", vec![n]),
    ] {
        assert_eq!(shape(&out[key]), dims, "{robot}: shape of {key}");
        let (got, want) = (flat(&out[key]), flat(&s[expected]));
        let err = got.iter().zip(&want).map(|(g, e)| (g - e).abs()).fold(0.0, f64::max);
        assert!(err <= TOL, "{robot}: {key} off by {err:e}\n got {got:?}\n expected {want:?}");
    }
    // qd and qdd default to zeros: RNEA is then the gravity torque.
    let mut args = vec!["eval", file, "--q", &q, "--json"];
    args.extend(options);
    let out: Value = serde_json::from_str(&ok(&args)).unwrap();
    assert_eq!(flat(&out["qd"]), vec![0.0; n]);
    let err = flat(&out["rnea"]).iter().zip(flat(&s["gravity_tau"])).map(|(g, e)| (g - e).abs()).fold(0.0, f64::max);
    assert!(err <= TOL, "{robot}: rnea at rest is not gravity (off by {err:e})");
}

/// The number after `label` on its line.
fn number_after(text: &str, label: &str) -> f64 {
    let line = text.lines().find(|l| l.starts_with(label)).unwrap_or_else(|| panic!("no `{label}` in\n{text}"));
    line[label.len()..].split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn inspect_puma560() {
    let file = root("robots/descriptions/puma560.toml");
    let out = ok(&["inspect", &file]);
    let o = oracle("puma560");
    assert!(out.contains("robot: puma560"), "{out}");
    assert!(out.lines().any(|l| l == "DoF: 6"), "{out}");
    assert!(out.contains("tip frame: link6"), "{out}");
    for name in names(&o["joint_names"]) {
        assert!(out.contains(&format!("{name} (q[")), "joint {name} missing:\n{out}");
    }
    assert!(out.contains("joint2 (q[1]): revolute, axis [0, 0, 1], limits [-0.785398, 3.92699] rad"), "{out}");
    assert!(out.contains("carries 17.4 kg"), "{out}");
    assert!((number_after(&out, "total mass: ") - o["total_mass"].as_f64().unwrap()).abs() < 1e-9, "{out}");
    assert!(out.contains("gravity: [0, 0, -9.81]"), "{out}");
    let warning = out.lines().find(|l| l.starts_with("warning: ") && l.contains("link1")).unwrap_or("");
    assert!(warning.contains("triangle inequality"), "no triangle-inequality warning for link1:\n{out}");
    // each joint is indented one step deeper than its parent (a chain)
    let indent = |name: &str| {
        let line = out.lines().find(|l| l.trim_start().starts_with(&format!("{name} (q["))).unwrap();
        line.len() - line.trim_start().len()
    };
    assert!(indent("joint1") < indent("joint2") && indent("joint2") < indent("joint6"));
}

#[test]
fn inspect_panda() {
    let file = root("robots/descriptions/panda.urdf");
    let mut args = vec!["inspect", &file];
    args.extend(PANDA_OPTIONS);
    let out = ok(&args);
    let o = oracle("panda");
    assert!(out.lines().any(|l| l == "DoF: 7"), "{out}");
    assert!(out.contains("base frame: panda_link0"), "{out}");
    assert!(out.contains("tip frame: panda_hand_tcp (on panda_joint7)"), "{out}");
    for name in names(&o["joint_names"]) {
        assert!(out.contains(&format!("{name} (q[")), "joint {name} missing:\n{out}");
    }
    assert!(!out.contains("panda_finger_joint1 (q["), "a locked joint is not a DoF:\n{out}");
    assert!(out.contains("locked joints: panda_finger_joint1 = 0, panda_finger_joint2 = 0"), "{out}");
    let mass = number_after(&out, "total mass: ");
    assert!((mass - o["total_mass"].as_f64().unwrap()).abs() < 1e-4, "{out}");
    let finger = out.lines().map(str::trim).find(|l| l.starts_with("panda_leftfinger ")).unwrap_or("");
    assert!(finger.ends_with(" on panda_joint7"), "frames and their joints:\n{out}");
    assert!(!out.contains("warning: "), "{out}");
}

#[test]
fn eval_puma560_matches_the_oracle() {
    eval_matches_oracle("puma560", &root("robots/descriptions/puma560.toml"), &[]);
}

#[test]
fn eval_panda_matches_the_oracle() {
    eval_matches_oracle("panda", &root("robots/descriptions/panda.urdf"), &PANDA_OPTIONS);
}

#[test]
fn eval_text_and_other_frames() {
    let file = root("robots/descriptions/puma560.toml");
    let out = ok(&["eval", &file, "--q", "0.1,0.2,0.3,0.4,0.5,0.6"]);
    for part in ["pose of `link6`", "Jacobian of `link6`", "mass matrix M(q)", "rnea", "gravity"] {
        assert!(out.contains(part), "no {part}:\n{out}");
    }
    // --frame: the base frame never moves; `=` works as a separator
    let out: Value =
        serde_json::from_str(&ok(&["eval", &file, "--q=0.1,0.2,0.3,0.4,0.5,0.6", "--frame=link0", "--json"])).unwrap();
    assert_eq!(out["frame"], "link0");
    assert_eq!(flat(&out["pose"]), flat(&serde_json::json!([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])));
    assert!(flat(&out["jacobian"]).iter().all(|&x| x == 0.0));
}

#[test]
fn help() {
    for args in [&[][..], &["--help"], &["help"]] {
        let out = ok(args);
        assert!(out.contains("Usage: articulate") && out.contains("--version"), "{out}");
        for command in ["inspect", "eval", "expand"] {
            assert!(out.lines().any(|l| l.trim_start().starts_with(command)), "no `{command}`:\n{out}");
        }
    }
    for (command, flags) in [
        ("inspect", &["--root", "--tip", "--lock"][..]),
        ("eval", &["--q <Q1,Q2,...>", "--qd", "--qdd", "--frame", "--json", "--tip", "--lock"]),
        ("expand", &["--name", "--scalar", "--functions", "--derivatives", "--snap", "--root", "--tip", "--lock"]),
    ] {
        for help in [&[command, "--help"][..], &[command, "-h"], &["help", command]] {
            let out = ok(help);
            assert!(out.contains(&format!("Usage: articulate {command} ")), "{help:?}:\n{out}");
            for flag in flags {
                assert!(out.contains(flag), "{help:?}: no {flag}:\n{out}");
            }
        }
    }
    let out = ok(&["eval", "--help"]);
    assert!(out.contains("geometric Jacobian") && out.contains("Joint positions, one per degree of freedom"), "{out}");
}

#[test]
fn version() {
    assert_eq!(ok(&["--version"]), format!("articulate {}\n", env!("CARGO_PKG_VERSION")));
}

/// `--q=-0.5,...` and `--q -0.5,...`: a value may start with a minus sign.
#[test]
fn negative_values_after_a_space_or_an_equals_sign() {
    let file = root("robots/descriptions/puma560.toml");
    let q = "-0.5,1,-0.25,0.1,-1e-1,2";
    let joined = ok(&["eval", &file, &format!("--q={q}"), &format!("--qd={q}"), "--json"]);
    let spaced = ok(&["eval", &file, "--q", q, "--qd", q, "--json"]);
    assert_eq!(joined, spaced);
    let out: Value = serde_json::from_str(&spaced).unwrap();
    assert_eq!(flat(&out["q"]), [-0.5, 1.0, -0.25, 0.1, -0.1, 2.0]);
    assert_eq!(flat(&out["qd"]), flat(&out["q"]));
}

/// `--tip` on a DH table picks one of its frames: the pose is `--frame`'s.
#[test]
fn tip_of_a_dh_table() {
    let file = root("robots/descriptions/puma560.toml");
    let q = "0.1,-0.2,0.3,-0.4,0.5,-0.6";
    let tip: Value = serde_json::from_str(&ok(&["eval", &file, "--tip", "link3", "--q", q, "--json"])).unwrap();
    let frame: Value = serde_json::from_str(&ok(&["eval", &file, "--frame", "link3", "--q", q, "--json"])).unwrap();
    assert_eq!(tip["frame"], "link3");
    assert_eq!(tip["pose"], frame["pose"]);
    assert_eq!(tip["jacobian"], frame["jacobian"]);
    let out = ok(&["inspect", &file, "--tip", "link3"]);
    assert!(out.contains("tip frame: link3 (on joint3)"), "{out}");
}

/// Usage errors are clap's (exit code 2); nothing panics, whatever the arguments.
#[test]
fn usage_errors() {
    let puma = root("robots/descriptions/puma560.toml");
    let err = fails(&["eval", &puma, "--q", "0,0,0,0,0,0", "--speed", "3"]);
    assert!(err.contains("unexpected argument '--speed' found") && err.contains("Usage: articulate eval"), "{err}");
    let err = fails(&["eval", &puma, "--q", "0,0,zero,0,0,0"]);
    assert!(err.contains("invalid value '0,0,zero,0,0,0' for '--q <Q1,Q2,...>': value 3: `zero` is not a number"));
    let err = fails(&["eval", &puma, "--q", "0,0,0,0,0,0", "--qdd", "1,,"]);
    assert!(err.contains("'--qdd <QDD1,...>': value 2: a value is missing"), "{err}");
    for args in [
        &["eval", &puma, "--q", ",,"][..],
        &["eval", &puma, "--q", "0,0,0,0,0,inf"],
        &["eval", &puma, "--q"],
        &["eval", &puma, "--q", "0,0,0,0,0,0", "--q", "0,0,0,0,0,0"],
        &["eval", "", "--q", "0"],
        &["inspect", ""],
        &["inspect", &puma, "--lock", "=1"],
        &["expand", &puma, "--snap", "nan"],
        &["expand", &puma, "--snap", "1e-3"],
        &["expand", &puma, "--snap", "-1"],
        &["expand", &puma, "--snap", "x"],
        &["expand", &puma, "--scalar", "f16"],
        &["--frobnicate"],
    ] {
        fails(args);
    }
    let err = fails(&["expand", &puma, "--snap", "1e-3"]);
    assert!(err.contains("too large"), "{err}");
}

#[cfg(unix)]
#[test]
fn arguments_that_are_not_utf8() {
    use std::ffi::OsStr;
    use std::os::unix::ffi::OsStrExt;
    let bad = OsStr::from_bytes(b"link\xff");
    let puma = root("robots/descriptions/puma560.toml");
    let (inspect, tip) = (OsStr::new("inspect"), OsStr::new("--tip"));
    for args in [&[inspect, OsStr::new(&puma), tip, bad][..], &[bad], &[inspect, bad]] {
        let out = Command::new(env!("CARGO_BIN_EXE_articulate")).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("error: ") && !err.contains("panicked"), "{args:?}: {err}");
    }
}

/// `articulate expand robot.urdf | head`: a closed pipe is not an error (the
/// Panda's expansion is larger than a pipe's buffer).
#[cfg(unix)]
#[test]
fn a_closed_stdout_is_not_an_error() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_articulate"))
        .args(["expand", &root("robots/descriptions/panda.urdf")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn errors_exit_with_code_2_and_say_why() {
    let puma = root("robots/descriptions/puma560.toml");
    let panda = root("robots/descriptions/panda.urdf");
    let err = fails(&["eval", &puma, "--q", "0.1,0.2,0.3"]);
    assert!(err.contains("`--q` has 3 values, but the robot has 6 degrees of freedom"), "{err}");
    let err = fails(&["eval", &puma, "--q", "0,0,0,0,0,0", "--qd", "1"]);
    assert!(err.contains("`--qd` has 1 value,"), "{err}");
    let err = fails(&["eval", &puma, "--q", "0,0,0,0,0,0", "--speed", "3"]);
    assert!(err.contains("unexpected argument '--speed'"), "{err}");
    let err = fails(&["inspect", &puma, "--json"]);
    assert!(err.contains("unexpected argument '--json'") && err.contains("Usage: articulate inspect"), "{err}");
    let err = fails(&["eval", &puma, "--q", "0,0,zero,0,0,0"]);
    assert!(err.contains("`zero` is not a number"), "{err}");
    let err = fails(&["eval", &puma]);
    assert!(err.contains("--q"), "{err}");
    let err = fails(&["eval", &puma, "--q", "0,0,0,0,0,0", "--frame", "flange"]);
    assert!(err.contains("unknown frame `flange`"), "{err}");
    let missing = root("robots/descriptions/no_such_robot.urdf");
    let err = fails(&["inspect", &missing]);
    assert!(err.contains("no_such_robot.urdf") && err.contains("cannot read"), "{err}");
    let err = fails(&["eval", &missing, "--q", "0"]);
    assert!(err.contains("no_such_robot.urdf"), "{err}");
    let err = fails(&["inspect", &panda, "--lock", "panda_finger_joint9=0"]);
    assert!(err.contains("panda.urdf") && err.contains("panda_finger_joint9"), "{err}");
    let err = fails(&["inspect", &puma, "--root", "link1"]);
    assert!(err.contains("puma560.toml") && err.contains("URDF files only"), "{err}");
    let err = fails(&["inspect", &puma, "--tip", "link9"]);
    assert!(err.contains("puma560.toml") && err.contains("unknown frame `link9`"), "{err}");
    let err = fails(&["inspect"]);
    assert!(err.contains("required arguments were not provided") && err.contains("<FILE>"), "{err}");
    let err = fails(&["simulate", &puma]);
    assert!(err.contains("unrecognized subcommand 'simulate'"), "{err}");
}

#[test]
fn expand_prints_the_generated_code_and_its_operation_counts() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_articulate"))
        .args(["expand", &root("robots/descriptions/planar2r.toml"), "--name", "Arm"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let code = String::from_utf8(out.stdout).unwrap();
    assert!(code.contains("pub struct Arm;"), "{code}");
    assert!(code.contains("impl ::articulate::runtime::Robot<2usize> for Arm"), "{code}");
    assert!(code.contains("pub fn mass_matrix("), "{code}");
    assert!(code.contains("// mass_matrix"), "{code}");
    assert!(code.contains("sin_cos_all(["), "{code}");
    let f32_code = std::process::Command::new(env!("CARGO_BIN_EXE_articulate"))
        .args(["expand", &root("robots/descriptions/planar2r.toml"), "--scalar", "f32", "--functions", "gravity"])
        .output()
        .unwrap();
    let code = String::from_utf8(f32_code.stdout).unwrap();
    assert!(
        code.contains("pub fn gravity(") && code.contains("q: &[f32; 2usize]") && !code.contains("fn rnea"),
        "{code}"
    );
    let with_derivatives = std::process::Command::new(env!("CARGO_BIN_EXE_articulate"))
        .args(["expand", &root("robots/descriptions/planar2r.toml"), "--derivatives"])
        .output()
        .unwrap();
    let code = String::from_utf8(with_derivatives.stdout).unwrap();
    assert!(code.contains("impl ::articulate::runtime::Derivatives<2usize> for Planar2r"), "{code}");
    // the counts of every function, the derivatives' with them
    assert!(
        code.contains(
            "// rnea_derivatives                  21      12     3     0        2  forward mode of classical"
        ),
        "{code}"
    );
    assert!(code.contains("// forward_dynamics_derivatives      58      48     4     1        5"), "{code}");
    assert!(code.contains("pub fn inverse_mass_matrix(") && code.contains("pub fn gravity_derivatives("), "{code}");
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_articulate"))
        .args(["expand", &root("robots/descriptions/planar2r.toml"), "--functions", "fly"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown function `fly`"));
}

/// `articulate poe` writes any chain as a PoE table that every command reads
/// back: `eval` on it gives the URDF's pose and Jacobian.
#[test]
fn poe_writes_a_table_the_commands_read_back() {
    let urdf = root("robots/descriptions/ur5.urdf");
    let table = ok(&["poe", &urdf, "--tip", "tool0"]);
    assert!(table.contains("frame = \"space\"") && table.contains("screw = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]"), "{table}");
    let dir = std::env::temp_dir().join(format!("articulate-poe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("ur5_poe.toml");
    std::fs::write(&file, &table).unwrap();
    let q = "--q=0.3,-1.2,0.8,0.1,-0.7,2.0";
    let json = |args: &[&str]| -> Value { serde_json::from_str(&ok(args)).unwrap() };
    let (a, b) =
        (json(&["eval", &urdf, "--tip", "tool0", q, "--json"]), json(&["eval", file.to_str().unwrap(), q, "--json"]));
    for key in ["pose", "jacobian", "mass_matrix", "rnea", "gravity"] {
        for (x, y) in flat(&a[key]).iter().zip(flat(&b[key])) {
            assert!((x - y).abs() < 1e-12 * x.abs().max(1.0), "{key}: {x} vs {y}");
        }
    }
    let err = fails(&["poe", &root("robots/descriptions/panda.urdf")]);
    assert!(err.contains("is not on the chain from the base to the tip"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--floating`: `eval --json` equals the floating-base oracle at a sample
/// (Pinocchio's layout), `inspect` counts the base, and the fixed-base
/// commands refuse the flag.
#[test]
fn floating_base() {
    let file = root("tests/data/anymal_c.urdf");
    let o = oracle("floating/anymal_c");
    let s = &o["samples"][0];
    let foot = o["frames"][0].as_str().unwrap();
    let (q, qd, qdd) = (arg(&s["q"]), arg(&s["qd"]), arg(&s["qdd"]));
    let args = ["eval", &file, "--floating", "--q", &q, "--qd", &qd, "--qdd", &qdd, "--frame", foot, "--json"];
    let out: Value = serde_json::from_str(&ok(&args)).unwrap();
    assert_eq!(names(&out["joint_names"]), names(&o["joint_names"]));
    for (key, expected, dims) in [
        ("pose", &s["frame_poses"][0], vec![4, 4]),
        ("jacobian", &s["frame_jacobians"][0], vec![6, 18]),
        ("mass_matrix", &s["mass_matrix"], vec![18, 18]),
        ("rnea", &s["rnea_tau"], vec![18]),
        ("gravity", &s["gravity_tau"], vec![18]),
    ] {
        assert_eq!(shape(&out[key]), dims, "shape of {key}");
        let (got, want) = (flat(&out[key]), flat(expected));
        let err = got.iter().zip(&want).map(|(g, e)| (g - e).abs() / e.abs().max(1.0)).fold(0.0, f64::max);
        assert!(err <= TOL, "{key} off by {err:e}");
    }
    let text = ok(&["inspect", &file, "--floating"]);
    assert!(text.contains("DoF: 18 (12 joints, 6 of the floating base; q has 19 entries)"), "{text}");
    let total = o["total_mass"].as_f64().unwrap();
    assert!((number_after(&text, "total mass:") - total).abs() < 1e-4, "{text}");
    let err = fails(&["eval", &file, "--floating", "--q", "0,0,0,0,0,0,1"]);
    assert!(err.contains("`--q` has 7 values, but the robot has 19 configuration entries (base_x, "), "{err}");
    let err = fails(&["eval", &file, "--floating", "--q", &q, "--qd", &format!("{qd},0")]);
    assert!(err.contains("`--qd` has 19 values, but the robot has 18 velocity entries (base_vx, "), "{err}");
    let mut bad: Vec<f64> = flat(&s["q"]);
    bad[6] *= 2.0;
    let bad = bad.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    assert!(fails(&["eval", &file, "--floating", "--q", &bad]).contains("must be a unit quaternion"));
    assert!(fails(&["poe", &file, "--floating"]).contains("`poe` reads fixed-base models only"));
    let text = ok(&["expand", &file, "--floating", "--frames", "LF_FOOT,RH_FOOT"]);
    assert!(text.contains("12 joints on a floating base, nq = 19, nv = 18"), "{text}");
    assert!(text.contains("impl ::articulate::runtime::FloatingRobot<12usize, 19usize, 18usize> for Anymal"), "{text}");
    assert!(text.contains("FRAME_NAMES: [&'static str; 2usize] = [\"LF_FOOT\", \"RH_FOOT\"];"), "{text}");
    assert!(fails(&["expand", &file, "--floating", "--frames", "LF_FOT"]).contains("no frame `LF_FOT`"));
    let text = ok(&["expand", &file, "--floating", "--frames", "LF_FOOT", "--derivatives"]);
    assert!(text.contains("impl ::articulate::runtime::FloatingDerivatives<12usize, 19usize, 18usize>"), "{text}");
    assert!(text.contains("rnea_derivatives"), "{text}");
    assert!(fails(&["expand", &file, "--floating", "--functions", "rnea"]).contains("applies to fixed-base models"));
    let dh = root("robots/descriptions/puma560.toml");
    assert!(fails(&["inspect", &dh, "--floating"]).contains("apply to URDF files only"));
}

/// A CSV of the Panda oracle's samples: the header, then `args` of each sample.
fn oracle_csv(name: &str, o: &Value, args: &[(&str, &str)]) -> String {
    let joints = names(&o["joint_names"]);
    let header: Vec<String> = args.iter().flat_map(|(a, _)| joints.iter().map(move |j| format!("{a}_{j}"))).collect();
    let mut text = header.join(",") + "\n";
    for s in o["samples"].as_array().unwrap() {
        let row: Vec<String> = args.iter().map(|(_, key)| arg(&s[*key])).collect();
        text += &(row.join(",") + "\n");
    }
    let path = format!("{}/{name}", env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The rows of a CSV after its header, as numbers.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect()
}

#[test]
fn eval_batch_matches_the_oracle() {
    let o = oracle("panda");
    let file = root("robots/descriptions/panda.urdf");
    let samples = o["samples"].as_array().unwrap();
    let rnea_csv = oracle_csv("panda_rnea.csv", &o, &[("q", "q"), ("qd", "qd"), ("qdd", "qdd")]);
    let fd_csv = oracle_csv("panda_fd.csv", &o, &[("q", "q"), ("qd", "qd"), ("tau", "aba_tau")]);
    let q_csv = oracle_csv("panda_q.csv", &o, &[("q", "q")]);
    for (function, csv, key) in [
        ("rnea", &rnea_csv, "rnea_tau"),
        ("forward_dynamics", &fd_csv, "aba_qdd"),
        ("mass_matrix", &q_csv, "mass_matrix"),
        ("jacobian", &q_csv, "jacobian"),
        ("gravity", &q_csv, "gravity_tau"),
    ] {
        let mut args = vec!["eval", &file, "--batch", csv, "--function", function];
        args.extend(PANDA_OPTIONS);
        let out = ok(&args);
        let got = rows(&out);
        assert_eq!(got.len(), samples.len(), "{function}: one row per state");
        for (row, s) in got.iter().zip(samples) {
            let want = flat(&s[key]);
            assert_eq!(row.len(), want.len(), "{function}: columns");
            let err = row.iter().zip(&want).map(|(g, e)| (g - e).abs() / e.abs().max(1.0)).fold(0.0, f64::max);
            assert!(err <= TOL, "{function} off by {err:e}");
        }
    }
    // the tip pose: position, then the rotation row by row; into a file with --output
    let output = format!("{}/panda_fk_out.csv", env!("CARGO_TARGET_TMPDIR"));
    let mut args = vec!["eval", &file, "--batch", &q_csv, "--function", "fk", "--output", &output];
    args.extend(PANDA_OPTIONS);
    let out = articulate(&args);
    assert!(out.stdout.is_empty() && stderr(&out).contains("fk at 20 states written to"), "{}", stderr(&out));
    let written = std::fs::read_to_string(&output).unwrap();
    assert!(written.starts_with("x,y,z,r11,r12,r13,r21"), "{written}");
    for (row, s) in rows(&written).iter().zip(samples) {
        let p = flat(&s["tip_pose"]);
        let want = [p[3], p[7], p[11], p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]];
        let err = row.iter().zip(&want).map(|(g, e)| (g - e).abs()).fold(0.0, f64::max);
        assert!(err <= TOL, "fk off by {err:e}");
    }
}

#[test]
fn eval_batch_rejects_bad_csv_with_a_clear_error() {
    let file = root("robots/descriptions/puma560.toml");
    let csv = |name: &str, text: &str| {
        let path = format!("{}/{name}", env!("CARGO_TARGET_TMPDIR"));
        std::fs::write(&path, text).unwrap();
        path
    };
    let header = "q_joint1,q_joint2,q_joint3,q_joint4,q_joint5,q_joint6";
    let run = |path: &str| fails(&["eval", &file, "--batch", path, "--function", "gravity"]);
    let err = run(&csv("wrong_header.csv", "q1,q2\n0,0\n"));
    assert!(
        err.contains("the header is `q1,q2`; expected one column per joint and argument:") && err.contains(header),
        "{err}"
    );
    let err = run(&csv("not_a_number.csv", &format!("{header}\n0,0,0,0,0,0\n0,0,x,0,0,0\n")));
    assert!(err.contains("line 3, column `q_joint3`: `x` is not a finite number"), "{err}");
    let err = run(&csv("short_row.csv", &format!("{header}\n0,0,0\n")));
    assert!(err.contains("short_row.csv") && err.contains("found record with 3 fields"), "{err}");
    let err = run(&csv("empty.csv", ""));
    assert!(err.contains("the header is ``"), "{err}");
    let err = run("/nonexistent/states.csv");
    assert!(err.contains("cannot read `/nonexistent/states.csv`"), "{err}");
    // rnea needs q, qd and qdd
    let err = fails(&["eval", &file, "--batch", &csv("q_only.csv", &format!("{header}\n0,0,0,0,0,0\n"))]);
    assert!(err.contains("qd_joint1") && err.contains("qdd_joint6"), "{err}");
}

/// A long run (100 000 states: the progress bar's threshold) writes every row,
/// and its progress bar stays off a stderr that is not a terminal.
#[test]
fn eval_batch_of_many_states() {
    let file = root("robots/descriptions/planar2r.toml");
    let mut text = String::from("q_joint1,q_joint2\n");
    for i in 0..100_000 {
        text += &format!("{},{}\n", (i % 628) as f64 * 0.01, 0.5);
    }
    let path = format!("{}/planar_many.csv", env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(&path, text).unwrap();
    let out = articulate(&["eval", &file, "--batch", &path, "--function", "gravity"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
    let rows = rows(&stdout(&out));
    assert_eq!(rows.len(), 100_000);
    assert_eq!(rows[628], rows[0], "the same state, the same torques");
    assert_ne!(rows[1], rows[0]);
}
