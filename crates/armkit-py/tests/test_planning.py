"""Collision checking and planning on the MotionBenchMaker UR5 (spherized) problems."""

import threading
import time

import numpy as np
import pytest

import armkit
from conftest import REPO


def interpolate(path, step=1.0 / 128.0):
    """Configurations along the straight segments of `path`, no joint moving more than `step`."""
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        k = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for t in np.arange(1, k + 1) / k:
            out.append(a + t * (b - a))
    return np.array(out)


def problem(mbm_problems, kind, i):
    p = mbm_problems[kind][i]
    return armkit.Scene.from_mbm(p), np.array(p["start"]), np.array(p["goals"])


def test_scene_from_file_dict_and_json(mbm_robot):
    path = REPO / "examples/mbm_table_pick_0.json"
    scene = armkit.Scene.from_mbm(str(path))
    assert len(scene) > 0
    assert armkit.Scene.from_mbm(path.read_text()).names == scene.names
    q = np.array([1.57, -1.57, 0, -1.57, -1.57, 3.14])
    assert mbm_robot.check(q, scene)  # the CLI README's example: free


def test_plan_is_valid_along_the_path(mbm_robot, mbm_problems):
    scene, start, goals = problem(mbm_problems, "table_pick", 0)
    result = armkit.plan(mbm_robot, scene, start, goals, time_limit=5.0, seed=0)
    assert result.status == "exact" and result.ok
    path = result.path
    assert path.shape[1] == 6 and path.shape[0] >= 2
    np.testing.assert_array_equal(path[0], start)
    np.testing.assert_allclose(path[-1], goals[result.goal_index])
    checker = mbm_robot.checker(scene)
    dense = interpolate(path)
    assert all(checker.check(q) for q in dense)
    assert checker.check_many(dense).all()
    assert result.planning_time_us > 0 and result.path_length > 0
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert result.path_length == pytest.approx(steps.sum(), rel=1e-9)


def test_invalid_start_is_a_status(mbm_robot, mbm_problems):
    scene = armkit.Scene()
    scene.add_sphere(5.0)  # everything collides
    result = armkit.plan(mbm_robot, scene, np.zeros(6), np.ones(6) * 0.1)
    assert result.status == "invalid_start" and result.path.shape == (0, 6)


def test_scene_primitives(mbm_robot):
    scene = armkit.Scene()
    q = np.array([1.57, -1.57, 0, -1.57, -1.57, 3.14])
    checker = mbm_robot.checker(scene)
    assert checker.check(q)
    pose = np.eye(4)
    pose[:3, 3] = [0.3, 0.3, 0.3]
    assert scene.add_box([0.1, 0.1, 0.1], pose) == "box_0"
    assert scene.add_cylinder(0.05, 0.2, name="can") == "can"
    assert scene.add_sphere(0.1, pose) == "sphere_0"
    assert scene.names == ["box_0", "can", "sphere_0"]
    with pytest.raises(armkit.InputError):
        scene.add_sphere(0.1, name="can")
    with pytest.raises(armkit.InputError):
        scene.add_box([0.1, 0.1], pose)
    scene.remove("can")
    assert len(scene) == 2
    big = armkit.Scene()
    big.add_box([2.0, 2.0, 2.0])
    assert not mbm_robot.checker(big).check(q)
    with pytest.raises(armkit.InputError):
        checker.check(np.full(6, np.nan))


@pytest.mark.parametrize("threads", [1, 2])
def test_check_many_equals_check(mbm_robot, mbm_problems, threads):
    scene, _, _ = problem(mbm_problems, "bookshelf_small", 0)
    checker = mbm_robot.checker(scene)
    rng = np.random.default_rng(7)
    qs = rng.uniform(-np.pi, np.pi, size=(503, 6))
    many = checker.check_many(qs, threads=threads)
    assert many.dtype == bool and many.shape == (503,)
    single = np.array([checker.check(q) for q in qs])
    np.testing.assert_array_equal(many, single)
    assert 0 < single.sum() < len(qs)


def test_plan_many_equals_plan(mbm_robot, mbm_problems):
    problems = [problem(mbm_problems, "table_pick", i) for i in range(4)]
    many = armkit.plan_many(mbm_robot, problems, threads=2, time_limit=5.0)
    as_dicts = [dict(scene=s, start=a, goals=g) for s, a, g in problems]
    again = armkit.plan_many(mbm_robot, as_dicts[:2], threads=1, time_limit=5.0)
    for r, (s, a, g) in zip(many, problems):
        single = armkit.plan(mbm_robot, s, a, g, time_limit=5.0)
        assert r.status == single.status == "exact"
        np.testing.assert_array_equal(r.path, single.path)
    np.testing.assert_array_equal(again[1].path, many[1].path)


def test_plan_many_releases_the_gil(mbm_robot, mbm_problems):
    """While plan_many plans (in Rust, after it has read every problem), another Python thread
    runs. The problems come from a generator that sets `read` once exhausted; the main thread
    waits for it. Were the GIL held through the planning, the main thread could only take it
    back after plan_many returned (Rust code never yields it), so it would see `read` after
    the return. An ordering, not a speed figure: the speed-up of threads=2 is measured by
    benchmarks/python/bench.py."""
    base = [problem(mbm_problems, "bookshelf_small", i) for i in range(12)]
    read = threading.Event()
    returned = []

    def problems():
        for _ in range(10):
            yield from base
        read.set()

    def run():
        results = armkit.plan_many(mbm_robot, problems(), time_limit=5.0)
        returned.append((time.perf_counter(), len(results)))

    worker = threading.Thread(target=run)
    worker.start()
    read.wait()
    seen = time.perf_counter()
    worker.join()
    (finished, count), = returned
    assert count == 120
    assert seen < finished, "the main thread ran only after plan_many returned: GIL held"


def test_robot_errors(ur5e, mbm_robot):
    with pytest.raises(armkit.InputError, match="planner"):
        armkit.plan(mbm_robot, armkit.Scene(), np.zeros(6), np.ones(6), planner="nope")
    with pytest.raises(armkit.InputError, match="time_limit"):
        armkit.plan(mbm_robot, armkit.Scene(), np.zeros(6), np.ones(6), time_limit=-1)
    with pytest.raises(armkit.InputError, match="shape"):
        armkit.plan(mbm_robot, armkit.Scene(), np.zeros(5), np.ones(6))
