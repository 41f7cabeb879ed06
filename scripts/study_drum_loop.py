#!/usr/bin/env python3
"""The drum loop of VALIDATION.md C3: grainflow's DEM of seed 003's drum for
the calibration cases and for the drums the calibration never sees, each
for several random seeds, stored in data/drum_loop/CASE_sSEED/ (the files
the calibration and the report read, gzipped) so that a later session
continues where the last one stopped.

  scripts/study_drum_loop.py dem --cases cal_5050,pred_7525 --seeds 1,2,3
  scripts/study_drum_loop.py store-chutes --from output/calibration --seeds 1
  scripts/study_drum_loop.py calibrate --name default [--set ENTRY=VALUE]
      [--drums cal_5050]
  scripts/study_drum_loop.py continuum --cases pred_7525 --closures C.prm
  scripts/study_drum_loop.py report
  scripts/study_drum_loop.py list

A run already stored is skipped; dem_drum.csv is kept every 10 ms. The
calibrate stage fits the closures to the stored chutes (data/chute_loop,
written by scripts/calibrate_from_dem.py and stored as the drums are) and the
calibration drums (cal_*) into data/drum_loop_closures/NAME. Each run is one `grainflow dem` of
prm/dem_rotating_drum.prm with the case's entries overridden; `--exe` runs a
copy of the binary (so that a rebuild does not change it under a running
study) and `--threads` its thread count.
"""
import argparse
import gzip
import os
import shutil
import subprocess
import sys
import tempfile
import time

from grainflow_bench import EXE, ROOT, block

DATA = os.path.join(ROOT, "data", "drum_loop")
BASE = "prm/dem_rotating_drum.prm"

# seed 003 section 3: 72 mm, 30 mm thick, 16 rpm, half full, 3 mm and 2 mm
# grains (species 0 the large ones); the density ratio 3.1 of its figure 12
DENSE = str(3.1 * 2500.)
CASES = {
    # calibration: seed 003's 50/50 and its reversed 10/90 with dense large
    "cal_5050": {},
    "cal_1090_dense": {"DEM/Mixture/Volume fractions": "0.1, 0.9",
                       "DEM/Mixture/Densities": DENSE + ", 2500"},
    # predictions: another mixture (seed 003 table 3), rate and fill
    "pred_7525": {"DEM/Mixture/Volume fractions": "0.75, 0.25"},
    "pred_5050_8rpm": {"DEM/Drum/Rotation rate": "8",
                       "DEM/Time stepping/End time": "30",
                       "DEM/Time stepping/Averaging start": "25"},
    "pred_5050_24rpm": {"DEM/Drum/Rotation rate": "24"},
    "pred_5050_fill035": {"DEM/Drum/Fill fraction": "0.35"},
}
# the continuum's drums: prm/drum_size_segregation_full.prm (the full mode,
# D2) with the case's mixture, rate, fill and end time, and the calibrated
# closures included last (they override the prm's constants)
CONTINUUM_BASE = "prm/drum_size_segregation_full.prm"
CONTINUUM = {
    "cal_5050": {"Time stepping/End time": "20"},
    "cal_1090_dense": {"Mixture/Initial concentrations": "0.1, 0.9",
                       "Mixture/Particle densities": DENSE + ", 2500",
                       "Time stepping/End time": "20"},
    "pred_7525": {"Mixture/Initial concentrations": "0.75, 0.25",
                  "Time stepping/End time": "20"},
    "pred_5050_8rpm": {"Scene/Rotating drum/Rotation rate": "8",
                       "Time stepping/End time": "30"},
    "pred_5050_24rpm": {"Scene/Rotating drum/Rotation rate": "24",
                        "Time stepping/End time": "20"},
    "pred_5050_fill035": {"Scene/Rotating drum/Fill fraction": "0.35",
                          "Time stepping/End time": "20"},
}
CONTINUUM_DATA = os.path.join(ROOT, "data", "drum_loop_continuum")
CONTINUUM_KEEP = ["segregation.csv", "segregation_fit.csv", "drum_flow.csv",
                  "surface_profile.csv", "surface_shape.csv", "log.txt"]

# what a stored run keeps (gzipped where marked)
KEEP = [("dem_parameters.prm", False), ("dem_drum.csv", True),
        ("dem_grid.csv", True), ("dem_grid_windows.csv", True),
        ("dem_segregation.csv", False), ("dem_final.csv", True),
        ("dem_initial.csv", True), ("log.txt", False)]


