#!/usr/bin/python3
"""Rotating-drum benchmarks: writes doc/benchmarks/drum.md.

Runs prm/drum_size_segregation.prm (D2, kinematic mode) for END_TIME seconds
of rotation at refinement levels 0, 1, 2 on 1 and 2 MPI ranks, fields off,
and reads the run log and segregation.csv: cells, DoFs, transport steps,
wall time of the process and of the time loop, the time loop's wall time per
revolution (run wall x revolution period / END_TIME;
the cost per simulated second is constant in the kinematic mode, where the
flow and the step do not change), microseconds per step per DoF, and S and
the mean r^2 of the large grains at END_TIME.
Usage: scripts/benchmark_drum.py [END_TIME]   (default 0.25 s)
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_case, write_benchmark  # noqa: E402

CASE = "prm/drum_size_segregation.prm"
def rotation_rate_rpm():
    return float(re.search(r"set Rotation rate\s*=\s*([0-9.e+-]+)", open(os.path.join(ROOT, CASE)).read()).group(1))


def run(level, ranks, end_time):
    log, out, wall = run_case(CASE, {"Scene/Refinement level": str(level),
                                     "Time stepping/End time": str(end_time)}, ranks)
    if log.returncode != 0:
        raise RuntimeError(log.stderr)
    s = log.stdout
    rows = [line.split(",") for line in open(os.path.join(out, "segregation.csv")) if not line.startswith("#")]
    return {"cells": int(re.search(r"(\d+) cells on", s).group(1)),
            "dofs": int(re.search(r"discontinuous Q\d, (\d+) DoFs", s).group(1)),
            "steps": int(re.search(r"transport work: (\d+) steps", s).group(1)),
            # the time loop's wall time (from the log): the process time
            # less mesh generation and MPI start-up
            "wall": float(re.search(r"linear iterations, ([0-9.e+-]+) s wall", s).group(1)),
            "process": wall,
            "S": float(rows[-1][1]),
            "r2": float(rows[-1][4]) / float(rows[0][4])}


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 0.25
    period = 60. / rotation_rate_rpm()
    lines = ["# Rotating-drum benchmarks", "",
             "Written by `scripts/benchmark_drum.py` (%g s of rotation of `%s`, D2 in the kinematic "
             "mode: S3 + K2, 3/2 mm, 16 rpm; fields off; this 2-core machine, Release). The wall time "
             "per revolution is the measured wall time scaled by the revolution period %.2f s over "
             "the %g s run: in the kinematic mode every second of rotation costs the same." %
             (end_time, CASE, period, end_time), "",
             "## Kinematic mode: wall time per revolution", "",
             "| level | cells | DoFs | ranks | steps | process [s] | run wall [s] | run wall per revolution [s] "
             "| us per step per DoF | S(%g s) | mean r^2 of large / initial |" % end_time,
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for level in (0, 1, 2):
        for ranks in (1, 2):
            r = run(level, ranks, end_time)
            lines.append("| %d | %d | %d | %d | %d | %.1f | %.1f | %.0f | %.2f | %.4f | %.5f |" % (
                level, r["cells"], r["dofs"], ranks, r["steps"], r["process"], r["wall"],
                r["wall"] * period / end_time,
                1e6 * r["wall"] * ranks / (r["steps"] * r["dofs"]), r["S"], r["r2"]))
            print(lines[-1], flush=True)
    lines += ["", "process: the whole `grainflow run` (gmsh, MPI start-up); run wall: the time loop "
              "(the run's own log line), which the per-revolution figure scales; us per step per DoF "
              "counts the core-seconds of the time loop (run wall x ranks)."]
    write_benchmark("drum", lines)


if __name__ == "__main__":
    main()
