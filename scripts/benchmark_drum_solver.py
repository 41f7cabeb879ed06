#!/usr/bin/python3
"""The full drum's linear solvers on 1 and 2 ranks: writes
doc/benchmarks/drum_solver.md.

D1 (prm/drum_flow.prm, the flow alone) on the generated meshes of 424,
1696 and 6784 cells (levels 0-2, 6 cells along the radius) and one of
12064 cells (level 2, 8 along the radius: about 1e5 DoFs), with
`Linear solver = iterative` (FGMRES, AMG, Cahouet-Chabard Schur
approximation) and `direct` (MUMPS), each on 1 and 2 MPI ranks, fields
off. The run goes to END s; the window timed is from the end of the first
step (the start from solid-body rotation, which the iterative solver
reaches by halving it) to END, read from drum_flow.csv's wall-time column.
Reported: steps and nonlinear iterations in the window, the median and the
largest FGMRES count per linear solve, the window's wall time, and the
speed-up of 2 ranks over 1. The surface's angle, layer and speed at END
are printed beside, so that the solvers can be seen to give the same drum.
Usage: scripts/benchmark_drum_solver.py [END]  (default 0.03)
"""
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case, write_benchmark  # noqa: E402

MESHES = [(0, 6), (1, 6), (2, 6), (2, 8)]


def window(out, log):
    """Steps, nonlinear iterations, FGMRES counts and wall after step 1."""
    rows = [line.split(",") for line in open(os.path.join(out, "drum_flow.csv"))
            if line[0].isdigit()]
    first_wall, last = float(rows[1][-1]), rows[-1]
    counts, nonlinear, steps, in_window = [], 0, 0, False
    current = []
    for line in log.splitlines():
        m = re.search(r"(?:Newton|Picard|chord) iteration +\d+: .*?, (\d+) linear iterations", line)
        if m:
            current.append(int(m.group(1)))
            continue
        if re.search(r"flow step \d+, t = ", line):
            if in_window:
                counts += current
                nonlinear += len(current)
                steps += 1
            in_window = True  # the first accepted step closes the start
            current = []
    return dict(steps=steps, nonlinear=nonlinear,
                median=statistics.median(counts) if counts else 0,
                largest=max(counts) if counts else 0,
                wall=float(last[-1]) - first_wall,
                angle=float(last[1]), layer=float(last[5]) * 1e3,
                speed=float(last[6]))


def main():
    end = sys.argv[1] if len(sys.argv) > 1 else "0.03"
    lines = ["# The full drum's linear solvers on 1 and 2 ranks", "",
             f"Written by `scripts/benchmark_drum_solver.py {end}`: D1 "
             "(prm/drum_flow.prm, flow only) to t = " + end + " s on the "
             "generated meshes, Release, fields off. The window is from the "
             "end of the first accepted step to the end (the first step, from "
             "solid-body rotation, is left out); walls from drum_flow.csv.", "",
             "| cells | DoFs | solver | ranks | steps | nonlinear iterations "
             "| FGMRES per solve, median / largest | wall [s] | speed-up 2/1 "
             "| angle [deg] | layer [mm] | surface speed [m/s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for level, cells in MESHES:
        for solver in ("iterative", "direct"):
            walls = {}
            for ranks in (1, 2):
                log, out, _ = run_case("prm/drum_flow.prm", {
                    "Scene/Refinement level": str(level),
                    "Scene/Rotating drum/Cells along radius": str(cells),
                    "Flow solver/Linear solver": solver,
                    "Flow solver/Maximum linear iterations": "3000",
                    "Time stepping/End time": end}, ranks=ranks)
                if log.returncode != 0:
                    raise RuntimeError(log.stderr)
                n_cells, dofs = re.search(r"(\d+) cells, (\d+) DoFs", log.stdout).groups()
                w = window(out, log.stdout)
                walls[ranks] = w["wall"]
                speed_up = "%.2f" % (walls[1] / w["wall"]) if ranks == 2 else "–"
                per_solve = ("%g / %d" % (w["median"], w["largest"])
                             if solver == "iterative" else "–")
                row = (f"| {n_cells} | {dofs} | {solver} | {ranks} | {w['steps']} "
                       f"| {w['nonlinear']} | {per_solve} | {w['wall']:.1f} "
                       f"| {speed_up} | {w['angle']:.4f} | {w['layer']:.4f} "
                       f"| {w['speed']:.5f} |")
                print(row, flush=True)
                lines.append(row)
    write_benchmark("drum_solver", lines)


if __name__ == "__main__":
    main()
