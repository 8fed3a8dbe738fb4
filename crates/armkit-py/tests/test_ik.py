"""Inverse kinematics: FK of every solution reproduces the pose; batches equal loops."""

import numpy as np
import pytest

import armkit
from conftest import random_q


@pytest.mark.parametrize("robot", ["ur5e", "ur5"])
def test_analytic_round_trips(robot, request):
    model = request.getfixturevalue(robot)
    data = model.create_data()
    tip = model.tip_frame
    for q in random_q(model, 50, seed=4):
        pose = armkit.frame_placement(model, data, tip, q=q)
        solutions, status = armkit.ik(model, pose, seed=q)
        assert status == "ok"
        assert 1 <= solutions.shape[0] <= 8 and solutions.shape[1] == model.nq
        for s in solutions:
            np.testing.assert_allclose(armkit.frame_placement(model, data, tip, q=s), pose, atol=1e-9)
        # Nearest the seed first: the seed itself is a solution.
        assert np.max(np.abs(solutions[0] - q)) < 1e-6
        one, status = armkit.ik(model, pose, all=False, seed=q)
        assert status == "ok" and one.shape == (1, model.nq)
        np.testing.assert_array_equal(one[0], solutions[0])


def test_equivalents_stay_inside_limits(ur5e):
    data = ur5e.create_data()
    q = np.array([0.3, -1.2, 1.4, -0.5, 1.1, 0.2])
    pose = armkit.frame_placement(ur5e, data, "tool", q=q)
    branches, _ = armkit.ik(ur5e, pose)
    everything, status = armkit.ik(ur5e, pose, equivalents=True)
    assert status == "ok" and everything.shape[0] > branches.shape[0]
    assert np.all(everything >= ur5e.lower_limits - 1e-12)
    assert np.all(everything <= ur5e.upper_limits + 1e-12)


def test_numeric_ik_panda(panda):
    data = panda.create_data()
    assert panda.ik_family() == "numeric"
    q = np.array([0.1, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5])
    pose = armkit.frame_placement(panda, data, panda.tip_frame, q=q)
    seed = q + 0.1
    solutions, status = armkit.ik(panda, pose, seed=seed)
    assert status == "ok"
    np.testing.assert_allclose(armkit.frame_placement(panda, data, panda.tip_frame, q=solutions[0]), pose, atol=1e-6)


def test_unreachable_is_a_status(ur5e):
    pose = np.eye(4)
    pose[0, 3] = 3.0
    solutions, status = armkit.ik(ur5e, pose)
    assert status == "unreachable" and solutions.shape == (0, 6)


@pytest.mark.parametrize("threads", [1, 2])
def test_batch_ik_equals_loop(ur5e, threads):
    data = ur5e.create_data()
    qs = random_q(ur5e, 40, seed=5)
    poses = armkit.frame_placement(ur5e, data, "tool", q=qs)
    poses[7, 0, 3] = 5.0  # one unreachable pose in the batch
    answers = armkit.ik(ur5e, poses, seed=qs, threads=threads)
    assert len(answers) == 40
    for i, (solutions, status) in enumerate(answers):
        single, single_status = armkit.ik(ur5e, poses[i], seed=qs[i])
        assert status == single_status
        np.testing.assert_array_equal(solutions, single)
    assert answers[7][1] == "unreachable"


def test_ik_rejects_non_rigid_pose(ur5e):
    with pytest.raises(armkit.InputError, match="rigid"):
        armkit.ik(ur5e, np.diag([2.0, 1.0, 1.0, 1.0]))
