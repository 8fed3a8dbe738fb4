#!/usr/bin/env python3
"""Which of example-robot-data's URDFs pinocchio loads, their joints in q order and link poses.

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/urdf_corpus.py

Writes tests/fixtures/urdf_corpus.json. No URDF is copied: the Rust test
(crates/armkit-urdf/tests/urdf_corpus.rs) reads them from this venv's example-robot-data and skips,
saying so, when they are absent. Per URDF (path relative to example-robot-data's robots/):
  loads:   whether pinocchio.buildModelFromUrdf (no root joint, mimic joints independent, its
           defaults) accepts it; if not, `error` holds its message
  joints:  joint names in q order, `types` pinocchio's joint model per joint (shortname)
  links:   BODY frame names in frame order
  cases:   2 configurations (seed 24), one angle / displacement per joint, uniform within the
           joint's position limits clipped to [-pi, pi] (continuous joints: [-pi, pi], passed to
           pinocchio as the (cos, sin) pair it uses), each with world_T_link for every link as
           12 numbers (the rows of the 3x4 [R | p], 13 significant digits).
"""
from __future__ import annotations

import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(REPO, "tests", "fixtures", "urdf_corpus.json")
ERD = os.path.join(sys.prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                   "site-packages", "cmeel.prefix", "share", "example-robot-data", "robots")
SEED = 24
CASES = 2


def urdfs() -> list[str]:
    found = []
    for root, _, files in os.walk(ERD):
        for f in files:
            if f.endswith(".urdf"):
                found.append(os.path.relpath(os.path.join(root, f), ERD))
    return sorted(found)


def short(x: float) -> float:
    return float(f"{x:.13g}")


def entry(rel: str, rng: np.random.Generator) -> dict:
    path = os.path.join(ERD, rel)
    try:
        model = pin.buildModelFromUrdf(path)
    except Exception as e:  # pinocchio raises ValueError / RuntimeError with its message
        return {"urdf": rel, "loads": False, "error": str(e).replace(ERD + os.sep, "").strip()}
    data = model.createData()
    joints, types, revolute_like = [], [], []
    for i in range(1, model.njoints):
        jm = model.joints[i]
        joints.append(model.names[i])
        types.append(jm.shortname())
        if jm.nq not in (1, 2) or jm.nv != 1:
            raise SystemExit(f"{rel}: joint {model.names[i]} has nq {jm.nq}, nv {jm.nv}")
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    cases = []
    for _ in range(CASES):
        angles = []
        q = np.zeros(model.nq)
        for i in range(1, model.njoints):
            jm = model.joints[i]
            if jm.nq == 2:  # continuous: (cos, sin)
                a = rng.uniform(-math.pi, math.pi)
                q[jm.idx_q], q[jm.idx_q + 1] = math.cos(a), math.sin(a)
            else:
                lo = max(model.lowerPositionLimit[jm.idx_q], -math.pi)
                hi = min(model.upperPositionLimit[jm.idx_q], math.pi)
                if not lo < hi:
                    lo, hi = -math.pi, math.pi
                a = rng.uniform(lo, hi)
                q[jm.idx_q] = a
            angles.append(a)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        poses = {}
        for f_id, f in enumerate(model.frames):
            if f.type == pin.FrameType.BODY:
                m = data.oMf[f_id].homogeneous[:3, :]
                poses[f.name] = [short(x) for x in m.reshape(-1)]
        cases.append({"q": angles, "world_t_link": poses})
    return {"urdf": rel, "loads": True, "joints": joints, "types": types, "links": links,
            "cases": cases}


def main() -> None:
    rng = np.random.default_rng(SEED)
    entries = [entry(rel, rng) for rel in urdfs()]
    out = {
        "source": "example-robot-data 6.0.0, share/example-robot-data/robots/",
        "generator": f"tools/refgen/urdf_corpus.py, pinocchio {pin.__version__}, seed {SEED}",
        "urdfs": entries,
    }
    with open(OUT, "w") as fh:
        json.dump(out, fh, separators=(",", ":"))
        fh.write("\n")
    loaded = sum(e["loads"] for e in entries)
    print(f"{OUT}: pinocchio loads {loaded} of {len(entries)} URDFs", file=sys.stderr)
    for e in entries:
        if not e["loads"]:
            print(f"  refused: {e['urdf']}: {e['error'][:100]}", file=sys.stderr)


if __name__ == "__main__":
    main()
