#!/usr/bin/python3
"""Work against precision of the drums' time stepping, old and new: writes
doc/benchmarks/drum_precision.md.

Each case is a shipped file on its own mesh, run at several settings of its
stepping, one run at a time on one core (Release, fields off), and compared
with a reference run at small steps solved in the same script:
- full D2 (prm/drum_size_segregation_full.prm, 424 cells, 2 revolutions):
  the old stepping is fixed flow steps with the transport in explicit
  SSP-RK3 sub-steps at its Courant limit and split diffusion (IMEX, the
  scheme of the fixed-mesh drum before, does not move with the mesh); the
  new one is the flow's PI
  controller with the surface sub-cycled and the transport in implicit
  advection steps. Reference: fixed 0.0025 s flow steps, split transport.
- D1 (prm/drum_flow.prm, 424 cells, flow only, 1 revolution): fixed steps
  (the shipped file) against the PI controller. Reference: fixed 0.0025 s.
- kinematic D2 (prm/drum_size_segregation.prm, no flow solve, 2
  revolutions): IMEX and split against implicit advection steps.
  Reference: split with 0.0025 s diffusion intervals at Courant number 0.5.
Errors against the reference, at its sampled times from 0.5 s on (the run's
values interpolated linearly in time): the largest relative error of S(t),
the largest error of the surface's angle and the largest relative errors of
the layer at the middle and the peak surface speed, and the same three at
the end.
Usage: scripts/benchmark_drum_precision.py [--only TEXT]  (cases whose
  name contains TEXT, with their references)
"""
import argparse
import bisect
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import run_case, write_benchmark  # noqa: E402

PERIOD = 60. / 16.
FROM = 0.5


def fixed_flow(step):
    return {"Time stepping/Time step error tolerance": "0", "Time stepping/Time step": step,
            "Time stepping/Surface sub-cycling": "false"}


def adaptive_flow(tolerance):
    return {"Time stepping/Time step error tolerance": tolerance,
            "Time stepping/Time step controller": "PI",
            "Time stepping/Surface sub-cycling": "true",
            "Time stepping/Maximum time step": "0.1"}


def imex():
    return {"Transport/Time integration": "IMEX", "Transport/Courant number": "0.25"}


def split(interval="0.01", courant="0.9"):
    return {"Transport/Time integration": "split", "Transport/Splitting interval": interval,
            "Transport/Courant number": courant}


def implicit(interval):
    return {"Transport/Time integration": "implicit advection",
            "Transport/Splitting interval": interval, "Transport/Courant number": "0.9"}


def merge(*parts):
    out = {}
    for p in parts:
        out.update(p)
    return out


# the flow-only drum's file stops at a steady state; here every run covers
# the whole window
WHOLE_WINDOW = {"Time stepping/Steady-state tolerance": "0"}

# (name, prm, revolutions, [(stepping, label, overrides)], reference overrides)
CASES = (
    ("full D2, 424 cells", "prm/drum_size_segregation_full.prm", 2,
     [("old", "fixed 0.02 s, split", merge(fixed_flow("0.02"), split())),
      ("old", "fixed 0.01 s, split", merge(fixed_flow("0.01"), split())),
      ("old", "fixed 0.005 s, split", merge(fixed_flow("0.005"), split())),
      ("new", "PI 1e-3, implicit <= 0.01 s", merge(adaptive_flow("1e-3"), implicit("0.01"))),
      ("new", "PI 3e-4, implicit <= 0.02 s", merge(adaptive_flow("3e-4"), implicit("0.02"))),
      ("new", "PI 3e-4, implicit <= 0.01 s (shipped)",
       merge(adaptive_flow("3e-4"), implicit("0.01"))),
      ("new", "PI 1e-4, implicit <= 0.01 s", merge(adaptive_flow("1e-4"), implicit("0.01"))),
      ("new", "PI 1e-4, implicit <= 0.005 s", merge(adaptive_flow("1e-4"), implicit("0.005")))],
     merge(fixed_flow("0.0025"), split())),
    ("D1, 424 cells", "prm/drum_flow.prm", 1,
     [("old", "fixed 0.02 s", merge(fixed_flow("0.02"), WHOLE_WINDOW)),
      ("old", "fixed 0.01 s (shipped)", merge(fixed_flow("0.01"), WHOLE_WINDOW)),
      ("old", "fixed 0.005 s", merge(fixed_flow("0.005"), WHOLE_WINDOW)),
      ("new", "PI 1e-3", merge(adaptive_flow("1e-3"), WHOLE_WINDOW)),
      ("new", "PI 3e-4", merge(adaptive_flow("3e-4"), WHOLE_WINDOW)),
      ("new", "PI 1e-4", merge(adaptive_flow("1e-4"), WHOLE_WINDOW))],
     merge(fixed_flow("0.0025"), WHOLE_WINDOW)),
    ("kinematic D2, 424 cells", "prm/drum_size_segregation.prm", 2,
     [("old", "IMEX, Courant 0.25", imex()),
      ("old", "split, 0.02 s", split("0.02")),
      ("new", "implicit 0.04 s", implicit("0.04")),
      ("new", "implicit 0.02 s (shipped)", implicit("0.02")),
      ("new", "implicit 0.01 s", implicit("0.01")),
      ("new", "implicit 0.005 s", implicit("0.005"))],
     split("0.0025", "0.5")),
)

