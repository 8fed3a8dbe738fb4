#!/usr/bin/env python3
"""Reference fixtures for crates/armkit/tests/trajectory.rs.

Run:  python3 -m venv /tmp/venv && /tmp/venv/bin/pip install numpy scipy toppra
      /tmp/venv/bin/python tools/refgen/trajectory.py

Writes
  tests/fixtures/trajectory_cubic.json  scipy.interpolate.CubicSpline (bc_type "natural" and
                                        "clamped") values and 1st-3rd derivatives at sample times
  tests/fixtures/trajectory_topp.json   toppra (TOPP-RA, Pham & Pham 2018) duration on the natural
                                        cubic-spline path through the waypoints at chord-length
                                        knots, 1000 uniform grid points, rest to rest
"""
import json
import time
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline
import toppra
import toppra.algorithm
import toppra.constraint

ROOT = Path(__file__).resolve().parents[2]
WAYPOINTS = np.array([
    [0, -1.2, 1.4, -0.3, 1.2, 0],
    [0.6, -0.9, 1.0, -0.6, 1.0, 0.8],
    [1.2, -1.3, 0.4, -0.1, 0.6, 1.6],
    [0.8, -0.6, 0.9, 0.5, 0.2, 0.9],
    [1.5, -0.4, 0.2, 0.9, -0.4, -0.5],
], dtype=float)
V_MAX = np.array([2, 2, 2.5, 3, 3, 3], dtype=float)
A_MAX = np.array([5, 5, 6, 8, 8, 8], dtype=float)
J_MAX = np.array([50, 50, 60, 80, 80, 80], dtype=float)
# Non-uniform knot times for the interpolation fixtures [s].
TIMES = np.array([0.0, 1.0, 2.5, 3.2, 4.5])
GRID_POINTS = 1000


def spline_fixture():
    ts = np.unique(np.concatenate([np.linspace(TIMES[0], TIMES[-1], 46), TIMES,
                                   TIMES[1:-1] - 1e-9, TIMES[1:-1] + 1e-9]))
    out = {"times": TIMES.tolist(), "waypoints": WAYPOINTS.tolist(), "sample_times": ts.tolist()}
    v0 = np.array([0.1, -0.2, 0.3, 0.0, -0.5, 0.4])
    v1 = np.array([-0.3, 0.2, 0.0, 0.1, 0.6, -0.2])
    cases = {
        "natural": CubicSpline(TIMES, WAYPOINTS, bc_type="natural"),
        "clamped": CubicSpline(TIMES, WAYPOINTS, bc_type=((1, v0), (1, v1))),
        "clamped_rest": CubicSpline(TIMES, WAYPOINTS, bc_type="clamped"),
    }
    out["clamped_start_velocity"] = v0.tolist()
    out["clamped_end_velocity"] = v1.tolist()
    for name, cs in cases.items():
        # Right-continuous jerk convention: at a knot, scipy evaluates the segment to the right
        # except at the last knot (the same as armkit).
        out[name] = {
            "position": cs(ts).tolist(),
            "velocity": cs(ts, 1).tolist(),
            "acceleration": cs(ts, 2).tolist(),
            "jerk": cs(ts, 3).tolist(),
        }
    return out


def topp_fixture():
    chord = np.linalg.norm(np.diff(WAYPOINTS, axis=0), axis=1)
    ss = np.concatenate([[0.0], np.cumsum(chord)])
    path = toppra.SplineInterpolator(ss, WAYPOINTS, bc_type="natural")
    grid = np.linspace(0.0, ss[-1], GRID_POINTS)
    vlim = np.vstack([-V_MAX, V_MAX]).T
    alim = np.vstack([-A_MAX, A_MAX]).T
    pc_vel = toppra.constraint.JointVelocityConstraint(vlim)
    pc_acc = toppra.constraint.JointAccelerationConstraint(alim)  # interpolation discretisation
    instance = toppra.algorithm.TOPPRA([pc_vel, pc_acc], path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        _sdd, sd, _ = instance.compute_parameterization(0.0, 0.0)
        best = min(best, time.perf_counter() - t0)
    # Duration of the discrete profile (constant s-double-dot between grid points).
    discrete = float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))
    traj = instance.compute_trajectory(0.0, 0.0)
    return {
        "waypoints": WAYPOINTS.tolist(),
        "v_max": V_MAX.tolist(),
        "a_max": A_MAX.tolist(),
        "j_max": J_MAX.tolist(),
        "path_knots": ss.tolist(),
        "grid_points": GRID_POINTS,
        "toppra_discrete_duration": discrete,
        "toppra_trajectory_duration": float(traj.duration),
        "toppra_parameterization_seconds": best,
        "toppra_version": getattr(toppra, "__version__", "0.6.10"),
    }


def main():
    fixtures = ROOT / "tests" / "fixtures"
    fixtures.mkdir(parents=True, exist_ok=True)
    (fixtures / "trajectory_cubic.json").write_text(json.dumps(spline_fixture(), indent=1) + "\n")
    topp = topp_fixture()
    (fixtures / "trajectory_topp.json").write_text(json.dumps(topp, indent=1) + "\n")
    print(json.dumps({k: v for k, v in topp.items() if "duration" in k or "seconds" in k}))


if __name__ == "__main__":
    main()
