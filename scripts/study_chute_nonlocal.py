#!/usr/bin/env python3
"""C2 closed by the mechanism (VALIDATION.md C2, PHYSICS.md K4): the chute's
basal layer against the local and the nonlocal rheology.

Both sets of closures are calibrated by `grainflow calibrate` on the stored
30 mm chutes at 21, 22, 23 and 25 deg (data/chute_loop), leaving 24 deg out;
the continuum then runs at 24 deg on the 30 mm bed and on the 15 mm and 45
mm beds (data/chute_depth), whose depths no calibration saw, and is held to
the DEM of each.

  scripts/study_chute_nonlocal.py calibrate
  scripts/study_chute_nonlocal.py continuum [--cases 15mm,30mm,45mm]
      [--drag "seed 003"]
  scripts/study_chute_nonlocal.py report
  scripts/study_chute_nonlocal.py continuum --tag NAME --set ENTRY=VALUE
      (a run that changes one entry; the report lists it beside the base)

Closures and continuum results go to data/chute_nonlocal/; the report to
doc/validation/chute_nonlocal.{md,csv}.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from grainflow_bench import EXE, ROOT, block
from study_calibration import PHI_BULK, bed_height, fitted, table
from study_drum_loop import unpacked

OUT = os.path.join(ROOT, "data", "chute_nonlocal")
RHO_P = 2500.  # the chutes' grains (data/chute_loop/*/dem_parameters.prm)
GRAVITY = 9.81
CALIBRATION_ANGLES = (21, 22, 23, 25)
ANGLE = 24
CASES = {"15mm": os.path.join(ROOT, "data", "chute_depth",
                              "chute_24deg_15mm_s1"),
         "30mm": os.path.join(ROOT, "data", "chute_loop", "chute_24deg_s1"),
         "45mm": os.path.join(ROOT, "data", "chute_depth",
                              "chute_24deg_45mm_s1")}
MODELS = ("local", "nonlocal")
# the c_D estimators `grainflow calibrate` reports (the default first)
ESTIMATORS = ("errors in variables", "seed 003", "inverse regression")
# C2's targets
TARGETS = {"velocity": 0.10, "tau_c": 0.30}


def calibrate(exe):
    work = tempfile.mkdtemp(prefix="chute-nonlocal-")
    runs = [unpacked(os.path.join(ROOT, "data", "chute_loop",
                                  f"chute_{a}deg_s1"),
                     os.path.join(work, f"chute_{a}deg"))
            for a in CALIBRATION_ANGLES]
    os.makedirs(OUT, exist_ok=True)
    for model in MODELS:
        closures = os.path.join(OUT, f"closures_{model}.prm")
        text = block("Calibration/DEM runs", ", ".join(runs))
        text += block("Calibration/Rheology model", model)
        text += block("Calibration/Output file", closures)
        prm = os.path.join(work, f"calibrate_{model}.prm")
        open(prm, "w").write(text)
        log = subprocess.run([exe, "calibrate", prm], capture_output=True,
                             text=True)
        open(os.path.join(OUT, f"calibrate_{model}.log"), "w").write(
            (log.stdout + log.stderr).replace(work, "UNPACKED"))
        print(log.stdout + log.stderr)
        if log.returncode:
            sys.exit("calibrate failed")
        # the closures name the unpacked runs: name the stored ones
        text = open(closures).read().replace(
            work + "/chute_", "data/chute_loop/chute_").replace(
            "deg (", "deg_s1 (")
        open(closures, "w").write(text)
    shutil.rmtree(work)


def drag_estimates():
    """c_D by each estimator, from the note of the nonlocal closures file:
    {name: value}"""
    line = [l for l in open(os.path.join(OUT, "closures_nonlocal.prm"))
            if "c_D by estimator" in l][0]
    values = {}
    for name in ESTIMATORS:
        values[name] = float(line.split(name + " ")[1].split()[0])
    return values


def continuum(exe, cases, drag=None, sets=(), tag=None):
    """each bed with each rheology's closures; with `drag` (an estimator's
    name), the nonlocal closures with that estimator's c_D; `sets`
    (ENTRY=VALUE) change single entries for a run that isolates one term,
    stored under the label's suffix `tag`"""
    models = MODELS if drag is None else ("nonlocal",)
    for case in cases:
        dem = table(os.path.join(CASES[case], "dem_profiles.csv"))
        H = bed_height(dem)
        for model in models:
            label = f"{case}_{model}" if drag is None else \
                f"{case}_{model}_drag_{drag.replace(' ', '_')}"
            if tag:
                label += "_" + tag
            target = os.path.join(OUT, "continuum", label)
            work = tempfile.mkdtemp(prefix="chute-nonlocal-run-")
            text = open(os.path.join(ROOT, "prm",
                                     "size_segregation_chute.prm")).read()
            text += "include " + os.path.join(OUT, f"closures_{model}.prm") \
                + "\n"
            for entry, value in [
                    ("Scene/Inclined chute/Inclination angle", ANGLE),
                    ("Scene/Inclined chute/Depth", f"{H:.6g}"),
                    ("Segregation/Closure", "kinetic stress partition"),
                    ("Segregation/Kinetic stress/Model", "local"),
                    ("Time stepping/End time", "12"),
                    ("Output/Directory", work),
                    ("Output/VTU", "false")]:
                text += block(entry, value)
            if drag is not None:
                text += block("Segregation/Kinetic stress partition/c_D",
                              f"{drag_estimates()[drag]:.6g}")
            for entry, value in (s.split("=", 1) for s in sets):
                text += block(entry.strip(), value.strip())
            prm = os.path.join(work, "chute.prm")
            open(prm, "w").write(text)
            log = subprocess.run([exe, "run", prm], capture_output=True,
                                 text=True)
            if log.returncode:
                print(log.stdout[-3000:], log.stderr)
                sys.exit(f"{case} {model}: grainflow run failed")
            os.makedirs(target, exist_ok=True)
            last = sorted(glob.glob(os.path.join(work,
                                                 "profile-depth-*.csv")))[-1]
            shutil.copy(last, os.path.join(target, "profile_depth.csv"))
            shutil.copy(os.path.join(work, "segregation_fit.csv"), target)
            open(os.path.join(target, "chute.prm"), "w").write(
                text.replace(work, "OUTPUT"))
            open(os.path.join(target, "log.txt"), "w").write(
                log.stdout.replace(work, "OUTPUT"))
            if sets:
                open(os.path.join(target, "changes.txt"), "w").write(
                    "\n".join(sets) + "\n")
            shutil.rmtree(work)
            print(label, "->", target)


