#!/usr/bin/python3
"""Does storing the grains in space order change what the DEM calibrates?
Writes doc/dem_spatial_sort.md.

The calibration test's pipeline (tests/calibration/test_dem_to_closures.cc:
prm/dem_periodic_chute.prm on 20 x 12 mm, 20 mm deep, 507 grains, at 22, 24
and 26 deg, 1.5 s averaged from 0.75 s, then `grainflow calibrate` with the
early time to 0.3 s and the late from 0.75 s) for several random seeds of
the insertion, with `DEM/Time stepping/Sort grains in space` off and on,
and off on two threads. The sort changes only the order of the force sums,
as two threads do (each thread sums its own share of the pairs), so the
three rows of a seed must agree within the seeds' own spread; whether the
fit of mu(I) is determined is then a matter of the chaotic realisation, not
of the sort, when it also fails on the two-thread row.
Usage: scripts/study_spatial_sort.py [SEEDS] [END AVERAGING_START]
(default 4 seeds, the test's 1.5 s averaged from 0.75 s; other times write
doc/dem_spatial_sort_END.md)
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import EXE, block, run_dem, write_benchmark  # noqa: E402

CONSTANTS = ("mu_s", "mu_2", "I_0", "f_max", "b_k", "n_k", "c_D", "D")


VARIANTS = (("off", False, 1), ("on", True, 1), ("off, 2 threads", False, 2))


def calibrate(seed, sort, threads, end, start):
    runs = []
    for angle in (22, 24, 26):
        _, out, _ = run_dem("prm/dem_periodic_chute.prm",
                            {"DEM/Chute/Length": 0.02, "DEM/Chute/Width": 0.012, "DEM/Chute/Depth": 0.02,
                             "DEM/Chute/Inclination angle": angle, "DEM/Time stepping/End time": end,
                             "DEM/Time stepping/Averaging start": start, "DEM/Time stepping/Random seed": seed,
                             "DEM/Time stepping/Sort grains in space": "true" if sort else "false",
                             "DEM/Time stepping/Threads": threads})
        runs.append(out)
    work = tempfile.mkdtemp(prefix="grainflow-sort-study-")
    prm = os.path.join(work, "calibrate.prm")
    open(prm, "w").write(block("Calibration/DEM runs", ", ".join(runs))
                         + block("Calibration/Early-time end", 0.3)
                         + block("Calibration/Late-time start", start)
                         + block("Calibration/Output file", os.path.join(work, "closures.prm")))
    log = subprocess.run([EXE, "calibrate", prm], capture_output=True, text=True).stdout
    found = {"rms": None}
    m = re.search(r"mu\(I\) \(R5\).*rms residual ([-0-9.e+]+)", open(os.path.join(work, "closures.prm")).read())
    if m:
        found["rms"] = float(m.group(1))
    for name in CONSTANTS:
        m = re.search(r"\b%s =\s+([-0-9.e+]+) \+-\s+([-0-9.e+]+)" % re.escape(name), log)
        found[name] = (float(m.group(1)), float(m.group(2))) if m else None
    return found


def main():
    seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    end, start = (float(sys.argv[2]), float(sys.argv[3])) if len(sys.argv) > 3 else (1.5, 0.75)
    variants = VARIANTS if (end, start) == (1.5, 0.75) else VARIANTS[:2]
    lines = ["# Storing the grains in space order against the calibration", "",
             ("Written by `scripts/study_spatial_sort.py %s`: the calibration test's three chutes "
             "(507 grains, 22/24/26 deg, %g s averaged from %g s) per random seed of the insertion, "
             "calibrated, with "
             "`Sort grains in space` off and on" + (", and off on two threads (another order of the "
                                                     "force sums without the sort)" if len(variants) > 2 else "")
             + ". Each cell: value ± the fit's uncertainty; '–' not "
             "determined. 'test' says whether the calibration test's mu(I) checks hold "
             "(0 < mu_s < mu_2, rms residual below 2 %% of mu_s).") % (" ".join(sys.argv[1:]) or "4", end, start),
             "",
             "| seed | sort | " + " | ".join(CONSTANTS) + " | test |",
             "|---|---|" + "---|" * (len(CONSTANTS) + 1)]
    for seed in range(1, seeds + 1):
        for label, sort, threads in variants:
            c = calibrate(seed, sort, threads, end, start)
            cells = ["%.3g ± %.2g" % c[n] if c[n] else "–" for n in CONSTANTS]
            holds = (c["mu_s"] is not None and c["mu_2"] is not None and c["rms"] is not None
                     and 0 < c["mu_s"][0] < c["mu_2"][0] and c["rms"] < 0.02 * c["mu_s"][0])
            lines.append("| %d | %s | %s | %s |" % (seed, label, " | ".join(cells),
                                                   "holds" if holds else "fails"))
            print(lines[-1], flush=True)
    write_benchmark("dem_spatial_sort" if (end, start) == (1.5, 0.75) else "dem_spatial_sort_%g" % end,
                    lines, folder=".")


if __name__ == "__main__":
    main()
