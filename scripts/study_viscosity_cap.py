#!/usr/bin/python3
"""D1 against the viscosity cap: the plug's eta_max of prm/drum_flow.prm.

Runs prm/drum_flow.prm (one core, fields off) with Rheology/Regularisation/
Maximum viscosity = CAPS, each with the shipped fixed steps (0.01 s, the
surface's Courant cut) and with adaptive steps (Time step error tolerance
3e-4, Maximum time step 0.1 s, surface sub-cycled, as the full D2 and D3
files), to END s or the steady state. Prints one row per run: cells, flow
steps, rejected steps, Newton/Picard iterations, wall time, and the last
sample of drum_flow.csv (angle, flowing layer, peak surface speed, area
drift); a failed run prints its last line.
Usage: scripts/study_viscosity_cap.py [END] [CAP ...]   (default 2 s; 1e3 1e5 1e7)
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case  # noqa: E402

ADAPTIVE = {"Time stepping/Time step error tolerance": "3e-4",
            "Time stepping/Maximum time step": "0.1",
            "Time stepping/Surface sub-cycling": "true"}


def study(cap, end, adaptive):
    overrides = {"Rheology/Regularisation/Maximum viscosity": cap,
                 "Time stepping/End time": end}
    if adaptive:
        overrides.update(ADAPTIVE)
    log, out, wall = run_case("prm/drum_flow.prm", overrides)
    s = log.stdout
    label = "%s, %s" % (cap, "adaptive" if adaptive else "fixed 0.01 s")
    if log.returncode != 0:
        last = (log.stderr.strip().splitlines() or ["?"])[-1]
        return "| %s | failed: %s |" % (label, last[:160])
    rows = [line.strip().split(",") for line in open(os.path.join(out, "drum_flow.csv"))
            if line[0].isdigit()]
    t, angle, _, _, drift, layer, speed = [float(v) for v in rows[-1][:7]]
    return "| %s | %s | %d | %d | %d | %.1f | %.3f | %.3f | %.2f | %.4f | %.1e |" % (
        label, re.search(r"(\d+) cells", s).group(1),
        int(re.search(r"work: (\d+) flow solve", s).group(1)),
        len(re.findall(r"step rejected", s)),
        int(re.search(r"(\d+) nonlinear and", s).group(1)), wall, t, angle,
        layer * 1e3, speed, drift)


def main():
    end = sys.argv[1] if len(sys.argv) > 1 else "2"
    caps = sys.argv[2:] or ["1e3", "1e5", "1e7"]
    print("| cap [Pa s], steps | cells | flow steps | rejected | iterations | wall [s] "
          "| t end [s] | angle [deg] | layer [mm] | surface speed [m/s] | area drift |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for cap in caps:
        for adaptive in (False, True):
            print(study(cap, end, adaptive), flush=True)


if __name__ == "__main__":
    main()
