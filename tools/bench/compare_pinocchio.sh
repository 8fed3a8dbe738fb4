#!/usr/bin/env bash
# Times armkit and pinocchio 4.1 (its own C++ benchmark, built by shared/bench/pinocchio) back to
# back on the same CPU, for the UR5 URDF and the 7-DOF Panda, and prints both sets of numbers.
#
#   bash ../shared/bench/pinocchio/setup.sh && BENCH_VARIANTS=generic bash ../shared/bench/pinocchio/build_pin_bench.sh
#   tools/bench/compare_pinocchio.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
B="${PINBENCH_DIR:-$HOME/.cache/armkit-pinbench}/build"
[ -x "$B/pin_bench_generic" ] || { echo "build pinocchio's benchmark first (see the header)" >&2; exit 1; }
cargo build --release -q -p armkit-cli
A=target/release/armkit
F=tests/fixtures/robots
UR5=(--robot "$F/ur5/ur_description/urdf/ur5_robot.urdf" --package-dir "$F/ur5" --tip tool0)
PANDA=(--robot "$F/panda/panda_description/urdf/panda.urdf" --package-dir "$F/panda"
       --lock panda_finger_joint1,panda_finger_joint2 --tip panda_hand_tcp)
PIN=(taskset -c 1)
echo "== pinocchio (median ns)"
"${PIN[@]}" "$B/pin_bench_generic" "$B/ur5.bin" --label ur5 --frame tool0 |
    grep -E "fk_q_ee|frameJac_LWA|rnea |crba_local|aba_local|gravity"
"${PIN[@]}" "$B/pin_bench_generic" "$B/panda.bin" --label panda_arm --frame panda_hand_tcp \
    --lock panda_finger_joint1,panda_finger_joint2 |
    grep -E "fk_q_ee|frameJac_LWA|rnea |crba_local|aba_local|gravity"
echo "== armkit (median ns)"
for robot in UR5 PANDA; do
    declare -n args=$robot
    echo "$robot kinematics $("${PIN[@]}" $A bench kinematics "${args[@]}" --json | tr -d ' \n')"
    echo "$robot dynamics   $("${PIN[@]}" $A bench dynamics "${args[@]}" --json | tr -d ' \n')"
done
