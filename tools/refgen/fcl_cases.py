#!/usr/bin/env python3
"""Write the mesh benchmark cases of crates/armkit-collision/benches/collision.rs (meshes as
trimesh loads them from the fixture STLs, duplicate vertices merged, and the two poses) as plain
text for tools/refgen/bench_fcl.cpp:
  per case: name / nvA ntA / vertices / faces / nvB ntB / vertices / faces / pose_A (16) / pose_B (16)
Run: ~/.cache/fcl-venv/bin/python tools/refgen/fcl_cases.py > /tmp/fcl_cases.txt"""
import json
import os
import sys

import trimesh

sys.path.insert(0, os.path.dirname(__file__))
from bench_fcl import CASES  # noqa: E402

FIX = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures")


def main():
    data = json.load(open(os.path.join(FIX, "collision_cases.json")))
    meshes = {k: trimesh.load(os.path.join(FIX, v["file"]), process=True) for k, v in data["meshes"].items()}
    out = sys.stdout
    for c in data["discrete"]:
        if c["name"] not in CASES:
            continue
        out.write(c["name"] + "\n")
        for side in ("A", "B"):
            m = meshes[c[side]]
            out.write(f"{len(m.vertices)} {len(m.faces)}\n")
            for v in m.vertices:
                out.write(" ".join(repr(float(x)) for x in v) + "\n")
            for f in m.faces:
                out.write(" ".join(str(int(i)) for i in f) + "\n")
        for side in ("pose_A", "pose_B"):
            out.write(" ".join(repr(float(x)) for row in c[side] for x in row) + "\n")


if __name__ == "__main__":
    main()
