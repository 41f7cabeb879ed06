#!/usr/bin/python3
"""D1 against the viscosity cap: the plug's eta_max of prm/drum_flow.prm.

Runs prm/drum_flow.prm (one core, fields off) with Rheology/Regularisation/
Maximum viscosity = CAPS, each with the shipped fixed steps (0.01 s, the
surface's Courant cut) and with adaptive steps (Time step error tolerance
3e-4, Maximum time step 0.1 s, surface sub-cycled, as the full D2 and D3
files), to END s or the steady state. Prints one row per run: cells, flow
steps, rejected steps, Newton/Picard iterations, wall time, the last
sample of drum_flow.csv (angle, flowing layer, peak surface speed, area
drift) and the bed's rotation: the rigid rotation fitted to the velocity of
the last field file below y = -20 mm, omega_fit = sum (x u_y - y u_x) /
sum (x^2 + y^2) over its points, over the drum's omega (a bed that turns
with the wall: 1); a failed run prints its last line.
Usage: scripts/study_viscosity_cap.py [END] [CAP ...]   (default 2 s; 1e3 1e5 1e7)
"""
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case  # noqa: E402
from grainflow_vtu import read_pvtu  # noqa: E402

OMEGA = 16. * 2. * np.pi / 60.   # prm/drum_flow.prm's 16 rpm
BED_BELOW = -0.02                # m: under the flowing layer at every angle


def bed_rotation(out):
    """(time, omega_fit / omega) of the last field file of the run"""
    pvd = open(os.path.join(out, "flow.pvd")).read()
    time, last = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)[-1]
    mesh = read_pvtu(os.path.join(out, last))
    x, y = mesh.points[:, 0], mesh.points[:, 1]
    u = mesh.data["velocity"]
    bed = y < BED_BELOW
    fit = (np.sum(x[bed] * u[bed, 1] - y[bed] * u[bed, 0])
           / np.sum(x[bed] ** 2 + y[bed] ** 2))
    return float(time), fit / OMEGA

ADAPTIVE = {"Time stepping/Time step error tolerance": "3e-4",
            "Time stepping/Maximum time step": "0.1",
            "Time stepping/Surface sub-cycling": "true"}


def study(cap, end, adaptive):
    overrides = {"Rheology/Regularisation/Maximum viscosity": cap,
                 "Time stepping/End time": end, "Output/Interval": "10"}
    if adaptive:
        overrides.update(ADAPTIVE)
    log, out, wall = run_case("prm/drum_flow.prm", overrides, fields=True)
    s = log.stdout
    label = "%s, %s" % (cap, "adaptive" if adaptive else "fixed 0.01 s")
    if log.returncode != 0:
        last = (log.stderr.strip().splitlines() or ["?"])[-1]
        return "| %s | failed: %s |" % (label, last[:160])
    rows = [line.strip().split(",") for line in open(os.path.join(out, "drum_flow.csv"))
            if line[0].isdigit()]
    t, angle, _, _, drift, layer, speed = [float(v) for v in rows[-1][:7]]
    bed_time, bed = bed_rotation(out)
    return ("| %s | %s | %d | %d | %d | %.1f | %.3f | %.3f | %.2f | %.4f | %.1e | %.4f (%.2f s) |" % (
        label, re.search(r"(\d+) cells", s).group(1),
        int(re.search(r"work: (\d+) flow solve", s).group(1)),
        len(re.findall(r"step rejected", s)),
        int(re.search(r"(\d+) nonlinear and", s).group(1)), wall, t, angle,
        layer * 1e3, speed, drift, bed, bed_time))


def main():
    end = sys.argv[1] if len(sys.argv) > 1 else "2"
    caps = sys.argv[2:] or ["1e3", "1e5", "1e7"]
    print("| cap [Pa s], steps | cells | flow steps | rejected | iterations | wall [s] "
          "| t end [s] | angle [deg] | layer [mm] | surface speed [m/s] | area drift "
          "| bed rotation / omega (at) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for cap in caps:
        for adaptive in (False, True):
            print(study(cap, end, adaptive), flush=True)


if __name__ == "__main__":
    main()
