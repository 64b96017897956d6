#!/usr/bin/env python3
"""PoseLib's robust fundamental matrix on a match file, once per RANSAC seed: the peer column of
scripts/eval_pairs.sh (lmhls_eval_pairs --poselib).

    poselib_fundamental.py MATCHES [--seeds N] [--threshold PX]

MATCHES holds one 'x1 y1 x2 y2' per line (pixels). For each seed 0..N-1 this calls
poselib.estimate_fundamental(x1, x2, {"max_epipolar_error": PX, "seed": seed}, {}) -- LO-RANSAC with MSAC
scoring and a Sampson-error LM on the inliers, PoseLib's defaults otherwise -- and prints one JSON object:
{"poselib": VERSION, "F": [[9 numbers, row-major] or null per seed], "inliers": [...]}. A seed for which
PoseLib returns no model gets null. Exit 3 with one line on stderr when PoseLib is not installed.
"""
import argparse
import json
import sys


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("matches")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--threshold", type=float, default=1.0, help="max_epipolar_error, pixels")
    args = parser.parse_args()
    try:
        import numpy as np
        import poselib
    except ImportError as e:
        print(f"poselib_fundamental: {e.name} is not installed (pip install poselib)", file=sys.stderr)
        return 3
    try:
        rows = np.loadtxt(args.matches, comments="#", ndmin=2)
    except (OSError, ValueError) as e:
        print(f"poselib_fundamental: {args.matches}: {e}", file=sys.stderr)
        return 2
    if rows.shape[1] != 4:
        print(f"poselib_fundamental: {args.matches}: rows of {rows.shape[1]} numbers, need x1 y1 x2 y2",
              file=sys.stderr)
        return 2
    x1, x2 = np.ascontiguousarray(rows[:, 0:2]), np.ascontiguousarray(rows[:, 2:4])
    fs, inliers = [], []
    for seed in range(max(1, args.seeds)):
        F, info = poselib.estimate_fundamental(x1, x2, {"max_epipolar_error": args.threshold, "seed": seed}, {})
        F = np.asarray(F, dtype=float)
        ok = F.shape == (3, 3) and np.all(np.isfinite(F)) and np.linalg.norm(F) > 0
        fs.append(F.reshape(9).tolist() if ok else None)
        inliers.append(int(info.get("num_inliers", 0)) if ok else 0)
    version = getattr(poselib, "__version__", "unknown")
    json.dump({"poselib": version, "F": fs, "inliers": inliers}, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
