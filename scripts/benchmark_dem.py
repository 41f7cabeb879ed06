#!/usr/bin/python3
"""DEM throughput: writes doc/benchmarks/dem.md.

grainflow's DEM (this checkout, and with --before DIR another built checkout
run beside it) against LIGGGHTS 3.8 (Debian package liggghts) with the same
grains, contact law (Hertz-Mindlin, restitution damping, tangential history,
Coulomb), time step and neighbour skin, one core each unless a column says
threads. grain-steps/s counts every grain, frozen base grains included.

Tables:
1. Dense flow: prm/dem_periodic_chute.prm scaled to ~1e3 and ~1e4 grains and
   a softer-grain chute (E = 1e6 Pa), timed over FLOW_START..FLOW_END after
   the insertion (the grains have landed and flow). grainflow now: the run's
   own "from the averaging start" line; grainflow before (no such line):
   the loop-time difference of a run to FLOW_END and one to FLOW_START;
   LIGGGHTS: from the same inserted grains, `run` to FLOW_START, then the
   loop time of a second `run` to FLOW_END. Each code at the common skin
   (0.1 of the smallest diameter), then each at the best of SKINS.
2. O(N): the first LANDING seconds after the insertion, 1e3 to 1e6 grains.
3. Seed 003's drum (prm/dem_rotating_drum.prm, its coarse graining on) from
   DRUM_START to DRUM_END, filled and turning, on 1 and 2 threads; LIGGGHTS
   from the same inserted grains, its cylinder a mesh turned by move/mesh
   (it turns no primitive wall), timed over the same window.
4. The machine's two cores: one-thread runs alone and two at once, beside a
   two-thread run (are two threads' speed-ups the code's or the host's?).
Usage: scripts/benchmark_dem.py [--before DIR] [--tables 1,2,3,4]
"""
import argparse
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import ROOT, run_dem, write_benchmark  # noqa: E402

CHUTE = "prm/dem_periodic_chute.prm"
DRUM = "prm/dem_rotating_drum.prm"
FLOW_START, FLOW_END = 0.1, 0.2
LANDING = 0.01
DRUM_START, DRUM_END = 0.5, 1.0
SKINS = (0.1, 0.3, 0.5)  # fractions of the smallest diameter
# chute length and width scales for ~1e3, 1e4, 1e5, 1e6 grains (30 mm deep)
SCALES = {1e3: 0.87, 1e4: 2.74, 1e5: 8.66, 1e6: 27.4}


def number(pattern, text):
    return float(re.search(pattern, text).group(1))


def grainflow(prm, overrides, checkout=ROOT):
    log, out, wall = run_dem(prm, overrides, checkout=checkout)
    r = {"grains": int(number(r"(\d+) grains", log)), "steps": int(number(r"(\d+) steps in", log)),
         "loop": number(r"steps in ([0-9.e+-]+) s", log), "dt": number(r"time step ([0-9.e+-]+) s", log),
         "out": out, "log": log}
    m = re.search(r"from the averaging start: (\d+) steps, ([0-9.e+-]+) s of wall", log)
    if m:
        r["flow_steps"], r["flow_loop"] = int(m.group(1)), float(m.group(2))
    return r


def chute_overrides(scale, end, start, extra):
    o = {"DEM/Chute/Length": 0.03 * scale, "DEM/Chute/Width": 0.015 * scale,
         "DEM/Time stepping/End time": end, "DEM/Time stepping/Averaging start": start}
    o.update(extra)
    return o


# LIGGGHTS's grains, contact law and step as grainflow's: three atom types
# (the two species, then the frozen base or the wall), Hertz-Mindlin with
# tangential history, restitution damping and Coulomb friction
LIGGGHTS_CONTACT = """neighbor {skin} bin
neigh_modify delay 0{exclude}
fix m1 all property/global youngsModulus peratomtype {E} {E} {E}
fix m2 all property/global poissonsRatio peratomtype {nu} {nu} {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 3 {e9}
fix m4 all property/global coefficientFriction peratomtypepair 3 {mu9}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
"""

LIGGGHTS_INPUT = """# the grainflow chute, same grains, contact law and step (written by
# scripts/benchmark_dem.py)
atom_style granular
atom_modify map array
boundary p p f
newton off
communicate single vel yes
units si
soft_particles yes
read_data data.chute
{contact}fix gravity all gravity 9.81 vector {gx} 0.0 {gz}
group mobile type 1 2
fix integrate mobile nve/sphere
thermo 1000000
run {steps1}
run {steps2}
"""

