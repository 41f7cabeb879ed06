#!/usr/bin/env python3
"""Flow steps on D2 full (doc/scenes/drum.md, "Adaptive steps"):
prm/drum_size_segregation_full.prm for END seconds (default 3.75, one
revolution from the shipped start) at fixed steps and at adaptive tolerances,
against fixed 0.0025 s steps: S(t) at 1 s, 2 s and the end, the surface's
angle, layer and speed at the end, and the wall before and after 1.5 s (from
drum_flow.csv's wall-time column). Runs two at a time with --parallel
(indicative walls), one at a time otherwise.

    scripts/study_drum_time_steps.py [END] [--parallel]
"""
import concurrent.futures
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case

PRM = "prm/drum_size_segregation_full.prm"
FIXED = {"Time stepping/Time step error tolerance": "0"}
CASES = (
    ("fixed 0.0025 s (reference)", dict(FIXED, **{"Time stepping/Time step": "0.0025",
                                                  "Time stepping/Surface sub-cycling": "false"})),
    ("fixed 0.01 s", dict(FIXED, **{"Time stepping/Time step": "0.01",
                                    "Time stepping/Surface sub-cycling": "false"})),
    ("fixed 0.04 s, sub-cycled", dict(FIXED, **{"Time stepping/Time step": "0.04",
                                                "Time stepping/Surface sub-cycling": "true"})),
    ("adaptive 1e-3", {"Time stepping/Time step error tolerance": "1e-3"}),
    ("adaptive 3e-4 (shipped)", {}),
)


def rows(path):
    return [l.strip().split(",") for l in open(path)
            if not l.startswith("#") and not l.startswith("t,")]


def run(case, end):
    name, overrides = case
    log, out, wall = run_case(PRM, dict(overrides, **{"Time stepping/End time": end}))
    if log.returncode != 0:
        return f"| {name} | failed: {log.stderr.strip().splitlines()[-1]} |"
    samples = rows(os.path.join(out, "segregation.csv"))
    S = lambda t: float(min(samples, key=lambda r: abs(float(r[0]) - t))[1])
    surface = rows(os.path.join(out, "drum_flow.csv"))
    last = surface[-1]
    middle = min(surface, key=lambda r: abs(float(r[0]) - 1.5))
    return (f"| {name} | {len(surface)} | {S(1.):.4f} | {S(2.):.4f} | {float(samples[-1][1]):.5f} "
            f"| {float(last[1]):.3f} | {1e3 * float(last[5]):.2f} | {float(last[6]):.5f} "
            f"| {float(middle[-1]):.1f} | {float(last[-1]) - float(middle[-1]):.1f} |")


def main():
    args = [a for a in sys.argv[1:] if a != "--parallel"]
    end = args[0] if args else "3.75"
    print("| steps | flow steps | S(1 s) | S(2 s) | S(end) | angle at the end [deg] | layer [mm] "
          "| surface speed [m/s] | wall to 1.5 s [s] | wall 1.5 s to the end [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    workers = 2 if "--parallel" in sys.argv else 1
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        for line in pool.map(lambda c: run(c, end), CASES):
            print(line, flush=True)


if __name__ == "__main__":
    main()
