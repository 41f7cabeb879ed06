#!/usr/bin/env python3
"""The drum's flowing layer read as a rheology (VALIDATION.md C3, PHYSICS.md
R5 and K4): along the normal through the middle of each stored DEM drum,
the DEM's own stress ratio mu, normal stress p and mixture diameter d, and
the shear rate each law predicts from them, beside the DEM's shear rate:

- local mu(I) (R5) inverted, gdot = I(mu) sqrt(p/rho_p) / d, with the
  loop's pooled mu(I) (data/drum_loop_closures/equal) and with the chutes'
  local and nonlocal fits (data/chute_nonlocal);
- K4 across the normal with the chutes' nonlocal constants (mu_s, mu_2,
  I_0, A), xi^2 g'' = g - g_loc, g' = 0 at the free surface and at the
  deep end of the profile in the bed (no wall there), gdot = mu g.

This holds the laws apart from any continuum flow: if K4 with the chutes'
constants gives the drum's shear rate where the local law does not, the
drum's higher friction at the chutes' I is the nonlocal effect of a thin
layer over a creeping bed. Written: doc/validation/drum_layer_rheology.md
and .csv.

  scripts/drum_layer_rheology.py [--cases cal_5050,...] [--seeds 1,2,3]
"""
import argparse
import math
import os
import sys

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drum_measures as dm  # noqa: E402
from study_calibration import table  # noqa: E402
from study_drum_loop import CASES, DATA, ROOT  # noqa: E402

STEP = 0.5e-3  # m between the samples along the normal
DEPTH = 0.030  # m of the profile below the surface (into the creeping bed)
SURFACE_F = 0.3  # the free surface: where f first exceeds this
LAYER_CUT = 0.05  # the flowing layer: downhill speed above this of the top's
CLOSURES = {
    "pooled local (loop)": os.path.join(
        ROOT, "data", "drum_loop_closures", "equal", "closures.prm"),
    "chutes' local": os.path.join(ROOT, "data", "chute_nonlocal",
                                  "closures_local.prm"),
    "chutes' K4": os.path.join(ROOT, "data", "chute_nonlocal",
                               "closures_nonlocal.prm")}
MINIMUM_FRICTION_EXCESS = 1e-3  # Rheology/Nonlocal fluidity's default


def wall_ratio(path):
    """K4's Wall fluidity ratio beta in a closures file"""
    for line in open(path):
        entry, _, value = line.strip().partition("=")
        if entry.strip() == "set Wall fluidity ratio":
            return float(value)
    raise KeyError("Wall fluidity ratio")


def constants(path):
    """mu_s, mu_2, I_0 and (K4) the amplitude of a closures file"""
    values = {}
    for line in open(path):
        entry, _, value = line.strip().partition("=")
        words = entry.split()
        if words[:1] == ["set"]:
            values[" ".join(words[1:])] = value.strip()
    out = {k: float(values[k]) for k in ("mu_s", "mu_2", "I_0")}
    if values.get("Enabled") == "true":
        out["A"] = float(values["Amplitude"])
    return out


class GridFields:
    """The steady DEM grid's fields, bilinear over the cell centres; the
    velocity weighted by f"""

    def __init__(self, path):
        c = dm.columns(path)
        xs = sorted(set(c["x"]))
        self.x0, self.h, self.n = xs[0], xs[1] - xs[0], len(xs)
        self.c = {k: np.array(v).reshape(self.n, self.n)
                  for k, v in c.items()}  # [k (z), i (x)]

    def at(self, name, x, z, weight=None):
        a, b = (x - self.x0) / self.h, (z - self.x0) / self.h
        i, k = int(math.floor(a)), int(math.floor(b))
        wx, wz = a - i, b - k
        num = den = 0.
        for di, dk, w in ((0, 0, (1 - wx) * (1 - wz)), (1, 0, wx * (1 - wz)),
                          (0, 1, (1 - wx) * wz), (1, 1, wx * wz)):
            ii, kk = i + di, k + dk
            if 0 <= ii < self.n and 0 <= kk < self.n:
                ww = w * (1. if weight is None else self.c[weight][kk, ii])
                num += ww * self.c[name][kk, ii]
                den += ww
        return num / den if den > 0. else float("nan")

    def tensor(self, x, z):
        """contact + kinetic stress (compression positive) at (x, z)"""
        s = np.zeros((2, 2))
        for (a, b), (i, j) in (("xx", (0, 0)), ("xz", (0, 1)),
                               ("zx", (1, 0)), ("zz", (1, 1))):
            s[i, j] = self.at(f"sigma_c_{a}{b}", x, z) + self.at(
                "sigma_k_" + ("xz" if a + b == "zx" else a + b), x, z)
        return s


