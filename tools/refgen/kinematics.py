#!/usr/bin/env python3
"""Kinematics reference fixtures (FK joint placements, frame placement, frame Jacobians) from
pinocchio, plus an independent numpy closed form for the UR5e standard-DH chain.

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/kinematics.py
Writes tests/fixtures/kinematics_{ur5,panda,rm65,panda_mdh,ur5e}.json (see tools/refgen/README.md).
Needs tests/fixtures/robots/ (tools/refgen/copy_robots.py) for the URDF robots.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
FIX = os.path.join(REPO, "tests", "fixtures")
ERD = os.path.join(sys.prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                   "site-packages", "cmeel.prefix", "share", "example-robot-data", "robots")
UR5_URDF = os.path.join(FIX, "robots", "ur5", "ur_description", "urdf", "ur5_robot.urdf")
PANDA_URDF = os.path.join(FIX, "robots", "panda", "panda_description", "urdf", "panda.urdf")

DEG = math.pi / 180.0

# ---------------------------------------------------------------- DH tables (docs/DESIGN.md)
# RealMan RM65-B, modified DH rows (a[i-1], alpha[i-1], d[i], offset[i], limit)
RM65_MDH = [
    (0.0, 0.0, 0.2405, 0.0, 178 * DEG),
    (0.0, 90 * DEG, 0.0, 90 * DEG, 130 * DEG),
    (0.256, 0.0, 0.0, 90 * DEG, 135 * DEG),
    (0.0, 90 * DEG, 0.210, 0.0, 178 * DEG),
    (0.0, -90 * DEG, 0.0, 0.0, 128 * DEG),
    (0.0, 90 * DEG, 0.144, 0.0, 360 * DEG),
]
# Franka Panda, modified DH rows (a[i-1], d[i], alpha[i-1]); offsets 0; flange TransZ(0.107)
PANDA_MDH = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -math.pi / 2),
    (0.0, 0.316, math.pi / 2),
    (0.0825, 0.0, math.pi / 2),
    (-0.0825, 0.384, -math.pi / 2),
    (0.0, 0.0, math.pi / 2),
    (0.088, 0.0, math.pi / 2),
]
PANDA_FLANGE_D = 0.107
PANDA_LIMITS = [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)]
# UR5e standard DH (d, a, alpha), offsets 0
UR5E_SDH = [
    (0.1625, 0.0, math.pi / 2),
    (0.0, -0.425, 0.0),
    (0.0, -0.3922, 0.0),
    (0.1333, 0.0, math.pi / 2),
    (0.0997, 0.0, -math.pi / 2),
    (0.0996, 0.0, 0.0),
]


# ---------------------------------------------------------------- numpy elementary transforms
def rotx(t):
    c, s = math.cos(t), math.sin(t)
    T = np.eye(4); T[1, 1] = c; T[1, 2] = -s; T[2, 1] = s; T[2, 2] = c
    return T


def rotz(t):
    c, s = math.cos(t), math.sin(t)
    T = np.eye(4); T[0, 0] = c; T[0, 1] = -s; T[1, 0] = s; T[1, 1] = c
    return T


def trans(x, y, z):
    T = np.eye(4); T[:3, 3] = (x, y, z)
    return T


def se3(T: np.ndarray) -> pin.SE3:
    return pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())


def m44(M) -> list:
    A = M.homogeneous if isinstance(M, pin.SE3) else M
    return np.asarray(A).tolist()


def sha256(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def rel(path):
    return os.path.relpath(path, REPO)


# ---------------------------------------------------------------- models
def ur5_model():
    return pin.buildModelFromUrdf(UR5_URDF)


def panda_model():
    full = pin.buildModelFromUrdf(PANDA_URDF)
    lock = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    return pin.buildReducedModel(full, lock, pin.neutral(full))


def chain_model(name, placements, limits, flange_in_last, joint_names=None, inertias=None):
    """Serial chain of JointModelRZ; placements[i] = 4x4 of joint i+1 in joint i (parent);
    inertias[i] = pin.Inertia of body i+1 in joint i+1's frame (default zero)."""
    model = pin.Model()
    model.name = name
    parent = 0
    for i, P in enumerate(placements):
        jn = joint_names[i] if joint_names else f"joint{i + 1}"
        lo, hi = limits[i]
        jid = model.addJoint(parent, pin.JointModelRZ(), se3(P), jn,
                             np.array([100.0]), np.array([10.0]), np.array([lo]), np.array([hi]))
        model.appendBodyToJoint(jid, inertias[i] if inertias else pin.Inertia.Zero(), pin.SE3.Identity())
        prev = model.nframes - 1  # previous link frame (0 = universe for the first joint)
        fj = model.addJointFrame(jid, prev)
        model.addBodyFrame(f"link{i + 1}", jid, pin.SE3.Identity(), fj)
        parent = jid
    model.addFrame(pin.Frame("flange", parent, model.getFrameId(f"link{len(placements)}"),
                             se3(flange_in_last), pin.FrameType.OP_FRAME))
    return model


