#!/usr/bin/python3
"""DEM throughput: writes doc/benchmarks/dem.md.

Runs `build/grainflow dem` on prm/dem_periodic_chute.prm with the periodic
length and width scaled so that the chute holds about 1e3, 1e4 and 1e5
grains (same depth, same contact parameters), for END_TIME seconds from the
insertion (the grains fall onto the base and start to flow), and reports
grain-steps per second of the whole process (insertion included; it is
O(N) and small). One thread: the module has no threads yet.
Usage: scripts/benchmark_dem.py [END_TIME]   (default 0.02 s)
"""
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import EXE, ROOT, block, write_benchmark  # noqa: E402

CASE = os.path.join(ROOT, "prm", "dem_periodic_chute.prm")


def run(scale, end_time):
    out = tempfile.mkdtemp(prefix="grainflow-dem-bench-")
    text = open(CASE).read()
    for path, value in (("DEM/Chute/Length", 0.03 * scale), ("DEM/Chute/Width", 0.015 * scale),
                        ("DEM/Time stepping/End time", end_time),
                        ("DEM/Time stepping/Averaging start", end_time / 2),
                        ("DEM/Output/Directory", out)):
        text += block(path, value)
    prm = os.path.join(out, "case.prm")
    open(prm, "w").write(text)
    start = time.time()
    log = subprocess.run([EXE, "dem", prm], capture_output=True, text=True, check=True).stdout
    wall = time.time() - start
    grains = int(re.search(r"(\d+) grains", log).group(1))
    steps = int(re.search(r"(\d+) steps;", log).group(1))
    return grains, steps, wall


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 0.02
    lines = ["# DEM benchmarks", "",
             "Written by `scripts/benchmark_dem.py`: `prm/dem_periodic_chute.prm` (3/2 mm, "
             "E = 1e7 Pa, e = 0.9, mu = 0.4, 24 deg, 30 mm deep) with the periodic length and "
             "width scaled, %g s from the insertion, one thread on this 2-core machine, "
             "Release. Grains include the frozen base." % end_time, "",
             "## Throughput", "",
             "| grains | steps | wall [s] | grain-steps per second |", "|---|---|---|---|"]
    for scale in (0.87, 2.74, 8.66):
        grains, steps, wall = run(scale, end_time)
        lines.append("| %d | %d | %.1f | %.3g |" % (grains, steps, wall, grains * steps / wall))
        print(lines[-1], flush=True)
    write_benchmark("dem", lines)


if __name__ == "__main__":
    main()
