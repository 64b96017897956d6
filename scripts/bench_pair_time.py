#!/usr/bin/env python3
"""End-to-end time of `lmhls refine IMG1 IMG2` against OpenCV's own pipeline on one thread (imread, SIFT 8000,
FLANN, ratio 0.8, USAC_MAGSAC; `bench_pair_vs_opencv --opencv-once`), each started as a fresh process, as a
user starts them, in turn A B A B ... after one warm-up each (page cache). Prints per command the median,
min and max wall seconds, the median of the run-by-run ratio (drift of a shared machine's speed cancels in
it) and the median of our per-stage timings (`--json` timings_ms).

Usage: scripts/bench_pair_time.py IMG1 IMG2 [--runs 7] [--build build] [-- extra lmhls refine options]
Default pair: fountain-P11 0004/0005 of ../shared/data (6.3 MP), skipped with a message when absent.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    t = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t
    if p.returncode != 0:
        sys.exit("bench_pair_time: %s exited %d: %s" % (cmd[0], p.returncode, p.stderr.strip()[-300:]))
    return wall, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("images", nargs="*")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--build", default=os.environ.get("LMHLS_BUILD_DIR", os.path.join(ROOT, "build")))
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:  # everything after it goes to lmhls refine (e.g. -- --max-size 0)
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    args = ap.parse_args(argv)
    if not args.images:
        d = os.path.join(os.environ.get("LMHLS_DATA_DIR", os.path.join(ROOT, "..", "shared", "data")),
                         "pairs", "fountain-P11", "images")
        args.images = [os.path.join(d, "0004.jpg"), os.path.join(d, "0005.jpg")]
        if not all(os.path.exists(p) for p in args.images):
            print("bench_pair_time: %s not found (real pairs are not part of the repository): skipping" % d)
            return 0
    if len(args.images) != 2:
        sys.exit("bench_pair_time: give two images")
    ours = [os.path.join(args.build, "host", "lmhls"), "refine", *args.images, "--json", *extra]
    peer = [os.path.join(args.build, "benchmarks", "image", "bench_pair_vs_opencv"), "--opencv-once", *args.images]
    for c in (ours, peer):
        if not os.access(c[0], os.X_OK):
            sys.exit("bench_pair_time: %s not built (cmake --build %s --target lmhls bench_pair_vs_opencv)"
                     % (c[0], args.build))
    run(ours)
    run(peer)
    t_ours, t_peer, stages = [], [], {}
    for _ in range(args.runs):
        w, out = run(ours)
        t_ours.append(w)
        for k, v in json.loads(out)["timings_ms"].items():
            stages.setdefault(k, []).append(v)
        t_peer.append(run(peer)[0])
    ratio = [a / b for a, b in zip(t_ours, t_peer)]
    print("pair %s / %s, %d runs each, in turn, fresh processes" % (args.images[0], args.images[1], args.runs))
    for name, v in (("lmhls refine (end to end)", t_ours), ("OpenCV SIFT+FLANN+MAGSAC, 1 thread", t_peer)):
        print("%-36s median %.3f s (min %.3f, max %.3f)" % (name, statistics.median(v), min(v), max(v)))
    print("%-36s median %.3f (min %.3f, max %.3f)" % ("ratio lmhls / OpenCV (run by run)", statistics.median(ratio),
                                                     min(ratio), max(ratio)))
    print("lmhls stages, median ms: " + ", ".join("%s %.0f" % (k, statistics.median(v)) for k, v in stages.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