def rm65_model():
    P = [rotx(al) @ trans(a, 0, 0) @ rotz(off) @ trans(0, 0, d) for (a, al, d, off, _) in RM65_MDH]
    lim = [(-l, l) for (*_, l) in RM65_MDH]
    return chain_model("rm65", P, lim, np.eye(4))


def panda_mdh_model():
    P = [rotx(al) @ trans(a, 0, 0) @ trans(0, 0, d) for (a, d, al) in PANDA_MDH]
    return chain_model("panda_mdh", P, PANDA_LIMITS, trans(0, 0, PANDA_FLANGE_D))


def ur5e_fixed_parts():
    """F_i = TransZ(d_i) TransX(a_i) RotX(alpha_i): DH frame i in joint-i frame (= DH_{i-1} RotZ(q_i))."""
    return [trans(0, 0, d) @ trans(a, 0, 0) @ rotx(al) for (d, a, al) in UR5E_SDH]


def ur5e_model():
    F = ur5e_fixed_parts()
    P = [np.eye(4)] + F[:-1]
    lim = [(-2 * math.pi, 2 * math.pi)] * 6
    return chain_model("ur5e", P, lim, F[-1])


def ur5e_dh_frames(q):
    """Numpy closed form: cumulative standard-DH frames T_01 .. T_06."""
    T = np.eye(4)
    out = []
    for qi, (d, a, al) in zip(q, UR5E_SDH):
        T = T @ rotz(qi) @ trans(0, 0, d) @ trans(a, 0, 0) @ rotx(al)
        out.append(T.copy())
    return out


# ---------------------------------------------------------------- cases
def random_q(lo, hi, n, seed, clip_pi=True):
    rng = np.random.default_rng(seed)
    lo = np.asarray(lo, float); hi = np.asarray(hi, float)
    if clip_pi:
        lo = np.maximum(lo, -math.pi); hi = np.minimum(hi, math.pi)
    return [rng.uniform(lo, hi) for _ in range(n)]


def fd_check(model, data, q, fid, J_lwa, eps=1e-7):
    err = 0.0
    for k in range(model.nv):
        dv = np.zeros(model.nv); dv[k] = eps
        pin.framesForwardKinematics(model, data, pin.integrate(model, q, dv)); Mp = data.oMf[fid].copy()
        pin.framesForwardKinematics(model, data, pin.integrate(model, q, -dv)); Mm = data.oMf[fid].copy()
        dp = (Mp.translation - Mm.translation) / (2 * eps)
        w = pin.log3(Mp.rotation @ Mm.rotation.T) / (2 * eps)
        err = max(err, np.abs(dp - J_lwa[:3, k]).max(), np.abs(w - J_lwa[3:, k]).max())
    return float(err)


def kin_case(model, data, fid, q):
    assert model.nq == model.nv
    q = np.asarray(q, float)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    jp = [m44(data.oMi[j]) for j in range(1, model.njoints)]
    fp = data.oMf[fid].copy()
    J_w = pin.computeFrameJacobian(model, data, q, fid, pin.WORLD).copy()
    J_l = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL).copy()
    J_a = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED).copy()
    # oracle self-checks
    R, p = fp.rotation, fp.translation
    B = np.zeros((6, 6)); B[:3, :3] = R.T; B[3:, 3:] = R.T
    Jw_from_a = J_a.copy(); Jw_from_a[:3] = J_a[:3] - np.cross(J_a[3:].T, p).T  # v_o = v_p - w x p
    checks = {"J_local_vs_rotated_lwa": float(np.abs(B @ J_a - J_l).max()),
              "J_world_vs_shifted_lwa": float(np.abs(Jw_from_a - J_w).max()),
              "J_lwa_vs_finite_diff": fd_check(model, data, q, fid, J_a)}
    case = {"q": q.tolist(), "joint_placements": jp, "frame_placement": m44(fp),
            "J_world": J_w.tolist(), "J_local": J_l.tolist(), "J_local_world_aligned": J_a.tolist()}
    return case, checks


