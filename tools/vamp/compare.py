#!/usr/bin/env python3
"""Summarises a head-to-head of VAMP and armkit runs (head_to_head.sh): per scene the median
over runs of each run's median planning time [µs], the p95 over all problems, solved counts,
and the median simplified path length [rad].

Usage: python compare.py DIR ROUNDS   (DIR holds vamp-R.jsonl and armkit-R.jsonl, R = 0..ROUNDS-1)
"""
import json
import statistics as st
import sys
from pathlib import Path


def load(path):
    """The per-problem records of one run, keyed by (scene, index)."""
    runs = {}
    for line in Path(path).read_text().splitlines():
        rec = json.loads(line)
        if "scene" in rec and "planning_time_us" in rec:
            runs[(rec["scene"], rec["index"])] = rec
    return runs


def p95(values):
    values = sorted(values)
    return values[int(0.95 * len(values))]


def main():
    folder, rounds = Path(sys.argv[1]), int(sys.argv[2])
    tools = {name: [load(folder / f"{name}-{r}.jsonl") for r in range(rounds)]
             for name in ("vamp", "armkit")}
    scenes = sorted({scene for scene, _ in tools["vamp"][0]})
    print(f"{'scene':18} {'VAMP':>8} {'armkit':>8}   per-run medians (VAMP | armkit)")
    for scene in scenes + ["all"]:
        row = {}
        for name, runs in tools.items():
            row[name] = [st.median(r["planning_time_us"] for k, r in run.items()
                                   if scene in ("all", k[0])) for run in runs]
        print(f"{scene:18} {st.median(row['vamp']):8.1f} {st.median(row['armkit']):8.1f}   "
              + " ".join(f"{v:.0f}" for v in row["vamp"]) + " | "
              + " ".join(f"{v:.0f}" for v in row["armkit"]))
    for name, runs in tools.items():
        tails = [p95(r["planning_time_us"] for r in run.values()) for run in runs]
        solved = [sum(r["solved"] for r in run.values()) for run in runs]
        lengths = [st.median(r["path_length_simplified"] for r in run.values()
                             if "path_length_simplified" in r) for run in runs
                   if any("path_length_simplified" in r for r in run.values())]
        length = f"{st.median(lengths):.2f} rad" if lengths else "-"
        print(f"{name}: p95 (all) {st.median(tails):.0f} µs, solved {min(solved)}–{max(solved)}"
              f" of {len(runs[0])}, median simplified path {length}")


if __name__ == "__main__":
    main()
