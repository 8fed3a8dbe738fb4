#!/usr/bin/env python3
"""A motion-planning dataset with armkit: random boxes and cylinders on a table in front of the
MotionBenchMaker UR5 (spherized; its base 25 cm above the table top), random collision-free start configurations and goal poses
whose every collision-free IK solution is a goal, RRT-Connect, simplification and
time-optimal timing, written to a compressed .npz.

    python examples/python/dataset.py --problems 50 [--processes 2] [--ray] [-o dataset.npz]

Arrays in the .npz (lengths in metres, angles in radians, times in seconds; poses in the
robot's world frame):
  obstacles (M, 9)   problem, kind (0 box, 1 cylinder), size (box half extents; cylinder
                     radius, length, 0), centre x, y, z, yaw about z
  start (P, 6), goal (P, 6)        the start and the goal configuration reached
  goal_pose (P, 4, 4)              world_t_tool0 of the goal
  path (K, 6), path_offsets (P+1,) waypoints of problem p: path[path_offsets[p]:path_offsets[p+1]]
  duration (P,)                    time-optimal duration under the velocity / acceleration limits
  traj (S, 6), traj_offsets (P+1,) the timed trajectory sampled at 50 Hz
  planning_time_us (P,)
Only solved problems are kept; the script prints how many were attempted.
"""

import argparse
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np

import armkit

REPO = Path(__file__).resolve().parents[2]
URDF = REPO / "tests/fixtures/mbm/ur5_spherized.urdf"
SRDF = REPO / "tests/fixtures/mbm/ur5.srdf"
RATE = 50.0  # [Hz] trajectory samples
A_MAX = 2.0  # [rad/s^2]

_robot = None


def robot():
    """The planning robot of this process (self-collision tables from the disk cache)."""
    global _robot
    if _robot is None:
        _robot = armkit.PlanningRobot.from_urdf(URDF, srdf=SRDF)
    return _robot


def pose_xyz_yaw(x, y, z, yaw):
    t = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    t[:2, :2] = [[c, -s], [s, c]]
    t[:3, 3] = [x, y, z]
    return t


def random_scene(rng, base):
    """A table 25 cm below the robot base (its mount reaches 10-20 cm down) with 2-5 boxes and cylinders on it, 0.35-0.8 m away."""
    scene = armkit.Scene()
    top = base[2] - 0.25
    scene.add_box([1.0, 1.0, 0.02], pose_xyz_yaw(base[0], base[1], top - 0.02, 0.0), name="table")
    rows = []
    for _ in range(rng.integers(2, 6)):
        r, phi, yaw = rng.uniform(0.35, 0.8), rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)
        x, y = base[0] + r * np.cos(phi), base[1] + r * np.sin(phi)
        if rng.random() < 0.5:
            h = rng.uniform([0.03, 0.03, 0.05], [0.12, 0.12, 0.25])
            scene.add_box(h, pose_xyz_yaw(x, y, top + h[2], yaw))
            rows.append((0, *h, x, y, top + h[2], yaw))
        else:
            radius, length = rng.uniform(0.02, 0.08), rng.uniform(0.1, 0.5)
            scene.add_cylinder(radius, length, pose_xyz_yaw(x, y, top + length / 2, 0.0))
            rows.append((1, radius, length, 0.0, x, y, top + length / 2, 0.0))
    return scene, rows, top


def free_configuration(rng, model, data, checker, top):
    lo, hi = model.lower_limits, model.upper_limits
    for _ in range(1000):
        q = rng.uniform(lo, hi)
        if checker.check(q) and armkit.frame_placement(model, data, "tool0", q=q)[2, 3] > top + 0.1:
            return q
    return None


