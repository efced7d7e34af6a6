//! The README's speed table, from the saved benchmark results:
//!
//! ```sh
//! cargo bench --bench generated && cargo bench --bench peers
//! bash ../shared/peers/pinocchio/run.sh 3        # optional: Pinocchio's columns
//! cargo run --release --example bench_table
//! ```
//!
//! Reads criterion's medians (`target/criterion/<group>/<id>/new/estimates.json`;
//! `CARGO_TARGET_DIR` is honoured): `<robot>/<op>/{generated,engine}` of
//! `benches/generated.rs` and `peers_<robot>/<op>/{generated,k,dynibo}` of
//! `benches/peers.rs`; and, when present, Pinocchio's `run<k>.tsv` in
//! `${ARTICULATE_PEERS_DIR:-/tmp/articulate-peers}/pinocchio/results/` (median
//! over the runs; its `RESULTS.md` when there is no TSV) and CasADi-generated
//! Pinocchio's `bench<k>.tsv` in `.../casadi/results/` (`bash
//! ../shared/peers/casadi/run.sh`; its `cse` variant, median over the runs).
//! Prints Markdown.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

const ROBOTS: [&str; 4] = ["panda", "ur5", "iiwa", "puma560"];
const OPS: [&str; 10] = [
    "fk_tip",
    "fk_all",
    "jacobian",
    "mass_matrix",
    "rnea",
    "gravity",
    "forward_dynamics",
    "coriolis",
    "rnea_derivatives",
    "forward_dynamics_derivatives",
];

const FLOATING_ROBOTS: [&str; 2] = ["anymal_c", "g1"];
const FLOATING_OPS: [&str; 11] = [
    "fk_frames",
    "contact_jacobians",
    "mass_matrix",
    "rnea",
    "gravity",
    "nonlinear_effects",
    "forward_dynamics",
    "com_jacobian",
    "centroidal",
    "rnea_derivatives",
    "forward_dynamics_derivatives",
];

/// Pinocchio's floating-base functions (`pin_bench_floating`'s TSV) → our operations.
fn pinocchio_floating_op(function: &str) -> Option<&'static str> {
    Some(match function {
        "fk+updateFramePlacements" => "fk_frames",
        "computeJointJacobians+getFrameJacobian(each contact frame)" => "contact_jacobians",
        "crba" => "mass_matrix",
        "rnea" => "rnea",
        "computeGeneralizedGravity" => "gravity",
        "nonLinearEffects" => "nonlinear_effects",
        "aba" => "forward_dynamics",
        "jacobianCenterOfMass" => "com_jacobian",
        "ccrba" => "centroidal",
        "computeRNEADerivatives" => "rnea_derivatives",
        "computeABADerivatives" => "forward_dynamics_derivatives",
        _ => return None,
    })
}

/// Pinocchio's functions (full names of `pin_bench`'s TSV, short names of its
/// RESULTS.md) → our operations.
fn pinocchio_op(function: &str) -> Option<&'static str> {
    Some(match function {
        "fk+updateFramePlacement(tip)" | "fk+tip" => "fk_tip",
        "fk+updateFramePlacements" | "fk+allFrames" => "fk_all",
        "computeFrameJacobian" | "frameJac" => "jacobian",
        "crba" => "mass_matrix",
        "rnea" => "rnea",
        "computeGeneralizedGravity" | "gravity" => "gravity",
        "aba" => "forward_dynamics",
        "computeCoriolisMatrix" | "coriolisMatrix" => "coriolis",
        "computeRNEADerivatives" | "rneaDerivatives" => "rnea_derivatives",
        "computeABADerivatives" | "abaDerivatives" => "forward_dynamics_derivatives",
        _ => return None,
    })
}

/// CasADi's generated functions (`peer.py`'s names) → our operations.
fn casadi_op(function: &str) -> Option<&'static str> {
    Some(match function {
        "fk" => "fk_tip",
        "jac" => "jacobian",
        "crba" => "mass_matrix",
        "rnea" => "rnea",
        "aba" => "forward_dynamics",
        _ => return None,
    })
}

