"""FK, frame Jacobians, RNEA, CRBA, ABA, gravity and nonlinear effects from Python against the
committed pinocchio 4.1 fixtures (the same the Rust tests in crates/armkit-urdf read)."""

import numpy as np
import pytest

import armkit
from conftest import load_fixture

TOL = 1e-10


def rel(got, expected):
    """max |got - expected| / max(1, |expected|_inf), as the Rust tests measure."""
    expected = np.asarray(expected)
    return np.max(np.abs(got - expected)) / max(1.0, np.max(np.abs(expected)))


@pytest.mark.parametrize("robot,fixture", [("ur5", "kinematics_ur5.json"), ("panda", "kinematics_panda.json")])
def test_kinematics_match_pinocchio(robot, fixture, request):
    model = request.getfixturevalue(robot)
    fx = load_fixture(fixture)
    assert model.joint_names == fx["joint_names"]
    np.testing.assert_allclose(model.lower_limits, fx["lower"], atol=1e-9)
    data = model.create_data()
    frame = fx["frame"]
    assert len(fx["cases"]) >= 100
    for case in fx["cases"]:
        q = np.array(case["q"])
        placements = armkit.forward_kinematics(model, data, q)
        assert np.max(np.abs(placements - np.array(case["joint_placements"]))) < TOL
        assert np.max(np.abs(data.joint_placements - placements)) == 0.0
        world_t_frame = armkit.frame_placement(model, data, frame)
        assert np.max(np.abs(world_t_frame - np.array(case["frame_placement"]))) < TOL
        index = model.frame_id(frame)
        assert np.array_equal(armkit.frame_placement(model, data, index), world_t_frame)
        for key, reference in [("J_world", "world"), ("J_local", "local"), ("J_local_world_aligned", "local_world_aligned")]:
            j = armkit.frame_jacobian(model, data, q, frame, reference=reference)
            assert j.shape == (6, model.nv)
            assert np.max(np.abs(j - np.array(case[key]))) < TOL, key


@pytest.mark.parametrize("robot,fixture", [("ur5", "dynamics_ur5.json"), ("panda", "dynamics_panda.json"), ("ur5e", "dynamics_ur5e.json")])
def test_dynamics_match_pinocchio(robot, fixture, request):
    model = request.getfixturevalue(robot)
    fx = load_fixture(fixture)
    np.testing.assert_array_equal(model.gravity, fx["meta"]["gravity"])
    data = model.create_data()
    worst = dict.fromkeys(["rnea", "crba", "aba", "gravity", "nle"], 0.0)
    for case in fx["cases"]:
        q, v, a, tau = (np.array(case[k]) for k in ("q", "v", "a", "tau"))
        worst["rnea"] = max(worst["rnea"], rel(armkit.rnea(model, data, q, v, a), case["rnea_tau"]))
        m = armkit.crba(model, data, q)
        assert m.shape == (model.nv, model.nv)
        worst["crba"] = max(worst["crba"], rel(m, case["crba_M"]))
        worst["aba"] = max(worst["aba"], rel(armkit.aba(model, data, q, v, tau), case["aba_ddq"]))
        worst["gravity"] = max(worst["gravity"], rel(armkit.gravity(model, data, q), case["gravity_g"]))
        worst["nle"] = max(worst["nle"], rel(armkit.nonlinear_effects(model, data, q, v), case["nle"]))
    for name, w in worst.items():
        assert w < TOL, f"{fixture}: {name} relative deviation {w:e}"


def test_coriolis_matrix_times_v_plus_gravity_is_nle(ur5):
    data = ur5.create_data()
    fx = load_fixture("dynamics_ur5.json")
    for case in fx["cases"][:20]:
        q, v = np.array(case["q"]), np.array(case["v"])
        c = armkit.coriolis_matrix(ur5, data, q, v)
        assert rel(c @ v + armkit.gravity(ur5, data, q), case["nle"]) < TOL
