"""Shared fixtures: the repository's robots and reference data (no pinocchio needed)."""

import json
from pathlib import Path

import numpy as np
import pytest

import armkit

REPO = Path(__file__).resolve().parents[3]
FIXTURES = REPO / "tests" / "fixtures"
UR5_URDF = FIXTURES / "robots/ur5/ur_description/urdf/ur5_robot.urdf"
PANDA_URDF = FIXTURES / "robots/panda/panda_description/urdf/panda.urdf"
MBM_URDF = FIXTURES / "mbm/ur5_spherized.urdf"
MBM_SRDF = FIXTURES / "mbm/ur5.srdf"
MBM_PROBLEMS = FIXTURES / "mbm/ur5_problems.json"


def load_fixture(name):
    return json.loads((FIXTURES / name).read_text())


@pytest.fixture(scope="session")
def ur5():
    return armkit.Model.from_urdf(UR5_URDF, package_dirs=[FIXTURES / "robots/ur5"])


@pytest.fixture(scope="session")
def panda():
    return armkit.Model.from_urdf(
        PANDA_URDF,
        package_dirs=str(FIXTURES / "robots/panda"),
        lock=["panda_finger_joint1", "panda_finger_joint2"],
    )


@pytest.fixture(scope="session")
def ur5e():
    return armkit.Model.preset("ur5e")


@pytest.fixture(scope="session")
def mbm_robot():
    return armkit.PlanningRobot.from_urdf(MBM_URDF, srdf=MBM_SRDF)


@pytest.fixture(scope="session")
def mbm_problems():
    return json.loads(MBM_PROBLEMS.read_text())["problems"]


def random_q(model, n, seed=0):
    rng = np.random.default_rng(seed)
    lo = np.maximum(model.lower_limits, -np.pi)
    hi = np.minimum(model.upper_limits, np.pi)
    return rng.uniform(lo, hi, size=(n, model.nq))
