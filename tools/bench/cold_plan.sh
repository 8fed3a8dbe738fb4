#!/usr/bin/env bash
# Wall time of a cold `armkit plan` (a fresh process per run) on one MotionBenchMaker UR5
# problem, with the self-collision tables in the disk cache (one priming run first) and, once,
# with an empty cache. Usage: tools/bench/cold_plan.sh [RUNS] [ARMKIT]
#   RUNS    runs with a warm cache (default 20)
#   ARMKIT  the binary (default target/release/armkit; build it with
#           `cargo build --release -p armkit-cli`)
set -euo pipefail
cd "$(dirname "$0")/../.."
RUNS="${1:-20}"
BIN="${2:-target/release/armkit}"
F=tests/fixtures/mbm
CACHE="$(mktemp -d)"
trap 'rm -rf "$CACHE"' EXIT
plan() {
  ARMKIT_CACHE_DIR="$CACHE" "$BIN" plan --robot $F/ur5_spherized.urdf --srdf $F/ur5.srdf \
    --scene examples/mbm_table_pick_0.json --start "1.57,-1.5707,0,-1.5707,-1.57,3.14" \
    --goal "1.4388,-0.6875,1.4341,-0.7445,1.5892,-3.14159" --simplify --seed "$1"
}
ms() { echo "scale=2; ($2 - $1) / 1000000" | bc; }
t0=$(date +%s%N); plan 0 > /dev/null; t1=$(date +%s%N)
echo "empty cache (tables built and stored): $(ms "$t0" "$t1") ms"
times=()
for i in $(seq 1 "$RUNS"); do
  t0=$(date +%s%N); plan $((i % 3)) > /dev/null; t1=$(date +%s%N)
  times+=("$(ms "$t0" "$t1")")
done
printf '%s\n' "${times[@]}" | sort -n | awk -v n="$RUNS" '
  { v[NR] = $1 }
  END { printf "warm cache, %d runs: median %.2f ms, min %.2f, max %.2f\n", n, (n % 2 ? v[(n+1)/2] : (v[n/2] + v[n/2+1]) / 2), v[1], v[n] }'