LIGGGHTS_DRUM = """# seed 003's drum as grainflow runs it, same grains, contact law and step
# (written by scripts/benchmark_dem.py): periodic along the axis (y), the
# cylinder a mesh of {facets} facets turned by move/mesh
atom_style granular
atom_modify map array
boundary f p f
newton off
communicate single vel yes
units si
soft_particles yes
read_data data.drum
{contact}fix gravity all gravity 9.81 vector 0.0 0.0 -1.0
fix cad all mesh/surface file drum.stl type 3
fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad
fix turn all move/mesh mesh cad rotate origin 0. 0. 0. axis 0. 1. 0. period {period}
fix integrate all nve/sphere
thermo 1000000
run {steps1}
run {steps2}
"""


def prm_value(prm, name):
    """The number an entry `name` is set to in the shipped prm file."""
    text = open(os.path.join(ROOT, prm)).read()
    return float(re.search(r"set %s\s*=\s*([0-9.e+-]+)" % re.escape(name), text).group(1))


def liggghts_case(r, name, bounds, input_text, contact):
    """Write LIGGGHTS's data file data.NAME from grainflow's inserted grains
    (`r`'s dem_initial.csv; frozen grains are type 3) within `bounds` (three
    (lo, hi) pairs, a function of the rows), and its input in.NAME with the
    contact block filled in (`contact`: its entries but the skin), run it,
    and return its loop times and number of grains."""
    out = r["out"]
    rows = [line.split(",") for line in open(os.path.join(out, "dem_initial.csv")) if not line.startswith("#")]
    atoms = ["%d %d %.12g %.12g %s %s %s" % (k + 1, int(r_[5]) + 1 if r_[6].strip() == "0" else 3,
                                             2 * float(r_[3]), float(r_[4]), r_[0], r_[1], r_[2])
             for k, r_ in enumerate(rows)]
    box = bounds(rows)
    data = ["LIGGGHTS data file from grainflow", "", "%d atoms" % len(atoms), "3 atom types", ""] + [
        "%.12g %.12g %slo %shi" % (lo, hi, axis, axis) for (lo, hi), axis in zip(box, "xyz")] + [
        "", "Atoms", ""] + atoms
    open(os.path.join(out, "data." + name), "w").write("\n".join(data) + "\n")
    smallest = min(2 * float(r_[3]) for r_ in rows)
    skin = contact.pop("skin_fraction") * smallest
    text = input_text.replace("{contact}", LIGGGHTS_CONTACT.format(skin=skin, **contact))
    open(os.path.join(out, "in." + name), "w").write(text)
    log = subprocess.run(["liggghts", "-in", "in." + name, "-log", "none"], cwd=out, capture_output=True,
                         text=True, check=True).stdout
    return [float(x) for x in re.findall(r"Loop time of ([0-9.e+-]+) on 1 procs", log)], len(atoms)


def liggghts(r, length, width, youngs_modulus, skin_fraction):
    """LIGGGHTS from grainflow's inserted grains (dem_initial.csv): the loop
    times of its two runs, to FLOW_START and on to the end of `r`'s run."""
    angle = math.radians(prm_value(CHUTE, "Inclination angle"))
    e, mu = prm_value(CHUTE, "Restitution"), prm_value(CHUTE, "Friction")
    total = r["steps"]
    first = int(round(FLOW_START / r["dt"])) if r.get("flow_steps") is None else total - r["flow_steps"]
    loops, grains = liggghts_case(
        r, "chute", lambda rows: ((0., length), (0., width), (-0.001, max(float(r_[2]) for r_ in rows) + 0.01)),
        LIGGGHTS_INPUT.format(contact="{contact}", gx=math.sin(angle), gz=-math.cos(angle), steps1=first,
                              steps2=total - first),
        {"skin_fraction": skin_fraction, "exclude": " exclude type 3 3", "E": youngs_modulus,
         "nu": prm_value(CHUTE, "Poisson ratio"), "e9": " ".join([str(e)] * 9), "mu9": " ".join([str(mu)] * 9),
         "dt": r["dt"]})
    return {"landing": loops[0], "flow": loops[1], "flow_steps": total - first, "grains": grains}


