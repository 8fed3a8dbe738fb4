#!/usr/bin/env python3
"""Motion reference fixtures from pinocchio: joint and frame velocities / accelerations, frame
classical accelerations, frame Jacobian time variations, the centre of mass, its velocity and its
Jacobian, for the UR5 and Panda URDFs of tests/fixtures/robots/ (loaded as kinematics.py loads them).

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/kinematics_derivatives.py
Writes tests/fixtures/kinematics_motion_{ur5,panda}.json (format: tools/refgen/README.md).
"""
from __future__ import annotations

import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kinematics import FIX, PANDA_URDF, UR5_URDF, panda_model, rel, sha256, ur5_model  # noqa: E402

N_CASES = 30
REFS = {"world": pin.WORLD, "local": pin.LOCAL, "local_world_aligned": pin.LOCAL_WORLD_ALIGNED}


def vec6(m: pin.Motion) -> list:
    return np.concatenate([m.linear, m.angular]).tolist()


def random_qva(model, n, seed):
    rng = np.random.default_rng(seed)
    lo = np.maximum(model.lowerPositionLimit, -math.pi)
    hi = np.minimum(model.upperPositionLimit, math.pi)
    out = []
    for _ in range(n):
        q = rng.uniform(lo, hi)
        v = rng.uniform(-1, 1, model.nv)
        a = rng.uniform(-1, 1, model.nv)
        out.append((q, v, a))
    return out


def frame_lwa_velocity(model, data, q, v, fid):
    pin.forwardKinematics(model, data, q, v)
    return pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector.copy()


def case(model, data, fids, q, v, a):
    """Everything pinocchio computes at (q, v, a), plus oracle self-checks (finite differences)."""
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    c = {"q": q.tolist(), "v": v.tolist(), "a": a.tolist(),
         "joint_velocities": [vec6(data.v[j]) for j in range(1, model.njoints)],
         "joint_accelerations": [vec6(data.a[j]) for j in range(1, model.njoints)],
         "frames": {}}
    for name, fid in fids.items():
        f = {}
        for key, rf in REFS.items():
            f[f"v_{key}"] = vec6(pin.getFrameVelocity(model, data, fid, rf))
            f[f"a_{key}"] = vec6(pin.getFrameAcceleration(model, data, fid, rf))
            f[f"a_classical_{key}"] = vec6(pin.getFrameClassicalAcceleration(model, data, fid, rf))
        c["frames"][name] = f
    pin.computeJointJacobiansTimeVariation(model, data, q, v)
    for name, fid in fids.items():
        for key, rf in REFS.items():
            c["frames"][name][f"dJ_{key}"] = pin.getFrameJacobianTimeVariation(model, data, fid, rf).tolist()
    com = pin.centerOfMass(model, data, q, v).copy()
    vcom = data.vcom[0].copy()
    Jcom = pin.jacobianCenterOfMass(model, data, q).copy()
    c.update({"com": com.tolist(), "com_velocity": vcom.tolist(), "com_jacobian": Jcom.tolist(),
              "mass": float(data.mass[0])})

    # oracle self-checks
    h = 1e-6
    checks = {"vcom_vs_Jcom_v": float(np.abs(Jcom @ v - vcom).max())}
    e = 0.0
    for k in range(model.nv):
        dq = np.zeros(model.nv); dq[k] = h
        cp = pin.centerOfMass(model, data, pin.integrate(model, q, dq)).copy()
        cm = pin.centerOfMass(model, data, pin.integrate(model, q, -dq)).copy()
        e = max(e, np.abs((cp - cm) / (2 * h) - Jcom[:, k]).max())
    checks["Jcom_vs_finite_diff"] = float(e)
    e_a, e_dj = 0.0, 0.0
    for name, fid in fids.items():
        # Classical acceleration (LWA) = d/dt of the LWA frame velocity along (q + v t, v + a t).
        vp = frame_lwa_velocity(model, data, q + v * h, v + a * h, fid)
        vm = frame_lwa_velocity(model, data, q - v * h, v - a * h, fid)
        acc = np.array(c["frames"][name]["a_classical_local_world_aligned"])
        e_a = max(e_a, np.abs((vp - vm) / (2 * h) - acc).max())
        for key, rf in REFS.items():
            Jp = pin.computeFrameJacobian(model, data, q + v * h, fid, rf)
            Jm = pin.computeFrameJacobian(model, data, q - v * h, fid, rf)
            e_dj = max(e_dj, np.abs((Jp - Jm) / (2 * h) - np.array(c["frames"][name][f"dJ_{key}"])).max())
    checks["a_classical_lwa_vs_finite_diff"] = float(e_a)
    checks["dJ_vs_finite_diff"] = float(e_dj)
    return c, checks


def write(robot, model, frames, seed, source, extra, fname):
    data = model.createData()
    fids = {}
    for name in frames:
        assert model.existFrame(name), name
        fids[name] = model.getFrameId(name)
    cases, worst = [], {}
    for q, v, a in random_qva(model, N_CASES, seed):
        c, ch = case(model, data, fids, q, v, a)
        cases.append(c)
        for k, x in ch.items():
            worst[k] = max(worst.get(k, 0.0), x)
    doc = {"robot": robot, "source": source, "frames": frames, "nv": model.nv,
           "pinocchio_version": pin.__version__,
           "joint_names": [model.names[j] for j in range(1, model.njoints)],
           "universe_mass_not_counted": float(model.inertias[0].mass),
           **extra, "seed": seed, "worst_checks": worst, "cases": cases}
    path = os.path.join(FIX, fname)
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=None, separators=(",", ":"))
        fh.write("\n")
    print(f"{fname}: {len(cases)} cases, {os.path.getsize(path)} B, worst "
          + ", ".join(f"{k}={x:.1e}" for k, x in worst.items()), file=sys.stderr)
    for k, x in worst.items():
        assert x < 1e-6, (fname, k, x)


COMMON = ("(q, v, a): q ~ U(max(lower,-pi), min(upper,pi)), v, a ~ U(-1, 1), drawn per case in that order "
          "from numpy default_rng(seed); forwardKinematics(q, v, a) + updateFramePlacements; "
          "getFrameVelocity / getFrameAcceleration / getFrameClassicalAcceleration (WORLD, LOCAL, "
          "LOCAL_WORLD_ALIGNED); computeJointJacobiansTimeVariation(q, v) + getFrameJacobianTimeVariation; "
          "centerOfMass(q, v) (data.com[0], data.vcom[0], data.mass[0]) and jacobianCenterOfMass(q)")


def main():
    write("ur5", ur5_model(), ["tool0", "forearm_link"], 11,
          "pinocchio.buildModelFromUrdf(tests/fixtures/robots/ur5/ur_description/urdf/ur5_robot.urdf); " + COMMON,
          {"urdf": rel(UR5_URDF), "urdf_sha256": sha256(UR5_URDF)}, "kinematics_motion_ur5.json")
    write("panda", panda_model(), ["panda_hand_tcp", "panda_link4"], 12,
          "pinocchio.buildModelFromUrdf(tests/fixtures/robots/panda/panda_description/urdf/panda.urdf) then "
          "buildReducedModel locking panda_finger_joint1, panda_finger_joint2 at 0 (7 DOF); " + COMMON,
          {"urdf": rel(PANDA_URDF), "urdf_sha256": sha256(PANDA_URDF),
           "locked_joints": ["panda_finger_joint1", "panda_finger_joint2"]}, "kinematics_motion_panda.json")


if __name__ == "__main__":
    main()
