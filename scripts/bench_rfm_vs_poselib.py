#!/usr/bin/env python3
"""Time per fundamental-matrix refinement: lmhls (C-simulation of the stream kernel, double and float)
against PoseLib's refine_fundamental, in one process, on the same data, from the same start, to the
same minimum.

Data: the synthetic two-view sets of the tests (0.5 px noise, seed = n) at 20, 96, 573 and 2000 matches,
made by lmhls itself (lmhls_bench_problem), start = the normalised 8-point F.
Objective: the Sampson distance in pixels. PoseLib minimises the Sampson distance of the points it is
given; we give it the points shifted to each image's centroid and scaled by ONE common factor, which
scales every Sampson distance by that factor and so leaves the minimiser unchanged (the same minimum as
pixel Sampson, which lmhls minimises with residual=Sampson). PoseLib: TRIVIAL loss, default options.
The normalisation for PoseLib happens outside its timed call; lmhls normalises inside its call.
Timing: the three refinements are interleaved, REPS times each; minimum and median per refinement.

Usage: bench_rfm_vs_poselib.py LIBLMHLS_RFM_BENCH.so [--reps 201]
Exit 0 also when poselib is missing (it says so); 2 on a usage error."""
import argparse
import ctypes
import statistics
import sys
import time

import numpy as np


def sampson_cost(F, m):
    x1 = np.c_[m[:, 0:2], np.ones(len(m))]
    x2 = np.c_[m[:, 2:4], np.ones(len(m))]
    l2 = x1 @ F.T
    l1 = x2 @ F
    r = np.sum(x2 * l2, axis=1)
    return float(np.sum(r * r / (l1[:, 0] ** 2 + l1[:, 1] ** 2 + l2[:, 0] ** 2 + l2[:, 1] ** 2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("lib")
    ap.add_argument("--reps", type=int, default=201)
    ap.add_argument("--sizes", default="20,96,573,2000")
    a = ap.parse_args()
    try:
        lib = ctypes.CDLL(a.lib)
    except OSError as e:
        print("bench_rfm_vs_poselib: cannot load %s: %s" % (a.lib, e), file=sys.stderr)
        return 2
    try:
        import poselib
    except ImportError:
        print("poselib (PyPI) is not installed: no PoseLib comparison (python3 -m pip install poselib)")
        return 0
    dp = ctypes.POINTER(ctypes.c_double)
    ip = ctypes.POINTER(ctypes.c_int)
    lib.lmhls_bench_problem.argtypes = [ctypes.c_int, dp, dp]
    lib.lmhls_bench_refine.argtypes = [dp, ctypes.c_int, dp, ctypes.c_int, ctypes.c_int, dp, ip]
    version = getattr(poselib, "__version__", "?")
    print("PoseLib %s refine_fundamental (TRIVIAL loss) vs lmhls refine_fundamental (stream, Sampson), same"
          " data, start and objective; %d interleaved runs each, times in microseconds" % (version, a.reps))
    print("%6s | %9s %9s %5s | %9s %9s %5s | %9s %9s %5s | %8s %8s | %10s %10s" % (
        "n", "poselib", "median", "iter", "lm/dbl", "median", "iter", "lm/flt", "median", "iter",
        "dbl/pl", "flt/dbl", "dC dbl", "dC flt"))
    for n in [int(s) for s in a.sizes.split(",")]:
        m = np.zeros((n, 4))
        F0 = np.zeros(9)
        if lib.lmhls_bench_problem(n, m.ctypes.data_as(dp), F0.ctypes.data_as(dp)) != 0:
            print("bench_rfm_vs_poselib: no problem of %d matches" % n, file=sys.stderr)
            return 2
        F0 = F0.reshape(3, 3)
        # One common scale for both images: Sampson distances scale uniformly, the minimiser is unchanged.
        c1, c2 = m[:, 0:2].mean(axis=0), m[:, 2:4].mean(axis=0)
        d = 0.5 * (np.linalg.norm(m[:, 0:2] - c1, axis=1).mean() + np.linalg.norm(m[:, 2:4] - c2, axis=1).mean())
        s = np.sqrt(2.0) / d
        T1 = np.array([[s, 0, -s * c1[0]], [0, s, -s * c1[1]], [0, 0, 1]])
        T2 = np.array([[s, 0, -s * c2[0]], [0, s, -s * c2[1]], [0, 0, 1]])
        p1 = np.ascontiguousarray((m[:, 0:2] - c1) * s)
        p2 = np.ascontiguousarray((m[:, 2:4] - c2) * s)
        G0 = np.linalg.inv(T2).T @ F0 @ np.linalg.inv(T1)
        G0 /= np.linalg.norm(G0)
        Fout = np.zeros(9)
        info = np.zeros(3, dtype=np.int32)
        t = {"pl": [], "d": [], "f": []}
        it = {}
        Fres = {}
        mp, F0p, Fp, infp = m.ctypes.data_as(dp), F0.ravel().copy(), Fout.ctypes.data_as(dp), info.ctypes.data_as(ip)
        F0pp = F0p.ctypes.data_as(dp)
        for _ in range(a.reps):
            t0 = time.perf_counter_ns()
            G, pinfo = poselib.refine_fundamental(p1, p2, G0, {})
            t1 = time.perf_counter_ns()
            t["pl"].append((t1 - t0) / 1e3)
            it["pl"] = pinfo.get("iterations", -1)
            Fres["pl"] = T2.T @ G @ T1
            for key, prec in (("d", 0), ("f", 1)):
                t0 = time.perf_counter_ns()
                status = lib.lmhls_bench_refine(mp, n, F0pp, 1, prec, Fp, infp)
                t1 = time.perf_counter_ns()
                t[key].append((t1 - t0) / 1e3)
                if status == 2:
                    print("bench_rfm_vs_poselib: lmhls failed on %d matches" % n, file=sys.stderr)
                    return 1
                it[key] = int(info[0])
                Fres[key] = Fout.reshape(3, 3).copy()
        c_pl = sampson_cost(Fres["pl"], m)
        mins = {k: min(v) for k, v in t.items()}
        med = {k: statistics.median(v) for k, v in t.items()}
        print("%6d | %9.1f %9.1f %5d | %9.1f %9.1f %5d | %9.1f %9.1f %5d | %8.2f %8.2f | %10.1e %10.1e" % (
            n, mins["pl"], med["pl"], it["pl"], mins["d"], med["d"], it["d"], mins["f"], med["f"], it["f"],
            mins["d"] / mins["pl"], mins["f"] / mins["d"], (sampson_cost(Fres["d"], m) - c_pl) / c_pl,
            (sampson_cost(Fres["f"], m) - c_pl) / c_pl))
    print("dbl/pl, flt/dbl: ratios of the minima; dC: (Sampson cost of lmhls's F - PoseLib's) / PoseLib's, pixels")
    return 0


if __name__ == "__main__":
    sys.exit(main())