def liggghts_drum(r, skin_fraction, facets=180):
    """LIGGGHTS on the drum from grainflow's inserted grains (`r`'s
    dem_initial.csv): the rate over its second run, DRUM_START to the end
    of `r`'s run. The drum's wall is a mesh cylinder (LIGGGHTS turns only
    meshes), its friction the wall's (the third atom type)."""
    R, T = prm_value(DRUM, "Radius"), prm_value(DRUM, "Thickness")
    stl = ["solid drum"]
    for k in range(facets):
        a, b = 2 * math.pi * k / facets, 2 * math.pi * (k + 1) / facets
        p = [(R * math.cos(a), 0., R * math.sin(a)), (R * math.cos(b), 0., R * math.sin(b)),
             (R * math.cos(b), T, R * math.sin(b)), (R * math.cos(a), T, R * math.sin(a))]
        for tri in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
            stl += [" facet normal %g 0 %g" % (-math.cos(0.5 * (a + b)), -math.sin(0.5 * (a + b))),
                    "  outer loop"] + ["   vertex %.12g %.12g %.12g" % v for v in tri] + ["  endloop", " endfacet"]
    open(os.path.join(r["out"], "drum.stl"), "w").write("\n".join(stl + ["endsolid drum"]) + "\n")
    e, mu, mu_w = prm_value(DRUM, "Restitution"), prm_value(DRUM, "Friction"), prm_value(DRUM, "Wall friction")
    friction = [mu_w if 3 in (a, b) else mu for a in (1, 2, 3) for b in (1, 2, 3)]
    first = r["steps"] - r["flow_steps"]
    loops, grains = liggghts_case(
        r, "drum", lambda rows: ((-1.01 * R, 1.01 * R), (0., T), (-1.01 * R, 1.01 * R)),
        LIGGGHTS_DRUM.format(contact="{contact}", facets=2 * facets, period=60. / prm_value(DRUM, "Rotation rate"),
                             steps1=first, steps2=r["flow_steps"]),
        {"skin_fraction": skin_fraction, "exclude": "", "E": prm_value(DRUM, "Young's modulus"),
         "nu": prm_value(DRUM, "Poisson ratio"), "e9": " ".join([str(e)] * 9),
         "mu9": " ".join(str(f) for f in friction), "dt": r["dt"]})
    return rate(grains, r["flow_steps"], loops[1])


def rate(grains, steps, seconds):
    return grains * steps / seconds


def dense_flow(before):
    lines = ["## Dense flow, one core",
             "",
             "grain-steps/s over t = %g..%g s after the insertion (landed, flowing); the skin as a "
             "fraction of the smallest diameter; best = the fastest of %s for each code." % (
                 FLOW_START, FLOW_END, ", ".join(str(s) for s in SKINS)), "",
             "| chute | grains | E [Pa] | skin | " + ("grainflow before | " if before else "")
             + "grainflow now | LIGGGHTS | now / LIGGGHTS | now, 2 threads (× one) |",
             "|---|---|---|---|" + ("---|" if before else "") + "---|---|---|---|"]
    for name, scale, modulus in (("1e3", SCALES[1e3], 1e7), ("1e4", SCALES[1e4], 1e7),
                                 ("1e4 soft", SCALES[1e4], 1e6)):
        extra = {"DEM/Mixture/Young's modulus": modulus}
        now, theirs = {}, {}
        for skin in SKINS:
            r = grainflow(CHUTE, chute_overrides(scale, FLOW_END, FLOW_START,
                                                 dict(extra, **{"DEM/Time stepping/Neighbour skin": skin})))
            now[skin] = rate(r["grains"], r["flow_steps"], r["flow_loop"])
            lg = liggghts(r, 0.03 * scale, 0.015 * scale, modulus, skin)
            theirs[skin] = rate(lg["grains"], lg["flow_steps"], lg["flow"])
            grains = r["grains"]
            print("  %s skin %g: now %.3g, LIGGGHTS %.3g grain-steps/s" % (name, skin, now[skin], theirs[skin]),
                  flush=True)
        old = ""
        if before:
            end = grainflow(CHUTE, chute_overrides(scale, FLOW_END, FLOW_START, extra), checkout=before)
            start = grainflow(CHUTE, chute_overrides(scale, FLOW_START, FLOW_START / 2, extra), checkout=before)
            old = "%.3g | " % rate(end["grains"], end["steps"] - start["steps"], end["loop"] - start["loop"])
        best_now = max(SKINS, key=lambda s: now[s])
        best_theirs = max(SKINS, key=lambda s: theirs[s])
        two = {}
        for skin in sorted({0.1, best_now}):
            r = grainflow(CHUTE, chute_overrides(scale, FLOW_END, FLOW_START, dict(
                extra, **{"DEM/Time stepping/Neighbour skin": skin, "DEM/Time stepping/Threads": 2})))
            two[skin] = rate(r["grains"], r["flow_steps"], r["flow_loop"])
        lines.append("| %s | %d | %g | 0.1 (both) | %s%.3g | %.3g | %.2f | %.3g (%.2f) |" % (
            name, grains, modulus, old, now[0.1], theirs[0.1], now[0.1] / theirs[0.1], two[0.1],
            two[0.1] / now[0.1]))
        lines.append("| %s | %d | %g | best: %g / %g | %s%.3g | %.3g | %.2f | %.3g (%.2f) |" % (
            name, grains, modulus, best_now, best_theirs, "| " if before else "", now[best_now],
            theirs[best_theirs], now[best_now] / theirs[best_theirs], two[best_now],
            two[best_now] / now[best_now]))
        print("\n".join(lines[-2:]), flush=True)
    return lines