def compare(case, model, label=None):
    """velocity and shear rate over the dense slabs, S_f and tau_c"""
    dem = table(os.path.join(CASES[case], "dem_profiles.csv"))
    run = os.path.join(OUT, "continuum", label or f"{case}_{model}")
    cont = table(os.path.join(run, "profile_depth.csv"))
    dense = dem["f"] >= PHI_BULK
    z = dem["z"][dense]
    u_dem = dem["u_x"][dense]
    u_cont = np.interp(z, cont["distance"], cont["u0"])
    gdot_dem = np.gradient(dem["u_x"], dem["z"])[dense]
    gdot_cont = np.interp(z, cont["distance"], cont["shear_rate"])
    S_dem, tau_dem = fitted(os.path.join(CASES[case], "dem_segregation.csv"))
    S_cont, tau_cont = fitted(os.path.join(run, "segregation_fit.csv"))
    rel = lambda a, b: np.linalg.norm(a - b) / np.linalg.norm(b)
    return {"velocity": (None, rel(u_cont, u_dem)),
            "shear_rate": (None, rel(gdot_cont, gdot_dem)),
            "surface_velocity": (u_dem[-1], u_cont[-1] / u_dem[-1] - 1.),
            "base_shear_rate": (gdot_dem[0], gdot_cont[0] / gdot_dem[0] - 1.),
            "S_f": (S_dem, S_cont / S_dem - 1.),
            "tau_c": (tau_dem, tau_cont / tau_dem - 1.)}


def loop_rows():
    """the nonlocal chutes as rows of doc/validation/dem_vs_continuum.csv:
    (case, quantity, dem, dem_spread, continuum, relative_difference,
    target, met); one DEM seed per bed, so no spread"""
    rows = []
    for case in CASES:
        if not os.path.isdir(os.path.join(OUT, "continuum",
                                          f"{case}_nonlocal")):
            continue
        for quantity, (dem, difference) in compare(case,
                                                   "nonlocal").items():
            target = TARGETS.get(quantity)
            rows.append((f"chute_24deg_{case}", quantity + (
                "_l2" if dem is None else ""),
                "" if dem is None else f"{dem:.4g}", "nan",
                "" if dem is None else f"{dem * (1. + difference):.4g}",
                f"{difference:+.3g}",
                "" if target is None else f"±{target:.0%}",
                "" if target is None else
                ("yes" if abs(difference) <= target else "no")))
    return rows


def closure_constant(model, name):
    """`set NAME = value` in the stored closures of `model` (the names used
    here occur once in the file)"""
    for line in open(os.path.join(OUT, f"closures_{model}.prm")):
        entry, _, value = line.strip().partition("=")
        if entry.split()[:1] == ["set"] and entry[3:].strip() == name:
            return float(value)
    raise KeyError(name)


