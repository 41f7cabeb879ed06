#!/usr/bin/env python3
"""Mutate every shipped parameter file (prm/*.prm) with a fixed seed and
hold `grainflow check` to the bad-input contract on each mutant: exit
status 0 or 2 only, a `grainflow: error:` message with every 2, and nothing
written. The mutations: a number made negative, zero, huge, overflowing,
denormal, NaN, infinite or text; a line deleted or duplicated; an `end`
dropped or added; the file truncated; garbage bytes inserted.

  tests/fuzz/fuzz_parameter_files.py GRAINFLOW [--mutants 240] [--seed 1]
      [--jobs 2]

Prints the totals by verdict; exit status 1 if any mutant broke the
contract (each is printed with its mutation and its output).
"""
import argparse
import concurrent.futures
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
NUMBER = re.compile(r"(?<![\w.])[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(?![\w.])")
VALUES = ["-1", "0", "1e308", "1e400", "1e-320", "nan", "inf", "-inf",
          "abc", "", "2147483648", "1e20", "-0", "30", "100000"]


def command_of(text):
    if re.search(r"^subsection DEM", text, re.M):
        return "dem"
    if re.search(r"^subsection Calibration", text, re.M):
        return "calibrate"
    return "run"


def with_absolute_includes(text):
    """includes are relative to the repository root; the mutant runs
    elsewhere"""
    return re.sub(r"^(\s*include\s+)(\S+)",
                  lambda m: m.group(1) + (m.group(2) if os.path.isabs(
                      m.group(2)) else os.path.join(ROOT, m.group(2))),
                  text, flags=re.M)


def mutate(text, rng):
    """(mutated text, description)"""
    lines = text.split("\n")
    kind = rng.choice(["number", "number", "number", "number", "delete",
                       "duplicate", "drop end", "add end", "truncate",
                       "garbage"])
    if kind == "number":
        candidates = [k for k, l in enumerate(lines)
                      if l.strip().startswith("set ") and NUMBER.search(
                          l.split("=", 1)[-1])]
        if candidates:
            k = rng.choice(candidates)
            name, _, value = lines[k].partition("=")
            matches = list(NUMBER.finditer(value))
            m = rng.choice(matches)
            new = rng.choice(VALUES)
            lines[k] = name + "=" + value[:m.start()] + new + value[m.end():]
            return "\n".join(lines), f"line {k + 1}: number -> '{new}'"
        kind = "delete"
    if kind == "delete":
        k = rng.randrange(len(lines))
        del lines[k]
        return "\n".join(lines), f"line {k + 1} deleted"
    if kind == "duplicate":
        k = rng.randrange(len(lines))
        lines.insert(k, lines[k])
        return "\n".join(lines), f"line {k + 1} duplicated"
    if kind == "drop end":
        ends = [k for k, l in enumerate(lines) if l.strip() == "end"]
        if ends:
            k = rng.choice(ends)
            del lines[k]
            return "\n".join(lines), f"'end' of line {k + 1} dropped"
        kind = "add end"
    if kind == "add end":
        k = rng.randrange(len(lines) + 1)
        lines.insert(k, "end")
        return "\n".join(lines), f"'end' added at line {k + 1}"
    if kind == "truncate":
        n = rng.randrange(len(text) + 1)
        return text[:n], f"truncated at byte {n}"
    k = rng.randrange(len(text) + 1)
    junk = "".join(chr(rng.randrange(1, 256)) for _ in range(rng.randint(1, 8)))
    return text[:k] + junk + text[k:], f"{len(junk)} garbage bytes at {k}"


def check(grainflow, source, text, description, timeout):
    work = tempfile.mkdtemp(prefix="grainflow-fuzz-")
    try:
        path = os.path.join(work, "mutant.prm")
        with open(path, "w", encoding="latin-1") as f:
            f.write(text)
        try:
            run = subprocess.run([grainflow, "check", command_of(text), path],
                                 cwd=work, capture_output=True,
                                 timeout=timeout)
            status, out, err = run.returncode, run.stdout, run.stderr
        except subprocess.TimeoutExpired:
            status, out, err = "timeout", b"", b""
        written = sorted(set(os.listdir(work)) - {"mutant.prm"})
        problems = []
        if status not in (0, 2):
            problems.append(f"exit status {status}")
        if status == 2 and b"grainflow: error:" not in err:
            problems.append("exit 2 without a message")
        if written:
            problems.append(f"wrote {written}")
        return (source, description, status, problems,
                err.decode("latin-1")[-600:])
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("grainflow")
    parser.add_argument("--mutants", type=int, default=240)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60.)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    sources = sorted(os.path.join(ROOT, "prm", n)
                     for n in os.listdir(os.path.join(ROOT, "prm"))
                     if n.endswith(".prm"))
    texts = {s: with_absolute_includes(open(s).read()) for s in sources}
    mutants = []
    for k in range(args.mutants):
        source = sources[k % len(sources)]
        text, description = mutate(texts[source], rng)
        mutants.append((os.path.relpath(source, ROOT), text, description))
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(
            lambda m: check(os.path.abspath(args.grainflow), *m,
                            args.timeout), mutants))
    verdicts = {}
    failures = [r for r in results if r[3]]
    for r in results:
        verdicts[str(r[2])] = verdicts.get(str(r[2]), 0) + 1
    print(f"{len(results)} mutants of {len(sources)} parameter files "
          f"(seed {args.seed}): " + ", ".join(
              f"exit {v}: {n}" for v, n in sorted(verdicts.items())))
    for source, description, status, problems, err in failures:
        print(f"BROKEN {source}, {description}: {'; '.join(problems)}\n"
              f"  {err.strip()}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