def scaling(before):
    lines = ["## O(N): the landing, one core", "",
             "grain-steps/s over the first %g s after the insertion (the grains fall onto the base: "
             "neighbour-list builds are frequent); skin 0.1." % LANDING, "",
             "| grains | " + ("grainflow before | " if before else "")
             + "grainflow now | now, relative to 1e3 | LIGGGHTS |",
             "|---|" + ("---|" if before else "") + "---|---|---|"]
    first = None
    for size in (1e3, 1e4, 1e5, 1e6):
        o = chute_overrides(SCALES[size], LANDING, LANDING / 2, {})
        r = grainflow(CHUTE, o)
        ours = rate(r["grains"], r["steps"], r["loop"])
        first = first or ours
        old = ""
        if before and size < 1e6:
            b = grainflow(CHUTE, o, checkout=before)
            old = "%.3g | " % rate(b["grains"], b["steps"], b["loop"])
        elif before:
            old = "– | "
        theirs = "–"
        if size < 1e6:
            r["flow_steps"] = 0
            lg = liggghts(r, 0.03 * SCALES[size], 0.015 * SCALES[size], 1e7, 0.1)
            theirs = "%.3g" % rate(lg["grains"], r["steps"], lg["landing"])
        lines.append("| %d | %s%.3g | %.2f | %s |" % (r["grains"], old, ours, ours / first, theirs))
        print(lines[-1], flush=True)
    return lines


def drum(before):
    lines = ["## Seed 003's drum", "",
             "`%s` (5614 grains, its coarse graining on, rotating at 16 rpm) from t = %g s (filled and "
             "turning) to %g s. now: the run's own \"from the averaging start\" line; before: the "
             "loop-time difference of a run to %g s and one to %g s; LIGGGHTS: from the grains `now` "
             "inserted, the loop time of its second `run` over the same window, the drum's wall a mesh "
             "cylinder of 360 triangles turned by `move/mesh`." % (
                 DRUM, DRUM_START, DRUM_END, DRUM_END, DRUM_START), "",
             "| version | threads | skin | grain-steps/s | the 20 s drum at this rate [min] |",
             "|---|---|---|---|---|"]

    def minutes(grain_steps_per_second, grains, dt):
        return 20. / dt * grains / grain_steps_per_second / 60.

    def drum_run(end, threads, checkout, skin=None):
        o = {"DEM/Time stepping/End time": end, "DEM/Time stepping/Averaging start": DRUM_START,
             "DEM/Time stepping/Threads": threads}
        if skin is not None:
            o["DEM/Time stepping/Neighbour skin"] = skin
        return grainflow(DRUM, o, checkout=checkout)

    if before:
        end = drum_run(DRUM_END, 1, before)
        o = {"DEM/Time stepping/End time": DRUM_START, "DEM/Time stepping/Averaging start": DRUM_START / 2}
        start = grainflow(DRUM, o, checkout=before)
        g = rate(end["grains"], end["steps"] - start["steps"], end["loop"] - start["loop"])
        lines.append("| before | 1 | 0.1 | %.3g | %.1f |" % (g, minutes(g, end["grains"], end["dt"])))
        print(lines[-1], flush=True)
    for threads, skin in ((1, 0.1), (2, 0.1), (1, 0.3), (2, 0.3)):
        r = drum_run(DRUM_END, threads, ROOT, skin)
        g = rate(r["grains"], r["flow_steps"], r["flow_loop"])
        lines.append("| now | %d | %g | %.3g | %.1f |" % (threads, skin, g, minutes(g, r["grains"], r["dt"])))
        print(lines[-1], flush=True)
        if threads == 1:
            theirs = liggghts_drum(r, skin)
            lines.append("| LIGGGHTS (mesh wall) | 1 | %g | %.3g | %.1f |" % (
                skin, theirs, minutes(theirs, r["grains"], r["dt"])))
            print(lines[-1], flush=True)
    return lines