def s3_steady_profile(z, sigma_k, f, phi_mean, b_c, b_k, d):
    """The zero-flux state of S3 across the chute (PHYSICS.md S3, equal
    densities): phi_L phi_S [(b_c - b_k) dsigma_k/dz / (f rho_p)
    + b_c g cos(theta)] = d dphi_L/dz, i.e. the logit of phi_L grows by
    the drive over d. c_D drops out. The constant of integration holds the
    f-weighted mean of phi_L at the DEM's."""
    drive = (b_c - b_k) * np.gradient(sigma_k, z) / (f * RHO_P) \
        + b_c * GRAVITY * np.cos(np.radians(ANGLE))
    logit = np.concatenate([[0.], np.cumsum(
        0.5 * (drive[1:] + drive[:-1]) * np.diff(z))]) / d
    mean = lambda l0: np.sum(f / (1. + np.exp(-(l0 + logit)))) / np.sum(f) \
        - phi_mean
    return 1. / (1. + np.exp(-(brentq(mean, -50., 50.) + logit)))


def k1_kinetic_stress(profile, f):
    """K1 (PHYSICS.md): sigma_k = f rho_p <v'v'> = f p a_k I^n_k on a
    continuum depth profile, with the stored closures' a_k, n_k"""
    return f * profile["p"] * closure_constant("nonlocal", "a_k") \
        * profile["inertial_number"] ** closure_constant("nonlocal", "n_k")


def steady_rows():
    """S3's steady profile fed the DEM's own sigma_k, f and mean phi_L,
    against the DEM's profile (steady where tau_c is well below the
    averaging start), and fed each continuum's K1 sigma_k: the closure held
    apart from the flow. Contrast: phi_L of the top dense slab minus the
    bottom's."""
    b_c = closure_constant("nonlocal", "b_c")
    b_k = closure_constant("nonlocal", "b_k")
    d = closure_constant("nonlocal", "d")
    mixture_f = closure_constant("nonlocal", "Solids fraction")
    rows = []
    for case in CASES:
        dem = table(os.path.join(CASES[case], "dem_profiles.csv"))
        dense = dem["f"] >= PHI_BULK
        z, f, phi = dem["z"][dense], dem["f"][dense], dem["phi_0"][dense]
        phi_mean = np.sum(phi * f) / np.sum(f)
        contrast = lambda p: p[-1] - p[0]
        sigma_k_misses = {}
        profiles = {"DEM": phi,
                    "S3, DEM sigma_k": s3_steady_profile(
                        z, dem["sigma_k_zz"][dense], f, phi_mean, b_c, b_k,
                        d)}
        for model in MODELS:
            run = os.path.join(OUT, "continuum", f"{case}_{model}",
                               "profile_depth.csv")
            if os.path.exists(run):
                cont = table(run)
                sigma_k = np.interp(z, cont["distance"],
                                    k1_kinetic_stress(cont, mixture_f))
                profiles[f"S3, {model} K1 sigma_k"] = s3_steady_profile(
                    z, sigma_k, np.full_like(z, mixture_f), phi_mean, b_c,
                    b_k, d)
                sigma_k_misses[model] = np.linalg.norm(
                    sigma_k - dem["sigma_k_zz"][dense]) / np.linalg.norm(
                    dem["sigma_k_zz"][dense])
        # the d with which S3 on the DEM's sigma_k comes closest to the
        # DEM's profile
        misfit = lambda log_d: np.sum((s3_steady_profile(
            z, dem["sigma_k_zz"][dense], f, phi_mean, b_c, b_k,
            np.exp(log_d)) - phi) ** 2)
        best = minimize_scalar(misfit, bounds=(np.log(d) - 5., np.log(d) + 3.),
                               method="bounded")
        rows.append((case, {k: contrast(v) for k, v in profiles.items()},
                     np.exp(best.x), np.sqrt(best.fun / len(z)),
                     sigma_k_misses))
    return rows, d


