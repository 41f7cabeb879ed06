#!/usr/bin/python3
"""Transport benchmarks: writes doc/benchmarks/transport.md.

Runs `build/grainflow run` on prm/size_segregation_chute.prm (S3 + K2 on the
F1 chute, 3/2 mm) with entries changed, and reads the run log and
segregation.csv:
  1. the skip logic: one-way (flow solved once) and two-way with reflow
     tolerances 0.1, 0.02 (default) and 0 (every step): flow solves, wall
     time, and max |S(t) - S_ref(t)| against the every-step run;
  2. transport cost per step per DoF at three resolutions (one-way, so that
     the flow solves do not enter), from the TimerOutput sections;
  3. work-precision of the prescribed-flow cases T1 (Pe 20, 100; L2 error at
     steady state) and T2 (L1 error at t = 0.4 and 1.2), Q1 and Q2, from
     build/tests/transport_work_precision.
Usage: scripts/benchmark_transport.py [END_TIME]   (default 2 s)
"""
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, write_benchmark  # noqa: E402

CASE = os.path.join(ROOT, "prm", "size_segregation_chute.prm")


def run(changes, end_time):
    text = open(CASE).read()
    changes = dict(changes)
    changes["End time"] = str(end_time)
    for entry, value in changes.items():
        text, n = re.subn(r"(set %s\s*=\s*)[^\n#]*" % re.escape(entry), r"\g<1>%s" % value, text)
        if n == 0:
            text = text.replace("subsection Transport\n", "subsection Transport\n  set %s = %s\n" % (entry, value), 1)
    work = tempfile.mkdtemp(prefix="grainflow-bench-")
    text = re.sub(r"set Directory\s*=\s*[^\n]*", "set Directory = %s/out" % work, text)
    prm = os.path.join(work, "case.prm")
    open(prm, "w").write(text)
    log = subprocess.run([os.path.join(ROOT, "build", "grainflow"), "run", prm],
                         capture_output=True, text=True, check=True).stdout
    result = {
        "flow_solves": int(re.search(r"work: (\d+) flow solve", log).group(1)),
        "wall": float(re.search(r"linear iterations, ([0-9.e+-]+) s wall", log).group(1)),
        "steps": int(re.search(r"transport work: (\d+) steps", log).group(1)),
        "dofs": int(re.search(r"discontinuous Q\d, (\d+) DoFs", log).group(1)),
    }
    transport_time = 0.
    for section in ("explicit step", "diffusion solve", "diffusion assembly", "kinetic stress", "flow cache"):
        m = re.search(r"\| transport: %s\s*\|\s*\d+\s*\|\s*([0-9.e+-]+)s" % section, log)
        if m:
            transport_time += float(m.group(1))
    result["transport_time"] = transport_time
    series = []
    for line in open(os.path.join(work, "out", "segregation.csv")):
        if not line.startswith("#"):
            t, S = line.split(",")[:2]
            series.append((float(t), float(S)))
    result["series"] = series
    return result


def interpolate(series, t):
    for (t0, s0), (t1, s1) in zip(series, series[1:]):
        if t0 <= t <= t1:
            return s0 + (s1 - s0) * (t - t0) / (t1 - t0) if t1 > t0 else s0
    return series[-1][1]


def work_precision():
    """Rows of build/tests/transport_work_precision as one table per case,
    with the observed order log2(e_coarse/e_fine) between resolutions."""
    output = subprocess.run([os.path.join(ROOT, "build", "tests", "transport_work_precision")],
                            capture_output=True, text=True, check=True).stdout
    rows = [line.split(",") for line in output.strip().splitlines()[1:]]
    lines = ["", "## Work–precision on prescribed flows (T1, T2 of VALIDATION.md)", "",
             "T1: F = q phi(1 - phi) up, D = q h/Pe, phi_0 = 0.5, h = q = 1, stepped from the uniform "
             "start until max|dphi/dt| < 1e-7 (the steps and wall time are those of the whole run); "
             "L2 error against the Gray–Chugunov profile. T2: D = 0, phi_0 = 0.5, a uniform flow "
             "along the strip; L1 error of phi(z) against the exact piecewise-constant solution "
             "(wall time and steps to t = 1.2). Periodic strip of n cells across the depth, one rank.", ""]
    for case in dict.fromkeys(r[0] for r in rows):
        lines += ["### %s" % case, "",
                  "| degree | cells | DoFs | steps | wall [s] | error | order |",
                  "|---|---|---|---|---|---|---|"]
        previous = {}
        for r in (r for r in rows if r[0] == case):
            degree, error = r[1], float(r[6])
            order = "" if degree not in previous else "%.2f" % math.log2(previous[degree] / error)
            previous[degree] = error
            lines.append("| Q%s | %s | %s | %s | %s | %.2e (%s) | %s |" % (degree, r[2], r[3], r[4], r[5],
                                                                          error, r[7], order))
        lines.append("")
    return lines


def main():
    end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 2.
    variants = [("one-way (flow solved once)", {"Two-way coupling": "false"}),
                ("two-way, reflow tolerance 0.1", {"Reflow tolerance": "0.1"}),
                ("two-way, reflow tolerance 0.02 (default)", {"Reflow tolerance": "0.02"}),
                ("two-way, flow re-solved every step", {"Reflow tolerance": "0"})]
    results = [(name, run(changes, end_time)) for name, changes in variants]
    reference = results[-1][1]["series"]
    lines = ["# Transport benchmarks", "",
             "Written by `scripts/benchmark_transport.py` (%s s of "
             "`prm/size_segregation_chute.prm`, S3 + K2, 3/2 mm glass on the F1 chute; "
             "one rank of this 2-core machine, Release)." % end_time, "",
             "## The skip logic: when the flow is re-solved", "",
             "| coupling | flow solves | transport steps | wall [s] | max abs(S - S_ref) |",
             "|---|---|---|---|---|"]
    for name, r in results:
        diff = max(abs(S - interpolate(reference, t)) for t, S in r["series"])
        lines.append("| %s | %d | %d | %.1f | %.2e |" % (name, r["flow_solves"], r["steps"], r["wall"], diff))
    lines += ["", "S_ref: the run that re-solves the flow at every step.", "",
              "## Transport cost per step per DoF (one-way)", "",
              "| refinement level | DoFs | steps | transport wall [s] | us per step per DoF |",
              "|---|---|---|---|---|"]
    for level in (0, 1, 2):
        r = run({"Two-way coupling": "false", "Refinement level": str(level)}, end_time)
        lines.append("| %d | %d | %d | %.2f | %.2f |" % (level, r["dofs"], r["steps"], r["transport_time"],
                                                        1e6 * r["transport_time"] / (r["steps"] * r["dofs"])))
    lines += work_precision()
    write_benchmark("transport", lines)


if __name__ == "__main__":
    main()
