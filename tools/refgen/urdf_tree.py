#!/usr/bin/env python3
"""Joint order and link poses of a tree URDF (example-robot-data's Solo quadruped) from pinocchio.

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/urdf_tree.py

Copies example-robot-data's solo_description/robots/solo.urdf unmodified to
tests/fixtures/robots/solo/solo.urdf (no meshes: the URDF still names them under package://), and
writes tests/fixtures/urdf_tree_solo.json:
  joints:  joint names in q order (pinocchio's: depth first from the root, a link's children in
           the order of their joints' names, as urdfdom sorts them; for Solo also file order)
  links:   names of every link (pinocchio BODY frame), file order
  cases:   10 configurations (seed 23, uniform in [-pi, pi]), each with q and, per link,
           world_T_link as a row-major 4x4.
The model is built without a root joint (base_link fixed to the world), as armkit does.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
FIX = os.path.join(REPO, "tests", "fixtures")
ERD = os.path.join(sys.prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                   "site-packages", "cmeel.prefix", "share", "example-robot-data", "robots")
SRC = os.path.join(ERD, "solo_description", "robots", "solo.urdf")
DST = os.path.join(FIX, "robots", "solo", "solo.urdf")
OUT = os.path.join(FIX, "urdf_tree_solo.json")
SEED = 23
CASES = 10


def main() -> None:
    os.makedirs(os.path.dirname(DST), exist_ok=True)
    shutil.copyfile(SRC, DST)
    digest = hashlib.sha256(open(DST, "rb").read()).hexdigest()

    model = pin.buildModelFromUrdf(DST)
    data = model.createData()
    assert model.nq == model.nv, "solo has no continuous joints"
    joints = [model.names[i] for i in range(1, model.njoints)]
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]

    rng = np.random.default_rng(SEED)
    cases = []
    for _ in range(CASES):
        q = rng.uniform(-math.pi, math.pi, model.nq)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        poses = {}
        for f_id, f in enumerate(model.frames):
            if f.type == pin.FrameType.BODY:
                poses[f.name] = data.oMf[f_id].homogeneous.tolist()
        cases.append({"q": q.tolist(), "world_t_link": poses})

    out = {
        "source": "example-robot-data 6.0.0 solo_description/robots/solo.urdf",
        "urdf_sha256": digest,
        "generator": f"tools/refgen/urdf_tree.py, pinocchio {pin.__version__}, seed {SEED}",
        "joints": joints,
        "links": links,
        "cases": cases,
    }
    with open(OUT, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print(f"{OUT}: {len(joints)} joints {joints}, {len(links)} links, {CASES} cases",
          file=sys.stderr)


if __name__ == "__main__":
    main()
