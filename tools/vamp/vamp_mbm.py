#!/usr/bin/env python3
"""VAMP's RRT-Connect for the UR5 on armkit's MotionBenchMaker problem file, for a head-to-head
with `armkit bench plan` on the same machine (see README.md in this folder).

Configured as VAMP's own scripts/evaluate_mbm.py does:
  (vamp_module, planner_func, plan_settings, simp_settings) =
      vamp.configure_robot_and_planner_with_kwargs("ur5", "rrtc")
  sampler = vamp_module.halton(); per problem sampler.reset(), then `trials` calls of
      planner_func(start, goals, env, plan_settings, sampler)
Planning time is result.nanoseconds (what vamp.results_to_dict reports as planning_time), in
microseconds. With --simplify each solved path is simplified after planning, untimed, as
evaluate_mbm.py does between problems.

Output: one JSON line per problem and trial (scene, index, planning_time_us, solved,
iterations, path_length_initial and, with --simplify, path_length_simplified and
simplify_time_us), then one
summary line per scene and one for all scenes (median and p95 over solved runs).

Usage: python vamp_mbm.py [--input PATH] [--trials K] [--scenes a,b] [--simplify]
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np
import vamp

DEFAULT_INPUT = str(
    Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "mbm" / "ur5_problems.json"
)


def to_vamp_problem(scene, problem):
    """Fill in the keys vamp.problem_dict_to_vamp expects (without mutating the input)."""
    d = dict(problem)
    d["problem"] = scene
    for kind in ("sphere", "cylinder", "box"):
        objs = []
        for j, obj in enumerate(d.get(kind) or []):
            obj = dict(obj)
            obj.setdefault("name", f"{kind}_{j}")
            objs.append(obj)
        d[kind] = objs
    return d


def percentile(values, q):
    return float(np.percentile(np.asarray(values, dtype=float), q)) if values else None


def summary(name, times_us, solved, attempted):
    return {
        "summary": name,
        "median_planning_time_us": percentile(times_us, 50),
        "p95_planning_time_us": percentile(times_us, 95),
        "solved": solved,
        "attempted": attempted,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", default=DEFAULT_INPUT)
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--scenes", default="", help="comma-separated scene names (default: all)")
    ap.add_argument("--simplify", action="store_true",
                    help="simplify each solved path after planning, untimed, as evaluate_mbm.py does")
    args = ap.parse_args()

    with open(args.input) as f:
        data = json.load(f)
    robot = data.get("robot", "ur5")
    if robot != "ur5":
        print(f"warning: input robot is {robot!r}, planning for ur5 anyway", file=sys.stderr)

    scenes = list(data["problems"].keys())
    if args.scenes:
        wanted = [s.strip() for s in args.scenes.split(",") if s.strip()]
        missing = [s for s in wanted if s not in data["problems"]]
        if missing:
            sys.exit(f"unknown scene(s): {missing}; available: {scenes}")
        scenes = wanted

    (vamp_module, planner_func, plan_settings,
     simp_settings) = vamp.configure_robot_and_planner_with_kwargs("ur5", "rrtc")
    sampler = vamp_module.halton()

    per_scene = {}
    all_times, all_solved, all_attempted = [], 0, 0
    for scene in scenes:
        times, solved, attempted = [], 0, 0
        for i, problem in enumerate(data["problems"][scene]):
            if not problem.get("valid", True):
                continue
            env = vamp.problem_dict_to_vamp(to_vamp_problem(scene, problem))
            start = problem["start"]
            goals = problem["goals"]
            index = problem.get("index", i)

            sampler.reset()
            for trial in range(args.trials):
                result = planner_func(start, goals, env, plan_settings, sampler)
                t_us = result.nanoseconds / 1000.0
                ok = bool(result.solved)
                rec = {
                    "scene": scene,
                    "index": index,
                    "planning_time_us": t_us,
                    "solved": ok,
                    "iterations": int(result.iterations),
                }
                if ok:
                    rec["path_length_initial"] = float(result.path.cost())
                if ok and args.simplify:
                    simple = vamp_module.simplify(result.path, env, simp_settings, sampler)
                    rec["path_length_simplified"] = float(simple.path.cost())
                    rec["simplify_time_us"] = simple.nanoseconds / 1000.0
                if args.trials > 1:
                    rec["trial"] = trial
                print(json.dumps(rec), flush=True)
                attempted += 1
                if ok:
                    solved += 1
                    times.append(t_us)
        per_scene[scene] = (times, solved, attempted)
        all_times += times
        all_solved += solved
        all_attempted += attempted

    # Summaries: planning-time stats over solved runs.
    for scene in scenes:
        print(json.dumps(summary(scene, *per_scene[scene])), flush=True)
    print(json.dumps(summary("all", all_times, all_solved, all_attempted)), flush=True)


if __name__ == "__main__":
    main()
