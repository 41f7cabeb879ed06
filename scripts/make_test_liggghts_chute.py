#!/usr/bin/env python3
"""tests/data/liggghts_chute_24deg: the frames of the last 0.195 s to 6 s,
10 ms apart (LIGGGHTS writes 19: nearly independent samples of the
developed flow), of LIGGGHTS's dumps of the small periodic chute at 24 deg, developed from the
grains grainflow inserts (scripts/liggghts_chute.py), with the input and
data files LIGGGHTS ran. `DumpReader.ReplaysADevelopedLiggghtsChute` samples
them through grainflow's coarse graining and holds the stresses to the
chute's momentum balance.

  scripts/make_test_liggghts_chute.py [--exe build/grainflow]
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from grainflow_bench import EXE, ROOT  # noqa: E402

TARGET = os.path.join(ROOT, "tests", "data", "liggghts_chute_24deg")
FRAMES, INTERVAL, END = 20, 1e-2, 6.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--exe", default=EXE)
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="liggghts-test-chute-")
    start = END - (FRAMES - 0.5) * INTERVAL
    subprocess.run([sys.executable,
                    os.path.join(ROOT, "scripts", "liggghts_chute.py"),
                    "--output", work, "--angle", "24",
                    "--end-time", str(END), "--averaging-start", "3",
                    "--dump-start", f"{start:.6g}",
                    "--interval", str(INTERVAL), "--exe", args.exe],
                   check=True)
    shutil.rmtree(TARGET, ignore_errors=True)
    os.makedirs(TARGET)
    for name in ("in.chute", "data.chute", "dump.grains", "dump.contacts",
                 "dem_parameters.prm"):
        shutil.copy(os.path.join(work, name), TARGET)
    shutil.rmtree(work)
    print("wrote", TARGET)


if __name__ == "__main__":
    main()
