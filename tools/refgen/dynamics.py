#!/usr/bin/env python3
"""Dynamics reference fixtures (pinocchio RNEA, CRBA, ABA, gravity, nonlinear effects).

Run: ~/.cache/armkit-pinbench/venv/bin/python tools/refgen/dynamics.py
Writes
  tests/fixtures/dynamics_ur5.json    dyn_ref.py ur5 --random 100 --seed 1        (URDF, frame tool0)
  tests/fixtures/dynamics_panda.json  dyn_ref.py panda_arm --random 100 --seed 2  (fingers locked, 7 DOF)
  tests/fixtures/dynamics_ur5e.json   UR5e standard-DH chain + tools/refgen/ur5e_physical.json inertias,
                                      dyn_ref.py format + "rnea_tau_wrench" (flange wrench), seed 6
dyn_ref.py here is a verbatim copy of /work/shared/bench/pinocchio/dyn_ref.py.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dyn_ref  # noqa: E402
import kinematics as kin  # noqa: E402

FIX = kin.FIX
# External wrench on the flange, (f, n) in the flange (DH frame 6) axes, moment about the flange origin;
# it is the wrench applied BY the environment ON the robot (pinocchio fext convention).
WRENCH_FLANGE = [5.0, -3.0, 10.0, 0.5, -0.2, 0.3]


def run_dyn_ref(name, seed, out):
    dyn_ref.main([name, "--random", "100", "--seed", str(seed), "-o", out])


def repo_copy_matches(fixture, urdf, lock):
    """The URDF copy in tests/fixtures/robots gives bit-identical results to example-robot-data's."""
    doc = json.load(open(fixture))
    model = dyn_ref.load_model(urdf, lock)
    data = model.createData()
    fid = model.getFrameId(doc["meta"]["ee_frame"])
    for c in doc["cases"][:5]:
        r = dyn_ref.compute_case(model, data, fid, c, False)
        for k in ("rnea_tau", "crba_M", "aba_ddq", "J_local_world_aligned"):
            assert np.array_equal(np.array(r[k]), np.array(c[k])), (fixture, k)


def ur5e_dyn_model():
    phys = json.load(open(os.path.join(HERE, "ur5e_physical.json")))
    F = kin.ur5e_fixed_parts()
    inertias = []
    for i, L in enumerate(phys["links"]):
        I_dh = pin.Inertia(L["mass"], np.array(L["com"], float), np.array(L["inertia"], float))
        inertias.append(kin.se3(F[i]).act(I_dh))  # DH link frame i -> joint i frame
    m = kin.chain_model("ur5e", [np.eye(4)] + F[:-1], [(-2 * np.pi, 2 * np.pi)] * 6, F[-1],
                        inertias=inertias)
    return m, phys


def numpy_M_g(phys, q, gvec):
    """Independent closed form from the numpy DH frames: M = sum m Jv^T Jv + Jw^T R I R^T Jw,
    g = -sum Jv^T m gvec, with Jv col j = z_{j-1} x (c_i - o_{j-1}), Jw col j = z_{j-1} (j <= i)."""
    T = kin.ur5e_dh_frames(q)
    frames = [np.eye(4)] + T
    M = np.zeros((6, 6)); g = np.zeros(6)
    for i, L in enumerate(phys["links"]):
        R = T[i][:3, :3]
        c = T[i][:3, :3] @ np.array(L["com"]) + T[i][:3, 3]
        Jv = np.zeros((3, 6)); Jw = np.zeros((3, 6))
        for j in range(i + 1):
            z, o = frames[j][:3, 2], frames[j][:3, 3]
            Jv[:, j] = np.cross(z, c - o); Jw[:, j] = z
        Iw = R @ np.array(L["inertia"]) @ R.T
        M += L["mass"] * Jv.T @ Jv + Jw.T @ Iw @ Jw
        g -= Jv.T @ (L["mass"] * gvec)
    return M, g


