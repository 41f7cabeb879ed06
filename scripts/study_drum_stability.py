#!/usr/bin/python3
"""Stability stress test of the full drum: writes
doc/scenes/drum_stability.md.

Runs prm/drum_flow.prm (D1: the mu(I) flow with inertia under the ALE free
surface) with the plain Jop law and with Barker & Gray's partially
regularised law (PHYSICS.md R5, R6), everything else equal (the shear-rate
floor, p_min and eta_max of the prm), on the generated mesh family (cells
along the radius, refinement level) 216, 424, 864, 1696 and, with --finest,
3456 cells, to END_TIME with the steady-state stop off. mu(I) is ill-posed
for small and large I (Barker et al. 2015): perturbations there grow the
faster the shorter their wavelength, so an ill-posed run shows grid-scale
noise that grows under refinement instead of converging. What is measured:
 - the solver: steps (rejected), nonlinear iterations per step;
 - in time: the standard deviation of the angle and of the peak surface
   speed over the last WINDOW seconds of drum_flow.csv (a steady flow: 0);
 - in space, at END_TIME: the jump index of the shear rate, sum over the
   points that neighbouring cells share of the spread of their values over
   the sum of their means (the VTU's discontinuous gdot of the Q2 velocity);
   a converging smooth field's jumps shrink with h, grid noise's do not;
 - the surface's straightness (largest distance of a vertex from its line).
Two runs go at a time (one rank each, the machine's two cores), so the wall
times are those of a shared machine. --cap ETA_MAX replaces the prm's
viscosity cap (1e3 Pa s), which stands in for the law wherever mu(I)
would ask for more, in the creeping bed below the layer, where I < I_1 and
the two laws differ; the table then goes to drum_stability_cap<ETA_MAX>.md.
--meshes N runs the N coarsest meshes only.
Usage: scripts/study_drum_stability.py [--finest] [--cap ETA_MAX] [--meshes N]
                                       [END_TIME [WINDOW]]
       (default 2.5 and 1 s)
"""
import concurrent.futures
import csv
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case, write_benchmark  # noqa: E402
from grainflow_vtu import read_pvtu  # noqa: E402

CASE = "prm/drum_flow.prm"
LAWS = ("Jop", "partially regularised")
MESHES = ((3, 0), (6, 0), (3, 1), (6, 1))
FINEST = (3, 2)


def shear_rate_jump_index(directory):
    """sum of (max - min) over the sum of the means of gdot at the points
    several cells share, in the last field file of the run"""
    pvd = open(os.path.join(directory, "flow.pvd")).read()
    last = re.findall(r'file="([^"]+)"', pvd)[-1]
    mesh = read_pvtu(os.path.join(directory, last))
    keys = np.round(mesh.points[:, :2] / 1e-9).astype(np.int64)
    order = np.lexsort((keys[:, 1], keys[:, 0]))
    keys, gdot = keys[order], mesh.data["shear_rate"][order]
    starts = np.flatnonzero(np.r_[True, np.any(keys[1:] != keys[:-1], axis=1)])
    counts = np.diff(np.r_[starts, len(keys)])
    shared = counts > 1
    spread = (np.maximum.reduceat(gdot, starts) - np.minimum.reduceat(gdot, starts))[shared]
    mean = (np.add.reduceat(gdot, starts) / counts)[shared]
    return spread.sum() / mean.sum()


