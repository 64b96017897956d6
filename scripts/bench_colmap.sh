#!/usr/bin/env bash
# COLMAP pipeline with COLMAP's own two-view verification vs `lmhls colmap verify`, and colmap
# bundle_adjuster vs `lmhls ba --colmap-model`, side by side on one image folder (docs/colmap.md).
#
#   scripts/bench_colmap.sh IMAGE_DIR [--truth DIR] [options]    photos; DIR holds IMAGE_NAME.camera (Strecha)
#   scripts/bench_colmap.sh --rendered [options]                 the six rendered views of the tests, with truth
# options:
#   --max-image-size PX   SIFT on images downscaled to PX (COLMAP's SiftExtraction.max_image_size; keypoints stay in
#                         the original pixels, so the true cameras still apply). Default 3200 (COLMAP's).
#   --camera-model M      COLMAP camera model of the extraction (default RADIAL); both bundle adjusters refine what
#                         the model has (f and its radial terms) with the principal point held, COLMAP's defaults
#   --single-camera       one camera shared by every image (COLMAP's ImageReader.single_camera); both adjusters
#                         refine one f (and distortion) for all images
#   --repeats N           timing repeats, medians printed (default 3)
#   --threads N           threads for COLMAP and --jobs of lmhls (default 1)
#   --work DIR            keep the work folder (default: a temporary one, removed)
#   --known-intrinsics    one PINHOLE camera with K of the first .camera file of --truth (used as given), a focal
#                         prior (so verification may classify pairs CALIBRATED), intrinsics held fixed by the
#                         mapper and by both bundle adjusters (refine_focal_length / --refine-focal-length 0).
# Environment: LMHLS_BUILD_DIR (default build/). Needs colmap (scripts/setup.sh installs it) and python3.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
export LMHLS_ROOT="$root" LMHLS_BUILD="${LMHLS_BUILD_DIR:-$root/build}" QT_QPA_PLATFORM=offscreen
command -v colmap >/dev/null || { echo "bench_colmap: colmap not found (scripts/setup.sh installs it)" >&2; exit 3; }
for t in "$LMHLS_BUILD/host/lmhls" "$LMHLS_BUILD/host/colmap/lmhls_render_views"; do
  [ -x "$t" ] || { echo "bench_colmap: $t not built (cmake --build $LMHLS_BUILD --target lmhls lmhls_render_views)" >&2; exit 3; }
done
exec python3 - "$@" <<'PY'
import argparse, json, os, re, shutil, sqlite3, statistics, subprocess, sys, tempfile, time

p = argparse.ArgumentParser(prog="bench_colmap.sh")
p.add_argument("images", nargs="?")
p.add_argument("--truth")
p.add_argument("--rendered", action="store_true")
p.add_argument("--max-image-size", type=int, default=3200)
p.add_argument("--camera-model", default="RADIAL")
p.add_argument("--repeats", type=int, default=3)
p.add_argument("--threads", type=int, default=1)
p.add_argument("--work")
p.add_argument("--known-intrinsics", action="store_true")
p.add_argument("--single-camera", action="store_true")
a = p.parse_args()
build = os.environ["LMHLS_BUILD"]
lmhls = os.path.join(build, "host", "lmhls")
work = a.work or tempfile.mkdtemp(prefix="bench_colmap_")
os.makedirs(work, exist_ok=True)

def sh(cmd, **kw):
    t = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"bench_colmap: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip().splitlines()[-1:]}")
    return r, time.perf_counter() - t

if a.rendered:
    images, truth = os.path.join(work, "images"), os.path.join(work, "truth")
    os.makedirs(images, exist_ok=True); os.makedirs(truth, exist_ok=True)
    sh([os.path.join(build, "host", "colmap", "lmhls_render_views"), images, "--cameras", truth])
else:
    if not a.images: sys.exit("bench_colmap: give IMAGE_DIR or --rendered")
    images, truth = a.images, a.truth
T = str(a.threads)

# Features and raw matches once; COLMAP's matcher also verifies (that database is the COLMAP-verification one).
base = os.path.join(work, "matched.db")
for f in (base, base + "-wal", base + "-shm"):
    if os.path.exists(f): os.remove(f)
camera_args, mapper_args = ["--ImageReader.camera_model", a.camera_model], []
# What both bundle adjusters refine besides poses and points: COLMAP's defaults, or nothing with known intrinsics.
colmap_refine, lmhls_refine = [], []
if a.single_camera:
    camera_args += ["--ImageReader.single_camera", "1"]
    a.camera_model += ", one camera shared by all images"
