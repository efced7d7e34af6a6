#!/usr/bin/env bash
# The speed tables of docs/benchmarks.md, measured side by side in rounds, both builds:
#
#   bash benches/side_by_side.sh [ROUNDS]        (default 5)
#
# The default build (`CARGO_TARGET_DIR`, else target/) and the native one (`RUSTFLAGS="-C
# target-cpu=native"`, in `NATIVE_TARGET_DIR`, else target/native). Each round times the peers
# once (CasADi's generated C, Pinocchio fixed and floating base), then the generated code of both
# builds (criterion, 0.3 s warm-up and 1 s measurement per function, saved as baseline round<k>),
# so that each ratio pairs times taken minutes apart and the peers' runs serve both builds;
# `bench_table` prints the tables from the fastest run on both sides of every ratio (interference on
# a shared VM only ever slows a run down). The engine and the Rust peers (k, dynibo: timed
# in-process next to the generated code) run once, default build.
#
# The peers must be built first: `bash ../shared/peers/pinocchio/run.sh 1` and
# `bash ../shared/peers/casadi/run.sh` (both under ${ARTICULATE_PEERS_DIR:-/tmp/articulate-peers}).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROUNDS="${1:-5}"
P="${ARTICULATE_PEERS_DIR:-/tmp/articulate-peers}"
PIN="$P/pinocchio" CAS="$P/casadi"
for f in "$PIN/build/pin_bench" "$PIN/build/pin_bench_floating" "$CAS/build/bench"; do
  [ -x "$f" ] || { echo "$f is missing: build the peers first (see the head of $0)" >&2; exit 1; }
done
FIXED=("$PIN"/models/{panda,ur5,iiwa,puma560}.txt)
FLOATING=("$PIN"/models/floating/{anymal_c,g1}.txt)
SHORT="--warm-up-time 0.3 --measurement-time 1 --noplot"
DEFAULT_DIR="${CARGO_TARGET_DIR:-target}"
NATIVE_DIR="${NATIVE_TARGET_DIR:-$DEFAULT_DIR/native}"
default() { env -u RUSTFLAGS -u CARGO_ENCODED_RUSTFLAGS CARGO_TARGET_DIR="$DEFAULT_DIR" "$@"; }
native() { env CARGO_TARGET_DIR="$NATIVE_DIR" RUSTFLAGS="-C target-cpu=native" "$@"; }
log() { echo "$(date -u +%H:%M:%S) $* (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2; }

default cargo bench --bench generated --bench floating --bench peers --no-run 2>/dev/null
native cargo bench --bench generated --bench floating --no-run 2>/dev/null
default cargo build --release --example bench_table 2>/dev/null
rm -f "$CAS"/results/bench*.tsv "$PIN"/results/run*.tsv "$PIN"/results/floating/run*.tsv
for k in $(seq 1 "$ROUNDS"); do
  log "round $k/$ROUNDS"
  "$CAS/build/bench" > "$CAS/results/bench$k.tsv"
  "$PIN/build/pin_bench" "${FIXED[@]}" > "$PIN/results/run$k.tsv" 2>/dev/null
  "$PIN/build/pin_bench_floating" "${FLOATING[@]}" > "$PIN/results/floating/run$k.tsv" 2>/dev/null
  for build in default native; do
    for bench in generated floating; do
      $build cargo bench -q --bench "$bench" -- generated --save-baseline "round$k" $SHORT > /dev/null 2>&1
    done
  done
done
log "engine, k, dynibo"
default cargo bench -q --bench generated -- engine $SHORT > /dev/null 2>&1
default cargo bench -q --bench floating -- engine $SHORT > /dev/null 2>&1
default cargo bench -q --bench peers -- $SHORT > /dev/null 2>&1
log done
ROUNDS="$ROUNDS" NATIVE_TARGET_DIR="$NATIVE_DIR" default cargo run -q --release --example bench_table
