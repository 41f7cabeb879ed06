#!/usr/bin/python3
"""Rotating drum, full against kinematic mode: writes
doc/benchmarks/drum_modes.md.

Runs D2 and D3 in both modes on the same 424-cell mesh, one rank, fields
off, for END_TIME seconds (default one revolution): prm/drum_size_segregation
.prm and prm/drum_density_reversal.prm (the prescribed flowing layer, no flow
solve) against prm/drum_size_segregation_full.prm and
prm/drum_density_reversal_full.prm (the mu(I) flow with inertia under the ALE
free surface, phi carried on the moving mesh). Reads the run log and
segregation.csv: transport steps, flow solves, the time loop's wall time and
its cost per revolution, S at END_TIME, the mean r^2 of both species over
their initial value, the relative change of phi's mass, and for the full mode
the angle and layer depth of the solved surface.
Usage: scripts/benchmark_drum_modes.py [END_TIME]   (default 3.75 s)
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case, write_benchmark  # noqa: E402

CASES = (("D2", "prm/drum_size_segregation.prm", "prm/drum_size_segregation_full.prm"),
         ("D3", "prm/drum_density_reversal.prm", "prm/drum_density_reversal_full.prm"))
PERIOD = 60. / 16.


def run(prm, end_time):
    log, out, wall = run_case(prm, {"Time stepping/End time": str(end_time)})
    if log.returncode != 0:
        raise RuntimeError(prm + ": " + log.stderr)
    s = log.stdout
    rows = [[float(v) for v in line.split(",")]
            for line in open(os.path.join(out, "segregation.csv")) if not line.startswith("#")]
    flow = re.search(r"work: (\d+) flow solve", s)
    surface = re.findall(r"surface at ([0-9.]+) deg, layer ([0-9.]+) mm", s)
    return {"cells": int(re.search(r"(\d+) cells", s).group(1)),
            "steps": int(re.search(r"transport work: (\d+) steps", s).group(1)),
            "flow": int(flow.group(1)) if flow else 0,
            "wall": float(re.search(r"linear iterations, ([0-9.e+-]+) s wall", s).group(1)),
            "S": rows[-1][1], "mass": rows[-1][3] / rows[0][3] - 1.,
            "r2": (rows[-1][4] / rows[0][4], rows[-1][5] / rows[0][5]),
            "surface": surface[-1] if surface else None}


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else PERIOD
    lines = ["# Rotating drum: full against kinematic mode", "",
             "Written by `scripts/benchmark_drum_modes.py` (%g s of rotation, %.2f revolutions, "
             "of D2 and D3 in each mode on the default 424-cell mesh; one rank, fields off; this "
             "2-core machine, Release). Kinematic: the prescribed flowing layer over solid-body "
             "rotation, no flow solve. Full: the mu(I) flow with inertia under the ALE free "
             "surface, phi carried on the moving mesh. The mass change is read from "
             "segregation.csv, to its 10 digits." % (end_time, end_time / PERIOD), "",
             "| case | mode | cells | transport steps | flow solves | run wall [s] "
             "| wall per revolution [s] | S(%g s) | mean r^2 / initial, species 0 "
             "| species 1 | mass change of phi | surface angle, layer |" % end_time,
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for case, kinematic, full in CASES:
        for mode, prm in (("kinematic", kinematic), ("full", full)):
            r = run(prm, end_time)
            surface = "%s deg, %s mm" % r["surface"] if r["surface"] else "prescribed"
            lines.append("| %s | %s | %d | %d | %d | %.1f | %.1f | %.4f | %.4f | %.4f | %.1e | %s |" % (
                case, mode, r["cells"], r["steps"], r["flow"], r["wall"],
                r["wall"] * PERIOD / end_time, r["S"], r["r2"][0], r["r2"][1], r["mass"], surface))
            print(lines[-1], flush=True)
    write_benchmark("drum_modes", lines)


if __name__ == "__main__":
    main()