# dem_drum.csv has a row per 1 ms sample; every 10th is kept (10 ms)
DRUM_STRIDE = 10


def thin(path, stride):
    """Keep the comment and header lines of a CSV and every stride-th data
    row (the first included)."""
    lines = open(path).read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    rest = [l for l in lines if not l.startswith("#")]
    kept = rest[:1] + rest[1::stride]
    open(path, "w").write("\n".join(head + kept) + "\n")


# dem_grid_windows.csv keeps the windows calibrate reads: the early ones
# (mid time to 5 s) and the last 10 s (seed 003 6.2's late windows)
EARLY_KEPT, LATE_KEPT = 5., 10.


def keep_windows(path):
    """Drop the grid windows between the early and the late ones."""
    lines = open(path).read().splitlines()
    rows = [l for l in lines if not l.startswith("#")]
    end = max(float(l.split(",", 1)[0]) for l in rows[1:])
    kept = [l for l in rows[1:] if float(l.split(",", 1)[0]) <= EARLY_KEPT
            or float(l.split(",", 1)[0]) >= end - LATE_KEPT]
    open(path, "w").write("\n".join(
        [l for l in lines if l.startswith("#")] + rows[:1] + kept) + "\n")


def copy_kept(source, target, keep):
    """Copy the (name, gzip?) files of `keep` from `source` into `target`,
    gzipping the marked ones."""
    for name, compress in keep:
        path = os.path.join(source, name)
        if compress:
            with open(path, "rb") as f, \
                    gzip.open(os.path.join(target, name + ".gz"), "wb") as g:
                shutil.copyfileobj(f, g)
        else:
            shutil.copy(path, target)


def stored(case, seed):
    return os.path.join(DATA, f"{case}_s{seed}")


def run_dem(case, seed, exe, threads):
    out = tempfile.mkdtemp(prefix=f"drum-{case}-s{seed}-")
    text = open(os.path.join(ROOT, BASE)).read()
    overrides = dict(CASES[case])
    overrides["DEM/Time stepping/Random seed"] = str(seed)
    overrides["DEM/Time stepping/Threads"] = str(threads)
    overrides["DEM/Output/Directory"] = out
    for path, value in overrides.items():
        text += block(path, value)
    prm = os.path.join(out, "case.prm")
    open(prm, "w").write(text)
    start = time.time()
    log = subprocess.run([exe, "dem", prm], capture_output=True, text=True)
    wall = time.time() - start
    open(os.path.join(out, "log.txt"), "w").write(
        log.stdout + log.stderr + f"# wall {wall:.0f} s, {threads} threads\n")
    if log.returncode != 0:
        sys.exit(f"{case} seed {seed} failed:\n{log.stdout}{log.stderr}")
    target = stored(case, seed)
    staging = target + ".partial"
    shutil.rmtree(staging, ignore_errors=True)
    os.makedirs(staging)
    thin(os.path.join(out, "dem_drum.csv"), DRUM_STRIDE)
    keep_windows(os.path.join(out, "dem_grid_windows.csv"))
    copy_kept(out, staging, KEEP)
    os.replace(staging, target)
    shutil.rmtree(out)
    print(f"{case} seed {seed}: {wall:.0f} s -> {target}", flush=True)