def solve_problem(index, seed):
    """One problem: returns a dict of arrays, or None when no valid problem or no path."""
    rng = np.random.default_rng([seed, index])
    r = robot()
    model = r.model
    data = model.create_data()
    base = armkit.forward_kinematics(model, data, np.zeros(model.nq))[0, :3, 3]
    scene, rows, top = random_scene(rng, base)
    checker = r.checker(scene)
    start = free_configuration(rng, model, data, checker, top)
    target = free_configuration(rng, model, data, checker, top)
    if start is None or target is None:
        return None
    goal_pose = armkit.frame_placement(model, data, "tool0", q=target)
    solutions, status = armkit.ik(model, goal_pose, seed=start)
    if status != "ok":
        return None
    goals = solutions[checker.check_many(solutions)]
    if len(goals) == 0:
        return None
    result = armkit.plan(r, scene, start, goals, time_limit=2.0, seed=index)
    if not result.ok:
        return None
    path = result.path
    v_max = model.velocity_limits
    if len(path) >= 2:
        traj = armkit.time_optimal(path, v_max, np.full(model.nq, A_MAX))
        t = np.arange(0.0, traj.duration, 1.0 / RATE)
        q, _, _ = traj.sample(np.append(t, traj.duration))
        duration = traj.duration
    else:
        q, duration = path.copy(), 0.0
    return {
        "obstacles": np.array([(index, *row) for row in rows], float),
        "start": start,
        "goal": goals[result.goal_index],
        "goal_pose": goal_pose,
        "path": path,
        "duration": duration,
        "traj": q,
        "planning_time_us": result.planning_time_us,
    }


def _solve(args):
    return solve_problem(*args)


def run_multiprocessing(problems, seed, processes):
    with mp.get_context("spawn").Pool(processes) as pool:
        return pool.map(_solve, [(i, seed) for i in range(problems)], chunksize=4)


def run_ray(problems, seed, processes):
    import ray

    ray.init(num_cpus=processes, include_dashboard=False, log_to_driver=False)
    task = ray.remote(solve_problem)
    try:
        return ray.get([task.remote(i, seed) for i in range(problems)])
    finally:
        ray.shutdown()


def save(results, path):
    kept = [r for r in results if r is not None]
    if not kept:
        raise SystemExit("no problem was solved")

    def offsets(key):
        return np.cumsum([0] + [len(r[key]) for r in kept])

    np.savez_compressed(
        path,
        obstacles=np.concatenate([r["obstacles"] for r in kept]),
        start=np.stack([r["start"] for r in kept]),
        goal=np.stack([r["goal"] for r in kept]),
        goal_pose=np.stack([r["goal_pose"] for r in kept]),
        path=np.concatenate([r["path"] for r in kept]),
        path_offsets=offsets("path"),
        duration=np.array([r["duration"] for r in kept]),
        traj=np.concatenate([r["traj"] for r in kept]),
        traj_offsets=offsets("traj"),
        planning_time_us=np.array([r["planning_time_us"] for r in kept]),
    )
    return len(kept)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--problems", type=int, default=100)
    parser.add_argument("--processes", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--ray", action="store_true", help="also run the problems with Ray when it is installed")
    parser.add_argument("-o", "--output", default="dataset.npz")
    args = parser.parse_args(argv)

    robot()  # build (or read from the cache) the self-collision tables once before forking workers
    t0 = time.perf_counter()
    results = run_multiprocessing(args.problems, args.seed, args.processes)
    wall = time.perf_counter() - t0
    kept = save(results, args.output)
    print(
        f"multiprocessing ({args.processes} processes): {kept} of {args.problems} problems solved "
        f"in {wall:.2f} s, {kept / wall:.1f} plans/s -> {args.output}"
    )
    if args.ray:
        try:
            import ray  # noqa: F401
        except ImportError:
            print("ray: not installed, skipped (pip install ray)")
        else:
            t0 = time.perf_counter()
            again = run_ray(args.problems, args.seed, args.processes)
            wall = time.perf_counter() - t0
            n = sum(r is not None for r in again)
            print(f"ray ({args.processes} CPUs): {n} of {args.problems} problems solved in {wall:.2f} s, {n / wall:.1f} plans/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
