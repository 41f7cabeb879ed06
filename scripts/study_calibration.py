#!/usr/bin/env python3
"""VALIDATION.md C2, the slow study: DEM chutes -> `grainflow
calibrate` -> `grainflow run` on the same chute, side by side with the DEM:
the velocity profile across the depth and the segregation time scale.
Writes doc/calibration_c2.md.

  scripts/study_calibration.py                 # DEM sweep (~40 min), then the rest
  scripts/study_calibration.py --skip-dem      # reuse output/calibration
"""
import argparse
import glob
import math
import os
import subprocess
import sys

import numpy as np
from scipy.optimize import curve_fit

from grainflow_bench import EXE, ROOT, block

PHI_BULK = 0.45  # the dense bed, as `grainflow calibrate` selects it


def table(path):
    """A grainflow CSV (comment lines, a header line) as name -> array."""
    lines = [l for l in open(path) if not l.startswith("#")]
    names = lines[0].strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def bed_height(profile):
    """Where f falls to half its bulk value, between slab centres."""
    z, f = profile["z"], profile["f"]
    bulk = np.median(f[f >= PHI_BULK])
    k = np.where(f >= 0.5 * bulk)[0][-1]
    return z[k] + (z[k + 1] - z[k]) * (f[k] - 0.5 * bulk) / (f[k] - f[k + 1])