def run_continuum(case, closures, exe, ranks, end_time=None, sets=(),
                  tag=None):
    """`grainflow run` of the case's continuum drum with `closures`
    included; the small outputs and the log stored in
    data/drum_loop_continuum/CASE (its closures file beside them). `sets`
    (ENTRY=VALUE, after the closures) change single entries for a run that
    isolates one term, stored in CASE_TAG instead."""
    out = tempfile.mkdtemp(prefix=f"continuum-{case}-")
    text = open(os.path.join(ROOT, CONTINUUM_BASE)).read()
    for path, value in CONTINUUM[case].items():
        text += block(path, value)
    if end_time:
        text += block("Time stepping/End time", end_time)
    text += block("Output/Directory", out)
    # the fields at the start and the end only (the pattern pictures)
    text += block("Output/VTU", "true")
    text += block("Output/HDF5", "false")
    text += block("Output/Interval", "1000000")
    for path in closures.split(","):
        text += f"include {os.path.abspath(path)}\n"
    for entry, value in (s.split("=", 1) for s in sets):
        text += block(entry.strip(), value.strip())
    prm = os.path.join(out, "case.prm")
    open(prm, "w").write(text)
    mpi = (["mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
            str(ranks)] if ranks > 1 else [])
    start = time.time()
    log = subprocess.run(mpi + [exe, "run", prm], capture_output=True,
                         text=True)
    wall = time.time() - start
    open(os.path.join(out, "log.txt"), "w").write(
        log.stdout + log.stderr + f"# wall {wall:.0f} s, {ranks} ranks\n")
    if log.returncode != 0:
        sys.exit(f"continuum {case} failed:\n{log.stdout}{log.stderr}")
    target = os.path.join(CONTINUUM_DATA, case + (f"_{tag}" if tag else ""))
    staging = target + ".partial"
    shutil.rmtree(staging, ignore_errors=True)
    os.makedirs(staging)
    for name in CONTINUUM_KEEP:
        shutil.copy(os.path.join(out, name), staging)
    last = sorted(n for n in os.listdir(out) if n.endswith(".vtu"))[-1]
    with open(os.path.join(out, last), "rb") as f, \
            gzip.open(os.path.join(staging, "final.vtu.gz"), "wb") as g:
        shutil.copyfileobj(f, g)
    shutil.copy(prm, os.path.join(staging, "case.prm"))
    for k, path in enumerate(closures.split(",")):
        shutil.copy(path, os.path.join(staging, f"closures_{k}.prm"))
    shutil.rmtree(target, ignore_errors=True)
    os.replace(staging, target)
    shutil.rmtree(out)
    print(f"continuum {case}: {wall:.0f} s -> {target}", flush=True)


CHUTE_DATA = os.path.join(ROOT, "data", "chute_loop")
CLOSURES = os.path.join(ROOT, "data", "drum_loop_closures")


CHUTE_KEEP = [("dem_parameters.prm", False), ("dem_profiles.csv", False),
              ("dem_windows.csv", True), ("dem_msd.csv", False),
              ("dem_segregation.csv", False), ("dem_series.csv", True)]


def store_chutes(source, seed):
    """Store the chute runs of scripts/calibrate_from_dem.py's output
    directory `source` (chute_*deg) as data/chute_loop/chute_*deg_sSEED."""
    for run in sorted(os.listdir(source)):
        directory = os.path.join(source, run)
        if not (run.startswith("chute_") and os.path.isdir(directory)):
            continue
        target = os.path.join(CHUTE_DATA, f"{run}_s{seed}")
        os.makedirs(target, exist_ok=True)
        copy_kept(directory, target, CHUTE_KEEP)
        print("stored", target)


def unpacked(directory, target):
    """A stored run with its gzipped files unpacked into `target`, as
    `grainflow calibrate` reads runs."""
    os.makedirs(target)
    for name in os.listdir(directory):
        source = os.path.join(directory, name)
        if name.endswith(".gz"):
            with gzip.open(source, "rb") as f, \
                    open(os.path.join(target, name[:-3]), "wb") as g:
                shutil.copyfileobj(f, g)
        else:
            shutil.copy(source, target)
    return target


def calibrate(exe, settings, name, drums):
    """`grainflow calibrate` on the stored chutes (data/chute_loop) and
    calibration drums (data/drum_loop/cal_*, or the cases `drums`); the
    closures, the input and the log stored in data/drum_loop_closures/NAME."""
    work = tempfile.mkdtemp(prefix="drum-loop-calibrate-")
    runs = []
    wanted = (lambda n: n.startswith("cal_")) if not drums else \
        (lambda n: n.rsplit("_s", 1)[0] in drums)
    for folder, pick in ((CHUTE_DATA, lambda n: True), (DATA, wanted)):
        if not os.path.isdir(folder):
            continue
        for run in sorted(os.listdir(folder)):
            if pick(run) and not run.endswith(".partial"):
                runs.append(unpacked(os.path.join(folder, run),
                                     os.path.join(work, run)))
    target = os.path.join(CLOSURES, name)
    os.makedirs(target, exist_ok=True)
    text = block("Calibration/DEM runs", ", ".join(runs))
    text += block("Calibration/Output file",
                  os.path.join(target, "closures.prm"))
    for setting in settings:
        entry, value = setting.split("=", 1)
        text += block("Calibration/" + entry, value)
    prm = os.path.join(target, "calibrate.prm")
    open(prm, "w").write(text.replace(work, "UNPACKED"))
    open(os.path.join(work, "calibrate.prm"), "w").write(text)
    log = subprocess.run([exe, "calibrate", os.path.join(work,
                                                         "calibrate.prm")],
                         capture_output=True, text=True)
    open(os.path.join(target, "log.txt"), "w").write(
        (log.stdout + log.stderr).replace(work, "UNPACKED"))
    print(log.stdout + log.stderr)
    shutil.rmtree(work)
    if log.returncode != 0:
        sys.exit(f"calibrate failed (exit {log.returncode})")


