#!/usr/bin/env python3
"""A uniform mixture on the drum's moving mesh (doc/scenes/drum.md, "Segregation
in the full mode"): prm/drum_size_segregation_full.prm on 216 cells with
identical species and no segregation velocity, from 30 degrees for END
seconds (default 1), at each flow step given (default 0.01 0.02 0.04 0.08 s;
above 0.01 s the surface is sub-cycled). phi = 1/2 is a steady state of T1:
what the bins of S(t) show is the scheme's error.

    scripts/study_ale_uniform.py [END [STEP ...]]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case


def rows(path):
    return [line.strip().split(",") for line in open(path) if not line.startswith("#")]


def main():
    end = sys.argv[1] if len(sys.argv) > 1 else "1"
    steps = sys.argv[2:] or ["0.01", "0.02", "0.04", "0.08"]
    base = {"Scene/Rotating drum/Cells along radius": "3",
            "Mixture/Particle diameters": "2e-3, 2e-3",
            "Segregation/Kinetic stress partition/b_k": "0",
            "Segregation/Diffusion/Model": "closure",
            "Output/Sampling interval": "0.1",
            "Time stepping/End time": end}
    print("| flow step [s] | surface | max |bin - 1/2| | largest S | mass drift | wall [s] |")
    print("|---|---|---|---|---|---|")
    for step in steps:
        overrides = dict(base)
        overrides["Time stepping/Time step"] = step
        subcycled = float(step) > 0.01
        overrides["Time stepping/Surface sub-cycling"] = "true" if subcycled else "false"
        log, out, wall = run_case("prm/drum_size_segregation_full.prm", overrides)
        if log.returncode != 0:
            print(f"| {step} | failed: {log.stderr.strip().splitlines()[-1]} |")
            continue
        profiles = rows(os.path.join(out, "segregation_profiles.csv"))
        deviation = max(abs(float(v) - 0.5) for r in profiles for v in r[1:])
        samples = rows(os.path.join(out, "segregation.csv"))
        largest_S = max(float(r[1]) for r in samples)
        masses = [float(r[3]) for r in samples]
        drift = max(abs(m / masses[0] - 1.) for m in masses)
        surface = "sub-cycled" if subcycled else "cut to its Courant number"
        print(f"| {step} | {surface} | {deviation:.2g} | {largest_S:.2g} | {drift:.1g} | {wall:.1f} |",
              flush=True)


if __name__ == "__main__":
    main()