if a.known_intrinsics:
    if not truth: sys.exit("bench_colmap: --known-intrinsics needs --truth DIR")
    first = sorted(f for f in os.listdir(truth) if f.endswith(".camera"))[0]
    K = [float(v) for v in open(os.path.join(truth, first)).read().split()[:9]]
    camera_args = ["--ImageReader.camera_model", "PINHOLE", "--ImageReader.single_camera", "1",
                   "--ImageReader.camera_params", f"{K[0]},{K[4]},{K[2]},{K[5]}"]
    mapper_args = ["--Mapper.ba_refine_focal_length", "0", "--Mapper.ba_refine_extra_params", "0"]
    colmap_refine = ["--BundleAdjustment.refine_focal_length", "0", "--BundleAdjustment.refine_extra_params", "0"]
    lmhls_refine = ["--refine-focal-length", "0", "--refine-extra-params", "0"]
    a.camera_model = f"PINHOLE from {first} (fixed)"
sh(["colmap", "feature_extractor", "--database_path", base, "--image_path", images, *camera_args,
    "--SiftExtraction.use_gpu", "0", "--SiftExtraction.max_image_size", str(a.max_image_size),
    "--SiftExtraction.num_threads", T])
sh(["colmap", "exhaustive_matcher", "--database_path", base, "--SiftMatching.use_gpu", "0",
    "--SiftMatching.num_threads", T])

def fresh_copy(name):
    path = os.path.join(work, name)
    shutil.copyfile(base, path)
    return path

def verify_colmap(rep):
    # COLMAP's verification alone: with the geometries deleted, exhaustive_matcher re-verifies the stored
    # raw matches of every pair and matches nothing again.
    db = fresh_copy(f"colmap_{rep}.db")
    c = sqlite3.connect(db); c.execute("DELETE FROM two_view_geometries"); c.commit(); c.close()
    _, t = sh(["colmap", "exhaustive_matcher", "--database_path", db, "--SiftMatching.use_gpu", "0",
               "--SiftMatching.num_threads", T])
    return db, t

def verify_lmhls(rep):
    db = fresh_copy(f"lmhls_{rep}.db")
    _, t = sh([lmhls, "colmap", "verify", "--database", db, "--jobs", T, "--quiet"])
    return db, t

def model_stats(model):
    r, _ = sh(["colmap", "model_analyzer", "--path", model])
    text = r.stdout + r.stderr
    get = lambda key: float(re.search(key + r":\s*([0-9.]+)", text).group(1))
    j = json.loads(sh([lmhls, "ba", "--colmap-model", model, "--max-iterations", "0", "--json", "--quiet"])[0].stdout)
    s = {"registered": int(get("Registered images")), "points": int(get("Points")),
         "track": get("Mean track length"), "error": j["initial_mean_reprojection_error_px"]}
    if truth:
        s["pose"] = json.loads(sh([lmhls, "colmap", "evaluate", "--model", model, "--truth", truth])[0].stdout)
    return s

n_images = len([f for f in os.listdir(images) if not f.startswith(".")])
rows = {}
for name, verify in (("colmap verification", verify_colmap), ("lmhls colmap verify", verify_lmhls)):
    runs = [verify(rep) for rep in range(a.repeats)]
    db = runs[0][0]
    out = os.path.join(work, "sparse_" + name.split()[0])
    shutil.rmtree(out, ignore_errors=True); os.makedirs(out)
    sh(["colmap", "mapper", "--database_path", db, "--image_path", images, "--output_path", out,
        "--Mapper.num_threads", T, *mapper_args])
    models = sorted(d for d in os.listdir(out) if os.path.isdir(os.path.join(out, d)))
    if not models: sys.exit(f"bench_colmap: the mapper built no model from the {name} database")
    # The largest model counts (COLMAP may split a scene).
    best = max(models, key=lambda d: model_stats(os.path.join(out, d))["registered"])
    model = os.path.join(out, best)
    rows[name] = dict(model_stats(model), verify_s=statistics.median(t for _, t in runs), model=model,
                      models=len(models), db=db)

