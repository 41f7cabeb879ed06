#!/usr/bin/python3
"""Drum speed, continuum against DEM: writes doc/benchmarks/drum_speed.md.

One core each, Release, fields off. Over the same simulated window (the
first REVOLUTIONS revolutions of the shipped files, start-up included):
- the DEM of seed 003's drum, prm/dem_rotating_drum.prm (`grainflow dem`,
  one thread), wall time of the whole run;
- full D2, prm/drum_size_segregation_full.prm (flow + segregation under the
  ALE free surface) on its 424 cells and on the 864 of doc/scenes/drum.md's
  mesh sequence (3 cells along the radius, level 1), and full D1,
  prm/drum_flow.prm at level 1 (1696 cells, flow only): the wall time of
  each revolution, read from drum_flow.csv's wall-time column, so that the
  first (start-up) and the last (settled) revolution are reported apart;
- kinematic D2, prm/drum_size_segregation.prm (no flow solve);
and the continuum/DEM ratio per revolution, with where the full D2's time
goes (the run's TimerOutput sections).
With --before DIR (another checkout of grainflow, built: DIR/build/grainflow)
the continuum rows are run with that checkout's binary and prm files too,
one after the other on the same machine, and the table has both.
Usage: scripts/benchmark_drum_speed.py [--before DIR] [REVOLUTIONS]  (default 2)
"""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_case, run_dem, write_benchmark  # noqa: E402

PERIOD = 60. / 16.


def timer_sections(log):
    """{section: (calls, wall seconds)} from the TimerOutput table."""
    sections = {}
    for m in re.finditer(r"^\| ([a-z][^|]*?)\s+\|\s+(\d+) \|\s+([0-9.e+-]+)s \|", log, re.M):
        sections[m.group(1)] = (int(m.group(2)), float(m.group(3)))
    return sections


def revolution_walls(out, revolutions):
    """Wall time of each revolution from drum_flow.csv (t, ..., wall_time)."""
    rows = [line.split(",") for line in open(os.path.join(out, "drum_flow.csv"))
            if line[0].isdigit()]
    t = [float(r[0]) for r in rows]
    wall = [float(r[-1]) for r in rows]
    marks = []
    for k in range(revolutions + 1):
        target = k * PERIOD
        marks.append(next(w for s, w in zip(t, wall) if s >= target * (1. - 1e-9)))
    return [b - a for a, b in zip(marks, marks[1:])]


def continuum(prm, overrides, revolutions, surface, checkout):
    end = "%.10g" % (revolutions * PERIOD)
    log, out, wall = run_case(prm, dict(overrides, **{"Time stepping/End time": end}),
                              checkout=checkout)
    if log.returncode != 0:
        raise RuntimeError(prm + ": " + log.stderr)
    s = log.stdout
    flow = re.search(r"work: (\d+) flow solve", s)
    newton = re.search(r"(\d+) nonlinear and", s)
    steps = re.search(r"transport work: (\d+) steps", s)
    loop = float(re.search(r"linear iterations, ([0-9.e+-]+) s wall", s).group(1))
    per_rev = revolution_walls(out, revolutions) if surface else [loop / revolutions] * revolutions
    return {"cells": int(re.search(r"(\d+) cells", s).group(1)),
            "flow": int(flow.group(1)) if flow else 0,
            "newton": int(newton.group(1)) if newton else 0,
            "steps": int(steps.group(1)) if steps else 0,
            "rejected": len(re.findall(r"step rejected", s)),
            "loop": loop, "wall": wall, "per_rev": per_rev, "timers": timer_sections(s)}


def dem(revolutions):
    end = revolutions * PERIOD
    log, _, wall = run_dem("prm/dem_rotating_drum.prm",
                           {"DEM/Time stepping/End time": "%.10g" % end,
                            "DEM/Time stepping/Averaging start": "%.10g" % (0.5 * end),
                            "DEM/Time stepping/Threads": 1})
    return {"grains": int(re.search(r"(\d+) grains", log).group(1)), "wall": wall,
            "per_rev": wall / revolutions}


CASES = (("full D2, flow + segregation", "prm/drum_size_segregation_full.prm", {}, True),
         ("full D2, flow + segregation", "prm/drum_size_segregation_full.prm",
          {"Scene/Refinement level": "1", "Scene/Rotating drum/Cells along radius": "3"}, True),
         ("full D1, flow only", "prm/drum_flow.prm",
          {"Scene/Refinement level": "1", "Time stepping/Steady-state tolerance": "0"}, True),
         ("kinematic D2", "prm/drum_size_segregation.prm", {}, False))


def commit_of(checkout):
    return subprocess.run(["git", "-C", checkout, "log", "-1", "--format=%h"],
                          capture_output=True, text=True).stdout.strip()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--before", help="a built checkout of grainflow to run beside this one")
    parser.add_argument("revolutions", nargs="?", type=int, default=2)
    args = parser.parse_args()
    revolutions = args.revolutions
    versions = ([("before", os.path.abspath(args.before))] if args.before else []) + [("now", ROOT)]
    results = {label: [continuum(prm, over, revolutions, surface, checkout)
                       for _, prm, over, surface in CASES]
               for label, checkout in versions}
    ref = dem(revolutions)
    described = "; ".join("%s: %s at %s" % (label, "this checkout" if checkout == ROOT
                                            else checkout, commit_of(checkout))
                          for label, checkout in versions)
    lines = ["# Drum speed: the continuum against the DEM it replaces", "",
             "Written by `scripts/benchmark_drum_speed.py%s %d` (%d revolutions of 3.75 s from "
             "the shipped files, start-up included; one core each, Release, fields off; %s). "
             "Per-revolution walls of the full modes come from drum_flow.csv's wall-time "
             "column: the first revolution holds the start-up avalanche, the last is settled. "
             "The DEM row is `grainflow dem` on prm/dem_rotating_drum.prm (%d grains, one "
             "thread) over the same simulated window; its per-revolution wall is the run's "
             "mean." % (" --before DIR" if args.before else "", revolutions, revolutions,
                        described, ref["grains"]), "",
             "| run | version | cells | flow steps | Newton/Picard iterations | transport steps "
             "| rejected steps | wall, first revolution [s] | wall, last revolution [s] "
             "| DEM / this, last revolution |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for k, (name, _, _, _) in enumerate(CASES):
        for label, _ in versions:
            r = results[label][k]
            lines.append("| %s | %s | %d | %d | %d | %d | %d | %.1f | %.1f | %.1f |" % (
                name, label, r["cells"], r["flow"], r["newton"], r["steps"], r["rejected"],
                r["per_rev"][0], r["per_rev"][-1], ref["per_rev"] / r["per_rev"][-1]))
    lines.append("| DEM, %d grains | now | – | – | – | – | – | %.1f (mean) | %.1f (mean) | 1 |" % (
        ref["grains"], ref["per_rev"], ref["per_rev"]))
    for label, _ in versions:
        d2 = results[label][0]
        lines += ["", "Where the full D2's %.1f s of time loop go, %s (TimerOutput, whole run; "
                  "nested sections are counted in their parents too):" % (d2["loop"], label),
                  "", "| section | calls | wall [s] | share |", "|---|---|---|---|"]
        for name, (calls, wall) in sorted(d2["timers"].items(), key=lambda kv: -kv[1][1]):
            lines.append("| %s | %d | %.1f | %.0f %% |" % (name, calls, wall,
                                                            100. * wall / d2["loop"]))
    write_benchmark("drum_speed", lines)


if __name__ == "__main__":
    main()