def ur5e_dynamics(out):
    model, phys = ur5e_dyn_model()
    data = model.createData()
    fid = model.getFrameId("flange")
    jMf = model.frames[fid].placement  # flange (DH frame 6) in joint-6 frame = F_6
    w_f = pin.Force(np.array(WRENCH_FLANGE[:3]), np.array(WRENCH_FLANGE[3:]))
    w_j6 = jMf.act(w_f)  # same wrench expressed in joint 6's frame (moment about joint-6 origin)
    cases_in = dyn_ref.random_cases(model, 100, 6)
    cases = []
    for c in cases_in:
        r = dyn_ref.compute_case(model, data, fid, c, False)
        q, v, a = (np.array(c[k]) for k in ("q", "v", "a"))
        fext = pin.StdVec_Force()
        for _ in range(model.njoints):
            fext.append(pin.Force.Zero())
        fext[model.njoints - 1] = w_j6
        tw = pin.rnea(model, data, q, v, a, fext).copy()
        r["rnea_tau_wrench"] = tw.tolist()
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
        r["checks"]["rnea_wrench_vs_rnea_minus_JlocalT_w"] = float(
            np.abs(tw - (np.array(r["rnea_tau"]) - J.T @ np.array(WRENCH_FLANGE))).max())
        Mn, gn = numpy_M_g(phys, q, model.gravity.linear)
        r["checks"]["crba_vs_numpy_closed_form"] = float(np.abs(Mn - np.array(r["crba_M"])).max())
        r["checks"]["gravity_vs_numpy_closed_form"] = float(np.abs(gn - np.array(r["gravity_g"])).max())
        # dh_frames from the numpy closed form, for convenience
        r["dh_frames"] = [t.tolist() for t in kin.ur5e_dh_frames(q)]
        r["checks"]["pin_flange_vs_numpy"] = float(
            np.abs(np.array(r["frames"]["flange"]) - kin.ur5e_dh_frames(q)[-1]).max())
        cases.append(r)
    worst = {k: max(c["checks"][k] for c in cases) for k in cases[0]["checks"]}
    src = os.path.join(HERE, "ur5e_physical.json")
    meta = {
        "generator": "tools/refgen/dynamics.py (dyn_ref.compute_case on a hand-built pinocchio model)",
        "pinocchio_version": pin.__version__,
        "urdf": None,
        "model": "UR5e standard DH (DESIGN.md; tools/refgen/kinematics.py UR5E_SDH), joints JointModelRZ, joint i "
                 "placed at F_{i-1} = TransZ(d_{i-1}) TransX(a_{i-1}) RotX(alpha_{i-1}) (joint 1 at identity); "
                 "body i = Inertia(mass_i, com_i, I_i) given in DH link frame i (tools/refgen/ur5e_physical.json), "
                 "moved into joint i's frame by F_i = TransZ(d_i) TransX(a_i) RotX(alpha_i). No base link inertia, "
                 "no armature/friction.",
        "physical_parameters": os.path.relpath(src, kin.REPO),
        "physical_parameters_sha256": hashlib.sha256(open(src, "rb").read()).hexdigest(),
        "physical_source": phys["source"],
        "model_name": model.name, "locked_joints": [], "nq": model.nq, "nv": model.nv,
        "joints": [{"name": model.names[j], "type": model.joints[j].shortname(), "idx_q": model.joints[j].idx_q,
                    "idx_v": model.joints[j].idx_v, "parent": model.names[model.parents[j]],
                    "lower": [float(model.lowerPositionLimit[j - 1])],
                    "upper": [float(model.upperPositionLimit[j - 1])]} for j in range(1, model.njoints)],
        "ee_frame": "flange", "ee_frame_parent_joint": model.names[model.frames[fid].parentJoint],
        "gravity": model.gravity.linear.tolist(), "seed": 6,
        "wrench_flange": WRENCH_FLANGE,
        "wrench_joint6": np.concatenate([w_j6.linear, w_j6.angular]).tolist(),
        "conventions": {
            "matrix_layout": "row-major nested lists; 4x4 homogeneous transforms world_T_frame",
            "jacobian_rows": "[vx, vy, vz, wx, wy, wz] (linear first), 6 x nv",
            "J_local_world_aligned": "frame-origin velocity, world axes",
            "J_local": "frame-origin velocity, frame axes",
            "J_world": "spatial velocity at world origin, world axes",
            "dynamics": "M ddq + C v + g = tau; no friction/damping/armature",
            "crba_M": "full symmetric (upper triangle mirrored)",
            "rnea_tau_wrench": "rnea(q, v, a, fext) with the wrench w = wrench_flange = [fx, fy, fz, nx, ny, nz] "
                               "[N, N m] applied BY the environment ON the robot's last link, expressed in flange "
                               "(DH frame 6) axes with the moment about the flange origin. "
                               "= rnea_tau - J_local(flange)^T w.",
            "dh_frames": "numpy cumulative standard-DH frames T_01..T_06 (T_06 = flange)",
        },
        "worst_checks": worst,
    }
    with open(out, "w") as fh:
        fh.write(json.dumps({"meta": meta, "cases": cases}, indent=1) + "\n")
    print(f"wrote {out}; worst checks: " + ", ".join(f"{k}={v:.1e}" for k, v in worst.items()), file=sys.stderr)
    for k, v in worst.items():
        if k != "M_symmetric_pd_min_eig":
            assert v < 1e-5, (k, v)


def main():
    ur5 = os.path.join(FIX, "dynamics_ur5.json")
    panda = os.path.join(FIX, "dynamics_panda.json")
    run_dyn_ref("ur5", 1, ur5)
    run_dyn_ref("panda_arm", 2, panda)
    repo_copy_matches(ur5, kin.UR5_URDF, [])
    repo_copy_matches(panda, kin.PANDA_URDF, ["panda_finger_joint1", "panda_finger_joint2"])
    ur5e_dynamics(os.path.join(FIX, "dynamics_ur5e.json"))


if __name__ == "__main__":
    main()