# Bundle adjustment of each mapper model: colmap bundle_adjuster vs lmhls ba, both as whole processes
# (read model, adjust, write model), and their solvers alone (COLMAP's report, lmhls's time_s). Errors recomputed from the written geometry by the same code.
for name, row in rows.items():
    tc, tl, sc, sl, ec, el = [], [], [], [], None, None
    for rep in range(a.repeats):
        oc, ol = os.path.join(work, f"ba_colmap_{rep}"), os.path.join(work, f"ba_lmhls_{rep}")
        for d in (oc, ol): shutil.rmtree(d, ignore_errors=True)
        os.makedirs(oc)
        rc, t = sh(["colmap", "bundle_adjuster", "--input_path", row["model"], "--output_path", oc, *colmap_refine])
        tc.append(t)
        # Its solver's own time: the "Time : X [s]" line of COLMAP's bundle adjustment report.
        sc.append(float(re.search(r"Time\s*:\s*([0-9.eE+-]+)\s*\[s\]", rc.stdout + rc.stderr).group(1)))
        r, t = sh([lmhls, "ba", "--colmap-model", row["model"], "--out", ol, "--max-iterations", "100", "--json", "--quiet",
                   *lmhls_refine])
        tl.append(t)
        jl = json.loads(r.stdout)
        sl.append(jl["time_s"])  # the adjuster's run, set-up included, without reading and writing the model
        jc = json.loads(sh([lmhls, "ba", "--colmap-model", oc, "--max-iterations", "0", "--json", "--quiet"])[0].stdout)
        el, cl = jl["final_mean_reprojection_error_px"], jl["final_cost"]
        ec, cc = jc["initial_mean_reprojection_error_px"], jc["initial_cost"]
    row.update(ba_colmap_s=statistics.median(tc), ba_lmhls_s=statistics.median(tl), ba_colmap_err=ec, ba_lmhls_err=el,
               ba_colmap_solver_s=statistics.median(sc), ba_lmhls_solver_s=statistics.median(sl),
               ba_colmap_cost=cc, ba_lmhls_cost=cl)

print(f"bench_colmap: {images} ({n_images} images), camera model {a.camera_model}, SIFT max size {a.max_image_size}, "
      f"{a.threads} thread(s), medians of {a.repeats}; {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}, shared machine")
names = list(rows)
def line(label, fn):
    print(f"{label:<40}" + "".join(f"{fn(rows[n]):>24}" for n in names))
print(f"{'':<40}" + "".join(f"{n:>24}" for n in names))
line("registered images", lambda r: f"{r['registered']}/{n_images}" + (f" ({r['models']} models)" if r["models"] > 1 else ""))
line("points", lambda r: str(r["points"]))
line("mean track length", lambda r: f"{r['track']:.3f}")
line("mean reprojection error (px)", lambda r: f"{r['error']:.4f}")
line("verification time (s)", lambda r: f"{r['verify_s']:.3f}")
if truth:
    line("position error mean / max", lambda r: f"{r['pose']['position_error']['mean']:.4g} / {r['pose']['position_error']['max']:.4g}")
    line("rotation error mean / max (deg)", lambda r: f"{r['pose']['rotation_error_deg']['mean']:.4f} / {r['pose']['rotation_error_deg']['max']:.4f}")
    line("relative rotation error mean (deg)", lambda r: f"{r['pose']['relative_rotation_error_deg']['mean']:.4f}")
    line("baseline direction error mean (deg)", lambda r: f"{r['pose']['relative_direction_error_deg']['mean']:.4f}")
# Which configurations the verification wrote (the mapper uses only the inliers and skips WATERMARK pairs).
def configs(db):
    c = sqlite3.connect(db)
    names = {0: "UNDEF", 1: "DEGEN", 2: "CALIB", 3: "UNCAL", 4: "PLANAR", 5: "PANO", 6: "PL/PA", 7: "WMARK", 8: "MULTI"}
    out = " ".join(f"{names.get(k, k)} {n}" for k, n in c.execute("SELECT config, COUNT(*) FROM two_view_geometries GROUP BY config"))
    c.close()
    return out
line("pairs per config", lambda r: configs(r["db"]))
line("inlier matches", lambda r: str(sqlite3.connect(r["db"]).execute("SELECT SUM(rows) FROM two_view_geometries").fetchone()[0]))
line("colmap bundle_adjuster: time (s)", lambda r: f"{r['ba_colmap_s']:.3f}")
line("colmap bundle_adjuster: error (px)", lambda r: f"{r['ba_colmap_err']:.5f}")
line("colmap bundle_adjuster: cost 1/2 sum r^2", lambda r: f"{r['ba_colmap_cost']:.4f}")
line("lmhls ba: time (s)", lambda r: f"{r['ba_lmhls_s']:.3f}")
line("lmhls ba: error (px)", lambda r: f"{r['ba_lmhls_err']:.5f}")
line("lmhls ba: cost 1/2 sum r^2", lambda r: f"{r['ba_lmhls_cost']:.4f}")
line("BA time lmhls / colmap", lambda r: f"{r['ba_lmhls_s'] / r['ba_colmap_s']:.2f}")
line("solver time (s): colmap / lmhls", lambda r: f"{r['ba_colmap_solver_s']:.3f} / {r['ba_lmhls_solver_s']:.3f}")
line("solver time lmhls / colmap", lambda r: f"{r['ba_lmhls_solver_s'] / r['ba_colmap_solver_s']:.2f}")
if not a.work: shutil.rmtree(work)
PY