def fitted(path):
    """'S_f - S_o exp(-t/tau_c) = ...' of a segregation_fit.csv, or of the
    header of a dem_segregation.csv: (S_f, tau_c)."""
    text = open(path).read()
    if "tau_c = " in text:
        S_f = float(text.split("S_f = ")[1].split(",")[0])
        return S_f, float(text.split("tau_c = ")[1].split(" ")[0])
    row = [l for l in text.splitlines() if l.startswith("S_f")][0].split(",")
    return float(row[1]), float(row[3])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", default=os.path.join(ROOT, "output",
                                                         "calibration"))
    parser.add_argument("--angles", default="21,22,23,24,25")
    parser.add_argument("--angle", default="23",
                        help="the chute run by grainflow run")
    parser.add_argument("--end-time", default="12")
    parser.add_argument("--averaging-start", default="8")
    parser.add_argument("--early-start", default="0",
                        help="windows for c_D from this time [s]")
    parser.add_argument("--early-end", default="2",
                        help="windows for c_D to this time [s]")
    parser.add_argument("--skip-dem", action="store_true")
    args = parser.parse_args()
    output = os.path.abspath(args.output)
    # c_D from the windows up to a sixth of the run (the flow developed, the
    # gradients of phi still small),
    # d from the steady part
    settings = {"Early-time start": args.early_start,
                "Early-time end": args.early_end,
                "Late-time start": args.averaging_start}

    if not args.skip_dem:
        subprocess.run([sys.executable,
                        os.path.join(ROOT, "scripts", "calibrate_from_dem.py"),
                        "--angles", args.angles, "--end-time", args.end_time,
                        "--averaging-start", args.averaging_start,
                        "--output", output]
                       + sum((["--calibration", f"{k}={v}"]
                              for k, v in settings.items()), []),
                       check=True)
    else:
        text = open(os.path.join(output, "calibrate.prm")).read()
        for k, v in settings.items():
            text += block("Calibration/" + k, v)
        path = os.path.join(output, "calibrate_study.prm")
        open(path, "w").write(text)
        subprocess.run([EXE, "calibrate", path], check=True)
    closures = os.path.join(output, "closures.prm")
    dem_dir = os.path.join(output, f"chute_{args.angle}deg")
    dem = table(os.path.join(dem_dir, "dem_profiles.csv"))
    H = bed_height(dem)

    # the continuum chute: the DEM mixture and bed, the calibrated closures,
    # S3 with the local kinetic stress K1 (the geometric K2 grows upward
    # from the base, the chute's fluctuations do not)
    text = open(os.path.join(ROOT, "prm", "size_segregation_chute.prm")).read()
    text += f"include {closures}\n"
    run_dir = os.path.join(output, f"continuum_{args.angle}deg")
    for entry, value in [
            ("Scene/Inclined chute/Inclination angle", args.angle),
            ("Scene/Inclined chute/Depth", f"{H:.6g}"),
            ("Segregation/Closure", "kinetic stress partition"),
            ("Segregation/Kinetic stress/Model", "local"),
            ("Time stepping/End time", args.end_time),
            ("Output/Directory", run_dir),
            ("Output/VTU", "false")]:
        text += block(entry, value)
    prm = os.path.join(output, f"continuum_{args.angle}deg.prm")
    open(prm, "w").write(text)
    log = subprocess.run([EXE, "run", prm], capture_output=True, text=True)
    print(log.stdout[-3000:], log.stderr)
    if log.returncode:
        sys.exit("grainflow run failed")

    last = sorted(glob.glob(os.path.join(run_dir, "profile-depth-*.csv")))[-1]
    continuum = table(last)
    bulk = dem["f"] >= PHI_BULK
    z = dem["z"][bulk]
    u_dem = dem["u_x"][bulk]
    u_cont = np.interp(z, continuum["distance"], continuum["u0"])
    slip = u_dem[0] - (u_dem[1] - u_dem[0]) / (z[1] - z[0]) * z[0]
    rel = np.linalg.norm(u_cont - u_dem) / np.linalg.norm(u_dem)
    rel_slip = np.linalg.norm(u_cont + slip - u_dem) / np.linalg.norm(u_dem)
    # the bulk the closures were fitted on: the shear rate, and the
    # velocity relative to the bottom of that bulk
    gdot_dem = np.gradient(dem["u_x"], dem["z"])[bulk]
    gdot_cont = np.interp(z, continuum["distance"], continuum["shear_rate"])
    largest = max(float(s) for s in
                  [l.split("=")[1] for l in open(os.path.join(dem_dir,
                                                              "dem_parameters.prm"))
                   if "set Diameters" in l][0].split(","))
    core = (z - z[0] >= 2 * largest) & (z[-1] - z >= 2 * largest)
    rel_gdot = (np.linalg.norm(gdot_cont[core] - gdot_dem[core])
                / np.linalg.norm(gdot_dem[core]))
    base = np.where(core)[0][0]
    du_dem = u_dem[core] - u_dem[base]
    du_cont = u_cont[core] - u_cont[base]
    rel_core = np.linalg.norm(du_cont - du_dem) / np.linalg.norm(du_dem)
    S_dem, tau_dem = fitted(os.path.join(dem_dir, "dem_segregation.csv"))
    # the DEM's S carries the sampling noise of a finite mixture (a random
    # one has S about S_0 of the first windows after the landing); removed
    # in quadrature, S_signal = sqrt(S^2 - S_0^2), then fitted alike
    series = table(os.path.join(dem_dir, "dem_segregation.csv"))
    t_dem, S_raw = series["t"], series["S"]
    landed = (t_dem > 0.1) & (t_dem < 0.4)
    S_0 = S_raw[landed].mean()
    S_signal = np.sqrt(np.maximum(S_raw ** 2 - S_0 ** 2, 0.))
    (S_sig_f, _, tau_sig), _ = curve_fit(
        lambda t, a, b, tau: a - b * np.exp(-t / tau), t_dem, S_signal,
        p0=(S_signal[-1], S_signal[-1], tau_dem))
    S_cont, tau_cont = fitted(os.path.join(run_dir, "segregation_fit.csv"))

    # the S3 flux law with the fitted constants, evaluated on the DEM's own
    # windows of the early times, against the flux the DEM measures
    constants = {l.split()[1]: float(l.split("=")[1])
                 for l in open(closures) if l.strip().startswith("set ")
                 and l.split()[1] in ("b_k", "b_c", "c_D", "d")}
    densities = [float(v) for v in
                 [l.split("=")[1] for l in open(os.path.join(
                     dem_dir, "dem_parameters.prm"))
                  if "set Densities" in l][0].split(",")]
    g_z = -9.81 * math.cos(math.radians(float(args.angle)))
    windows = table(os.path.join(dem_dir, "dem_windows.csv"))
    early = ((windows["t"] >= float(args.early_start))
             & (windows["t"] <= float(args.early_end)))
    flux_rows = {}
    for t in np.unique(windows["t"][early]):
        w = {k: v[windows["t"] == t] for k, v in windows.items()}
        phi = w["phi_0"]
        rho = w["f"] * (phi * densities[0] + (1 - phi) * densities[1])
        X = ((constants["b_c"] - constants["b_k"]) * phi * (1 - phi)
             * np.gradient(w["sigma_k_zz"], w["z"]) / np.maximum(rho, 1e-9)
             - constants["b_c"] * phi * (1 - phi) * g_z)
        law = (X - constants["d"] * np.gradient(phi, w["z"])) / constants["c_D"]
        for k, zk in enumerate(w["z"]):
            row = flux_rows.setdefault(k, [zk, 0., 0., 0., 0])
            row[1] += w["f"][k]
            row[2] += w["flux_z_0"][k]
            row[3] += law[k]
            row[4] += 1

    lines = ["# C2: DEM chute -> closures -> grainflow chute",
             "",
             "Generated by `scripts/study_calibration.py` (VALIDATION.md C2).",
             "DEM: `prm/dem_periodic_chute.prm` at "
             f"{args.angles} deg, {args.end_time} s, averaged from "
             f"{args.averaging_start} s; closures `grainflow calibrate`; "
             f"continuum: `prm/size_segregation_chute.prm` at {args.angle} "
             f"deg with the DEM bed height H = {H * 1e3:.2f} mm, the "
             "closures included, S3 with K1.",
             "",
             "## Closures",
             "",
             "```",
             open(closures).read().rstrip(),
             "```",
             "",
             f"## Velocity across the depth at {args.angle} deg",
             "",
             "| z [mm] | DEM u [m/s] | grainflow u [m/s] | difference "
             "| DEM shear rate [1/s] | grainflow shear rate [1/s] "
             "| difference | fitted bulk |",
             "|---|---|---|---|---|---|---|---|"]
    for zi, a, b, ga, gb, c in zip(z, u_dem, u_cont, gdot_dem, gdot_cont,
                                   core):
        lines.append(f"| {zi * 1e3:.2f} | {a:.4f} | {b:.4f} | "
                     f"{(b - a) / a * 100:+.1f} % | {ga:.2f} | {gb:.2f} | "
                     f"{(gb - ga) / ga * 100:+.1f} % | {'yes' if c else ''} |")
    lines += ["",
              f"Relative L2 difference over the dense slabs: {rel * 100:.1f} %"
              f" (C2 asks for 10 %); with the DEM's slip at the rough base "
              f"({slip:.3f} m/s, extrapolated) added to the no-slip "
              f"continuum: {rel_slip * 100:.1f} %. In the bulk the "
              f"closures were fitted on (more than two large diameters "
              f"from the base and the top): shear rate {rel_gdot * 100:.1f} "
              f"%, velocity relative to the bottom of that bulk "
              f"{rel_core * 100:.1f} %.",
              "",
              "## Segregation time scale",
              "",
              "| | S_f | tau_c [s] |",
              "|---|---|---|",
              f"| DEM (dem_segregation.csv) | {S_dem:.3f} | {tau_dem:.2f} |",
              f"| DEM, noise level S_0 = {S_0:.3f} removed | {S_sig_f:.3f} | "
              f"{tau_sig:.2f} |",
              f"| grainflow (segregation_fit.csv) | {S_cont:.3f} | "
              f"{tau_cont:.2f} |",
              "",
              f"tau_c differs by {(tau_cont - tau_dem) / tau_dem * 100:+.0f} %"
              f" from the DEM's, {(tau_cont - tau_sig) / tau_sig * 100:+.0f} %"
              " from its noise-free part (C2 asks for 30 %)."]
    lines += ["",
              f"## Segregation flux of the large grains, windows of "
              f"{args.early_start}-{args.early_end} s",
              "",
              "The DEM's measured phi_L (u_L - u)_z against the S3 law with the "
              "fitted constants evaluated on the DEM's own profiles (its "
              "phi, f and sigma_k): where they part, the law, not the "
              "continuum solver, misses the DEM.",
              "",
              "| z [mm] | f | DEM flux [m/s] | S3 on the DEM profiles [m/s] |",
              "|---|---|---|---|"]
    for k in sorted(flux_rows):
        zk, f, F, law, n = flux_rows[k]
        if f / n >= PHI_BULK:
            lines.append(f"| {zk * 1e3:.2f} | {f / n:.3f} | {F / n:.2e} | "
                         f"{law / n:.2e} |")
    out = os.path.join(ROOT, "doc", "calibration_c2.md")
    open(out, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
