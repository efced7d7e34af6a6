#!/usr/bin/env bash
# The clean release build of a small client crate with one `robot!` (the
# Panda, every function), everything from scratch (dependencies included)
# in a fresh target directory: what a user's first build costs.
#   bash benches/client_build.sh [ARTICULATE_ROOT]   (default: this repository)
# Prints the wall time; `--timings` reports go to the client's target/cargo-timings/.
set -euo pipefail
ROOT="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/..}" && pwd)"
W="${TMPDIR:-/tmp}/articulate-client-$(basename "$ROOT")"
rm -rf "$W" && mkdir -p "$W/src"
cp "$ROOT/robots/descriptions/panda.urdf" "$W/panda.urdf"
cp "$ROOT/Cargo.lock" "$W/Cargo.lock"   # the same dependency versions as the repository's
cat > "$W/Cargo.toml" <<TOML
[package]
name = "articulate-client"
version = "0.1.0"
edition = "2021"
[dependencies]
articulate = { path = "$ROOT" }
[workspace]
TOML
cat > "$W/src/lib.rs" <<'RS'
articulate::robot!(Panda, urdf = "panda.urdf", root = "panda_link0", tip = "panda_hand_tcp",
    lock = { panda_finger_joint1: 0.0, panda_finger_joint2: 0.0 });
pub fn torque(q: &[f64; 7]) -> f64 { Panda::gravity(q)[0] }
RS
cd "$W"
cargo fetch -q 2>/dev/null || true
s=$(date +%s.%N)
cargo build --release --offline -q --timings 2>/dev/null
e=$(date +%s.%N)
printf "clean release build of a client with one robot! (%s): %.1f s\n" "$ROOT" "$(echo "$e - $s" | bc)"