# C3's targets on the predicted drums: (quantity, tolerance, relative?)
TARGETS = [("angle", 1.0, False), ("layer_depth", 0.15, True),
           ("surface_speed", 0.10, True), ("S_f", 0.20, True),
           ("tau_c", 0.30, True)]
REPORTED = ["bed_rotation", "t_d", "early", "S_2s", "S_5s", "S_10s",
            "r2_0_ratio", "r2_1_ratio"]


def continuum_measures(directory):
    """The continuum's values of the quantities drum_measures.measure
    gives the DEM, from its stored outputs."""
    import drum_measures as dm
    flow = dm.columns(os.path.join(directory, "drum_flow.csv"))
    t = flow["t"]
    late = [k for k in range(len(t)) if t[k] >= t[-1] - 5.]
    profile = dm.columns(os.path.join(directory, "surface_profile.csv"))
    middle = min(range(len(profile["along"])),
                 key=lambda k: abs(profile["along"][k]))
    fit = [l.split(",") for l in open(os.path.join(directory,
                                                   "segregation_fit.csv"))
           if l.startswith("S_f")][0]
    segregation = [l.split(",") for l in open(os.path.join(directory,
                                                           "segregation.csv"))
                   if not l.startswith("#")]
    r2 = [[float(v) for v in row[4:6]] for row in segregation]
    series = dm.segregation_at(os.path.join(directory, "segregation.csv"))
    return {**series,"angle": sum(flow["angle"][k] for k in late) / len(late),
            "layer_depth": profile["layer_thickness"][middle],
            "surface_speed": profile["surface_speed"][middle],
            "S_f": float(fit[1]), "S_o": float(fit[2]),
            "tau_c": float(fit[3]), "t_d": float(fit[5]),
            "early": float(fit[6]), "bed_rotation": float("nan"),
            "r2_0_ratio": r2[-1][0] / r2[0][0],
            "r2_1_ratio": r2[-1][1] / r2[0][1]}


