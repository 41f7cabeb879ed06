#!/usr/bin/python3
"""Plot phi(y, t) and S(t) of a grainflow segregation run.

Usage: scripts/plot_segregation.py OUTPUT_DIR PNG [TITLE]

Reads OUTPUT_DIR/segregation_profiles.csv (mean phi of species 0 in slabs
across the layer, one row per time) and OUTPUT_DIR/segregation.csv (S(t))
and segregation_fit.csv, written by `grainflow run` for cases with a
segregation closure, and draws phi(y) at six times and S(t) with its fit
S_f - S_o exp(-(t - t_d)/tau_c) (seed 003 (4.2)).
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_rows(path):
    with open(path) as f:
        return [row for row in csv.reader(f) if row and not row[0].startswith("#")]


def header(path):
    with open(path) as f:
        return f.readline()


def main():
    directory, png = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else directory
    profiles = [[float(v) for v in row] for row in read_rows(directory + "/segregation_profiles.csv")]
    # "# time [s], then mean phi of species 0 in N slabs from y = a to b m"
    words = header(directory + "/segregation_profiles.csv").split()
    y_min, y_max = float(words[-4]), float(words[-2])
    n_bins = len(profiles[0]) - 1
    y = [1e3 * (y_min + (y_max - y_min) * (j + 0.5) / n_bins) for j in range(n_bins)]

    series = [[float(v) for v in row] for row in read_rows(directory + "/segregation.csv")]
    fit = read_rows(directory + "/segregation_fit.csv")[0]
    S_f, S_o, tau = float(fit[1]), float(fit[2]), float(fit[3])
    t_d = float(fit[5]) if len(fit) > 5 else 0.

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    picks = sorted({round(k * (len(profiles) - 1) / 5) for k in range(6)})
    for k in picks:
        left.step(profiles[k][1:], y, where="mid", label=f"t = {profiles[k][0]:.3g} s")
    left.set_xlabel("phi of species 0 (slab mean)")
    left.set_ylabel("y [mm]")
    left.set_xlim(-0.02, 1.02)
    left.legend(fontsize=8)
    t = [row[0] for row in series]
    right.plot(t, [row[1] for row in series], label="S(t)")
    right.plot(t, [S_f - S_o * math.exp(-max(ti - t_d, 0.) / tau) for ti in t], "--",
               label=f"fit S_f = {S_f:.3f}, tau_c = {tau:.3g} s")
    right.set_xlabel("t [s]")
    right.set_ylabel("S")
    right.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
