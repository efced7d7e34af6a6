//! The speed tables of the benchmarks guide (fixed base against Pinocchio and
//! CasADi, the Rust peers, floating base), from the saved benchmark results:
//!
//! ```sh
//! cargo bench --bench generated && cargo bench --bench floating && cargo bench --bench peers
//! bash ../shared/peers/pinocchio/run.sh 3        # optional: Pinocchio's columns
//! cargo run --release --example bench_table
//! ```
//! (or `bash benches/side_by_side.sh`: both builds in rounds, then this).
//!
//! Reads criterion's medians (`target/criterion/<group>/<id>/new/estimates.json`;
//! `CARGO_TARGET_DIR` is honoured): `<robot>/<op>/{generated,engine}` of
//! `benches/generated.rs` and `peers_<robot>/<op>/{generated,k,dynibo}` of
//! `benches/peers.rs`; and, when present, Pinocchio's `run<k>.tsv` in
//! `${ARTICULATE_PEERS_DIR:-/tmp/articulate-peers}/pinocchio/results/` (its
//! `RESULTS.md` when there is no TSV) and CasADi-generated Pinocchio's
//! `bench<k>.tsv` in `.../casadi/results/` (`bash ../shared/peers/casadi/run.sh`;
//! its `cse` variant).
//! With `ROUNDS=K` (what `benches/side_by_side.sh` runs), the generated code's
//! times are criterion's baselines `round1` … `roundK`; with `NATIVE_TARGET_DIR`
//! (the target directory of a `-C target-cpu=native` build timed the same way),
//! the `generated, native` columns are that build's. Where a quantity has
//! several runs (rounds, the peers' runs), its time is the fastest run's
//! (each run's own figure a median), on both sides of every ratio.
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

/// A peer's ns per call by (robot, op), one map per run.
type Runs = Vec<HashMap<(String, &'static str), f64>>;

/// CasADi-generated Pinocchio's ns per call (`cse` variant) by (robot, op),
/// one map per `bench<k>.tsv` (`robot fn variant median_ns ...`).
fn casadi(results: &Path) -> Runs {
    let row = |f: &[&str]| match f {
        [robot, function, "cse", ns, ..] => Some((robot.to_string(), casadi_op(function)?, ns.parse().ok()?)),
        _ => None,
    };
    runs(results, "bench").iter().map(|run| read_run(run, row)).collect()
}

/// One run's tab-separated rows after the header, `row` picking (robot, op, ns) from each.
fn read_run(
    path: &Path,
    row: impl Fn(&[&str]) -> Option<(String, &'static str, f64)>,
) -> HashMap<(String, &'static str), f64> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let rows = text.lines().skip(1).filter_map(|line| row(&line.split('\t').collect::<Vec<_>>()));
    rows.map(|(robot, op, ns)| ((robot, op), ns)).collect()
}

/// The files `<prefix>*.tsv` in `results`, sorted by their run number.
fn runs(results: &Path, prefix: &str) -> Vec<PathBuf> {
    let mut runs: Vec<(u32, PathBuf)> = std::fs::read_dir(results)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect::<Vec<_>>())
        .unwrap_or_default()
        .into_iter()
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?;
            let k = name.strip_prefix(prefix)?.strip_suffix(".tsv")?.parse().ok()?;
            Some((k, p))
        })
        .collect();
    runs.sort();
    runs.into_iter().map(|(_, p)| p).collect()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some((v[n / 2 - 1] + v[n / 2]) / 2.0),
    }
}

/// One quantity's times, one per round (a peer's: one per run).
#[derive(Clone)]
struct Timed(Vec<Option<f64>>);

impl Timed {
    /// A peer's time of (robot, op) in each of its runs.
    fn peer(runs: &Runs, robot: &str, op: &str) -> Timed {
        Timed(runs.iter().map(|run| run.get(&(robot.to_string(), op)).copied()).collect())
    }

    /// The fastest of the rounds: interference on a shared machine only ever
    /// slows a run down, for a second or for minutes.
    fn best(&self) -> Option<f64> {
        self.0.iter().flatten().copied().reduce(f64::min)
    }