# Each miss of the report and the run that isolated its mechanism
# (doc/calibration.md, "The prediction"; doc/calibration_c2.md): (cases, or
# None for every case; quantity; text). The first match serves.
MISS_MECHANISMS = [
    (None, "angle",
     "mu(I) lacks the drum's friction at low I. Held to the DEM's own layer "
     "(drum_layer_rheology.md), the pooled mu(I) misses 0.3-1.7 deg of "
     "friction at the DEM's I, most at 8 rpm (I 0.115), least at 24 rpm "
     "(I 0.22), the order of the continuum's misses. The continuum's slower "
     "top lowers its I and its friction further. K4 fitted to the chutes and "
     "the drum together carries the layer's shear rate within 11-19 % where "
     "the local law misses 24-58 %; the transient drum cannot run K4 yet."),
    (None, "surface_speed",
     "The pressure floor's skin and mu(I) at low I: Minimum pressure 3 Pa "
     "instead of 10 Pa took cal_5050's surface from 0.131 to 0.200 m/s "
     "(DEM 0.172) with the angle and layer unchanged; on cal_1090_dense "
     "only from 0.117 to 0.125 m/s."),
    (("cal_5050", "pred_7525", "cal_1090_dense"), "tau_c",
     "K2's kinetic stress on the continuum's slower layer: sigma_k,nn along "
     "the middle normal reaches 0.47-0.56 Pa under the top against the "
     "DEM's 0.81-0.84 (cal_5050, pred_7525) and 0.5 against 1.25 "
     "(cal_1090_dense), and falls 1.3-3x less steeply. Raised to the DEM's "
     "(xi_v x1.34, x1.52), cal_5050's tau_c went from 8.35 to 4.24 s (DEM "
     "5.30, S_f 0.413 against 0.409) and cal_1090_dense's from 71 to 15 s "
     "(S(10 s) 0.063 to 0.131, DEM 0.157); c_B two standard errors lower "
     "moved the latter's S(10 s) only to 0.083."),
    (("cal_1090_dense",), "S_f",
     "No plateau by 20 s (S still rising), so S_f is extrapolated; the same "
     "kinetic-stress deficit as its tau_c."),
    (("pred_5050_24rpm",), "tau_c",
     "K2's kinetic stress at the top: the continuum's sigma_k,nn is 1.66 Pa "
     "at the surface and falls to 0.68 Pa 4 mm down, where the DEM's "
     "rises from 0.86 to 1.15 Pa, peaking 2-4 mm under the surface. K2 "
     "accumulates fluctuations up to the surface; the DEM's fade in the "
     "sparse top. The steep top gradient segregates the continuum 2.2x "
     "faster."),
    (("pred_5050_8rpm",), None,
     "The continuum's layer kinematics with the rotation rate: its peak "
     "shear rate grows 3.7x from 8 to 24 rpm against the DEM's 1.9x "
     "(drum_normal_profiles.csv), and K2's sigma_k (gdot^2) 14x against "
     "3.5x; each drum's own xi_v moves tau_c by 15-25 % only. The layer "
     "at 8 rpm stays 14 mm where the DEM's thins to 11.9 mm: mu(I) at "
     "low I again."),
    (("chute_24deg_15mm", "chute_24deg_45mm"), "velocity_l2",
     "K4's fit: its rms residual is 0.125 of each chute's mean shear rate; "
     "on the 15 mm bed the 1D K4 with the DEM's own mu, p and d gives 11 %, "
     "the rest is the continuum's composition and pressure."),
    (("chute_24deg_15mm", "chute_24deg_30mm"), "tau_c",
     "c_D, which the chutes' early fluxes fix only to a factor 3 (106-346 "
     "1/s by estimator; with seed 003's the 30 mm bed meets 30 %), and S3's "
     "calibrated d, three times the 15 mm bed's steady one "
     "(chute_nonlocal.md: S3 fed the DEM's own sigma_k)."),
]


def miss_mechanism(case, quantity):
    for cases, q, text in MISS_MECHANISMS:
        if (cases is None or case in cases) and (q is None or q == quantity):
            return text
    return "not isolated"