def write(robot, model, frame, qs, source, extra, fname, post=None):
    data = model.createData()
    assert model.existFrame(frame), (frame, [f.name for f in model.frames])
    fid = model.getFrameId(frame)
    cases, worst = [], {}
    for q in qs:
        c, ch = kin_case(model, data, fid, q)
        if post:
            ch.update(post(model, data, fid, q, c))
        cases.append(c)
        for k, v in ch.items():
            worst[k] = max(worst.get(k, 0.0), v)
    doc = {"robot": robot, "source": source, "frame": frame, "nv": model.nv,
           "pinocchio_version": pin.__version__,
           "joint_names": [model.names[j] for j in range(1, model.njoints)],
           "lower": model.lowerPositionLimit.tolist(), "upper": model.upperPositionLimit.tolist(),
           "frame_parent_joint": model.names[model.frames[fid].parentJoint],
           **extra, "worst_checks": worst, "cases": cases}
    path = os.path.join(FIX, fname)
    with open(path, "w") as fh:
        json.dump(doc, fh, indent=None, separators=(",", ":"))
        fh.write("\n")
    print(f"{fname}: {len(cases)} cases, nv={model.nv}, frame={frame}, {os.path.getsize(path)} B, worst "
          + ", ".join(f"{k}={v:.1e}" for k, v in worst.items()), file=sys.stderr)
    for k, v in worst.items():
        assert v < 1e-5, (fname, k, v)


def same_as_erd(model_copy, erd_urdf, lock=()):
    """The repo copy differs only by mesh URIs; confirm the kinematic model is identical."""
    m = pin.buildModelFromUrdf(erd_urdf)
    if lock:
        m = pin.buildReducedModel(m, [m.getJointId(n) for n in lock], pin.neutral(m))
    assert m.njoints == model_copy.njoints and m.nframes == model_copy.nframes
    for a, b in zip(m.jointPlacements, model_copy.jointPlacements):
        assert np.allclose(a.homogeneous, b.homogeneous, atol=0, rtol=0)
    for a, b in zip(m.inertias, model_copy.inertias):
        assert np.array_equal(a.matrix(), b.matrix())


