#!/usr/bin/env python3
"""Times armkit's Python calls (and pinocchio's, when importable, for ratios) on the UR5 URDF
of the pinocchio comparison; collision checks and one plan on the MotionBenchMaker UR5.

    python benchmarks/python/bench.py            # armkit only
    ~/.cache/armkit-pinbench/venv/bin/python benchmarks/python/bench.py   # with pinocchio

Prints the median ns per call over repeated batches (timeit), lowest of 5 repeats.
"""

import json
import timeit
from pathlib import Path

import numpy as np

import armkit

REPO = Path(__file__).resolve().parents[2]
FIX = REPO / "tests/fixtures"
UR5 = FIX / "robots/ur5/ur_description/urdf/ur5_robot.urdf"


def ns(fn, number=20000):
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e9


def main():
    model = armkit.Model.from_urdf(UR5, package_dirs=[FIX / "robots/ur5"])
    data = model.create_data()
    rng = np.random.default_rng(0)
    q, v, a = rng.uniform(-1, 1, size=(3, 6))
    qs = rng.uniform(-np.pi, np.pi, size=(1000, 6))
    rows = {}
    rows["rnea"] = ns(lambda: armkit.rnea(model, data, q, v, a))
    rows["aba"] = ns(lambda: armkit.aba(model, data, q, v, a))
    rows["crba"] = ns(lambda: armkit.crba(model, data, q))

    def fk_frame():
        armkit.forward_kinematics(model, data, q)
        return armkit.frame_placement(model, data, "tool0")

    rows["fk+frame"] = ns(fk_frame)
    rows["fk+frame (one call, q=)"] = ns(lambda: armkit.frame_placement(model, data, "tool0", q=q))
    rows["frame jacobian"] = ns(lambda: armkit.frame_jacobian(model, data, q, "tool0"))
    rows["batch fk 1000 (per config)"] = ns(lambda: armkit.frame_placement(model, data, "tool0", q=qs), 200) / 1000
    rows["batch fk 1000, 2 threads (per config)"] = (
        ns(lambda: armkit.frame_placement(model, data, "tool0", q=qs, threads=2), 200) / 1000
    )

    pin = {}
    try:
        import pinocchio as pino
    except ImportError:
        pino = None
    if pino is not None:
        pm = pino.buildModelFromUrdf(str(UR5))
        pd = pm.createData()
        fid = pm.getFrameId("tool0")
        pin["rnea"] = ns(lambda: pino.rnea(pm, pd, q, v, a))
        pin["aba"] = ns(lambda: pino.aba(pm, pd, q, v, a))
        pin["crba"] = ns(lambda: pino.crba(pm, pd, q))

        def pin_fk_frame():
            pino.forwardKinematics(pm, pd, q)
            return pino.updateFramePlacement(pm, pd, fid)

        pin["fk+frame"] = ns(pin_fk_frame)
        pin["frame jacobian"] = ns(
            lambda: pino.computeFrameJacobian(pm, pd, q, fid, pino.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        )

        def pin_batch():
            for row in qs:
                pino.forwardKinematics(pm, pd, row)
                pino.updateFramePlacement(pm, pd, fid)

        pin["batch fk 1000 (per config)"] = ns(pin_batch, 20) / 1000

    robot = armkit.PlanningRobot.from_urdf(FIX / "mbm/ur5_spherized.urdf", srdf=FIX / "mbm/ur5.srdf")
    problems = json.loads((FIX / "mbm/ur5_problems.json").read_text())["problems"]
    p = problems["table_pick"][0]
    scene = armkit.Scene.from_mbm(p)
    checker = robot.checker(scene)
    cq = rng.uniform(-np.pi, np.pi, size=(1000, 6))
    rows["check (spherized UR5, table_pick)"] = ns(lambda: checker.check(cq[0]))
    rows["check_many 1000 (per config)"] = ns(lambda: checker.check_many(cq), 200) / 1000

    start, goals = np.array(p["start"]), np.array(p["goals"])
    walls, plans = [], []
    for _ in range(20):
        t = timeit.default_timer()
        r = armkit.plan(robot, scene, start, goals, seed=0)
        walls.append((timeit.default_timer() - t) * 1e6)
        plans.append(r.planning_time_us + r.simplify_time_us + r.verify_time_us)
    assert r.ok

    print(f"{'call':42s} {'armkit ns':>11s} {'pinocchio ns':>13s} {'ratio':>7s}")
    for k, t in rows.items():
        base = k.replace(" (one call, q=)", "").replace(", 2 threads", "")
        if base in pin and base == k:
            print(f"{k:42s} {t:11.0f} {pin[base]:13.0f} {pin[base] / t:6.2f}x")
        else:
            print(f"{k:42s} {t:11.0f}")
    print(
        f"plan table_pick[0] (rrtconnect, simplify): wall {np.median(walls):.0f} us, "
        f"planning+simplify+verify {np.median(plans):.0f} us (median of 20)"
    )
    if pino is None:
        print("pinocchio: not importable in this interpreter; ratios skipped")


if __name__ == "__main__":
    main()
