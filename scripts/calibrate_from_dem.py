#!/usr/bin/env python3
"""The DEM -> closures pipeline (PHYSICS.md "Calibration"): run
`grainflow dem` on a DEM parameter file at several chute angles (two at a
time on two cores), then `grainflow calibrate` on their output, which
writes the closures .prm that `grainflow run` includes.

  scripts/calibrate_from_dem.py --angles 22,24,26,28 --end-time 4 \
      --averaging-start 2 --output output/calibration
"""
import argparse
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from grainflow_bench import EXE, ROOT, block


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--prm", default="prm/dem_periodic_chute.prm")
    parser.add_argument("--angles", default="22,24,26,28")
    parser.add_argument("--end-time", default="4")
    parser.add_argument("--averaging-start", default="2")
    parser.add_argument("--output", default="output/calibration")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--exe", default=EXE,
                        help="a copy of the binary (a rebuild then does not "
                             "change it under the runs)")
    parser.add_argument("--calibration", action="append", default=[],
                        help="ENTRY=VALUE of the Calibration section")
    args = parser.parse_args()

    base = open(os.path.join(ROOT, args.prm)).read()
    output = os.path.abspath(args.output)
    os.makedirs(output, exist_ok=True)
    runs = []
    for angle in args.angles.split(","):
        directory = os.path.join(output, f"chute_{angle}deg")
        text = base + block("DEM/Chute/Inclination angle", angle)
        text += block("DEM/Time stepping/End time", args.end_time)
        text += block("DEM/Time stepping/Averaging start",
                      args.averaging_start)
        text += block("DEM/Output/Directory", directory)
        path = os.path.join(output, f"chute_{angle}deg.prm")
        open(path, "w").write(text)
        runs.append((path, directory))

    def dem(run):
        log = subprocess.run([args.exe, "dem", run[0]], capture_output=True,
                             text=True)
        print(log.stdout + log.stderr, flush=True)
        return log.returncode

    with ThreadPoolExecutor(args.jobs) as pool:
        if any(pool.map(dem, runs)):
            sys.exit("a DEM run failed")

    text = block("Calibration/DEM runs", ", ".join(d for _, d in runs))
    text += block("Calibration/Output file",
                  os.path.join(output, "closures.prm"))
    for setting in args.calibration:
        entry, value = setting.split("=", 1)
        text += block("Calibration/" + entry, value)
    path = os.path.join(output, "calibrate.prm")
    open(path, "w").write(text)
    sys.exit(subprocess.run([args.exe, "calibrate", path]).returncode)


if __name__ == "__main__":
    main()