def report():
    rows = []
    for case in CASES:
        for model in MODELS:
            if not os.path.isdir(os.path.join(OUT, "continuum",
                                              f"{case}_{model}")):
                continue
            for quantity, (dem, difference) in compare(case, model).items():
                target = TARGETS.get(quantity)
                met = "" if target is None else \
                    ("yes" if abs(difference) <= target else "no")
                rows.append([case, model, quantity,
                             "" if dem is None else f"{dem:.4g}",
                             f"{difference:.3f}" if dem is None
                             else f"{difference:+.3f}",
                             "" if target is None else f"±{target:.0%}", met])
    header = ["bed", "rheology", "quantity", "dem", "relative_difference",
              "target", "met"]
    doc = os.path.join(ROOT, "doc", "validation")
    with open(os.path.join(doc, "chute_nonlocal.csv"), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(r) + "\n")
    lines = ["# C2 with the nonlocal fluidity: the chute at 24 deg on three "
             "depths", "",
             "Written by `scripts/study_chute_nonlocal.py report`. Both "
             "rheologies' closures come from `grainflow calibrate` on the "
             "30 mm chutes at 21, 22, 23 and 25 deg (data/chute_nonlocal/"
             "closures_*.prm); 24 deg and the 15 and 45 mm depths are "
             "predictions. Velocity and shear rate: relative l2 difference "
             "over the DEM's dense slabs (f >= 0.45); the others: relative "
             "difference from the DEM's value (column dem).", "",
             "| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    drag_rows = []
    for case in CASES:
        for name in ESTIMATORS:
            label = f"{case}_nonlocal_drag_{name.replace(' ', '_')}"
            if not os.path.isdir(os.path.join(OUT, "continuum", label)):
                continue
            c = compare(case, "nonlocal", label)
            drag_rows.append(f"| {case} | {name} | "
                             f"{drag_estimates()[name]:.4g} | "
                             f"{c['S_f'][1]:+.3f} | {c['tau_c'][1]:+.3f} |")
    if drag_rows:
        lines += ["", "## tau_c and S_f by the c_D estimator", "",
                  "The nonlocal closures with c_D from each estimator "
                  "`grainflow calibrate` reports on the same chutes "
                  "(`continuum --drag NAME`); relative differences from the "
                  "DEM.", "",
                  "| bed | estimator | c_D [1/s] | S_f | tau_c |",
                  "|---|---|---|---|---|"] + drag_rows
    steady, d = steady_rows()
    names = list(steady[0][1])
    lines += ["", "## S3 held apart from the flow: its steady state", "",
              "`steady_rows()`: the zero-flux profile of S3 with the "
              "calibrated b_c, b_k and d (c_D drops out), fed the DEM's own "
              "sigma_k, f and mean phi_L, and fed each continuum's K1 "
              "sigma_k (relative l2 miss of that sigma_k from the DEM's "
              "over the dense slabs in the last columns). The contrast is phi_L of the top dense slab minus "
              "the bottom's. The DEM's profile is steady only where tau_c is "
              "well below its averaging start (8 s): the 15 mm bed. The last "
              "columns: the d with which S3 on the DEM's sigma_k comes "
              "closest to the DEM's profile, and the rms of phi_L there. "
              f"Calibrated d = {d:.3g} m^2/s^2.", "",
              "| bed | " + " | ".join(f"contrast, {n}" for n in names)
              + " | d closest to the DEM | rms | "
              + " | ".join(f"sigma_k miss, {m}" for m in MODELS) + " |",
              "|---|" + "---|" * (len(names) + 2 + len(MODELS))]
    lines += [f"| {case} | " + " | ".join(f"{c[n]:.3f}" for n in names)
              + f" | {best:.3g} | {rms:.3f} | "
              + " | ".join(f"{misses[m]:.2f}" for m in MODELS) + " |"
              for case, c, best, rms, misses in steady]
    isolated = []
    for case in CASES:
        for model in MODELS:
            for run in sorted(glob.glob(os.path.join(
                    OUT, "continuum", f"{case}_{model}_*", "changes.txt"))):
                label = os.path.basename(os.path.dirname(run))
                c = compare(case, model, label)
                changes = "; ".join(open(run).read().split("\n")).strip("; ")
                isolated.append(
                    f"| {case} | {model} | {changes} | "
                    f"{c['velocity'][1]:.3f} | {c['S_f'][1]:+.3f} | "
                    f"{c['tau_c'][1]:+.3f} |")
    if isolated:
        lines += ["", "## Runs that change one thing", "",
                  "`continuum --tag NAME --set ENTRY=VALUE`: the closures of "
                  "the rheology with the entries named changed; relative "
                  "differences from the DEM.", "",
                  "| bed | rheology | changed | velocity | S_f | tau_c |",
                  "|---|---|---|---|---|---|"] + isolated
    open(os.path.join(doc, "chute_nonlocal.md"), "w").write(
        "\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("stage", choices=["calibrate", "continuum", "report"])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--drag", choices=ESTIMATORS,
                        help="continuum: the nonlocal closures with this "
                        "estimator's c_D")
    parser.add_argument("--set", action="append", default=[],
                        metavar="ENTRY=VALUE",
                        help="continuum: change one entry (a run that "
                        "isolates a term); needs --tag")
    parser.add_argument("--tag", help="continuum: the label suffix of the "
                        "runs made with --set")
    parser.add_argument("--exe", default=EXE)
    args = parser.parse_args()
    if args.stage == "calibrate":
        calibrate(args.exe)
    elif args.stage == "continuum":
        if args.set and not args.tag:
            sys.exit("--set needs --tag: the runs are stored under it")
        continuum(args.exe, args.cases.split(","), args.drag, args.set,
                  args.tag)
    else:
        report()


if __name__ == "__main__":
    main()
