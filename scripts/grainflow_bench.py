"""Shared by the benchmark scripts: run `build/grainflow run` on a prm of the
repository with entries overridden, on 1 or 2 MPI ranks, in a fresh
temporary output directory."""
import os
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "grainflow")
# as root, Open MPI needs --allow-run-as-root, and 2 ranks on 2 cores
# --oversubscribe
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]


def block(path, value):
    """'A/B/entry' -> the nested subsections setting entry = value; appended
    to a prm, it overrides an earlier setting of the same entry."""
    parts = path.split("/")
    text = "".join(f"subsection {p}\n" for p in parts[:-1])
    text += f"set {parts[-1]} = {value}\n" + "end\n" * (len(parts) - 1)
    return text


def run_case(prm, overrides, ranks=1, fields=False, checkout=ROOT):
    """Returns (completed process, output directory, wall seconds). Field
    output is off unless asked for, so that the timing is the solver's.
    `checkout`: another built checkout of grainflow (the "before" of a
    benchmark), whose own prm file and build/grainflow are run."""
    with open(os.path.join(checkout, prm)) as f:
        text = f.read()
    out = tempfile.mkdtemp(prefix="grainflow-bench-")
    text += block("Output/Directory", out)
    if not fields:
        text += block("Output/VTU", "false") + block("Output/HDF5", "false")
        text += block("Output/Profiles", "false")
    for k, v in overrides.items():
        text += block(k, v)
    path = os.path.join(out, "case.prm")
    with open(path, "w") as f:
        f.write(text)
    exe = os.path.join(checkout, "build", "grainflow")
    cmd = (MPI if ranks == 2 else []) + [exe, "run", path]
    start = time.time()
    log = subprocess.run(cmd, capture_output=True, text=True)
    return log, out, time.time() - start


def run_dem(prm, overrides, checkout=ROOT):
    """`grainflow dem` on a prm of `checkout` with entries overridden
    ({path: value}), output in a fresh temporary directory. Returns (log,
    output directory, wall seconds); a failed run raises."""
    out = tempfile.mkdtemp(prefix="grainflow-dem-bench-")
    text = open(os.path.join(checkout, prm)).read()
    for path, value in list(overrides.items()) + [("DEM/Output/Directory", out)]:
        text += block(path, value)
    path = os.path.join(out, "case.prm")
    open(path, "w").write(text)
    start = time.time()
    exe = os.path.join(checkout, "build", "grainflow")
    log = subprocess.run([exe, "dem", path], capture_output=True, text=True, check=True).stdout
    return log, out, time.time() - start


READING = "## Reading the tables"


def write_benchmark(name, lines, folder="benchmarks"):
    """Write doc/FOLDER/NAME.md from the generated lines, keeping the
    hand-written reading of an earlier version (from READING on): it
    survives a re-run, to be checked against the new numbers."""
    out = os.path.join(ROOT, "doc", folder, name + ".md")
    previous = open(out).read() if os.path.exists(out) else ""
    if READING in previous:
        lines = lines + ["", previous[previous.index(READING):].rstrip("\n")]
    open(out, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
