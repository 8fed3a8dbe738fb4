#!/usr/bin/env python3
"""Reference fixtures for the dynamics derivatives, M^-1, the centre of mass and the regressor
(pinocchio computeRNEADerivatives, computeABADerivatives, computeMinverse, centerOfMass,
jacobianCenterOfMass, computeJointTorqueRegressor).

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/dynamics_derivatives.py
Writes tests/fixtures/dynamics_derivatives_{ur5,panda,xarm7,rm65}.json from the URDF copies in
tests/fixtures/robots/ (the Panda with its fingers locked: 7 DOF), 40 seeded cases each:
  q ~ U(lower, upper) clipped to [-pi, pi]; v, a, tau ~ U(-1, 1) (dyn_ref.random_cases);
  fext: one wrench per joint body, U(-10, 10) N and U(-1, 1) N m, in the joint frame, applied by
  the environment on the robot (pinocchio's convention).
Matrices are row-major nested lists. pinocchio fills only the upper triangle of M and M^-1: they
are symmetrised here. Each case also records the oracle's self-checks (regressor times the
parameters against rnea, the ABA derivatives against -M^-1 times the RNEA derivatives, central
differences of rnea), which must be ~1e-8 or less.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dyn_ref  # noqa: E402

REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
FIX = os.path.join(REPO, "tests", "fixtures")
ROBOTS = {
    "ur5": ("robots/ur5/ur_description/urdf/ur5_robot.urdf", [], 21),
    "panda": ("robots/panda/panda_description/urdf/panda.urdf",
              ["panda_finger_joint1", "panda_finger_joint2"], 22),
    "xarm7": ("robots/xarm7/xarm_description/urdf/xarm7.urdf", [], 23),
    "rm65": ("robots/rm65/rm_description/urdf/rm_65.urdf", [], 24),
}
CASES = 40


def sym(m):
    m = np.array(m)
    return np.triu(m) + np.triu(m, 1).T


def rows(m):
    return np.asarray(m).tolist()


def forces(model, rng):
    fext = pin.StdVec_Force()
    fext.append(pin.Force.Zero())
    wrenches = []
    for _ in range(1, model.njoints):
        w = np.concatenate([rng.uniform(-10, 10, 3), rng.uniform(-1, 1, 3)])
        fext.append(pin.Force(w[:3], w[3:]))
        wrenches.append(w.tolist())
    return fext, wrenches


def copies(results):
    """pinocchio returns views of `data`: copy them before the next call overwrites them."""
    return tuple(np.array(r, copy=True) for r in results)


def case(model, data, c, rng):
    q, v, a, tau = (np.array(c[k]) for k in ("q", "v", "a", "tau"))
    fext, wrenches = forces(model, rng)
    out = {"q": c["q"], "v": c["v"], "a": c["a"], "tau": c["tau"], "fext": wrenches}
    dq, dv, da = copies(pin.computeRNEADerivatives(model, data, q, v, a))
    out["dtau_dq"], out["dtau_dv"], out["dtau_da"] = rows(dq), rows(dv), rows(sym(da))
    dq_f, dv_f, _ = copies(pin.computeRNEADerivatives(model, data, q, v, a, fext))
    out["dtau_dq_fext"], out["dtau_dv_fext"] = rows(dq_f), rows(dv_f)
    ddq_dq, ddq_dv, ddq_dtau = copies(pin.computeABADerivatives(model, data, q, v, tau))
    out["ddq_dq"], out["ddq_dv"], out["ddq_dtau"] = rows(ddq_dq), rows(ddq_dv), rows(sym(ddq_dtau))
    ddq_dq_f, ddq_dv_f, _ = copies(pin.computeABADerivatives(model, data, q, v, tau, fext))
    out["ddq_dq_fext"], out["ddq_dv_fext"] = rows(ddq_dq_f), rows(ddq_dv_f)
    minv = sym(pin.computeMinverse(model, data, q).copy())
    out["minverse"] = rows(minv)
    pin.centerOfMass(model, data, q, v)
    out["com"], out["com_velocity"] = data.com[0].tolist(), data.vcom[0].tolist()
    out["com_jacobian"] = rows(pin.jacobianCenterOfMass(model, data, q).copy())
    y = pin.computeJointTorqueRegressor(model, data, q, v, a).copy()
    out["regressor"] = rows(y)

    # The oracle's self-checks.
    pi = np.concatenate([model.inertias[j].toDynamicParameters() for j in range(1, model.njoints)])
    tau_rnea = pin.rnea(model, data, q, v, a).copy()
    ddq = pin.aba(model, data, q, v, tau).copy()
    rdq, rdv, _ = copies(pin.computeRNEADerivatives(model, data, q, v, ddq))
    h = 1e-6
    fd = np.zeros((model.nv, model.nv))
    for k in range(model.nv):
        e = np.zeros(model.nv)
        e[k] = h
        fd[:, k] = (pin.rnea(model, data, q + e, v, a) - pin.rnea(model, data, q - e, v, a)) / (2 * h)
    scale = max(1.0, np.abs(tau_rnea).max())
    out["checks"] = {
        "regressor_pi_vs_rnea": float(np.abs(y @ pi - tau_rnea).max() / scale),
        "aba_derivatives_vs_minv_rnea_derivatives": float(
            max(np.abs(ddq_dq + minv @ rdq).max(), np.abs(ddq_dv + minv @ rdv).max())),
        "minv_times_m": float(np.abs(minv @ sym(pin.crba(model, data, q)) - np.eye(model.nv)).max()),
        "dtau_dq_vs_central_difference": float(np.abs(fd - dq).max() / max(1.0, np.abs(dq).max())),
    }
    return out


def main():
    for name, (rel, lock, seed) in ROBOTS.items():
        urdf = os.path.join(FIX, rel)
        model = dyn_ref.load_model(urdf, lock)
        data = model.createData()
        assert model.nq == model.nv, name
        rng = np.random.default_rng(seed + 1000)
        cases = [case(model, data, c, rng) for c in dyn_ref.random_cases(model, CASES, seed)]
        worst = {k: max(c["checks"][k] for c in cases) for k in cases[0]["checks"]}
        for k, v in worst.items():
            assert v < 1e-6, (name, k, v)
        meta = {
            "generator": "tools/refgen/dynamics_derivatives.py",
            "pinocchio_version": pin.__version__,
            "urdf": os.path.relpath(urdf, REPO),
            "locked_joints": lock,
            "seed": seed,
            "nv": model.nv,
            "joints": [model.names[j] for j in range(1, model.njoints)],
            "gravity": model.gravity.linear.tolist(),
            "total_mass": float(sum(model.inertias[j].mass for j in range(1, model.njoints))),
            "conventions": {
                "matrices": "row-major nested lists",
                "dtau_da": "= M, symmetrised", "ddq_dtau": "= M^-1, symmetrised",
                "minverse": "computeMinverse, symmetrised",
                "fext": "per joint [fx, fy, fz, nx, ny, nz] in the joint frame, applied on the robot",
                "*_fext": "the derivatives with fext",
                "com": "centerOfMass(q, v): data.com[0], data.vcom[0] (moving bodies only)",
                "com_jacobian": "jacobianCenterOfMass(q), 3 x nv, world axes",
                "regressor": "computeJointTorqueRegressor(q, v, a), nv x 10 nv; per body "
                             "[m, mc_x, mc_y, mc_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz], I about the joint origin",
            },
            "worst_checks": worst,
        }
        out = os.path.join(FIX, f"dynamics_derivatives_{name}.json")
        with open(out, "w") as fh:
            fh.write(json.dumps({"meta": meta, "cases": cases}, separators=(",", ":")) + "\n")
        print(f"wrote {out} ({os.path.getsize(out) / 1e6:.2f} MB); worst checks: "
              + ", ".join(f"{k}={v:.1e}" for k, v in worst.items()), file=sys.stderr)


if __name__ == "__main__":
    main()