def report():
    """doc/validation/dem_vs_continuum.md and .csv: each case's DEM (mean
    and spread over its seeds) beside the continuum with the calibrated
    closures, the relative difference and C3's target."""
    import statistics
    import drum_measures as dm
    rows = [("case", "quantity", "dem", "dem_spread", "continuum",
             "relative_difference", "target", "met")]
    for case in CASES:
        seeds = sorted(d for d in os.listdir(DATA)
                       if d.startswith(case + "_s") and not d.endswith(".partial")) \
            if os.path.isdir(DATA) else []
        if not seeds:
            continue
        dem = []
        for d in seeds:
            m = dm.measure(os.path.join(DATA, d))
            m["r2_0_ratio"] = m["r2_0_end"] / m["r2_0_start"]
            m["r2_1_ratio"] = m["r2_1_end"] / m["r2_1_start"]
            dem.append(m)
        directory = os.path.join(CONTINUUM_DATA, case)
        cont = continuum_measures(directory) if os.path.isdir(directory) else None
        for name, tolerance, relative in [(q, t, r) for q, t, r in TARGETS] + \
                [(q, None, None) for q in REPORTED]:
            values = [m[name] for m in dem]
            mean = sum(values) / len(values)
            spread = statistics.stdev(values) if len(values) > 1 else float("nan")
            c = cont[name] if cont else float("nan")
            difference = (c - mean) / abs(mean) if relative or tolerance is None \
                else c - mean
            target = "" if tolerance is None else (
                f"±{tolerance:.0%}" if relative else f"±{tolerance:g}°")
            met = "" if tolerance is None or not cont else (
                "yes" if abs(difference) <= tolerance else "no")
            rows.append((case, name, f"{mean:.4g}", f"{spread:.2g}",
                         f"{c:.4g}", f"{difference:+.3g}", target, met))
    # C2: the chutes with the nonlocal rheology (scripts/study_chute_nonlocal.py)
    import study_chute_nonlocal
    chute_rows = study_chute_nonlocal.loop_rows()
    rows += chute_rows
    out = os.path.join(ROOT, "doc", "validation")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "dem_vs_continuum.csv"), "w") as f:
        f.write("\n".join(",".join(r) for r in rows) + "\n")
    lines = ["# The calibrated continuum against the DEM (VALIDATION.md C2, C3)", "",
             "Written by `scripts/study_drum_loop.py report` from the stored "
             "DEM runs (data/drum_loop, the mean and standard deviation over "
             "their random seeds) and the continuum's (data/drum_loop_continuum, "
             "the full mode with the calibrated closures). Relative "
             "differences, except the angle's (degrees). The definitions are "
             "in scripts/drum_measures.py; S(t) and its fit are the same C++ "
             "code on both sides (doc/dem.md, \"One S(t)\"). The "
             "chute_24deg_* rows are C2's 24 deg chute with the nonlocal "
             "rheology, calibrated on 21-25 deg without 24 "
             "(scripts/study_chute_nonlocal.py, doc/calibration_c2.md): "
             "velocity_l2 and shear_rate_l2 are relative l2 differences "
             "over the DEM's dense slabs.", "",
             "| " + " | ".join(rows[0]) + " |",
             "|" + "---|" * len(rows[0])]
    lines += ["| " + " | ".join(r) + " |" for r in rows[1:]]
    misses = [r for r in rows[1:] if r[7] == "no"]
    if misses:
        lines += ["", "## What misses, by how much, and why", "",
                  f"{len(misses)} of "
                  f"{sum(1 for r in rows[1:] if r[7])} targets missed. "
                  "Each mechanism was found by a run or a measurement that "
                  "isolates it; the runs are in doc/calibration.md (\"The "
                  "prediction\") and doc/calibration_c2.md.", "",
                  "| case | quantity | miss | target | mechanism |",
                  "|---|---|---|---|---|"]
        lines += [f"| {r[0]} | {r[1]} | {r[5]} | {r[6]} | "
                  f"{miss_mechanism(r[0], r[1])} |" for r in misses]
    pictures = [c for c in CASES if os.path.exists(
        os.path.join(out, f"drum_pattern_{c}.png"))]
    if pictures:
        lines += ["", "The final patterns, DEM (seed 1) beside the continuum "
                  "(`scripts/plot_drum_patterns.py`):", ""]
        lines += [f"![{c}](drum_pattern_{c}.png)" for c in pictures]
    open(os.path.join(out, "dem_vs_continuum.md"), "w").write(
        "\n".join(lines) + "\n")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("stage",
                        choices=["dem", "store-chutes", "calibrate",
                                 "continuum", "report", "list"])
    parser.add_argument("--from", dest="source",
                        help="store-chutes: calibrate_from_dem.py's output")
    parser.add_argument("--set", action="append", default=[],
                        metavar="ENTRY=VALUE",
                        help="calibrate: an entry of the Calibration "
                        "section; continuum: any entry, changed after the "
                        "closures (a run that isolates a term; needs --tag)")
    parser.add_argument("--name", default="default",
                        help="the calibration's name (its folder)")
    parser.add_argument("--drums", default="",
                        help="calibrate: the drum cases it reads (default: "
                             "every cal_*)")
    parser.add_argument("--tag", help="continuum: stored as CASE_TAG")
    parser.add_argument("--closures",
                        help="the closures .prm files the continuum "
                             "includes, in order (comma-separated)")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--end-time", help="the continuum's, for a trial")
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--exe", default=EXE)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    cases = args.cases.split(",")
    for case in cases:
        if case not in CASES:
            sys.exit(f"unknown case {case}; the cases: {', '.join(CASES)}")
    if args.stage == "report":
        report()
        return
    if args.stage == "store-chutes":
        store_chutes(args.source, args.seeds.split(",")[0])
        return
    if args.stage == "calibrate":
        calibrate(args.exe, args.set, args.name,
                  [d for d in args.drums.split(",") if d])
        return
    if args.stage == "continuum":
        if not args.closures:
            sys.exit("the continuum stage needs --closures FILE")
        if args.set and not args.tag:
            sys.exit("--set needs --tag: the runs are stored under it")
        for case in cases:
            run_continuum(case, args.closures, args.exe, args.ranks,
                          args.end_time, args.set, args.tag)
        return
    for seed in args.seeds.split(","):
        for case in cases:
            done = os.path.isdir(stored(case, seed))
            if args.stage == "list":
                print(f"{case} seed {seed}: {'stored' if done else 'to run'}")
            elif not done:
                run_dem(case, seed, args.exe, args.threads)


if __name__ == "__main__":
    main()