def run(law, cells, level, end_time, window, cap):
    overrides = {"Rheology/Friction law": law,
                 "Scene/Rotating drum/Cells along radius": str(cells),
                 "Scene/Refinement level": str(level),
                 "Time stepping/End time": str(end_time),
                 "Time stepping/Steady-state tolerance": "0",
                 # fields at t = 0 and at the end only
                 "Output/Interval": "1000000",
                 "Output/HDF5": "false"}
    if cap:
        overrides["Rheology/Regularisation/Maximum viscosity"] = cap
    log, out, wall = run_case(CASE, overrides, fields=True)
    s = log.stdout
    r = {"law": law, "cells": int(re.search(r"Q2-Q1, (\d+) cells", s).group(1)),
         "rejected": s.count("step rejected"), "wall": wall, "failed": log.returncode != 0}
    if r["failed"]:
        times = re.findall(r"step \d+, t = ([0-9.e+-]+) s", s)
        r["t_end"] = float(times[-1]) if times else 0.
        r["error"] = ([line for line in log.stderr.splitlines() if "grainflow:" in line]
                      or ["(no message)"])[-1]
        open(os.path.join(out, "run.log"), "w").write(s + log.stderr)
        print("%s, %d cells failed: log in %s" % (law, r["cells"], out), flush=True)
        return r
    with open(os.path.join(out, "drum_flow.csv")) as f:
        rows = [row for row in csv.DictReader(line for line in f if not line.startswith("#"))]
    late = [row for row in rows if float(row["t"]) >= end_time - window]
    angle = np.array([float(row["angle"]) for row in late])
    speed = np.array([float(row["peak_surface_speed"]) for row in late])
    r.update({"steps": int(re.search(r"work: (\d+) flow solve", s).group(1)),
              "nonlinear": int(re.search(r"flow solve\(s\), (\d+) nonlinear", s).group(1)),
              "angle": angle[-1], "angle_std": angle.std(),
              "speed": speed[-1], "speed_std": speed.std() / speed.mean(),
              "straightness": float(rows[-1]["straightness"]),
              "jump": shear_rate_jump_index(out)})
    return r


def row(cells, level, r):
    if r["failed"]:
        return "| %d, %d | %d | %s | failed at t = %.3g s after %d rejected steps: %s | | | | | | | | %.0f |" % (
            cells, level, r["cells"], r["law"], r["t_end"], r["rejected"], r["error"][:120],
            r["wall"])
    return ("| %d, %d | %d | %s | %d (%d) | %.1f | %.2f | %.3f | %.4f | %.4f | %.3f | %.2f | %.0f |"
            % (cells, level, r["cells"], r["law"], r["steps"], r["rejected"],
               r["nonlinear"] / r["steps"], r["angle"], r["angle_std"], r["speed"],
               r["speed_std"], r["jump"], 1e3 * r["straightness"], r["wall"]))


def main():
    args = [a for a in sys.argv[1:] if a != "--finest"]
    meshes = MESHES + ((FINEST,) if "--finest" in sys.argv else ())
    if "--meshes" in args:
        meshes = meshes[:int(args.pop(args.index("--meshes") + 1))]
        args.remove("--meshes")
    cap = None
    if "--cap" in args:
        cap = args.pop(args.index("--cap") + 1)
        args.remove("--cap")
    end_time = float(args[0]) if args else 2.5
    window = float(args[1]) if len(args) > 1 else 1.
    lines = ["# Rotating drum: stability stress test (plain Jop against partially regularised%s)"
             % (", eta_max = " + cap if cap else ""), "",
             "Written by `scripts/study_drum_stability.py` (`%s` to t = %g s, steady-state stop "
             "off, each law on the generated mesh family; everything but the friction law as in "
             "the prm: gdot_min, p_min, %s; this 2-core machine, Release, two runs at a "
             "time). Time statistics over the last %g s; the shear-rate jump index and the "
             "straightness at the end (see the script's docstring)." % (
                 CASE, end_time, "eta_max = %s Pa s instead of the prm's" % cap if cap else "eta_max",
                 window), "",
             "| cells along R, level | cells | law | steps (rejected) | nonlinear its per step "
             "| angle [deg] | std angle [deg] | peak surface speed [m/s] | std / mean speed "
             "| gdot jump index | straightness [mm] | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        for cells, level in meshes:
            results = list(pool.map(lambda law: run(law, cells, level, end_time, window, cap),
                                    LAWS))
            for r in results:
                lines.append(row(cells, level, r))
                print(lines[-1], flush=True)
    write_benchmark("drum_stability" + ("_cap" + cap if cap else ""), lines, folder="scenes")


if __name__ == "__main__":
    main()
