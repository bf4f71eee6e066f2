#!/usr/bin/env python3
"""Runs the same Google Benchmark program from two builds in turn and prints,
per benchmark, the median of each and after/before.

  benchmarks/compare_builds.py [--runs N] BEFORE AFTER [BENCHMARK ARGS...]

BEFORE and AFTER are the program as built from two commits (for example a
git worktree of the older commit built into its own folder). The two are
interleaved, N times each (default 3), so load on the machine falls on both
alike. CPU time is compared, real time for benchmarks registered with
UseRealTime (their names end in /real_time: the multi-threaded ones).
Lines a program prints that start with "ratio" are shown from its last run.
"""
import argparse
import re
import statistics
import subprocess
import sys

ROW = re.compile(r"^(BM_\S+)\s+([\d.]+) (ns|us|ms|s)\s+([\d.]+) (ns|us|ms|s)\s+\d+")
COLOUR = re.compile(r"\x1b\[[0-9;]*m")
MICROSECONDS = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def run(program, args):
    """{benchmark: time [us]} and the ratio lines of one run."""
    done = subprocess.run([program] + args, capture_output=True, text=True, check=True)
    times, ratios = {}, []
    for line in COLOUR.sub("", done.stdout).splitlines():
        m = ROW.match(line)
        if m:
            real = m.group(1).endswith("/real_time")
            value, unit = (m.group(2), m.group(3)) if real else (m.group(4), m.group(5))
            times[m.group(1)] = float(value) * MICROSECONDS[unit]
        elif line.startswith("ratio"):
            ratios.append(line)
    return times, ratios


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("args", nargs=argparse.REMAINDER)
    a = parser.parse_args(argv)
    if a.runs < 1:
        parser.error("--runs must be at least 1")
    samples = {"before": {}, "after": {}}
    last_ratios = {}
    for _ in range(a.runs):
        for side, program in (("before", a.before), ("after", a.after)):
            times, ratios = run(program, a.args)
            for name, t in times.items():
                samples[side].setdefault(name, []).append(t)
            last_ratios[side] = ratios
    for name, before in samples["before"].items():
        after = samples["after"].get(name)
        if not after:
            continue
        b, f = statistics.median(before), statistics.median(after)
        print("%-36s before %12.3f us  after %12.3f us  after/before %.3f" % (name, b, f, f / b))
    for side in ("before", "after"):
        for line in last_ratios.get(side, []):
            print("%s: %s" % (side, line))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
