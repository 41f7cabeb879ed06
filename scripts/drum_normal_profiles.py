#!/usr/bin/env python3
"""The downhill velocity along the normal to the surface through the middle
of the drum (VALIDATION.md C3), DEM beside the continuum, for each case of
the drum loop: doc/validation/drum_normal_profiles.{csv,png}. The DEM's
from its steady grid about its mean surface line (drum_measures.py's
f-weighted bilinear velocity); the continuum's from its last VTU about the
least-squares line of its free surface (surface_shape.csv), inverse-
distance weighted over the output points within a cell size. Also the peak
shear rate below the top 2 mm of each profile.

  scripts/drum_normal_profiles.py [--cases ...] [--seed 1]
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drum_measures as dm  # noqa: E402
from plot_drum_patterns import vtu_arrays  # noqa: E402
from study_drum_loop import CASES, CONTINUUM_DATA, DATA, ROOT  # noqa: E402

RADIUS = 0.036
STEP = 1e-3  # m between the samples along the normal
SKIN = 2e-3  # m under the surface left out of the peak shear rate


def frame(a):
    t = (math.cos(a), math.sin(a))
    n = (-t[1], t[0])
    down = t if t[1] < 0. else (-t[0], -t[1])
    return n, down


def dem_profile(directory):
    rpm = float(dm.prm_value(directory, "Rotation rate"))
    start = float(dm.prm_value(directory, "Averaging start"))
    drum = dm.columns(dm.find(directory, "dem_drum.csv"))
    grid = dm.Grid(dm.find(directory, "dem_grid.csv"))
    a, offset = dm.surface_line(drum, start, rpm * 2. * math.pi / 60.)
    n, down = frame(a)
    out, s = [], 0.
    while s < RADIUS + offset - STEP:
        p = ((offset - s) * n[0], (offset - s) * n[1])
        v = grid.velocity(*p)
        out.append((s, float("nan") if v is None
                    else v[0] * down[0] + v[1] * down[1]))
        s += STEP
    return out


def continuum_profile(directory):
    header, rows = dm.read_csv(os.path.join(directory, "surface_shape.csv"))
    xs, ys = [r[0] for r in rows], [r[1] for r in rows]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / \
        sum((x - mx) ** 2 for x in xs)
    a = math.atan(slope)
    n, down = frame(a)
    offset = mx * n[0] + my * n[1]
    fields = vtu_arrays(os.path.join(directory, "final.vtu.gz"))
    px, py = fields["Points"][0::3], fields["Points"][1::3]
    ux, uy = fields["velocity"][0::3], fields["velocity"][1::3]
    out, s = [], 0.
    while s < RADIUS + offset - STEP:
        p = ((offset - s) * n[0], (offset - s) * n[1])
        w = sx = sy = 0.
        for k in range(len(px)):
            r2 = (px[k] - p[0]) ** 2 + (py[k] - p[1]) ** 2
            if r2 < 1e-6:
                weight = 1. / (r2 + 1e-12)
                w += weight
                sx += weight * ux[k]
                sy += weight * uy[k]
        out.append((s, (sx * down[0] + sy * down[1]) / w if w > 0.
                    else float("nan")))
        s += STEP
    return out


def peak_shear_rate(profile):
    rates = [abs(profile[k + 1][1] - profile[k - 1][1]) / (2. * STEP)
             for k in range(1, len(profile) - 1)
             if profile[k][0] >= SKIN and all(
                 math.isfinite(profile[j][1]) for j in (k - 1, k + 1))]
    return max(rates) if rates else float("nan")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seed", default="1")
    args = parser.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = [c for c in args.cases.split(",")
             if os.path.isdir(os.path.join(CONTINUUM_DATA, c))
             and os.path.isdir(os.path.join(DATA, f"{c}_s{args.seed}"))]
    fig, axes = plt.subplots(1, len(cases), figsize=(2.6 * len(cases), 3.6),
                             sharey=True, squeeze=False)
    rows = ["case,side,depth,downhill_speed"]
    summary = []
    for ax, case in zip(axes[0], cases):
        sides = {"DEM": dem_profile(os.path.join(DATA, f"{case}_s{args.seed}")),
                 "continuum": continuum_profile(
                     os.path.join(CONTINUUM_DATA, case))}
        for side, profile in sides.items():
            ax.plot([p[1] for p in profile], [1e3 * p[0] for p in profile],
                    label=side)
            rows += [f"{case},{side},{p[0]:.4g},{p[1]:.5g}" for p in profile]
        summary.append((case, peak_shear_rate(sides["DEM"]),
                        peak_shear_rate(sides["continuum"])))
        ax.set_title(case, fontsize=8)
        ax.set_xlabel("downhill speed [m/s]")
        ax.axvline(0., color="grey", lw=0.5)
    axes[0][0].set_ylabel("depth under the surface line [mm]")
    axes[0][0].invert_yaxis()
    axes[0][0].legend(fontsize=7)
    out = os.path.join(ROOT, "doc", "validation")
    fig.savefig(os.path.join(out, "drum_normal_profiles.png"), dpi=90,
                bbox_inches="tight")
    open(os.path.join(out, "drum_normal_profiles.csv"), "w").write(
        "\n".join(rows) + "\n")
    print("case, peak shear rate below 2 mm [1/s]: DEM, continuum")
    for case, dem, cont in summary:
        print(f"{case}: {dem:.1f}, {cont:.1f}")


if __name__ == "__main__":
    main()