    /// `other / self`, the fastest rounds of each.
    fn ratio(&self, other: &Timed) -> Option<f64> {
        Some(other.best()? / self.best()?)
    }

    /// The slowest round over the fastest.
    fn spread(&self) -> Option<f64> {
        let times: Vec<f64> = self.0.iter().flatten().copied().collect();
        (times.len() > 1).then(|| times.iter().copied().fold(0.0, f64::max) / self.best().unwrap_or(f64::NAN))
    }
}

/// How far the rounds of each timed cell spread (the slowest over the fastest).
#[derive(Default)]
struct Spread(Vec<(f64, String)>);

impl Spread {
    fn add(&mut self, cell: String, timed: &Timed) {
        if let Some(s) = timed.spread() {
            self.0.push((s, cell));
        }
    }

    /// One sentence: the median and the widest spread, if any cell has two rounds.
    fn describe(&self, what: &str) -> Option<String> {
        let mid = median(self.0.iter().map(|(s, _)| *s).collect())?;
        let (widest, cell) = self.0.iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
        Some(format!(
            "{what}, the slowest round over the fastest: median {mid:.2} over {} cells, widest {widest:.2} ({cell}).",
            self.0.len()
        ))
    }
}

/// Criterion's median (ns) of `<group>/<op>/<who>` in each of `baselines`
/// (`new`, or `round1`, `round2`, … of `benches/side_by_side.sh`).
fn criterion(dir: &Path, baselines: &[String], group: &str, op: &str, who: &str) -> Timed {
    let one = |baseline: &String| {
        let path = dir.join(group).join(format!("{op}_{who}")).join(baseline).join("estimates.json");
        let text = std::fs::read_to_string(path).ok()?;
        let json: serde_json::Value = serde_json::from_str(&text).ok()?;
        json["median"]["point_estimate"].as_f64()
    };
    Timed(baselines.iter().map(one).collect())
}

/// Pinocchio's ns per call by (robot, op), one map per `run<k>.tsv` in `results`
/// (`robot nv function ns`).
fn pinocchio_runs(results: &Path, op: fn(&str) -> Option<&'static str>) -> Runs {
    let row = |f: &[&str]| match f {
        [robot, _nv, function, ns] => Some((robot.to_string(), op(function)?, ns.parse().ok()?)),
        _ => None,
    };
    runs(results, "run").iter().map(|run| read_run(run, row)).collect()
}

