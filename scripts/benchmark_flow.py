#!/usr/bin/python3
"""Flow-solver benchmarks (issue: foundation). Runs build/grainflow on the F1
and F3 cases and writes doc/benchmarks/flow.md: work-precision per level and
element degree, Picard vs Newton, linear iterations per level, DoFs/s, and
1 vs 2 MPI ranks. Not a test: numbers depend on the machine."""
import os, re, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_case  # noqa: E402


def run(prm, overrides, ranks=1):
    log, out, wall = run_case(prm, overrides, ranks)
    if log.returncode != 0:
        return None
    s = log.stdout
    r = {"wall": wall}
    m = re.search(r"(\d+) cells, (\d+) DoFs", s)
    r["cells"], r["dofs"] = int(m.group(1)), int(m.group(2))
    m = re.search(r"L2 = ([\d.e+-]+), \|u - u_h\|_H1 = ([\d.e+-]+), \|\|p - p_h\|\|_L2 = ([\d.e+-]+)", s)
    r["u_l2"], r["u_h1"], r["p_l2"] = map(float, m.groups())
    m = re.search(r"(\d+) nonlinear and (\d+) linear iterations, ([\d.e+-]+) s wall", s)
    r["nonlinear"], r["linear"], r["solve_wall"] = int(m.group(1)), int(m.group(2)), float(m.group(3))
    r["stages"] = len(re.findall(r"continuation stage", s))
    r["per_solve"] = sorted(int(n) for n in re.findall(r"iteration +\d+: .*?, (\d+) linear iterations", s))
    return r


def main():
    lines = ["# Flow solver benchmarks", "",
             "Produced by `scripts/benchmark_flow.py` on the development machine "
             "(2 cores, Debian 12, deal.II 9.4, Trilinos ML AMG, Release build). "
             "Wall times are whole runs of `grainflow run` (setup, solve, "
             "error computation; no output files). `solve s` is the run's own "
             "wall clock from the log. DoFs/s = DoFs / solve s.", ""]

    for name, prm, levels in [("F1 inclined chute", "prm/inclined_chute.prm", range(0, 6)),
                              ("F3 manufactured flow", "prm/manufactured_flow.prm", range(0, 5))]:
        lines += [f"## Work-precision: {name}", "",
                  "| degree | level | cells | DoFs | nonlinear its | linear its | solve s | DoFs/s | ‖u−u_h‖_L2 | ‖p−p_h‖_L2 |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for k in (1, 2):
            for level in levels:
                if k == 2 and level > max(levels) - 1:
                    continue
                r = run(prm, {"Scene/Refinement level": level, "Flow solver/Pressure degree": k})
                if r is None:
                    lines.append(f"| Q{k+1}-Q{k} | {level} | failed | | | | | | | |")
                    continue
                lines.append(f"| Q{k+1}-Q{k} | {level} | {r['cells']} | {r['dofs']} | {r['nonlinear']} | "
                             f"{r['linear']} | {r['solve_wall']:.3g} | {r['dofs']/r['solve_wall']:.3g} | "
                             f"{r['u_l2']:.3e} | {r['p_l2']:.3e} |")
                print(lines[-1], flush=True)
        lines.append("")

    lines += ["## Picard vs Newton (to relative residual 1e-8, with continuation in gdot_min)", "",
              "| case | level | solver | nonlinear its | linear its | solve s |", "|---|---|---|---|---|---|"]
    for prm, level in [("prm/inclined_chute.prm", 3), ("prm/manufactured_flow.prm", 3)]:
        for solver in ("Picard", "Picard then Newton", "Newton"):
            r = run(prm, {"Scene/Refinement level": level, "Flow solver/Nonlinear solver": solver,
                          "Flow solver/Maximum nonlinear iterations": 1000})
            if r is None:
                lines.append(f"| {prm} | {level} | {solver} | did not converge | | |")
            else:
                lines.append(f"| {prm} | {level} | {solver} | {r['nonlinear']} | {r['linear']} | {r['solve_wall']:.3g} |")
            print(lines[-1], flush=True)
    lines.append("")

    lines += ["## Linear iterations per level (F3, FGMRES with the block preconditioner)", "",
              "FGMRES iterations per linear solve over the whole default nonlinear solve "
              "(Picard then Newton, continuation), with the velocity block inverted by one "
              "AMG V-cycle or by inner GMRES to 1e-2 (the default).", "",
              "| level | DoFs | velocity block | linear solves | median | mean | max | solve s |",
              "|---|---|---|---|---|---|---|---|"]
    for level in range(1, 6):
        for label, tol in (("1 V-cycle", "0"), ("GMRES 1e-2", "1e-2")):
            r = run("prm/manufactured_flow.prm", {"Scene/Refinement level": level,
                                                  "Flow solver/Velocity block tolerance": tol})
            if r is None:
                lines.append(f"| {level} | | {label} | failed | | | | |")
                continue
            c = r["per_solve"]
            median = (c[len(c) // 2] + c[(len(c) - 1) // 2]) / 2
            lines.append(f"| {level} | {r['dofs']} | {label} | {len(c)} | {median:g} | "
                         f"{sum(c)/len(c):.1f} | {c[-1]} | {r['solve_wall']:.3g} |")
            print(lines[-1], flush=True)
    lines.append("")

    lines += ["## 1 vs 2 MPI ranks (same case, same numbers)", "",
              "| case | level | DoFs | ranks | solve s | speed-up | ‖u−u_h‖_L2 |", "|---|---|---|---|---|---|---|"]
    for prm, level in [("prm/manufactured_flow.prm", 4), ("prm/inclined_chute.prm", 6)]:
        base = None
        for ranks in (1, 2):
            r = run(prm, {"Scene/Refinement level": level}, ranks)
            if r is None:
                continue
            base = base or r["solve_wall"]
            lines.append(f"| {prm} | {level} | {r['dofs']} | {ranks} | {r['solve_wall']:.3g} | "
                         f"{base / r['solve_wall']:.2f} | {r['u_l2']:.6e} |")
            print(lines[-1], flush=True)
    lines.append("")

    os.makedirs(os.path.join(ROOT, "doc", "benchmarks"), exist_ok=True)
    with open(os.path.join(ROOT, "doc", "benchmarks", "flow.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