COLUMNS = (("S", "S"), ("angle", "surface angle [deg]"), ("layer", "layer thickness [m]"),
           ("speed", "peak surface speed [m/s]"))


def series(out):
    """{quantity: [(t, value)]} from the run's statistics.csv."""
    rows = [r for r in csv.reader(open(os.path.join(out, "statistics.csv")))
            if r and not r[0].startswith("#")]
    head, rows = rows[0], rows[1:]
    t = head.index("time")
    result = {}
    for key, column in COLUMNS:
        if column in head:
            j = head.index(column)
            result[key] = sorted((float(r[t]), float(r[j])) for r in rows if r[j] != "nan")
    return result


def at(data, t):
    times = [s for s, _ in data]
    k = min(max(bisect.bisect_left(times, t), 1), len(data) - 1)
    (t0, v0), (t1, v1) = data[k - 1], data[k]
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0) if t1 > t0 else v1


def errors(run, ref):
    """Largest errors from FROM on and at the end: relative for S, layer and
    speed, absolute [deg] for the angle."""
    result = {}
    for key, _ in COLUMNS:
        if len(ref.get(key, [])) < 2 or len(run.get(key, [])) < 2:
            continue
        rel = key != "angle"
        end = min(run[key][-1][0], ref[key][-1][0])

        def err(t, v):
            return abs(at(run[key], t) / v - 1.) if rel else abs(at(run[key], t) - v)
        result[key] = (max(err(t, v) for t, v in ref[key] if FROM <= t <= end + 1e-12),
                       err(end, at(ref[key], end)))
    return result


def run(prm, revolutions, overrides):
    end = "%.10g" % (revolutions * PERIOD)
    log, out, wall = run_case(prm, dict(overrides, **{"Time stepping/End time": end}))
    if log.returncode != 0:
        raise RuntimeError(prm + ": " + log.stderr)
    s = log.stdout
    flow = re.search(r"work: (\d+) flow solve", s)
    steps = re.search(r"transport work: (\d+) steps", s)
    return {"flow": int(flow.group(1)) if flow else 0,
            "steps": int(steps.group(1)) if steps else 0,
            "rejected": len(re.findall(r"step rejected", s)), "wall": wall,
            "series": series(out)}


def cell(e, key, scale, digits):
    if key not in e:
        return "–"
    return ("%." + str(digits) + "f / %." + str(digits) + "f") % (scale * e[key][0],
                                                                  scale * e[key][1])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    lines = ["# Work against precision of the drums' time stepping", "",
             "Written by `scripts/benchmark_drum_precision.py`: each shipped drum at its "
             "old and its new stepping, one run at a time on one core (Release, fields "
             "off), against a reference at small steps run in the same script. Errors "
             "from %.1f s on / at the end of the window: S relative [%%], the surface's "
             "angle [deg], the layer at the middle and the peak surface speed relative "
             "[%%]. Wall: the whole run." % FROM]
    for name, prm, revolutions, settings, reference in CASES:
        if args.only not in name:
            continue
        ref = run(prm, revolutions, reference)
        lines += ["", "## %s (%s, %d revolution%s)" % (name, prm, revolutions,
                                                       "s" if revolutions > 1 else ""), "",
                  "| stepping | setting | flow steps | transport steps | rejected | wall [s] "
                  "| S error [%] | angle error [deg] | layer error [%] | speed error [%] |",
                  "|---|---|---|---|---|---|---|---|---|---|",
                  "| reference | %s | %d | %d | %d | %.1f | – | – | – | – |" % (
                      ", ".join("%s = %s" % (k.split("/")[-1], v) for k, v in reference.items()),
                      ref["flow"], ref["steps"], ref["rejected"], ref["wall"])]
        for stepping, label, overrides in settings:
            r = run(prm, revolutions, overrides)
            e = errors(r["series"], ref["series"])
            lines.append("| %s | %s | %d | %d | %d | %.1f | %s | %s | %s | %s |" % (
                stepping, label, r["flow"], r["steps"], r["rejected"], r["wall"],
                cell(e, "S", 100., 2), cell(e, "angle", 1., 3), cell(e, "layer", 100., 2),
                cell(e, "speed", 100., 2)))
            print(lines[-1], flush=True)
    write_benchmark("drum_precision", lines)


if __name__ == "__main__":
    main()
