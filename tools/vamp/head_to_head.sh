#!/usr/bin/env bash
# Head-to-head of VAMP's and armkit's RRT-Connect on the MotionBenchMaker UR5 file, on this
# machine, alternated run by run (VAMP, then armkit with seed r), both pinned to one core and
# simplifying between problems (untimed). Usage: tools/vamp/head_to_head.sh ROUNDS [PYTHON]
# with PYTHON an interpreter that can `import vamp` (see README.md). Results in target/vamp/.
set -euo pipefail
rounds=${1:-8}
python=${2:-python3}
root=$(cd "$(dirname "$0")/../.." && pwd)
mbm=$root/tests/fixtures/mbm
out=$root/target/vamp
mkdir -p "$out"
cargo build --release -q -p armkit-cli --manifest-path "$root/Cargo.toml"
for r in $(seq 0 $((rounds - 1))); do
  taskset -c 1 "$python" "$root/tools/vamp/vamp_mbm.py" --simplify > "$out/vamp-$r.jsonl"
  taskset -c 1 "$root/target/release/armkit" bench plan --robot "$mbm/ur5_spherized.urdf" \
    --srdf "$mbm/ur5.srdf" --problems "$mbm/ur5_problems.json" --simplify --json --seed "$r" \
    | grep '"planning_time_us":' > "$out/armkit-$r.jsonl"
done
python3 "$root/tools/vamp/compare.py" "$out" "$rounds"
