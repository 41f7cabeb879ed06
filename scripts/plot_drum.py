#!/usr/bin/python3
"""Snapshots of a grainflow rotating-drum run: phi at three times, the speed,
S(t) with its fit and the radial moments of both species.

Usage: scripts/plot_drum.py OUTPUT_DIR PNG [TITLE]

Reads OUTPUT_DIR/flow.pvd (the field time series), the .pvtu files it lists,
OUTPUT_DIR/segregation.csv and segregation_fit.csv.
"""
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_vtu import read_pvtu  # noqa: E402


def read_rows(path):
    with open(path) as f:
        return [row for row in csv.reader(f) if row and not row[0].startswith("#")]


def snapshots(directory):
    text = open(os.path.join(directory, "flow.pvd")).read()
    return [(float(t), os.path.join(directory, f))
            for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def triangulation(mesh):
    """deal.II writes each quad cell as its own 4 (or, with subdivisions,
    more) points; split every quad into two triangles."""
    triangles = []
    for cell in mesh.cells:
        if len(cell) == 4:
            triangles += [[cell[0], cell[1], cell[2]], [cell[0], cell[2], cell[3]]]
    return mtri.Triangulation(mesh.points[:, 0] * 1e3, mesh.points[:, 1] * 1e3, triangles)


def main():
    directory, png = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else directory
    series = snapshots(directory)
    picks = sorted({0, len(series) // 2, len(series) - 1})
    fig, axes = plt.subplots(2, 3, figsize=(13, 8))
    for ax, k in zip(axes[0], picks):
        time, path = series[k]
        mesh = read_pvtu(path)
        image = ax.tripcolor(triangulation(mesh), mesh.data["phi"], shading="gouraud",
                             vmin=0., vmax=1., cmap="coolwarm")
        ax.set_title(f"phi of species 0, t = {time:.3g} s")
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        fig.colorbar(image, ax=ax, shrink=0.7)

    for ax in axes[0][len(picks):]:
        ax.set_visible(False)
    mesh = read_pvtu(series[-1][1])
    speed = np.linalg.norm(mesh.data["velocity"], axis=1)
    image = axes[1][0].tripcolor(triangulation(mesh), speed, shading="gouraud", cmap="viridis")
    axes[1][0].set_title(f"speed [m/s], t = {series[-1][0]:.3g} s")
    axes[1][0].set_aspect("equal")
    axes[1][0].set_xlabel("x [mm]")
    fig.colorbar(image, ax=axes[1][0], shrink=0.7)

    rows = [[float(v) for v in row] for row in read_rows(os.path.join(directory, "segregation.csv"))]
    fit = read_rows(os.path.join(directory, "segregation_fit.csv"))[0]
    S_f, S_o, tau = float(fit[1]), float(fit[2]), float(fit[3])
    t_d = float(fit[5]) if len(fit) > 5 else 0.
    t = [row[0] for row in rows]
    axes[1][1].plot(t, [row[1] for row in rows], label="S(t), bed under the central 1/7")
    axes[1][1].plot(t, [S_f - S_o * math.exp(-max(ti - t_d, 0.) / tau) for ti in t], "--",
                    label=f"fit S_f = {S_f:.3f}, tau_c = {tau:.3g} s")
    axes[1][1].set_xlabel("t [s]")
    axes[1][1].set_ylabel("S")
    axes[1][1].legend(fontsize=8)

    r2 = rows[0][4]
    axes[1][2].plot(t, [row[4] / r2 for row in rows], label="species 0")
    axes[1][2].plot(t, [row[5] / r2 for row in rows], label="species 1")
    axes[1][2].set_xlabel("t [s]")
    axes[1][2].set_ylabel("mean r^2 / its initial value")
    axes[1][2].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=100)


if __name__ == "__main__":
    main()
