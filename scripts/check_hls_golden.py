#!/usr/bin/python3
"""Regenerates the hand-off golden data into a scratch directory and compares it with the committed
data/golden/: the committed files must be what the generator (testbench/handoff/golden/make_golden.cpp)
produces for the current shipped-top list, so golden data can never silently go stale or be hand-edited.

Comparison: same top directories, files, entry names and counts; numbers equal to a relative 1e-9
(the generator is deterministic; the slack only absorbs last-bit differences of another libm/Eigen build
in the reference minimiser, far below every testbench tolerance).

Usage: check_hls_golden.py --tool lmhls_handoff_golden --list shipped_tops.txt --golden data/golden --work DIR
                           [--only TOP]
"""

import argparse
import os
import shutil
import subprocess
import sys

RTOL = 1e-9


def parse(path):
    entries, tokens = {}, []
    for line in open(path, encoding="utf-8"):
        tokens += line.split("#", 1)[0].split()
    k = 0
    while k < len(tokens):
        name, count = tokens[k], int(tokens[k + 1])
        entries[name] = [float(v) for v in tokens[k + 2:k + 2 + count]]
        k += 2 + count
    return entries


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tool", required=True)
    ap.add_argument("--list", required=True)
    ap.add_argument("--golden", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--only", help="compare this top only")
    args = ap.parse_args()
    if os.path.isdir(args.work):
        shutil.rmtree(args.work)
    proc = subprocess.run([args.tool, args.list, args.work], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True)
    print(proc.stdout, end="")
    if proc.returncode != 0:
        print("check_hls_golden: the generator failed (exit %d)" % proc.returncode)
        return 1
    problems = []
    fresh_tops = sorted(t for t in os.listdir(args.work) if args.only in (None, t))
    for top in fresh_tops:
        for f in sorted(os.listdir(os.path.join(args.work, top))):
            committed = os.path.join(args.golden, top, f)
            if not os.path.isfile(committed):
                problems.append("%s/%s: not committed (run scripts/make_handoff_golden.sh)" % (top, f))
                continue
            try:
                a, b = parse(committed), parse(os.path.join(args.work, top, f))
            except (ValueError, IndexError):
                problems.append("%s/%s: malformed (an entry's count does not match its values)" % (top, f))
                continue
            if sorted(a) != sorted(b):
                problems.append("%s/%s: entries differ: %s vs %s" % (top, f, sorted(a), sorted(b)))
                continue
            for name in a:
                if len(a[name]) != len(b[name]):
                    problems.append("%s/%s: '%s' has %d values, the generator writes %d" %
                                    (top, f, name, len(a[name]), len(b[name])))
                    continue
                for k, (x, y) in enumerate(zip(a[name], b[name])):
                    if abs(x - y) > RTOL * max(abs(x), abs(y)):
                        problems.append("%s/%s: '%s'[%d] = %.17g, the generator writes %.17g" % (top, f, name, k, x, y))
                        break
    for p in problems:
        print("check_hls_golden: " + p)
    if problems:
        return 1
    print("check_hls_golden: data/golden matches the generator for %d top(s)" % len(fresh_tops))
    return 0


if __name__ == "__main__":
    sys.exit(main())