/// Pinocchio's ns per call by (robot, op), and what they were read from.
fn pinocchio(results: &Path) -> (Runs, String) {
    let all = pinocchio_runs(results, pinocchio_op);
    if !all.is_empty() {
        return (all.clone(), format!("{} run(s) (`{}/run*.tsv`)", all.len(), results.display()));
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
    (vec![out], from)
}

fn ns(x: Option<f64>) -> String {
    match x {
        Some(x) if x < 10.0 => format!("{x:.1}"),
        Some(x) => format!("{x:.0}"),
        None => "–".into(),
    }
}

/// How many times faster `of` is than `other`, the fastest runs of each.
fn ratio(other: &Timed, of: &Timed) -> String {
    match of.ratio(other) {
        Some(r) if r < 10.0 => format!("{r:.2}"),
        Some(r) => format!("{r:.1}"),
        None => "–".into(),
    }
}

/// The baselines the generated code was timed in: `round1` … `roundK` when
/// `ROUNDS=K` is set (`benches/side_by_side.sh`), else criterion's latest (`new`).
fn baselines() -> Vec<String> {
    match std::env::var("ROUNDS").ok().and_then(|k| k.parse::<usize>().ok()) {
        Some(k) if k > 0 => (1..=k).map(|r| format!("round{r}")).collect(),
        _ => vec!["new".to_string()],
    }
}

/// A Markdown table row: the robot, the operation, then `cells`.
fn row<const K: usize>(robot: &str, op: &str, cells: [String; K]) -> String {
    format!("| {robot} | {op} | {} |", cells.join(" | "))
}

/// One line per set of runs that spread: how far (see [`Spread::describe`]).
fn describe<const K: usize>(spreads: [(Spread, &str); K]) {
    for (spread, who) in spreads {
        if let Some(spread) = spread.describe(who) {
            println!("{spread}");
        }
    }
}

/// A build's criterion results (`<target>/criterion`) and the baselines its
/// generated code was timed in.
struct Build {
    dir: PathBuf,
    rounds: Vec<String>,
}

impl Build {
    fn generated(&self, group: &str, op: &str) -> Timed {
        criterion(&self.dir, &self.rounds, group, op, "generated")
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let dir = target.join("criterion");
    let rounds = baselines();
    // the native build's (`-C target-cpu=native`), when side_by_side.sh timed one
    let native = std::env::var_os("NATIVE_TARGET_DIR")
        .map(|t| Build { dir: root.join(t).join("criterion"), rounds: rounds.clone() });
    let default = Build { dir, rounds };
    let peers_dir =
        std::env::var_os("ARTICULATE_PEERS_DIR").map_or_else(|| PathBuf::from("/tmp/articulate-peers"), PathBuf::from);
    let (pin, pin_from) = pinocchio(&peers_dir.join("pinocchio/results"));
    let cas = casadi(&peers_dir.join("casadi/results"));
    let dir = &default.dir;
    let latest = ["new".to_string()];
    let unmeasured = Timed(vec![]);

    println!("| robot | function | generated | generated, native | engine | Pinocchio | CasADi | Pinocchio / generated | Pinocchio / native | CasADi / generated | CasADi / native |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut rust_peers = Vec::new();
    // The generated code and the engine, timed again in `benches/peers.rs`: a noise gauge.
    let mut drift: Vec<f64> = Vec::new();
    let mut off: Vec<String> = Vec::new();
    let mut missing = 0;
    let (mut ours, mut ours_native, mut peer) = (Spread::default(), Spread::default(), Spread::default());
    for robot in ROBOTS {
        let peers = format!("peers_{robot}");
        for op in OPS {
            let generated = default.generated(robot, op);
            let generated_native = native.as_ref().map_or(unmeasured.clone(), |b| b.generated(robot, op));
            let engine = criterion(dir, &latest, robot, op, "engine");
            let pinocchio = Timed::peer(&pin, robot, op);
            let casadi = Timed::peer(&cas, robot, op);
            // k and dynibo against the generated code timed next to them
            let next_to_them = criterion(dir, &latest, &peers, op, "generated");
            let k = criterion(dir, &latest, &peers, op, "k");
            let dynibo = criterion(dir, &latest, &peers, op, "dynibo");
            for (who, here) in [("generated", generated.best()), ("engine", engine.best())] {
                if let (Some(a), Some(b)) = (criterion(dir, &latest, &peers, op, who).best(), here) {
                    drift.push(a / b);
                    if !(0.8..=1.25).contains(&(a / b)) {
                        off.push(format!("{robot} {op} {who} {a:.0}/{b:.0}"));
                    }
                }
            }
            ours.add(format!("{robot} {op}"), &generated);
            ours_native.add(format!("{robot} {op}"), &generated_native);
            peer.add(format!("{robot} {op} Pinocchio"), &pinocchio);
            peer.add(format!("{robot} {op} CasADi"), &casadi);
            missing += usize::from(generated.best().is_none());
            println!(
                "{}",
                row(
                    robot,
                    op,
                    [
                        ns(generated.best()),
                        ns(generated_native.best()),
                        ns(engine.best()),
                        ns(pinocchio.best()),
                        ns(casadi.best()),
                        ratio(&pinocchio, &generated),
                        ratio(&pinocchio, &generated_native),
                        ratio(&casadi, &generated),
                        ratio(&casadi, &generated_native),
                    ]
                )
            );
            if k.best().is_some() || dynibo.best().is_some() {
                rust_peers.push(row(
                    robot,
                    op,
                    [
                        ns(next_to_them.best()),
                        ns(k.best()),
                        ns(dynibo.best()),
                        ratio(&k, &next_to_them),
                        ratio(&dynibo, &next_to_them),
                    ],
                ));
            }
        }
    }
    println!();
    let timed = match default.rounds.len() {
        1 => "criterion's median".to_string(),
        k => format!("criterion's median in the fastest of {k} rounds; the peers' too: the fastest of their runs"),
    };
    let native_from = match &native {
        Some(b) => format!("`generated, native`: `{}`", b.dir.display()),
        None => "no native build (`NATIVE_TARGET_DIR`)".to_string(),
    };
    println!("ns per call ({timed}; Pinocchio: {pin_from}; CasADi: its `cse` variant, `casadi/results/bench*.tsv`; {native_from}). Ratios above 1: the generated code is that many times faster.");
    if let Some(mid) = median(drift.clone()) {
        let lo = drift.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = drift.iter().copied().fold(0.0, f64::max);
        let n = drift.len();
        print!("Noise: `benches/peers.rs` times the generated code and the engine again; over their times here, median {mid:.2}, range {lo:.2}–{hi:.2} ({n} cells)");
        if off.is_empty() {
            println!(".");
        } else {
            println!("; off by more than 25 %: {} (ns there/here).", off.join(", "));
        }
    }
    let spreads =
        [(ours, "The generated code's rounds"), (ours_native, "The native build's rounds"), (peer, "The peers' runs")];
    describe(spreads);
    println!();
    println!("| robot | function | generated | k | dynibo | k / generated | dynibo / generated |");
    println!("|---|---|---:|---:|---:|---:|---:|");
    for row in rust_peers {
        println!("{row}");
    }
    println!();
    println!("`benches/peers.rs`: k and dynibo against the generated code timed there (criterion's latest run, default build).");
    floating_table(&default, native.as_ref(), &peers_dir.join("pinocchio/results/floating"));
    if missing > 0 {
        eprintln!(
            "{missing} generated cell(s) missing: run `cargo bench --bench generated` (and `--bench peers`) first"
        );
    }
}

/// The floating-base table: `benches/floating.rs` and Pinocchio's `pin_bench_floating`.
fn floating_table(default: &Build, native: Option<&Build>, pinocchio_results: &Path) {
    let pin = pinocchio_runs(pinocchio_results, pinocchio_floating_op);
    let latest = ["new".to_string()];
    let (mut ours, mut ours_native, mut peer) = (Spread::default(), Spread::default(), Spread::default());
    println!();
    println!("| robot | function | generated | generated, native | engine | Pinocchio | engine / generated | Pinocchio / generated | Pinocchio / native |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|");
    for robot in FLOATING_ROBOTS {
        let group = format!("floating_{robot}");
        for op in FLOATING_OPS {
            let generated = default.generated(&group, op);
            let generated_native = native.map_or(Timed(vec![]), |b| b.generated(&group, op));
            let engine = criterion(&default.dir, &latest, &group, op, "engine");
            let pinocchio = Timed::peer(&pin, robot, op);
            ours.add(format!("{robot} {op}"), &generated);
            ours_native.add(format!("{robot} {op}"), &generated_native);
            peer.add(format!("{robot} {op}"), &pinocchio);
            println!(
                "{}",
                row(
                    robot,
                    op,
                    [
                        ns(generated.best()),
                        ns(generated_native.best()),
                        ns(engine.best()),
                        ns(pinocchio.best()),
                        ratio(&engine, &generated),
                        ratio(&pinocchio, &generated),
                        ratio(&pinocchio, &generated_native),
                    ]
                )
            );
        }
    }
    println!();
    println!(
        "Floating base: `benches/floating.rs`; Pinocchio: {} run(s) of `{}/run*.tsv`.",
        pin.len(),
        pinocchio_results.display()
    );
    let spreads =
        [(ours, "The generated code's rounds"), (ours_native, "The native build's rounds"), (peer, "Pinocchio's runs")];
    describe(spreads);
}
