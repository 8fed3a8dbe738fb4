"""Batches (N, nq) equal loops of single calls, on one thread and on several."""

import numpy as np
import pytest

import armkit
from conftest import random_q


def loop(fn, model, *arrays, **kw):
    data = model.create_data()
    return np.stack([fn(model, data, *row, **kw) for row in zip(*arrays)])


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_batches_equal_loops(ur5, threads):
    n = 101
    q = random_q(ur5, n, seed=1)
    rng = np.random.default_rng(2)
    v, a = rng.normal(size=(2, n, ur5.nv))
    data = ur5.create_data()
    cases = [
        (armkit.forward_kinematics, (q,), {}),
        (armkit.frame_jacobian, (q, "tool0"), {"reference": "world"}),
        (armkit.rnea, (q, v, a), {}),
        (armkit.crba, (q,), {}),
        (armkit.aba, (q, v, a), {}),
        (armkit.gravity, (q,), {}),
        (armkit.nonlinear_effects, (q, v), {}),
        (armkit.coriolis_matrix, (q, v), {}),
    ]
    for fn, args, kw in cases:
        batch = fn(ur5, data, *args, threads=threads, **kw)
        if fn is armkit.frame_jacobian:
            expected = np.stack([fn(ur5, data, row, "tool0", **kw) for row in q])
        else:
            expected = loop(fn, ur5, *args, **kw)
        assert batch.shape == (n,) + expected.shape[1:], fn.__name__
        np.testing.assert_array_equal(batch, expected, err_msg=fn.__name__)


def test_batch_frame_placement_and_data_untouched(ur5):
    data = ur5.create_data()
    q0 = np.zeros(6)
    armkit.forward_kinematics(ur5, data, q0)
    before = data.joint_placements
    qs = random_q(ur5, 1000, seed=3)
    poses = armkit.frame_placement(ur5, data, "tool0", q=qs, threads=2)
    assert poses.shape == (1000, 4, 4)
    np.testing.assert_array_equal(data.joint_placements, before)
    for i in (0, 499, 999):
        np.testing.assert_array_equal(poses[i], armkit.frame_placement(ur5, data, "tool0", q=qs[i]))


def test_empty_batch(ur5):
    out = armkit.rnea(ur5, ur5.create_data(), np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 6)))
    assert out.shape == (0, 6)


def test_batch_error_names_the_row(ur5):
    q = np.zeros((5, 6))
    q[3, 2] = np.nan
    with pytest.raises(armkit.InputError, match="row 3"):
        armkit.gravity(ur5, ur5.create_data(), q, threads=2)