def normal_profile(directory):
    """depth s below the surface, f, downhill speed, p, |tau| and the
    mixture diameter along the normal through the middle"""
    rpm = float(dm.prm_value(directory, "Rotation rate"))
    start = float(dm.prm_value(directory, "Averaging start"))
    diameters = [float(v) for v in
                 dm.prm_value(directory, "Diameters").split(",")]
    densities = [float(v) for v in
                 dm.prm_value(directory, "Densities").split(",")]
    drum = dm.columns(dm.find(directory, "dem_drum.csv"))
    grid = GridFields(dm.find(directory, "dem_grid.csv"))
    a, offset = dm.surface_line(drum, start, rpm * 2. * math.pi / 60.)
    t = np.array([math.cos(a), math.sin(a)])
    n = np.array([-t[1], t[0]])
    down = t if t[1] < 0. else -t
    rows = []
    s = -5e-3
    while s < DEPTH:
        x, z = (offset - s) * n
        f = grid.at("f", x, z)
        u = np.array([grid.at("u_x", x, z, "f"), grid.at("u_z", x, z, "f")])
        sigma = grid.tensor(x, z)
        fs = [grid.at(f"f_{k}", x, z) for k in range(len(diameters))]
        # the mixture's diameter and particle density by volume (R2)
        mean = lambda values: sum(fk * vk for fk, vk in zip(fs, values)) \
            / sum(fs) if sum(fs) > 0. else float("nan")
        rows.append((s, f, u @ down, n @ sigma @ n, abs(down @ sigma @ n),
                     mean(diameters), mean(densities)))
        s += STEP
    prof = np.array(rows)
    top = np.argmax(prof[:, 1] > SURFACE_F)
    prof = prof[top:]
    prof[:, 0] -= prof[0, 0]
    return prof


def local_shear_rate(mu, p, d, rho, k):
    I = np.where(mu <= k["mu_s"], 0.,
                 np.where(mu >= k["mu_2"], 1.,
                          k["I_0"] * (mu - k["mu_s"])
                          / np.maximum(k["mu_2"] - mu, 1e-12)))
    return np.minimum(I, 1.) * np.sqrt(np.maximum(p, 1e-3) / rho) / d


def k4_shear_rate(s, mu, p, d, rho, k, wall_ratio=None):
    """xi^2 g'' = g - g_loc by second-order differences on the uniformly
    spaced samples s, g' = 0 at the last one (the free surface of a chute,
    whose s runs up from its base) and at the first, or there the rough
    wall's g = wall_ratio g_loc (K4 with Henann & Kamrin's boundary-layer
    law, as grainflow's); gdot = mu g"""
    g_loc = np.where(mu > 0., local_shear_rate(mu, p, d, rho, k)
                     / np.maximum(mu, 1e-12), 0.)
    xi2 = (k["A"] * d) ** 2 / np.maximum(np.abs(mu - k["mu_s"]),
                                         MINIMUM_FRICTION_EXCESS)
    m, h = len(s), s[1] - s[0]
    M = np.zeros((m, m))
    for i in range(m):
        M[i, i] = 1. + 2. * xi2[i] / h ** 2
        left, right = max(i - 1, 0), min(i + 1, m - 1)
        # the ghost node mirrors its neighbour: g' = 0 at the ends
        if i == 0:
            left = 1
        if i == m - 1:
            right = m - 2
        M[i, left] -= xi2[i] / h ** 2
        M[i, right] -= xi2[i] / h ** 2
    rhs = g_loc.copy()
    if wall_ratio is not None:
        M[0, :] = 0.
        M[0, 0] = 1.
        rhs[0] = wall_ratio * g_loc[0]
    return mu * np.linalg.solve(M, rhs)


# the joint K4 fit: the chutes calibrate used (data/chute_nonlocal), with
# seed 003's 50/50 drum (its three seeds)
JOINT_CHUTES = (21, 22, 23, 25)
JOINT_DRUMS = ("cal_5050",)
CHUTE_DATA = os.path.join(ROOT, "data", "chute_loop")
CHUTE_NODES = 200


