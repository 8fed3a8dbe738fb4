"""IK-Geo solution counts on the UR5 -> tests/fixtures/ik_ur5_counts.json.

Reference: the `ik-geo` Python package (1.0.3; Elias and Wen, "IK-Geo: Unified robot inverse
kinematics using subproblem decomposition", arXiv:2211.05737). The UR5 is armkit's `ur5` preset
(standard DH, d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823), rebuilt
here with numpy alone: its zero-configuration axes H and offsets P (IK-Geo's kinematic
description) are taken from the DH frames, and `Robot.three_parallel_two_intersecting(H, P)`
is the solver. 1000 poses come from uniform random configurations in [-pi, pi]^6 (seed 2024)
through the numpy DH forward kinematics, as the pose of the preset's `tool` frame (4x4,
row-major). For each pose the count is the number of ik-geo results NOT flagged least-squares
that are distinct (modulo 2 pi, 1e-6 rad); each counted result is checked to reproduce the
pose to 1e-8. ik-geo's get_ik reads its rotation argument column-major, so R.T is passed.

Run from the repo root: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/ik_counts.py
"""

import json
from collections import Counter

import numpy as np
import ik_geo

D = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
A = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]
ALPHA = [np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0]


def dh(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ])


def fk(q):
    t = np.eye(4)
    for i in range(6):
        t = t @ dh(q[i], D[i], A[i], ALPHA[i])
    return t


def description():
    """H (3x6 axes) and P (3x7 offsets) at q = 0, and the tool rotation R_6T at q = 0."""
    t = np.eye(4)
    frames = [t]
    for i in range(6):
        t = t @ dh(0.0, D[i], A[i], ALPHA[i])
        frames.append(t)
    h = np.array([frames[i][:3, 2] for i in range(6)]).T  # joint i turns about z of frame i-1
    o = [frames[i][:3, 3] for i in range(6)]
    # Axis 5 is z4 and axis 6 is z5; with a5 = 0 the origin of frame 5 lies on both.
    o[4] = o[5] = frames[5][:3, 3]
    p = np.zeros((3, 7))
    p[:, 0] = o[0]
    for i in range(1, 6):
        p[:, i] = o[i] - o[i - 1]
    p[:, 6] = frames[6][:3, 3] - o[5]
    return h, p, frames[6][:3, :3]


def same(a, b, tol=1e-6):
    d = np.mod(np.asarray(a) - np.asarray(b), 2 * np.pi)
    return bool(np.all(np.minimum(d, 2 * np.pi - d) <= tol))


def main():
    h, p, r6t = description()
    robot = ik_geo.Robot.three_parallel_two_intersecting(h.T.tolist(), p.T.tolist())
    rng = np.random.default_rng(2024)
    cases = []
    for _ in range(1000):
        q = rng.uniform(-np.pi, np.pi, 6)
        t = fk(q)
        r06 = t[:3, :3] @ r6t.T  # IK-Geo's end frame has R_6T = I
        sols = robot.get_ik(r06.T.tolist(), t[:3, 3].tolist())
        exact = []
        for qs, is_ls in sols:
            if is_ls:
                continue
            te = fk(qs)
            assert np.abs(te - t).max() < 1e-8, (q, qs)
            if not any(same(qs, e) for e in exact):
                exact.append(list(qs))
        assert any(same(q, e) for e in exact), ("generating q missing", q)
        cases.append({"q": q.tolist(), "matrix": t.tolist(), "count": len(exact)})
    hist = Counter(c["count"] for c in cases)
    out = {
        "source": "ik-geo 1.0.3 (pip), Robot.three_parallel_two_intersecting on the ur5 preset",
        "robot": "ur5",
        "frame": "tool",
        "histogram": {str(k): v for k, v in sorted(hist.items(), reverse=True)},
        "cases": cases,
    }
    with open("tests/fixtures/ik_ur5_counts.json", "w") as f:
        json.dump(out, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print("histogram", dict(sorted(hist.items(), reverse=True)))


if __name__ == "__main__":
    main()
