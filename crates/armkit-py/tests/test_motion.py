"""Trajectories and hand-eye calibration."""

import numpy as np
import pytest

import armkit


def test_time_optimal_respects_limits_and_ends():
    path = np.array([[0, 0, 0, 0, 0, 0], [0.5, -0.5, 0.8, 0, 0.3, 0], [1, -1, 1.2, 0.2, 0.6, 0.4]], float)
    v_max = np.array([1, 1, 1, 2, 2, 2], float)
    a_max = np.array([2, 2, 2, 4, 4, 4], float)
    traj = armkit.time_optimal(path, v_max, a_max)
    assert traj.dof == 6 and traj.duration > 0
    t = np.linspace(0, traj.duration, 2001)
    q, v, a = traj.sample(t)
    assert q.shape == v.shape == a.shape == (2001, 6)
    np.testing.assert_allclose(q[0], path[0], atol=1e-12)
    np.testing.assert_allclose(q[-1], path[-1], atol=1e-9)
    assert np.all(np.abs(v) <= v_max * (1 + 1e-6))
    assert np.all(np.abs(a) <= a_max * (1 + 1e-3))
    # Time-optimal: some joint runs at a limit somewhere.
    assert np.max(np.abs(v) / v_max) > 0.95 or np.max(np.abs(a) / a_max) > 0.95
    q1, _, _ = traj.sample(0.5 * traj.duration)
    assert q1.shape == (6,)


def test_trajectory_errors():
    with pytest.raises(armkit.InputError):
        armkit.time_optimal(np.zeros((3, 2)), [1, 1, 1], [1, 1])
    with pytest.raises(armkit.InputError):
        armkit.time_optimal(np.zeros((3, 2)), [1, np.nan], [1, 1])
    with pytest.raises(armkit.Error):
        armkit.time_optimal(np.zeros((3, 2)), [1, 1], [1, 1])  # coinciding waypoints


def test_cubic_spline_interpolates():
    times = np.array([0.0, 1.0, 2.5])
    points = np.array([[0.0, 1.0], [1.0, 0.0], [0.5, 2.0]])
    for clamped in (False, True):
        s = armkit.cubic_spline(times, points, clamped=clamped)
        q, v, _ = s.sample(times)
        np.testing.assert_allclose(q, points, atol=1e-12)
        if clamped:
            np.testing.assert_allclose(v[[0, -1]], 0.0, atol=1e-12)


def random_pose(rng, scale=0.5):
    w = rng.normal(size=3)
    angle = rng.uniform(0.3, 1.5)
    k = w / np.linalg.norm(w)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    t = np.eye(4)
    t[:3, :3] = np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx
    t[:3, 3] = rng.normal(scale=scale, size=3)
    return t


@pytest.mark.parametrize("method", ["seed", "tsai", "park", "daniilidis", "refine"])
def test_hand_eye_recovers_x(method):
    rng = np.random.default_rng(3)
    gripper_t_camera = random_pose(rng, 0.1)
    base_t_target = random_pose(rng, 1.0)
    robot = np.array([random_pose(rng) for _ in range(12)])  # base_t_gripper
    camera = np.array([np.linalg.inv(b @ gripper_t_camera) @ base_t_target for b in robot])
    result = armkit.calibrate_hand_eye(robot, camera, method=method)
    np.testing.assert_allclose(result.X, gripper_t_camera, atol=1e-8)
    np.testing.assert_allclose(result.target, base_t_target, atol=1e-8)
    assert result.method == method and result.rot_rms_deg < 1e-6


def test_hand_eye_errors():
    rng = np.random.default_rng(4)
    robot = np.array([random_pose(rng) for _ in range(5)])
    with pytest.raises(armkit.InputError):
        armkit.calibrate_hand_eye(robot, robot[:4])
    with pytest.raises(armkit.InputError, match="method"):
        armkit.calibrate_hand_eye(robot, robot, method="nope")
    same = np.array([np.eye(4)] * 5)
    with pytest.raises(armkit.CalibrationError):
        armkit.calibrate_hand_eye(same, same)
