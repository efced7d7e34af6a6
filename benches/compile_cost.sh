#!/usr/bin/env bash
# What `robot!` costs at compile time: a crate with one 7-DoF URDF robot (the
# Panda, all functions), release build, with and without the macro call, and
# with the derivatives of the dynamics (`derivatives = true`); and the 35-DoF
# humanoid G1 on a floating base (`floating = true`, four contact frames), and
# with its derivatives (`g1-floating-derivatives`, not in the default set).
#   bash benches/compile_cost.sh        (from the repository root; VARIANTS="g1-floating" for one)
# Dependencies are built first; then each variant's crate alone is rebuilt
# (touch + cargo build --release) three times and the median wall time printed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
W="${TMPDIR:-/tmp}/articulate-compile-cost"
rm -rf "$W" && mkdir -p "$W/src"
cp "$ROOT/robots/descriptions/panda.urdf" "$W/panda.urdf"
cp "$ROOT/tests/data/g1.urdf" "$W/g1.urdf"
cat > "$W/Cargo.toml" <<TOML
[package]
name = "compile-cost"
version = "0.1.0"
edition = "2021"
[dependencies]
articulate = { path = "$ROOT" }
[workspace]
TOML
variant() {
  if [ "$1" = g1-floating ]; then
    cat > "$W/src/lib.rs" <<'RS'
articulate::robot!(G1, urdf = "g1.urdf", floating = true,
    frames = ["left_ankle_roll_link", "right_ankle_roll_link", "left_rubber_hand", "right_rubber_hand"]);
pub fn load(q: &[f64; 36]) -> f64 { G1::gravity(q)[0] }
RS
  elif [ "$1" = g1-floating-derivatives ]; then
    cat > "$W/src/lib.rs" <<'RS'
articulate::robot!(G1, urdf = "g1.urdf", floating = true, derivatives = true,
    frames = ["left_ankle_roll_link", "right_ankle_roll_link", "left_rubber_hand", "right_rubber_hand"]);
pub fn load(q: &[f64; 36]) -> f64 { G1::gravity(q)[0] }
RS
  elif [ "$1" = with-derivatives ]; then
    cat > "$W/src/lib.rs" <<'RS'
articulate::robot!(Panda, urdf = "panda.urdf", root = "panda_link0", tip = "panda_hand_tcp",
    lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 }, derivatives = true);
pub fn torque(q: &[f64; 7]) -> f64 { Panda::gravity(q)[0] }
RS
  elif [ "$1" = with ]; then
    cat > "$W/src/lib.rs" <<'RS'
articulate::robot!(Panda, urdf = "panda.urdf", root = "panda_link0", tip = "panda_hand_tcp",
    lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 });
pub fn torque(q: &[f64; 7]) -> f64 { Panda::gravity(q)[0] }
RS
  else
    cat > "$W/src/lib.rs" <<'RS'
pub fn torque(q: &[f64; 7]) -> f64 { q[0] }
RS
  fi
}
cd "$W"
variant with && cargo build --release -q 2>/dev/null   # dependencies, once
for v in ${VARIANTS:-without with with-derivatives g1-floating}; do
  variant "$v"
  times=()
  for _ in 1 2 3; do
    touch src/lib.rs
    s=$(date +%s.%N); cargo build --release -q; e=$(date +%s.%N)
    times+=("$(printf "%.2f" "$(echo "$e - $s" | bc)")")
  done
  median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 2p)
  echo "$v robot!: ${median} s (runs: ${times[*]})"
done
