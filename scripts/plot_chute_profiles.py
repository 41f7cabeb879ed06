#!/usr/bin/python3
"""Computed vs exact profiles of the chute scenes (F1, F2): reads the CSV
profiles that `grainflow run prm/inclined_chute.prm` and
`grainflow run prm/vertical_chute.prm` write and saves
doc/scenes/chute_profiles.png."""
import csv, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


fig, axes = plt.subplots(1, 3, figsize=(12, 4))
f1 = read(os.path.join(ROOT, "output/inclined_chute/profile-depth-00000.csv"))
axes[0].plot(f1["u0_exact"], f1["x1"], "k-", label="exact (Bagnold)")
axes[0].plot(f1["u0"][::4], f1["x1"][::4], "o", mfc="none", label="grainflow Q2-Q1")
axes[0].set(xlabel="u (m/s)", ylabel="y (m)", title="F1 inclined chute, 25°")
axes[0].legend()
axes[1].plot(f1["p_exact"], f1["x1"], "k-", label="exact (lithostatic)")
axes[1].plot(f1["p"][::4], f1["x1"][::4], "o", mfc="none", label="grainflow")
axes[1].set(xlabel="p (Pa)", ylabel="y (m)", title="F1 pressure")
axes[1].legend()
f2 = read(os.path.join(ROOT, "output/vertical_chute/profile-width-00000.csv"))
axes[2].plot(f2["x1"], f2["u0_exact"], "k-", label="exact")
axes[2].plot(f2["x1"][::3], f2["u0"][::3], "o", mfc="none", label="grainflow")
axes[2].set(xlabel="y (m)", ylabel="u (m/s)", title="F2 vertical chute (plug |y| < W/3)")
axes[2].legend()
fig.tight_layout()
os.makedirs(os.path.join(ROOT, "doc/scenes"), exist_ok=True)
fig.savefig(os.path.join(ROOT, "doc/scenes/chute_profiles.png"), dpi=110)
