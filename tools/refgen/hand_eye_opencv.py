#!/usr/bin/env python3
"""Reference fixtures for armkit's hand-eye calibration (eye-in-hand, AX = XB).

For each setting (N poses, rotation/translation noise) and each of SEEDS seeds this script
draws a synthetic scene with a known X = T_cam2gripper, perturbs both the robot poses
(gripper2base) and the camera poses (target2cam), rounds the noisy poses to 1e-9 and then
runs cv2.calibrateHandEye (TSAI, PARK, HORAUD, ANDREFF, DANIILIDIS) on the rounded poses, so
that the Rust test runs armkit on IDENTICAL data.

Noise model (per axis, independent, on both pose lists):
    R <- R . Exp(w), w ~ N(0, sigma_rot^2 I)   [rad]
    t <- t + e,      e ~ N(0, sigma_trans^2 I) [m], in the pose's parent frame.

Wire format of a pose in the fixture: [rx, ry, rz, tx, ty, tz], rotation vector (axis * angle,
rad) then translation (m); R = Exp([rx, ry, rz]) (Rodrigues).

Errors stored per seed and method: rotation error angle(R_est R_true^T) [deg] and translation
error |t_est - t_true| [mm]. Run:
    python3 -m venv /work/venv-cv && /work/venv-cv/bin/pip install opencv-python-headless numpy
    /work/venv-cv/bin/python tools/refgen/hand_eye_opencv.py
"""
import json
import os

import cv2
import numpy as np

SEEDS = 50
SETTINGS = [
    # name, N, rotation noise [deg], translation noise [mm]
    ("n10_low", 10, 0.1, 1.0),
    ("n10_high", 10, 0.5, 2.0),
    ("n20_low", 20, 0.1, 1.0),
    ("n20_high", 20, 0.5, 2.0),
]
METHODS = [
    ("tsai", cv2.CALIB_HAND_EYE_TSAI),
    ("park", cv2.CALIB_HAND_EYE_PARK),
    ("horaud", cv2.CALIB_HAND_EYE_HORAUD),
    ("andreff", cv2.CALIB_HAND_EYE_ANDREFF),
    ("daniilidis", cv2.CALIB_HAND_EYE_DANIILIDIS),
]
OUT = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures")


def exp_so3(w):
    r, _ = cv2.Rodrigues(np.asarray(w, dtype=np.float64).reshape(3, 1))
    return r


def log_so3(r):
    w, _ = cv2.Rodrigues(r)
    return w.reshape(3)


def pose(r, t):
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = t
    return m


def inv(m):
    r = m[:3, :3]
    return pose(r.T, -r.T @ m[:3, 3])


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def look_at(eye, target, roll):
    z = target - eye
    z /= np.linalg.norm(z)
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    r = np.column_stack([x, y, z]) @ exp_so3([0.0, 0.0, roll])
    return r


def scene(rng, n):
    """True X (cam2gripper), Y (target2base) and n camera poses looking at the target."""
    x_true = pose(random_rotation(rng), rng.uniform(-0.1, 0.1, 3))
    y_true = pose(exp_so3(rng.normal(scale=0.2, size=3)), np.array([0.6, 0.0, 0.0]) + rng.uniform(-0.05, 0.05, 3))
    target = y_true[:3, 3]
    grippers, cams = [], []
    for _ in range(n):
        # camera on a cap of directions within 45 deg of the base's +z, 0.3-0.6 m from the target
        theta = np.radians(rng.uniform(0.0, 45.0))
        phi = rng.uniform(-np.pi, np.pi)
        d = np.array([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)])
        eye = target + rng.uniform(0.3, 0.6) * d
        aim = target + rng.uniform(-0.05, 0.05, 3)
        cam2base = pose(look_at(eye, aim, rng.uniform(-np.pi, np.pi)), eye)
        grippers.append(cam2base @ inv(x_true))
        cams.append(inv(cam2base) @ y_true)
    return x_true, y_true, grippers, cams


def perturb(rng, m, sr, st):
    return pose(m[:3, :3] @ exp_so3(rng.normal(scale=sr, size=3)), m[:3, 3] + rng.normal(scale=st, size=3))


def wire(m):
    return [round(float(v), 9) for v in list(log_so3(m[:3, :3])) + list(m[:3, 3])]


def unwire(v):
    return pose(exp_so3(v[:3]), np.array(v[3:]))


def errors(r_est, t_est, x_true):
    dr = r_est @ x_true[:3, :3].T
    ang = np.degrees(np.arccos(np.clip((np.trace(dr) - 1.0) / 2.0, -1.0, 1.0)))
    return float(ang), float(np.linalg.norm(t_est.reshape(3) - x_true[:3, 3]) * 1e3)


def main():
    for name, n, rot_deg, trans_mm in SETTINGS:
        rng = np.random.default_rng(20260 + n * 10 + int(rot_deg * 10))
        sr, st = np.radians(rot_deg), trans_mm * 1e-3
        cases = []
        for seed in range(SEEDS):
            x_true, _, grippers, cams = scene(rng, n)
            g_wire = [wire(perturb(rng, g, sr, st)) for g in grippers]
            c_wire = [wire(perturb(rng, c, sr, st)) for c in cams]
            g = [unwire(v) for v in g_wire]
            c = [unwire(v) for v in c_wire]
            case = {"seed": seed, "x_true": wire(x_true), "gripper2base": g_wire, "target2cam": c_wire, "opencv": {}}
            for mname, flag in METHODS:
                r_est, t_est = cv2.calibrateHandEye(
                    [m[:3, :3] for m in g], [m[:3, 3] for m in g],
                    [m[:3, :3] for m in c], [m[:3, 3] for m in c], method=flag)
                er, et = errors(r_est, t_est, x_true)
                case["opencv"][mname] = {"x": wire(pose(r_est, t_est.reshape(3))), "rot_err_deg": round(er, 9), "trans_err_mm": round(et, 9)}
            cases.append(case)
        means = {m: {"rot_err_deg": float(np.mean([c["opencv"][m]["rot_err_deg"] for c in cases])),
                     "trans_err_mm": float(np.mean([c["opencv"][m]["trans_err_mm"] for c in cases]))}
                 for m, _ in METHODS}
        doc = {
            "description": "Eye-in-hand hand-eye datasets with OpenCV cv2.calibrateHandEye errors; generated by tools/refgen/hand_eye_opencv.py",
            "opencv_version": cv2.__version__,
            "pose_format": "[rx, ry, rz, tx, ty, tz]: rotation vector [rad] then translation [m]",
            "n_poses": n, "rot_noise_deg": rot_deg, "trans_noise_mm": trans_mm,
            "opencv_mean": means, "cases": cases,
        }
        path = os.path.join(OUT, f"hand_eye_{name}.json")
        with open(path, "w") as f:
            json.dump(doc, f, separators=(",", ":"))
        best_r = min(means.items(), key=lambda kv: kv[1]["rot_err_deg"])
        best_t = min(means.items(), key=lambda kv: kv[1]["trans_err_mm"])
        print(name, {k: (round(v["rot_err_deg"], 4), round(v["trans_err_mm"], 3)) for k, v in means.items()},
              "best rot", best_r[0], "best trans", best_t[0], os.path.getsize(path), "bytes")


if __name__ == "__main__":
    main()