def main():
    os.makedirs(FIX, exist_ok=True)

    # UR5 (URDF)
    m = ur5_model()
    same_as_erd(m, os.path.join(ERD, "ur_description/urdf/ur5_robot.urdf"))
    write("ur5", m, "tool0", random_q(m.lowerPositionLimit, m.upperPositionLimit, 100, 1),
          "pinocchio.buildModelFromUrdf(tests/fixtures/robots/ur5/ur_description/urdf/ur5_robot.urdf) "
          "(example-robot-data 6.0.0 ur5_robot.urdf, mesh URIs rewritten only); q ~ U(max(lower,-pi), "
          "min(upper,pi)) numpy default_rng(1); forwardKinematics + updateFramePlacements + "
          "computeFrameJacobian(WORLD/LOCAL/LOCAL_WORLD_ALIGNED)",
          {"urdf": rel(UR5_URDF), "urdf_sha256": sha256(UR5_URDF), "seed": 1}, "kinematics_ur5.json")

    # Panda (URDF, fingers locked)
    m = panda_model()
    same_as_erd(m, os.path.join(ERD, "panda_description/urdf/panda.urdf"),
                ("panda_finger_joint1", "panda_finger_joint2"))
    write("panda", m, "panda_hand_tcp", random_q(m.lowerPositionLimit, m.upperPositionLimit, 100, 2),
          "pinocchio.buildModelFromUrdf(tests/fixtures/robots/panda/panda_description/urdf/panda.urdf) then "
          "buildReducedModel locking panda_finger_joint1, panda_finger_joint2 at 0 (7 DOF); q ~ "
          "U(max(lower,-pi), min(upper,pi)) numpy default_rng(2); pinocchio FK + frame Jacobians",
          {"urdf": rel(PANDA_URDF), "urdf_sha256": sha256(PANDA_URDF), "seed": 2,
           "locked_joints": ["panda_finger_joint1", "panda_finger_joint2"]}, "kinematics_panda.json")

    # RM65-B (modified DH, hand-built pinocchio model)
    m = rm65_model()
    d = m.createData(); pin.framesForwardKinematics(m, d, np.zeros(6))
    assert np.allclose(d.oMf[m.getFrameId("flange")].translation, [0, 0, 0.8505], atol=1e-12)
    write("rm65", m, "flange", random_q(m.lowerPositionLimit, m.upperPositionLimit, 100, 3, clip_pi=False),
          "pinocchio model built by hand from the RM65-B modified-DH table in DESIGN.md: joint i = "
          "JointModelRZ placed at RotX(alpha[i-1]) TransX(a[i-1]) RotZ(offset[i]) TransZ(d[i]) in joint i-1; "
          "q = theta (offset NOT included in q); flange = joint 6 frame; q ~ U(-limit, limit) (not clipped) "
          "numpy default_rng(3)",
          {"seed": 3, "mdh_rows": {"columns": ["a_prev", "alpha_prev", "d", "offset", "limit"],
                                   "rows": [list(r) for r in RM65_MDH]},
           "flange_in_last_joint": m44(np.eye(4))}, "kinematics_rm65.json")

    # Panda (modified DH, hand-built); cross-check against the URDF panda_link8
    m = panda_mdh_model()
    urdf_m = panda_model(); urdf_d = urdf_m.createData(); fid8 = urdf_m.getFrameId("panda_link8")

    def cross(model, data, fid, q, c):
        pin.framesForwardKinematics(urdf_m, urdf_d, np.asarray(q))
        e = np.abs(urdf_d.oMf[fid8].homogeneous - np.array(c["frame_placement"])).max()
        ej = max(np.abs(urdf_d.oMi[j].homogeneous - np.array(c["joint_placements"][j - 1])).max()
                 for j in range(1, 8))
        return {"flange_vs_urdf_panda_link8": float(e), "joints_vs_urdf_joints": float(ej)}

    write("panda_mdh", m, "flange", random_q(m.lowerPositionLimit, m.upperPositionLimit, 100, 4, clip_pi=False),
          "pinocchio model built by hand from the Panda modified-DH table in DESIGN.md: joint i = JointModelRZ "
          "placed at RotX(alpha[i-1]) TransX(a[i-1]) TransZ(d[i]) in joint i-1 (offsets 0); flange = joint 7 "
          "frame * TransZ(0.107); q ~ U(lower, upper) numpy default_rng(4). Cross-checked against the URDF "
          "(panda_link8 frame and joint frames agree, see worst_checks)",
          {"seed": 4, "mdh_rows": {"columns": ["a_prev", "d", "alpha_prev"],
                                   "rows": [list(r) for r in PANDA_MDH]},
           "flange_in_last_joint": m44(trans(0, 0, PANDA_FLANGE_D))}, "kinematics_panda_mdh.json", post=cross)

    # UR5e (standard DH): numpy closed form + pinocchio Jacobians of the same chain
    m = ur5e_model()
    F = ur5e_fixed_parts()
    qs = random_q(-np.pi * np.ones(6), np.pi * np.ones(6), 100, 5)
    dh_by_q = {}

    def ur5e_post(model, data, fid, q, c):
        T = ur5e_dh_frames(q)
        c["dh_frames"] = [m44(t) for t in T]
        c["flange_pose_numpy"] = m44(T[-1])
        e_f = np.abs(T[-1] - np.array(c["frame_placement"])).max()
        e_j = max(np.abs(np.array(c["joint_placements"][i]) @ F[i] - T[i]).max() for i in range(6))
        return {"pin_flange_vs_numpy": float(e_f), "pin_oMi_Fi_vs_numpy_dh": float(e_j)}

    write("ur5e", m, "flange", qs,
          "UR5e standard DH from DESIGN.md, T_i = RotZ(q_i) TransZ(d_i) TransX(a_i) RotX(alpha_i) (offsets 0). "
          "dh_frames / flange_pose_numpy: plain numpy products T_1...T_i. joint_placements / frame_placement / "
          "Jacobians: pinocchio model of the same chain, joint i (JointModelRZ) placed at F_{i-1} = TransZ(d_{i-1}) "
          "TransX(a_{i-1}) RotX(alpha_{i-1}) in joint i-1 (joint 1 at identity), flange frame = F_6 on joint 6, so "
          "oMi[i] = T_0,i-1 RotZ(q_i) and oMi[i] F_i = T_0i. q ~ U(-pi, pi) numpy default_rng(5)",
          {"seed": 5, "sdh_rows": {"columns": ["d", "a", "alpha"], "rows": [list(r) for r in UR5E_SDH]},
           "flange_in_last_joint": m44(F[-1]),
           "fixed_parts_F": [m44(f) for f in F]}, "kinematics_ur5e.json", post=ur5e_post)


if __name__ == "__main__":
    main()
