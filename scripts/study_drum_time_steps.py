#!/usr/bin/env python3
"""Work against precision of the flow's time stepping on D2 full
(doc/scenes/drum.md, "Adaptive steps"): prm/drum_size_segregation_full.prm
for END seconds (default 3.75, one revolution from the shipped start, the
start-up avalanche included) at fixed steps and at adaptive tolerances with
the I and the PI step controller, against fixed 0.0025 s steps: S(t) at 1 s,
2 s and the end, the surface's angle, layer and speed at the end, their
errors against the reference, the flow steps, the rejected steps and the
wall time of the run. One run at a time (the walls comparable); --parallel
runs two at a time (indicative walls).

    scripts/study_drum_time_steps.py [END] [--parallel] [--only TEXT]

--only TEXT runs the reference and the cases whose name contains TEXT.
"""
import concurrent.futures
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case  # noqa: E402

PRM = "prm/drum_size_segregation_full.prm"
FIXED = {"Time stepping/Time step error tolerance": "0"}


def fixed(step, subcycled=False):
    return dict(FIXED, **{"Time stepping/Time step": step,
                          "Time stepping/Surface sub-cycling": "true" if subcycled else "false"})


def adaptive(tolerance, controller):
    return {"Time stepping/Time step error tolerance": tolerance,
            "Time stepping/Time step controller": controller}


def implicit_transport(overrides, interval="0.1"):
    """The transport in implicit advection steps of the flow's step (up to
    `interval`) instead of SSP-RK3 sub-steps and split diffusion."""
    return dict(overrides, **{"Transport/Time integration": "implicit advection",
                              "Transport/Splitting interval": interval})


CASES = (
    ("fixed 0.0025 s (reference)", fixed("0.0025")),
    ("fixed 0.01 s", fixed("0.01")),
    ("fixed 0.04 s, sub-cycled", fixed("0.04", True)),
    ("I, 1e-3", adaptive("1e-3", "I")),
    ("I, 3e-4", adaptive("3e-4", "I")),
    ("I, 1e-4", adaptive("1e-4", "I")),
    ("PI, 1e-3", adaptive("1e-3", "PI")),
    ("PI, 3e-4", adaptive("3e-4", "PI")),
    ("PI, 1e-4", adaptive("1e-4", "PI")),
    ("fixed 0.0025 s, implicit advection", implicit_transport(fixed("0.0025"))),
    ("PI, 1e-3, implicit advection", implicit_transport(adaptive("1e-3", "PI"))),
    ("PI, 3e-4, implicit advection", implicit_transport(adaptive("3e-4", "PI"))),
    ("PI, 1e-4, implicit advection", implicit_transport(adaptive("1e-4", "PI"))),
    ("PI, 3e-4, implicit advection, steps <= 0.04 s",
     implicit_transport(adaptive("3e-4", "PI"), "0.04")),
    ("PI, 3e-4, implicit advection, steps <= 0.02 s",
     implicit_transport(adaptive("3e-4", "PI"), "0.02")),
)


def rows(path):
    return [line.strip().split(",") for line in open(path)
            if not line.startswith("#") and not line.startswith("t,")]


def run(case, end):
    name, overrides = case
    log, out, wall = run_case(PRM, dict(overrides, **{"Time stepping/End time": end}))
    if log.returncode != 0:
        return name, None
    samples = rows(os.path.join(out, "segregation.csv"))
    S = lambda t: float(min(samples, key=lambda r: abs(float(r[0]) - t))[1])  # noqa: E731
    surface = rows(os.path.join(out, "drum_flow.csv"))
    last = surface[-1]
    return name, {"flow steps": len(surface) - 1,
                  "rejected": len(re.findall(r"step rejected", log.stdout)),
                  "S": (S(1.), S(2.), float(samples[-1][1])),
                  "angle": float(last[1]), "layer": 1e3 * float(last[5]),
                  "speed": float(last[6]), "wall": wall}


def main():
    args = sys.argv[1:]
    only = None
    if "--only" in args:
        only = args[args.index("--only") + 1]
        del args[args.index("--only"):args.index("--only") + 2]
    args = [a for a in args if a != "--parallel"]
    end = args[0] if args else "3.75"
    workers = 2 if "--parallel" in sys.argv else 1
    cases = [c for i, c in enumerate(CASES) if i == 0 or only is None or only in c[0]]
    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        results = list(pool.map(lambda c: run(c, end), cases))
    ref = results[0][1]
    print("| steps | flow steps | rejected | S(1 s) | S(2 s) | S(end) | max |S err| [%] "
          "| angle at the end [deg] | angle err [deg] | layer [mm] | speed [m/s] "
          "| max |layer, speed err| [%] | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, r in results:
        if r is None:
            print(f"| {name} | failed |")
            continue
        s_err = max(abs(a / b - 1.) for a, b in zip(r["S"], ref["S"]))
        ls_err = max(abs(r["layer"] / ref["layer"] - 1.), abs(r["speed"] / ref["speed"] - 1.))
        print(f"| {name} | {r['flow steps']} | {r['rejected']} | {r['S'][0]:.4f} "
              f"| {r['S'][1]:.4f} | {r['S'][2]:.5f} | {100 * s_err:.2f} | {r['angle']:.3f} "
              f"| {r['angle'] - ref['angle']:+.3f} | {r['layer']:.2f} | {r['speed']:.5f} "
              f"| {100 * ls_err:.2f} | {r['wall']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
