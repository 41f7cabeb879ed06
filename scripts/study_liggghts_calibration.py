#!/usr/bin/env python3
"""Calibration from another DEM code (doc/dem.md, "Other DEM codes'
dumps"): the small periodic chute run by LIGGGHTS and by grainflow's own DEM
from the same inserted grains, with the same contact law, parameters and
step, at several angles; `grainflow calibrate` on each code's runs; the two
calibrations side by side.

  scripts/study_liggghts_calibration.py run [--angles 22,23,24,25]
  scripts/study_liggghts_calibration.py calibrate
  scripts/study_liggghts_calibration.py report

`run` makes each angle with scripts/liggghts_chute.py (dumps every 1 ms
from t = 0, in a scratch directory: about 95 MB per simulated second), has
grainflow sample LIGGGHTS's dumps (DEM/Dumps), and stores both codes' runs
in data/liggghts_chutes/{grainflow,liggghts}_ANGLEdeg (the files calibrate
reads). `calibrate` writes data/liggghts_chutes/closures_CODE.prm and its
log; `report` doc/validation/liggghts_calibration.{md,csv}.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import EXE, ROOT, block  # noqa: E402
from study_calibration import fitted, table  # noqa: E402
from study_drum_loop import copy_kept, unpacked  # noqa: E402

OUT = os.path.join(ROOT, "data", "liggghts_chutes")
CODES = ("grainflow", "liggghts")
END_TIME = 6.0  # s: the chute develops by about 3 s at these angles
AVERAGING_START = 3.0
KEEP = [("dem_parameters.prm", False), ("dem_profiles.csv", False),
        ("dem_segregation.csv", False), ("dem_msd.csv", False),
        ("dem_series.csv", True), ("dem_windows.csv", True)]
# the constants compared: (closures entry, label)
CONSTANTS = [("mu_s", "mu_s"), ("mu_2", "mu_2"), ("I_0", "I_0"),
             ("a_k", "K1 a_k"), ("n_k", "K1 n_k"), ("xi_v", "K2 xi_v"),
             ("b_k", "b_k"), ("b_c", "b_c"), ("c_D", "c_D [1/s]"),
             ("d", "d [m^2/s^2]"),
             ("Diffusivity", "D from the MSD [m^2/s]"),
             ("Coefficient", "C_gdot (shear-rate diffusion)")]


def run(angles, exe):
    os.makedirs(OUT, exist_ok=True)
    for angle in angles:
        work = tempfile.mkdtemp(prefix=f"liggghts-{angle}-")
        subprocess.run([sys.executable,
                        os.path.join(ROOT, "scripts", "liggghts_chute.py"),
                        "--output", work, "--angle", angle,
                        "--end-time", str(END_TIME),
                        "--averaging-start", str(AVERAGING_START),
                        "--exe", exe], check=True)
        log = open(os.path.join(work, "grainflow.log")).read()
        dt = log.split("time step ")[1].split(" ")[0]
        replay = open(os.path.join(work, "chute.prm")).read()
        for entry, value in (
                ("DEM/Dumps/Grains", os.path.join(work, "dump.grains")),
                ("DEM/Dumps/Contacts", os.path.join(work, "dump.contacts")),
                ("DEM/Dumps/Time step", dt),
                ("DEM/Output/Directory", os.path.join(work, "liggghts"))):
            replay += block(entry, value)
        open(os.path.join(work, "replay.prm"), "w").write(replay)
        subprocess.run([exe, "dem", os.path.join(work, "replay.prm")],
                       check=True, capture_output=True)
        for code in CODES:
            target = os.path.join(OUT, f"{code}_{angle}deg")
            shutil.rmtree(target, ignore_errors=True)
            os.makedirs(target)
            copy_kept(os.path.join(work, code), target, KEEP)
        shutil.copy(os.path.join(work, "in.chute"),
                    os.path.join(OUT, f"in.chute_{angle}deg"))
        shutil.rmtree(work)
        print(angle, "deg stored")


def stored_angles():
    return sorted({name.split("_")[1][:-3] for name in os.listdir(OUT)
                   if name.startswith("grainflow_") and name.endswith("deg")},
                  key=float)


def calibrate(exe, angles):
    """both codes' closures from the stored runs at `angles` (all stored
    ones if None)"""
    work = tempfile.mkdtemp(prefix="liggghts-calibrate-")
    open(os.path.join(OUT, "calibration_angles.txt"), "w").write(
        ",".join(angles or stored_angles()) + "\n")
    for code in CODES:
        runs = [unpacked(os.path.join(OUT, f"{code}_{a}deg"),
                         os.path.join(work, f"{code}_{a}deg"))
                for a in angles or stored_angles()]
        closures = os.path.join(OUT, f"closures_{code}.prm")
        text = block("Calibration/DEM runs", ", ".join(runs))
        text += block("Calibration/Output file", closures)
        prm = os.path.join(work, f"calibrate_{code}.prm")
        open(prm, "w").write(text)
        log = subprocess.run([exe, "calibrate", prm], capture_output=True,
                             text=True)
        open(os.path.join(OUT, f"calibrate_{code}.log"), "w").write(
            (log.stdout + log.stderr).replace(work, "UNPACKED"))
        if log.returncode:
            sys.exit(f"calibrate on the {code} runs failed:\n" + log.stdout
                     + log.stderr)
        text = open(closures).read().replace(work + "/", "data/liggghts_"
                                             "chutes/")
        open(closures, "w").write(text)
    shutil.rmtree(work)


def fitted_values(path):
    """{entry: (value, standard error or None)} of a closures file: each
    value is preceded by a comment `# ...: +- ERROR, ...`"""
    out, error = {}, None
    for line in open(path):
        line = line.strip()
        if line.startswith("#") and ": +- " in line:
            error = float(line.split(": +- ")[1].split(",")[0])
        elif line.startswith("set "):
            entry, _, value = line[4:].partition("=")
            try:
                out[entry.strip()] = (float(value), error)
            except ValueError:
                pass
            error = None
    return out


def undetermined(path):
    """the closures file's 'not determined' notes"""
    return [line.split("not determined:", 1)[1].strip()
            for line in open(path) if "not determined:" in line]


