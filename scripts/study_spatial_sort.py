#!/usr/bin/python3
"""Does storing the grains in space order change what the DEM calibrates?
Writes doc/dem_spatial_sort.md.

The calibration test's pipeline (tests/calibration/test_dem_to_closures.cc:
prm/dem_periodic_chute.prm on 20 x 12 mm, 20 mm deep, 507 grains, at 22, 24
and 26 deg, 1.5 s averaged from 0.75 s, then `grainflow calibrate` with the
early time to 0.3 s and the late from 0.75 s) for several random seeds of
the insertion, with `DEM/Time stepping/Sort grains in space` off and on.
The sort changes only the order of the force sums, so the two columns must
agree within the seeds' own spread.
Usage: scripts/study_spatial_sort.py [SEEDS]   (default 4)
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import EXE, block, run_dem, write_benchmark  # noqa: E402

CONSTANTS = ("mu_s", "mu_2", "I_0", "f_max", "b_k", "n_k", "c_D", "D")


def calibrate(seed, sort):
    runs = []
    for angle in (22, 24, 26):
        _, out, _ = run_dem("prm/dem_periodic_chute.prm",
                            {"DEM/Chute/Length": 0.02, "DEM/Chute/Width": 0.012, "DEM/Chute/Depth": 0.02,
                             "DEM/Chute/Inclination angle": angle, "DEM/Time stepping/End time": 1.5,
                             "DEM/Time stepping/Averaging start": 0.75, "DEM/Time stepping/Random seed": seed,
                             "DEM/Time stepping/Sort grains in space": "true" if sort else "false"})
        runs.append(out)
    work = tempfile.mkdtemp(prefix="grainflow-sort-study-")
    prm = os.path.join(work, "calibrate.prm")
    open(prm, "w").write(block("Calibration/DEM runs", ", ".join(runs))
                         + block("Calibration/Early-time end", 0.3)
                         + block("Calibration/Late-time start", 0.75)
                         + block("Calibration/Output file", os.path.join(work, "closures.prm")))
    log = subprocess.run([EXE, "calibrate", prm], capture_output=True, text=True).stdout
    found = {}
    for name in CONSTANTS:
        m = re.search(r"\b%s =\s+([-0-9.e+]+) \+-\s+([-0-9.e+]+)" % re.escape(name), log)
        found[name] = (float(m.group(1)), float(m.group(2))) if m else None
    return found


def main():
    seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    lines = ["# Storing the grains in space order against the calibration", "",
             "Written by `scripts/study_spatial_sort.py %d`: the calibration test's three chutes "
             "(507 grains, 22/24/26 deg, 1.5 s) per random seed of the insertion, calibrated, with "
             "`Sort grains in space` off and on. Each cell: value ± the fit's uncertainty; "
             "'–' not determined." % seeds, "",
             "| seed | sort | " + " | ".join(CONSTANTS) + " |", "|---|---|" + "---|" * len(CONSTANTS)]
    for seed in range(1, seeds + 1):
        for sort in (False, True):
            c = calibrate(seed, sort)
            cells = ["%.3g ± %.2g" % c[n] if c[n] else "–" for n in CONSTANTS]
            lines.append("| %d | %s | %s |" % (seed, "on" if sort else "off", " | ".join(cells)))
            print(lines[-1], flush=True)
    write_benchmark("dem_spatial_sort", lines, folder=".")


if __name__ == "__main__":
    main()