def chute_profile(angle):
    """a stored 30 mm chute's dense slabs (f >= 0.75 of the bed's median,
    as calibrate takes them): z, mu = |sigma_xz|/sigma_zz, p = sigma_zz,
    d, rho_p and gdot, and the bed's top"""
    t = table(os.path.join(CHUTE_DATA, f"chute_{angle}deg_s1",
                           "dem_profiles.csv"))
    f = t["f"]
    dense = f >= 0.75 * np.median(f[f > 0.3])
    z = t["z"][dense]
    fs = [t[f"f_{k}"][dense] for k in (0, 1)]
    d = (fs[0] * 3e-3 + fs[1] * 2e-3) / (fs[0] + fs[1])
    return {"chute": True, "z": z,
            "mu": np.abs(t["sigma_xz"][dense]) / t["sigma_zz"][dense],
            "p": t["sigma_zz"][dense], "d": d,
            "rho": np.full_like(z, 2500.),
            "gdot": np.gradient(t["u_x"], t["z"])[dense],
            "top": z[-1] + 0.5 * (z[1] - z[0])}


def drum_normal(case, seed):
    """the dense part of a drum's normal from its first dense sample down,
    with the flowing layer marked"""
    s, f, u, p, tau, d, rho = normal_profile(
        os.path.join(DATA, f"{case}_s{seed}")).T
    mu = tau / np.maximum(p, 1e-12)
    ok = (f > 0.45) & np.isfinite(mu) & np.isfinite(d)
    rest = np.arange(np.argmax(ok), len(s))
    rest = rest[ok[rest]]
    return {"chute": False, "s": s[rest], "mu": mu[rest], "p": p[rest],
            "d": d[rest], "rho": rho[rest],
            "gdot": -np.gradient(u, s)[rest],
            "layer": u[rest] > LAYER_CUT * np.nanmax(u)}


def predicted(profile, k):
    """K4's shear rate on a chute (on CHUTE_NODES nodes from the base, the
    wall law there) or along a drum's normal (g' = 0 at both ends), over
    the samples held to the DEM"""
    if profile["chute"]:
        z = np.linspace(0., profile["top"], CHUTE_NODES)
        at = {name: np.interp(z, profile["z"], profile[name])
              for name in ("mu", "p", "d", "rho")}
        gdot = k4_shear_rate(z, at["mu"], at["p"], at["d"], at["rho"], k,
                             k["beta"])
        return np.interp(profile["z"], z, gdot), profile["gdot"]
    gdot = k4_shear_rate(profile["s"], profile["mu"], profile["p"],
                         profile["d"], profile["rho"], k)
    return gdot[profile["layer"]], profile["gdot"][profile["layer"]]


def joint_fit(chutes, drums, start):
    """mu_s, mu_2, I_0, A and beta fitted to the chutes' and the drums'
    shear rates together, each profile relative to its own mean (as
    calibrate fits the chutes)"""
    names = ("mu_s", "mu_2", "I_0", "A", "beta")

    def residuals(x):
        k = dict(zip(names, x))
        out = []
        for profile in chutes + drums:
            model, dem = predicted(profile, k)
            out.append((model - dem) / np.mean(dem))
        return np.concatenate(out)

    fit = least_squares(residuals, [start[n] for n in names],
                        bounds=([0.1, 0.4, 0.01, 0.05, 0.],
                                [0.6, 2., 3., 5., 20.]))
    return dict(zip(names, fit.x)), np.sqrt(np.mean(fit.fun ** 2))


def miss(profile, k):
    model, dem = predicted(profile, k)
    return np.linalg.norm(model - dem) / np.linalg.norm(dem)