def flow_rows():
    """per angle: the two codes' steady profiles over the dense slabs
    (f >= 0.45 in both): relative l2 difference of u_x, sigma_zz and
    sigma_xz (LIGGGHTS from grainflow's), and each code's surface speed,
    S_f and tau_c"""
    rows = []
    for angle in stored_angles():
        p = {code: table(os.path.join(OUT, f"{code}_{angle}deg",
                                      "dem_profiles.csv")) for code in CODES}
        dense = (p["grainflow"]["f"] >= 0.45) & (p["liggghts"]["f"] >= 0.45)
        rel = lambda name: np.linalg.norm(
            p["liggghts"][name][dense] - p["grainflow"][name][dense]) / \
            np.linalg.norm(p["grainflow"][name][dense])
        fits = {code: fitted(os.path.join(OUT, f"{code}_{angle}deg",
                                          "dem_segregation.csv"))
                for code in CODES}
        rows.append((angle, rel("u_x"), rel("sigma_zz"), rel("sigma_xz"),
                     [p[c]["u_x"][dense][-1] for c in CODES],
                     [fits[c][0] for c in CODES],
                     [fits[c][1] for c in CODES]))
    return rows


def report():
    values = {code: fitted_values(os.path.join(OUT, f"closures_{code}.prm"))
              for code in CODES}
    rows = []
    for entry, label in CONSTANTS:
        (a, ea), (b, eb) = values["grainflow"].get(entry, (None, None)), \
            values["liggghts"].get(entry, (None, None))
        if a is None or b is None:
            continue
        combined = (ea ** 2 + eb ** 2) ** 0.5 if ea and eb else None
        rows.append((label, a, ea, b, eb,
                     None if combined is None else (b - a) / combined))
    fmt = lambda v, e: f"{v:.4g}" + ("" if e is None else f" ± {e:.2g}")
    doc = os.path.join(ROOT, "doc", "validation")
    with open(os.path.join(doc, "liggghts_calibration.csv"), "w") as f:
        f.write("constant,grainflow,grainflow_error,liggghts,"
                "liggghts_error,difference_in_combined_errors\n")
        for label, a, ea, b, eb, z in rows:
            f.write(f"{label},{a:.6g},{'' if ea is None else f'{ea:.3g}'},"
                    f"{b:.6g},{'' if eb is None else f'{eb:.3g}'},"
                    f"{'' if z is None else f'{z:.2f}'}\n")
    angles = open(os.path.join(OUT, "calibration_angles.txt")).read() \
        .strip().replace(",", ", ")
    lines = ["# One chute, two DEM codes, two calibrations", "",
             "Written by `scripts/study_liggghts_calibration.py report`. The "
             f"periodic chute (20 x 12 mm, 20 mm deep, 507 grains) at {angles}"
             f" deg (calibrated; the flows table has every stored angle), "
             f"{END_TIME:g} s from the same inserted grains, run by "
             "grainflow's DEM and by LIGGGHTS 3.8 (Debian's `liggghts`) with "
             "the same Hertz-Mindlin contact law, parameters and time step "
             "(scripts/liggghts_chute.py). LIGGGHTS's dumps are sampled by "
             "grainflow (`DEM/Dumps`) through the same coarse graining; "
             "`grainflow calibrate` then reads both codes' runs the same way "
             f"(steady averages from {AVERAGING_START:g} s; "
             "data/liggghts_chutes). The last column: the difference in "
             "units of the two standard errors combined.", "",
             "| constant | grainflow DEM | LIGGGHTS | difference / combined "
             "error |", "|---|---|---|---|"]
    lines += [f"| {label} | {fmt(a, ea)} | {fmt(b, eb)} | "
              f"{'' if z is None else f'{z:+.1f}'} |"
              for label, a, ea, b, eb, z in rows]
    if all("mu_s" in values[c] for c in CODES):
        law = {c: [values[c][k][0] for k in ("mu_s", "mu_2", "I_0")]
               for c in CODES}
        mu = lambda k, I: k[0] + (k[1] - k[0]) * I / (k[2] + I)
        points = (0.15, 0.2, 0.25, 0.3)
        lines += ["", "The fitted mu(I) curves, where the bulk slabs lie "
                  "(the parameters trade off against each other; the curves "
                  "are what the data fix):", "",
                  "| I | " + " | ".join(f"{I:g}" for I in points) + " |",
                  "|---|" + "---|" * len(points)]
        lines += [f"| mu, {c} | " + " | ".join(
            f"{mu(law[c], I):.4f}" for I in points) + " |" for c in CODES]
    for code in CODES:
        for note in undetermined(os.path.join(OUT, f"closures_{code}.prm")):
            lines += ["", f"Not determined from the {code} runs: {note}"]
    lines += ["", "## The two codes' flows", "",
              "Per angle, over the slabs dense (f >= 0.45) in both runs: the "
              "relative l2 difference of LIGGGHTS's steady profile from "
              "grainflow's, the surface speed of the top dense slab, and "
              "each run's S(t) fit (seed 003 (4.2)). Two realisations of a "
              "chaotic flow from the same grains, not one.", "",
              "| angle | u_x | sigma_zz | sigma_xz | surface speed "
              "grainflow / LIGGGHTS [m/s] | S_f | tau_c [s] |",
              "|---|---|---|---|---|---|---|"]
    # a run that stopped has no speed to be relative to
    speed = lambda du, u: f"{du:.3f}" if min(u) > 0.01 else "one run stopped"
    lines += [f"| {a} | {speed(du, u)} | {dp:.3f} | {dt:.3f} | {u[0]:.3f} / "
              f"{u[1]:.3f} | {S[0]:.3f} / {S[1]:.3f} | {t[0]:.2f} / "
              f"{t[1]:.2f} |" for a, du, dp, dt, u, S, t in flow_rows()]
    open(os.path.join(doc, "liggghts_calibration.md"), "w").write(
        "\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("stage", choices=["run", "calibrate", "report"])
    parser.add_argument("--angles", help="run: the angles to make "
                        "(default 21-26); calibrate: the stored angles to "
                        "fit on (default all)")
    parser.add_argument("--exe", default=EXE)
    args = parser.parse_args()
    if args.stage == "run":
        run((args.angles or "21,22,23,24,25,26").split(","), args.exe)
    elif args.stage == "calibrate":
        calibrate(args.exe, args.angles.split(",") if args.angles else None)
    else:
        report()


if __name__ == "__main__":
    main()
