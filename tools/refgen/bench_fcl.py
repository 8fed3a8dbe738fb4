#!/usr/bin/env python3
"""Time FCL (python-fcl) and coal mesh-mesh collision and distance on the benchmark cases of
crates/armkit-collision/benches/collision.rs (same meshes and poses, from collision_cases.json).
Time per call is the minimum over 150 batches of ~1 ms (wall clock, time.perf_counter): on a
shared, loaded machine the minimum is the stable estimate (the Rust side,
crates/armkit-collision/tests/cpu_time.rs, measures the same way). The Python call overhead is
measured on the same calls between two far-apart spheres (whose own FCL work is a few tens of
ns); `*_net_s` = raw minus that overhead.

Run: python3 -m venv ~/.cache/fcl-venv && ~/.cache/fcl-venv/bin/pip install python-fcl coal trimesh numpy scipy
     ~/.cache/fcl-venv/bin/python tools/refgen/bench_fcl.py [out.json]"""
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import collision as ref  # noqa: E402

import coal  # noqa: E402
import fcl  # noqa: E402
import trimesh  # noqa: E402

CASES = ["tori_interlocked_free", "tori_interlocked_tilted_free", "tori_interlocked_overlapping",
         "tori10k_interlocked_free", "tori10k_interlocked_tilted", "tori10k_1k_overlap", "torus10k_box_tilted",
         "ball_in_torus_hole", "ball_in_torus10k_hole_tilted", "tori_interlocked_near_touching",
         "tori10k_1k_separated_stacked"]


def timeit(f, batches=150, batch_s=1e-3):
    """Minimum over `batches` batches of about `batch_s` seconds of the time per call [s]."""
    t0 = time.perf_counter()
    f()
    n = max(1, int(batch_s / (time.perf_counter() - t0)))
    best = float("inf")
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def main():
    data = json.load(open(os.path.join(ref.FIX, "collision_cases.json")))
    meshes = {k: trimesh.load(os.path.join(ref.FIX, v["file"]), process=True) for k, v in data["meshes"].items()}
    out = {}
    far = np.eye(4)
    far[0, 3] = 10.0
    sa, sb = fcl.CollisionObject(fcl.Sphere(0.01)), ref.fcl_obj(fcl.Sphere(0.01), far)
    overhead = {
        "collision": timeit(lambda: fcl.collide(sa, sb, fcl.CollisionRequest(), fcl.CollisionResult())),
        "distance": timeit(lambda: fcl.distance(sa, sb, fcl.DistanceRequest(), fcl.DistanceResult())),
    }
    out["python_call_overhead_s"] = overhead
    print(f"python call overhead: collision {overhead['collision'] * 1e6:.2f}us distance {overhead['distance'] * 1e6:.2f}us")
    for c in data["discrete"]:
        if c["name"] not in CASES:
            continue
        Ma, Mb = np.array(c["pose_A"]), np.array(c["pose_B"])
        fa, fb = ref.fcl_bvh(meshes[c["A"]]), ref.fcl_bvh(meshes[c["B"]])
        oa, ob = ref.fcl_obj(fa, Ma), ref.fcl_obj(fb, Mb)
        ca, cb = ref.coal_bvh(meshes[c["A"]]), ref.coal_bvh(meshes[c["B"]])
        ta, tb = ref.coal_tf(Ma), ref.coal_tf(Mb)
        r = {
            "fcl_collision_s": timeit(lambda: fcl.collide(oa, ob, fcl.CollisionRequest(), fcl.CollisionResult())),
            "fcl_distance_s": timeit(lambda: fcl.distance(oa, ob, fcl.DistanceRequest(), fcl.DistanceResult())),
            "coal_collision_s": timeit(lambda: coal.collide(ca, ta, cb, tb, coal.CollisionRequest(), coal.CollisionResult())),
            "coal_distance_s": timeit(lambda: coal.distance(ca, ta, cb, tb, coal.DistanceRequest(), coal.DistanceResult())),
        }
        r["fcl_collision_net_s"] = r["fcl_collision_s"] - overhead["collision"]
        r["fcl_distance_net_s"] = r["fcl_distance_s"] - overhead["distance"]
        out[c["name"]] = r
        print(f"{c['name']:32s} " + " ".join(f"{k}={v * 1e6:9.1f}us" for k, v in r.items()))
    json.dump(out, sys.stdout if len(sys.argv) < 2 else open(sys.argv[1], "w"), indent=1)


if __name__ == "__main__":
    main()