def joint_fit_lines(seeds):
    """the table of the chutes' K4 constants against the joint fit's"""
    chutes = {a: chute_profile(a) for a in (21, 22, 23, 24, 25)}
    drums = {}
    for case in CASES:
        for seed in seeds:
            directory = os.path.join(DATA, f"{case}_s{seed}")
            if os.path.isdir(directory) and "sigma_c_xx" in dm.read_csv(
                    dm.find(directory, "dem_grid.csv"))[0]:
                drums[(case, seed)] = drum_normal(case, seed)
    chutes_k4 = constants(CLOSURES["chutes' K4"])
    chutes_k4["beta"] = wall_ratio(CLOSURES["chutes' K4"])
    joint, rms = joint_fit([chutes[a] for a in JOINT_CHUTES],
                           [p for (c, _), p in drums.items()
                            if c in JOINT_DRUMS], chutes_k4)
    lines = ["", "## One K4 for the chutes and the drum", "",
             "mu_s, mu_2, I_0, A and beta fitted together (scipy "
             "least_squares, each profile's shear rate relative to its "
             "mean) to the 30 mm chutes at "
             + ", ".join(str(a) for a in JOINT_CHUTES)
             + " deg and to the normals of " + ", ".join(JOINT_DRUMS)
             + f" (every stored seed): rms {rms:.3f}. Beside it the chutes' "
             "own K4 (data/chute_nonlocal, the same chutes alone). Relative "
             "l2 miss of the shear rate: a chute over its dense slabs, a "
             "drum over its flowing layer; (fitted) marks the data of the "
             "fit.", "",
             "| constants | " + " | ".join(
                 ("mu_s", "mu_2", "I_0", "A", "beta")) + " |",
             "|---|---|---|---|---|---|"]
    for name, k in (("chutes' K4", chutes_k4), ("joint", joint)):
        lines.append(f"| {name} | " + " | ".join(
            f"{k[n]:.3f}" for n in ("mu_s", "mu_2", "I_0", "A", "beta"))
            + " |")
    lines += ["", "| profile | chutes' K4 | joint |", "|---|---|---|"]
    for a, profile in chutes.items():
        mark = " (fitted)" if a in JOINT_CHUTES else ""
        lines.append(f"| chute {a} deg{mark} | {miss(profile, chutes_k4):.3f}"
                     f" | {miss(profile, joint):.3f} |")
    for (case, seed), profile in drums.items():
        mark = " (fitted)" if case in JOINT_DRUMS else ""
        lines.append(f"| {case} s{seed}{mark} | "
                     f"{miss(profile, chutes_k4):.3f} | "
                     f"{miss(profile, joint):.3f} |")
    return lines