def two_cores(before):
    """Whether the machine's two cores are two: the 1e4-grain chute on one
    thread alone, as two one-thread processes at once, and on two threads,
    REPEATS times. Two processes that each keep the rate of one alone mean
    two whole cores; each at about half of it, one core shared (two
    hyperthreads of one core, or a host that schedules both virtual cores
    on one)."""
    import concurrent.futures
    lines = ["## The machine's two cores", "",
             "The 1e4-grain chute (t = %g..%g s, skin 0.1) on one thread alone, as two one-thread "
             "processes started together (each one's rate), and on two threads; %d repeats in a row. "
             "Two processes at the rate of one alone: two whole cores." % (FLOW_START, FLOW_END, REPEATS),
             "", "| repeat | one alone | two at once (each) | 2 threads | 2 threads / one alone |",
             "|---|---|---|---|---|"]
    o = chute_overrides(SCALES[1e4], FLOW_END, FLOW_START, {"DEM/Time stepping/Neighbour skin": 0.1})
    one = lambda r: rate(r["grains"], r["flow_steps"], r["flow_loop"])
    for k in range(REPEATS):
        alone = one(grainflow(CHUTE, o))
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            pair = [one(f.result()) for f in [pool.submit(grainflow, CHUTE, o) for _ in range(2)]]
        two = one(grainflow(CHUTE, dict(o, **{"DEM/Time stepping/Threads": 2})))
        lines.append("| %d | %.3g | %.3g, %.3g | %.3g | %.2f |" % (k + 1, alone, pair[0], pair[1], two, two / alone))
        print(lines[-1], flush=True)
    return lines


REPEATS = 4


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--before", help="a built checkout of grainflow to run beside this one")
    parser.add_argument("--tables", default="1,2,3,4")
    args = parser.parse_args()
    before = os.path.abspath(args.before) if args.before else None
    head = ["# DEM benchmarks", "",
            "Written by `scripts/benchmark_dem.py%s --tables %s` on this 2-core machine, Release: grainflow's "
            "DEM%s against LIGGGHTS 3.8 (Debian) with the same grains (read from grainflow's inserted "
            "`dem_initial.csv`), contact law, time step and skin. `%s`: 3/2 mm, E = 1e7 Pa, e = 0.9, "
            "mu = 0.4, 24 deg, 30 mm deep, length and width scaled; grains include the frozen base." % (
                " --before DIR" if before else "", args.tables,
                " (now, and before: another checkout run beside it)" if before else "", CHUTE), ""]
    # a table not asked for keeps its section from the file's last version
    headings = {"1": "## Dense flow", "2": "## O(N)", "3": "## Seed 003's drum", "4": "## The machine's two cores"}
    out = os.path.join(ROOT, "doc", "benchmarks", "dem.md")
    previous = open(out).read().split("\n") if os.path.exists(out) else []
    kept = {}
    for table, heading in headings.items():
        start = next((k for k, line in enumerate(previous) if line.startswith(heading)), None)
        if start is not None:
            end = next((k for k in range(start + 1, len(previous)) if previous[k].startswith("## ")), len(previous))
            kept[table] = previous[start:end]
    asked = args.tables.split(",")
    if set(kept) - set(asked):
        head[2] += " Tables %s are kept from the file's previous run." % ", ".join(sorted(set(kept) - set(asked)))
    done = {}
    for table in asked:
        done[table] = {"1": dense_flow, "2": scaling, "3": drum, "4": two_cores}[table](before) + [""]
        body = []
        for t in sorted(headings):
            body += done.get(t, kept.get(t, []))
        write_benchmark("dem", head + body)


if __name__ == "__main__":
    main()
