#!/usr/bin/python3
"""A LIGGGHTS run of grainflow's periodic chute, for calibration from
another DEM code: the grains grainflow's `dem` inserts (its
dem_initial.csv), the same contact law, parameters and time step as
scripts/benchmark_dem.py's LIGGGHTS chute, and two dumps sampled every
`--interval` seconds from `--dump-start`:

- dump.grains: `dump custom` of id type radius x y z vx vy vz (type 1 and 2
  the species, 3 the frozen base);
- dump.contacts: `dump local` of `compute pair/gran/local pos id force`:
  x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz, the force on atom id1 (a
  per-contact dump: per-atom stresses cannot be split between species as
  grainflow splits contacts).

  scripts/liggghts_chute.py --output DIR [--length 0.02 --width 0.012
      --depth 0.02 --angle 24 --end-time 1.5 --dump-start 0 --interval 1e-3]

DIR also gets grainflow's own run of the same chute (grainflow/), for the
comparison of the two calibrations, and dem_parameters.prm, the parameters
both ran with.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from benchmark_dem import LIGGGHTS_CONTACT  # noqa: E402
from grainflow_bench import EXE, ROOT, block  # noqa: E402

CHUTE = "prm/dem_periodic_chute.prm"

INPUT = """# grainflow's periodic chute in LIGGGHTS (written by
# scripts/liggghts_chute.py): the same grains, contact law and step
atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
units si
soft_particles yes
read_data data.chute
{contact}fix gravity all gravity {g} vector {gx} 0.0 {gz}
group mobile type 1 2
fix integrate mobile nve/sphere
thermo 1000000
# LIGGGHTS wants the per-contact compute defined before the first run
compute pl all pair/gran/local pos id force
run {steps_before}
dump grains all custom {every} dump.grains id type radius x y z vx vy vz
dump_modify grains sort id
dump contacts all local {every} dump.contacts c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11] c_pl[12]
run {steps_dumped}
"""


def prm_number(text, name):
    value = None
    for line in text.splitlines():
        s = line.split("#")[0].strip()
        if s.startswith("set " + name + " ") or s.startswith("set " + name + "="):
            value = s.split("=", 1)[1].strip()
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--output", required=True)
    parser.add_argument("--length", default="0.02")
    parser.add_argument("--width", default="0.012")
    parser.add_argument("--depth", default="0.02")
    parser.add_argument("--angle", default="24")
    parser.add_argument("--end-time", default="1.5")
    parser.add_argument("--averaging-start", default="0.75")
    parser.add_argument("--window", default="0.1")
    parser.add_argument("--dump-start", type=float, default=0.)
    parser.add_argument("--interval", type=float, default=1e-3)
    parser.add_argument("--exe", default=EXE)
    args = parser.parse_args()

    out = os.path.abspath(args.output)
    os.makedirs(out, exist_ok=True)
    text = open(os.path.join(ROOT, CHUTE)).read()
    for path, value in (("DEM/Chute/Length", args.length),
                        ("DEM/Chute/Width", args.width),
                        ("DEM/Chute/Depth", args.depth),
                        ("DEM/Chute/Inclination angle", args.angle),
                        ("DEM/Time stepping/End time", args.end_time),
                        ("DEM/Time stepping/Averaging start",
                         args.averaging_start),
                        ("DEM/Output/Window", args.window),
                        ("DEM/Output/Directory", os.path.join(out, "grainflow"))):
        text += block(path, value)
    prm = os.path.join(out, "chute.prm")
    open(prm, "w").write(text)
    log = subprocess.run([args.exe, "dem", prm], capture_output=True,
                         text=True, check=True).stdout
    open(os.path.join(out, "grainflow.log"), "w").write(log)
    dt = float(log.split("time step ")[1].split(" ")[0])
    own = os.path.join(out, "grainflow")
    shutil.copy(os.path.join(own, "dem_parameters.prm"), out)
    params = open(os.path.join(own, "dem_parameters.prm")).read()

    rows = [l.split(",") for l in open(os.path.join(own, "dem_initial.csv"))
            if not l.startswith("#")]
    atoms = ["%d %d %.12g %.12g %s %s %s" % (
        k + 1, int(r[5]) + 1 if r[6].strip() == "0" else 3, 2 * float(r[3]),
        float(r[4]), r[0], r[1], r[2]) for k, r in enumerate(rows)]
    top = max(float(r[2]) for r in rows) + 0.01
    data = ["LIGGGHTS data file from grainflow", "", "%d atoms" % len(atoms),
            "3 atom types", "",
            "0 %s xlo xhi" % args.length, "0 %s ylo yhi" % args.width,
            "-0.001 %.12g zlo zhi" % top, "", "Atoms", ""] + atoms
    open(os.path.join(out, "data.chute"), "w").write("\n".join(data) + "\n")

    angle = math.radians(float(args.angle))
    e = prm_number(params, "Restitution")
    mu = prm_number(params, "Friction")
    smallest = min(2 * float(r[3]) for r in rows)
    skin = float(prm_number(params, "Neighbour skin")) * smallest
    contact = LIGGGHTS_CONTACT.format(
        skin=skin, exclude=" exclude type 3 3",
        E=prm_number(params, "Young's modulus"),
        nu=prm_number(params, "Poisson ratio"), e9=" ".join([e] * 9),
        mu9=" ".join([mu] * 9), dt=dt)
    steps = int(round(float(args.end_time) / dt))
    before = int(round(args.dump_start / dt))
    every = max(1, int(round(args.interval / dt)))
    open(os.path.join(out, "in.chute"), "w").write(INPUT.format(
        contact=contact, g=prm_number(params, "Gravity"),
        gx=math.sin(angle), gz=-math.cos(angle), steps_before=before,
        steps_dumped=steps - before, every=every))
    run = subprocess.run(["liggghts", "-in", "in.chute", "-log", "none"],
                         cwd=out, capture_output=True, text=True)
    open(os.path.join(out, "liggghts.log"), "w").write(run.stdout + run.stderr)
    if run.returncode != 0:
        sys.exit("LIGGGHTS failed:\n" + run.stdout[-3000:] + run.stderr)
    print(f"{len(atoms)} grains, dt {dt:.4g} s, dumps every {every} steps "
          f"from step {before} to {steps}: {out}/dump.grains, "
          f"{out}/dump.contacts")


if __name__ == "__main__":
    main()
