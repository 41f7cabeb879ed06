#!/usr/bin/python3
"""Full-mode rotating-drum benchmarks (D1): writes doc/benchmarks/drum_flow.md.

Runs prm/drum_flow.prm (the mu(I) flow with inertia under the ALE free
surface) to END_TIME seconds with the steady-state stop off, on the
generated mesh at three resolutions (cells along the radius, refinement
level) on 1 and 2 MPI ranks, fields off, and reads the run log and
drum_flow.csv: cells, DoFs, steps (and rejected ones), nonlinear iterations,
the wall time of the run, the wall time per revolution in the settled flow
(the slope of drum_flow.csv's wall time over the last SETTLED seconds times
the revolution period), and the D1 diagnostics at END_TIME: the angle, the
layer depth at the middle, the peak surface speed and the area drift
(work-precision: what each resolution costs and what it gives).
Usage: scripts/benchmark_drum_flow.py [END_TIME [SETTLED]]   (default 3, 0.5)
"""
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_case, write_benchmark  # noqa: E402

CASE = "prm/drum_flow.prm"
MESHES = ((3, 0), (6, 0), (3, 1))


def rotation_rate_rpm():
    return float(re.search(r"set Rotation rate\s*=\s*([0-9.e+-]+)",
                           open(os.path.join(ROOT, CASE)).read()).group(1))


def run(cells, level, ranks, end_time, settled):
    log, out, wall = run_case(CASE, {"Scene/Rotating drum/Cells along radius": str(cells),
                                     "Scene/Refinement level": str(level),
                                     "Time stepping/End time": str(end_time),
                                     "Time stepping/Steady-state tolerance": "0"}, ranks)
    if log.returncode != 0:
        raise RuntimeError(log.stderr)
    s = log.stdout
    with open(os.path.join(out, "drum_flow.csv")) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    last = rows[-1]
    start = min(rows, key=lambda r: abs(float(r["t"]) - (end_time - settled)))
    settled_rate = (float(last["wall_time"]) - float(start["wall_time"])) / \
        (float(last["t"]) - float(start["t"]))
    return {"cells": int(re.search(r"Q2-Q1, (\d+) cells", s).group(1)),
            "dofs": int(re.search(r"cells, (\d+) DoFs", s).group(1)),
            "steps": int(re.search(r"work: (\d+) flow solve", s).group(1)),
            "rejected": s.count("step rejected"),
            "nonlinear": int(re.search(r"flow solve\(s\), (\d+) nonlinear", s).group(1)),
            "wall": float(re.search(r"linear iterations, ([0-9.e+-]+) s wall", s).group(1)),
            "rate": settled_rate,
            "angle": float(last["angle"]), "layer": float(last["layer_thickness"]),
            "speed": float(last["peak_surface_speed"]), "drift": float(last["area_drift"])}


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 3.
    settled = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
    period = 60. / rotation_rate_rpm()
    lines = ["# Rotating-drum benchmarks, full mode (D1)", "",
             "Written by `scripts/benchmark_drum_flow.py` (`%s` to t = %g s, steady-state stop off; "
             "fields off; this 2-core machine, Release). The wall time per revolution is the slope "
             "of the run's wall time over its last %g s (the settled flow, where a step takes 1-2 "
             "Newton iterations) times the revolution period %.2f s; the start-up avalanche costs "
             "more (the run wall column). The kinematic mode's costs are in drum.md." %
             (CASE, end_time, settled, period), "",
             "| cells along R, level | cells | DoFs | ranks | steps (rejected) | nonlinear its "
             "| run wall [s] | settled wall per revolution [s] | angle [deg] | layer [mm] "
             "| peak surface speed [m/s] | area drift |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for cells, level in MESHES:
        for ranks in (1, 2):
            r = run(cells, level, ranks, end_time, settled)
            lines.append("| %d, %d | %d | %d | %d | %d (%d) | %d | %.1f | %.1f | %.2f | %.2f | %.4f "
                         "| %.1e |" % (cells, level, r["cells"], r["dofs"], ranks, r["steps"],
                                       r["rejected"], r["nonlinear"], r["wall"],
                                       r["rate"] * period, r["angle"], 1e3 * r["layer"],
                                       r["speed"], r["drift"]))
            print(lines[-1], flush=True)
    write_benchmark("drum_flow", lines)


if __name__ == "__main__":
    main()
