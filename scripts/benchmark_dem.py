#!/usr/bin/python3
"""DEM throughput: writes doc/benchmarks/dem.md.

Runs `build/grainflow dem` on prm/dem_periodic_chute.prm with the periodic
length and width scaled so that the chute holds about 1e3, 1e4 and 1e5
grains (same depth, same contact parameters), for END_TIME seconds from the
insertion (the grains fall onto the base and start to flow), and reports
grain-steps per second of the time loop (the run's own timing). The same
initial grains, contact law, step and number of steps then run in LIGGGHTS
(Debian package liggghts), from the loop time it prints.
LIGGGHTS runs on one core; grainflow on one thread, then on two.
Usage: scripts/benchmark_dem.py [END_TIME]   (default 0.05 s)
"""
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_dem, write_benchmark  # noqa: E402

CASE = os.path.join(ROOT, "prm", "dem_periodic_chute.prm")


def run(scale, end_time, threads=1):
    log, out, wall = run_dem("prm/dem_periodic_chute.prm",
                             {"DEM/Chute/Length": 0.03 * scale,
                              "DEM/Chute/Width": 0.015 * scale,
                              "DEM/Time stepping/End time": end_time,
                              "DEM/Time stepping/Averaging start": end_time / 2,
                              "DEM/Time stepping/Threads": threads})
    return {"grains": int(re.search(r"(\d+) grains", log).group(1)),
            "steps": int(re.search(r"(\d+) steps in", log).group(1)),
            "loop": float(re.search(r"steps in ([0-9.e+-]+) s", log).group(1)),
            "dt": float(re.search(r"time step ([0-9.e+-]+) s", log).group(1)),
            "wall": wall, "out": out, "length": 0.03 * scale, "width": 0.015 * scale}


LIGGGHTS_INPUT = """# the grainflow chute, same grains, contact law and step (written by
# scripts/benchmark_dem.py)
atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
units si
read_data data.chute
neighbor {skin} bin
neigh_modify delay 0 exclude type 3 3
fix m1 all property/global youngsModulus peratomtype {E} {E} {E}
fix m2 all property/global poissonsRatio peratomtype {nu} {nu} {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 3 {e9}
fix m4 all property/global coefficientFriction peratomtypepair 3 {mu9}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
fix gravity all gravity 9.81 vector {gx} 0.0 {gz}
group mobile type 1 2
fix integrate mobile nve/sphere
thermo 100000
run {steps}
"""


def liggghts(out, steps, dt, angle, length, width):
    """The same initial grains (dem_initial.csv), contact law (Hertz with
    restitution-derived damping, tangential history, Coulomb), step and
    number of steps in LIGGGHTS; returns its loop time."""
    rows = [line.split(",") for line in open(os.path.join(out, "dem_initial.csv")) if not line.startswith("#")]
    atoms = ["%d %d %.12g %.12g %s %s %s" % (k + 1, int(r[5]) + 1, 2 * float(r[3]), float(r[4]), r[0], r[1], r[2])
             for k, r in enumerate(rows)]
    top = max(float(r[2]) for r in rows) + 0.01
    data = ["LIGGGHTS data file from grainflow", "", "%d atoms" % len(atoms), "3 atom types", "",
            "0 %.12g xlo xhi" % length, "0 %.12g ylo yhi" % width, "-0.001 %.12g zlo zhi" % top, "",
            "Atoms", ""] + atoms
    open(os.path.join(out, "data.chute"), "w").write("\n".join(data) + "\n")
    text = open(CASE).read()
    get = lambda name: float(re.search(r"set %s\s*=\s*([0-9.e+-]+)" % re.escape(name), text).group(1))
    e, mu = get("Restitution"), get("Friction")
    open(os.path.join(out, "in.chute"), "w").write(LIGGGHTS_INPUT.format(
        skin=2e-4, E=get("Young's modulus"), nu=get("Poisson ratio"), e9=" ".join([str(e)] * 9),
        mu9=" ".join([str(mu)] * 9), dt=dt, gx=math.sin(angle), gz=-math.cos(angle), steps=steps))
    log = subprocess.run(["liggghts", "-in", "in.chute", "-log", "none"], cwd=out, capture_output=True,
                         text=True, check=True).stdout
    return float(re.search(r"Loop time of ([0-9.e+-]+) on 1 procs", log).group(1))


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 0.05
    lines = ["# DEM benchmarks", "",
             "Written by `scripts/benchmark_dem.py`: `prm/dem_periodic_chute.prm` (3/2 mm, "
             "E = 1e7 Pa, e = 0.9, mu = 0.4, 24 deg, 30 mm deep) with the periodic length and "
             "width scaled, from the insertion, on this 2-core machine, "
             "Release. Grains include the frozen base.", "",
             "## Throughput", "",
             "| grains | simulated [s] | steps | grainflow loop [s] | grainflow grain-steps/s | LIGGGHTS loop [s] "
             "| LIGGGHTS grain-steps/s | LIGGGHTS / grainflow time | grainflow 2 threads loop [s] "
             "| 2-thread speed-up |", "|---|---|---|---|---|---|---|---|---|---|"]
    angle = math.radians(float(re.search(r"set Inclination angle\s*=\s*([0-9.e+-]+)", open(CASE).read()).group(1)))
    # the first end_time seconds at three sizes (the O(N) check: falling,
    # landing, starting to flow), then the small chute on into dense flow
    for scale, duration in ((0.87, end_time), (2.74, end_time), (8.66, end_time), (0.87, 10 * end_time)):
        r = run(scale, duration)
        other = liggghts(r["out"], r["steps"], r["dt"], angle, r["length"], r["width"])
        two = run(scale, duration, threads=2)
        n = r["grains"] * r["steps"]
        lines.append("| %d | %g | %d | %.3g | %.3g | %.3g | %.3g | %.2f | %.3g | %.2f |" % (
            r["grains"], duration, r["steps"], r["loop"], n / r["loop"], other, n / other, other / r["loop"],
            two["loop"], r["loop"] / two["loop"]))
        print(lines[-1], flush=True)
    write_benchmark("dem", lines)


if __name__ == "__main__":
    main()
