#!/usr/bin/env python3
"""Remake tests/data/dem_drum_short/: `grainflow dem` on
tests/data/dem_drum_short.prm (seed 003's drum for 1.5 s), keeping the files
`grainflow calibrate` reads from a drum run. The calibration test of drum
runs reads them (a stored run: the DEM itself takes a minute)."""
import os
import shutil
import subprocess
import tempfile

from grainflow_bench import EXE, ROOT, block

KEEP = ["dem_parameters.prm", "dem_drum.csv", "dem_grid.csv",
        "dem_grid_windows.csv", "dem_segregation.csv"]


def main():
    prm_path = os.path.join(ROOT, "tests", "data", "dem_drum_short.prm")
    out = tempfile.mkdtemp(prefix="dem-drum-short-")
    prm = os.path.join(out, "case.prm")
    text = open(prm_path).read().replace(
        "include ../../prm/", "include " + os.path.join(ROOT, "prm") + "/")
    open(prm, "w").write(text + block("DEM/Output/Directory", out))
    subprocess.run([EXE, "dem", prm], check=True)
    target = os.path.join(ROOT, "tests", "data", "dem_drum_short")
    shutil.rmtree(target, ignore_errors=True)
    os.makedirs(target)
    for name in KEEP:
        shutil.copy(os.path.join(out, name), target)
    shutil.rmtree(out)
    print("written", target)


if __name__ == "__main__":
    main()