/// CasADi-generated Pinocchio's ns per call (`cse` variant) by (robot, op):
/// the median over its runs' `bench<k>.tsv` (`robot fn variant median_ns ...`).
fn casadi(results: &Path) -> HashMap<(String, &'static str), f64> {
    let mut all: HashMap<(String, &'static str), Vec<f64>> = HashMap::new();
    for run in runs(results, "bench") {
        let text = std::fs::read_to_string(run).unwrap_or_default();
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split('\t').collect();
            if let [robot, function, "cse", ns, ..] = f[..] {
                if let (Some(op), Ok(ns)) = (casadi_op(function), ns.parse::<f64>()) {
                    all.entry((robot.to_string(), op)).or_default().push(ns);
                }
            }
        }
    }
    all.into_iter().map(|(k, v)| (k, median(v))).collect()
}

/// The files `<prefix>*.tsv` in `results`, sorted.
fn runs(results: &Path, prefix: &str) -> Vec<PathBuf> {
    let mut runs: Vec<PathBuf> =
        std::fs::read_dir(results).map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect()).unwrap_or_default();
    runs.retain(|p| {
        p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with(prefix) && n.ends_with(".tsv"))
    });
    runs.sort();
    runs
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Criterion's median (ns) of `<group>/<op>/<who>`, if saved.
fn criterion(dir: &Path, group: &str, op: &str, who: &str) -> Option<f64> {
    let path = dir.join(group).join(format!("{op}_{who}")).join("new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json["median"]["point_estimate"].as_f64()
}

/// Pinocchio's ns per call by (robot, op) from its `run<k>.tsv` in `results`
/// (`robot nv function ns`), the median over the runs; and how many runs.
fn pinocchio_runs(
    results: &Path,
    op: fn(&str) -> Option<&'static str>,
) -> (HashMap<(String, &'static str), f64>, usize) {
    let runs = runs(results, "run");
    let mut all: HashMap<(String, &'static str), Vec<f64>> = HashMap::new();
    for run in &runs {
        let text = std::fs::read_to_string(run).unwrap_or_default();
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split('\t').collect();
            if let [robot, _nv, function, ns] = f[..] {
                if let (Some(op), Ok(ns)) = (op(function), ns.parse::<f64>()) {
                    all.entry((robot.to_string(), op)).or_default().push(ns);
                }
            }
        }
    }
    (all.into_iter().map(|(k, v)| (k, median(v))).collect(), runs.len())
}

/// Pinocchio's ns per call by (robot, op), and what they were read from.
fn pinocchio(results: &Path) -> (HashMap<(String, &'static str), f64>, String) {
    let (all, runs) = pinocchio_runs(results, pinocchio_op);
    if !all.is_empty() {
        return (all, format!("median over {runs} run(s) (`{}/run*.tsv`)", results.display()));
    }
    // No TSV: the table of RESULTS.md (`| robot | nv | fk+allFrames | ... |`).
    let md = results.join("RESULTS.md");
    let text = std::fs::read_to_string(&md).unwrap_or_default();
    let mut header: Vec<&str> = Vec::new();
    let mut out = HashMap::new();
    for line in text.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        if cells.first() == Some(&"robot") {
            if !header.is_empty() {
                break; // a second table (Python bindings): not ours
            }
            header = cells;
        } else if !header.is_empty() {
            for (h, c) in header.iter().zip(&cells).skip(2) {
                if let (Some(op), Ok(ns)) = (pinocchio_op(h), c.parse::<f64>()) {
                    out.insert((cells[0].to_string(), op), ns);
                }
            }
        }
    }
    let from = if out.is_empty() { "not found".to_string() } else { format!("`{}`", md.display()) };
    (out, from)
}

fn ns(x: Option<f64>) -> String {
    match x {
        Some(x) if x < 10.0 => format!("{x:.1}"),
        Some(x) => format!("{x:.0}"),
        None => "–".into(),
    }
}

fn ratio(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if a / b < 10.0 => format!("{:.2}", a / b),
        (Some(a), Some(b)) => format!("{:.1}", a / b),
        _ => "–".into(),
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let dir = target.join("criterion");
    let peers_dir =
        std::env::var_os("ARTICULATE_PEERS_DIR").map_or_else(|| PathBuf::from("/tmp/articulate-peers"), PathBuf::from);
    let (pin, pin_from) = pinocchio(&peers_dir.join("pinocchio/results"));
    let cas = casadi(&peers_dir.join("casadi/results"));

    println!("| robot | operation | generated | engine | Pinocchio | CasADi | k | dynibo | engine / generated | Pinocchio / generated | CasADi / generated | k / generated | dynibo / generated |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    // The generated code and the engine, timed again in `benches/peers.rs`: a noise gauge.
    let mut drift: Vec<f64> = Vec::new();
    let mut off: Vec<String> = Vec::new();
    let mut missing = 0;
    for robot in ROBOTS {
        let peers = format!("peers_{robot}");
        for op in OPS {
            let generated = criterion(&dir, robot, op, "generated");
            let engine = criterion(&dir, robot, op, "engine");
            let pinocchio = pin.get(&(robot.to_string(), op)).copied();
            let casadi = cas.get(&(robot.to_string(), op)).copied();
            let k = criterion(&dir, &peers, op, "k");
            let dynibo = criterion(&dir, &peers, op, "dynibo");
            for (who, here) in [("generated", generated), ("engine", engine)] {
                if let (Some(a), Some(b)) = (criterion(&dir, &peers, op, who), here) {
                    drift.push(a / b);
                    if !(0.8..=1.25).contains(&(a / b)) {
                        off.push(format!("{robot} {op} {who} {a:.0}/{b:.0}"));
                    }
                }
            }
            missing += usize::from(generated.is_none());
            println!(
                "| {robot} | {op} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                ns(generated),
                ns(engine),
                ns(pinocchio),
                ns(casadi),
                ns(k),
                ns(dynibo),
                ratio(engine, generated),
                ratio(pinocchio, generated),
                ratio(casadi, generated),
                ratio(k, generated),
                ratio(dynibo, generated),
            );
        }
    }
    println!();
    println!("ns per call (criterion's median; Pinocchio: {pin_from}; CasADi: its `cse` variant, median over `casadi/results/bench*.tsv`). Ratios above 1: the generated code is that many times faster.");
    println!("`generated` and `engine`: `benches/generated.rs`; `k` and `dynibo`: `benches/peers.rs`; every ratio divides by the `generated` column.");
    if !drift.is_empty() {
        let lo = drift.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = drift.iter().copied().fold(0.0, f64::max);
        let n = drift.len();
        let mid = median(drift);
        print!("Noise: `benches/peers.rs` times the generated code and the engine again; over their times here, median {mid:.2}, range {lo:.2}–{hi:.2} ({n} cells)");
        if off.is_empty() {
            println!(".");
        } else {
            println!("; off by more than 25 %: {} (ns there/here).", off.join(", "));
        }
    }
    floating_table(&dir, &peers_dir.join("pinocchio/results/floating"));
    if missing > 0 {
        eprintln!(
            "{missing} generated cell(s) missing: run `cargo bench --bench generated` (and `--bench peers`) first"
        );
    }
}

/// The floating-base table: `benches/floating.rs` and Pinocchio's `pin_bench_floating`.
fn floating_table(dir: &Path, pinocchio_results: &Path) {
    let (pin, runs) = pinocchio_runs(pinocchio_results, pinocchio_floating_op);
    println!();
    println!("| robot | operation | generated | engine | Pinocchio | engine / generated | Pinocchio / generated |");
    println!("|---|---|---:|---:|---:|---:|---:|");
    for robot in FLOATING_ROBOTS {
        let group = format!("floating_{robot}");
        for op in FLOATING_OPS {
            let generated = criterion(dir, &group, op, "generated");
            let engine = criterion(dir, &group, op, "engine");
            let pinocchio = pin.get(&(robot.to_string(), op)).copied();
            println!(
                "| {robot} | {op} | {} | {} | {} | {} | {} |",
                ns(generated),
                ns(engine),
                ns(pinocchio),
                ratio(engine, generated),
                ratio(pinocchio, generated),
            );
        }
    }
    println!();
    println!(
        "Floating base: `benches/floating.rs`; Pinocchio: median over {runs} run(s) of `{}/run*.tsv`.",
        pinocchio_results.display()
    );
}