def compare(case, seed, laws):
    directory = os.path.join(DATA, f"{case}_s{seed}")
    s, f, u, p, tau, d, rho = normal_profile(directory).T
    mu = tau / np.maximum(p, 1e-12)
    gdot = -np.gradient(u, s)  # the downhill speed falls with depth
    layer = u > LAYER_CUT * np.nanmax(u)
    dense = f > 0.45
    ok = dense & np.isfinite(mu) & np.isfinite(d)
    I = gdot * d / np.sqrt(np.maximum(p, 1e-12) / rho)
    # the layer's dense part, weighted by p (the weight each depth carries
    # in the momentum balance that sets the slope)
    w = np.where(ok & layer, p, 0.)
    I_layer = np.sum(w * I) / np.sum(w)
    mu_layer = np.sum(w * mu) / np.sum(w)
    out = {"layer_depth": s[layer].max(), "I_layer": I_layer,
           "mu_layer": mu_layer,
           "mu_mid_layer": np.interp(0.5 * s[layer].max(), s, mu),
           "profile": (s, f, u, p, mu, gdot, d)}
    for name, k in laws.items():
        law_mu = k["mu_s"] + (k["mu_2"] - k["mu_s"]) * I / (k["I_0"] + I)
        out[name + " dangle"] = math.degrees(
            math.atan(np.sum(w * law_mu) / np.sum(w))
            - math.atan(mu_layer))
        sel = ok & layer
        pred_local = local_shear_rate(mu, p, d, rho, k)
        rel = lambda pred: np.linalg.norm(pred[sel] - gdot[sel]) / \
            np.linalg.norm(gdot[sel])
        out[name + " local"] = rel(pred_local)
        if "A" in k:
            # K4 on the dense part of the normal, from the first dense
            # sample down
            first = np.argmax(ok)
            rest = np.arange(first, len(s))
            rest = rest[ok[rest]]
            pred = np.full_like(s, np.nan)
            pred[rest] = k4_shear_rate(s[rest], mu[rest], p[rest], d[rest],
                                       rho[rest], k)
            out[name + " K4"] = rel(pred)
            out["k4_profile"] = pred
        out[name + " local_profile"] = pred_local
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--verbose", action="store_true",
                        help="print each profile")
    args = parser.parse_args()
    laws = {name: constants(path) for name, path in CLOSURES.items()}
    short = {"pooled local (loop)": "pooled", "chutes' local": "chutes",
             "chutes' K4": "chutes K4"}
    head = ["case", "seed", "layer_depth_mm", "I_layer", "angle_of_mu_layer"]
    head += [f"dangle {short[n]}" for n in laws]
    gdot_columns = []
    for name, k in laws.items():
        gdot_columns.append(name + " local")
        if "A" in k:
            gdot_columns.append(name + " K4")
    head += [f"gdot miss {short[c.rsplit(' ', 1)[0]]} "
             f"{c.rsplit(' ', 1)[1]}" for c in gdot_columns]
    head += ["continuum angle miss"]
    misses = continuum_angle_misses()
    rows = []
    for case in args.cases.split(","):
        for seed in args.seeds.split(","):
            if not os.path.isdir(os.path.join(DATA, f"{case}_s{seed}")):
                continue
            if "sigma_c_xx" not in dm.read_csv(dm.find(os.path.join(
                    DATA, f"{case}_s{seed}"), "dem_grid.csv"))[0]:
                print(case, seed, ": its grid has no stresses, left out")
                continue
            c = compare(case, seed, laws)
            rows.append([case, seed, f"{c['layer_depth'] * 1e3:.1f}",
                         f"{c['I_layer']:.3f}",
                         f"{math.degrees(math.atan(c['mu_layer'])):.2f}"]
                        + [f"{c[n + ' dangle']:+.2f}" for n in laws]
                        + [f"{c[k]:.3f}" for k in gdot_columns]
                        + [misses.get(case, "")])
            s, f, u, p, mu, gdot, d = c["profile"]
            local_k4 = c["chutes' K4 local_profile"]
            for i in range(0, len(s), 4) if args.verbose else ():
                print(f"  s {s[i]*1e3:5.1f} mm f {f[i]:.2f} u {u[i]:.3f} "
                      f"p {p[i]:6.1f} mu {mu[i]:.3f} gdot {gdot[i]:6.2f} "
                      f"local(K4 consts) {local_k4[i]:6.2f} "
                      f"K4 {c['k4_profile'][i]:6.2f}")
    doc = os.path.join(ROOT, "doc", "validation")
    with open(os.path.join(doc, "drum_layer_rheology.csv"), "w") as out:
        out.write(",".join(head) + "\n")
        for r in rows:
            out.write(",".join(r) + "\n")
    lines = ["# The drum's flowing layer as a rheology", "",
             "Written by `scripts/drum_layer_rheology.py` from each stored "
             "DEM drum's steady grid, along the normal through the middle. "
             "I_layer and the angle of mu_layer: the DEM's inertial number "
             "(R2, the local mixture's d and rho_p) and stress ratio "
             "|t.sigma.n|/(n.sigma.n), averaged over the dense flowing layer "
             "(downhill speed above 5 % of the top's) with weight p. dangle: "
             "atan of each law's mu at the DEM's own I, so averaged, minus "
             "the angle of the DEM's mu (degrees): the friction the law "
             "misses. The laws: the loop's pooled mu(I) (data/drum_loop_"
             "closures/equal), the chutes' local fit and the chutes' K4 fit "
             "(data/chute_nonlocal). gdot miss: the relative l2 difference "
             "over the layer of the shear rate each law predicts from the "
             "DEM's own mu, p and d (local: mu(I) inverted; K4: the nonlocal "
             "fluidity across the normal with the chutes' constants, g' = 0 "
             "at the surface and 30 mm down in the bed) from the DEM's. Last "
             "column: the continuum's angle miss in doc/validation/"
             "dem_vs_continuum.csv.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    lines += joint_fit_lines(args.seeds.split(","))
    open(os.path.join(doc, "drum_layer_rheology.md"), "w").write(
        "\n".join(lines) + "\n")
    print("\n".join(lines))


def continuum_angle_misses():
    """{case: the continuum's angle minus the DEM's} from the loop's
    report"""
    path = os.path.join(ROOT, "doc", "validation", "dem_vs_continuum.csv")
    out = {}
    for line in open(path):
        cells = line.strip().split(",")
        if len(cells) > 5 and cells[1] == "angle":
            out[cells[0]] = cells[5]
    return out


if __name__ == "__main__":
    main()
