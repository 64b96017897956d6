#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer harnesses (fuzz/corpus/<harness>/): small valid inputs of each
format, for the kernel harnesses encoded problems (layout in fuzz/harness/fuzz_*_kernel.cpp), for
colmap_model a small model in both forms (layout in fuzz/harness/fuzz_colmap_model.cpp) and for
colmap_database small SQLite databases of COLMAP's schema (Python's sqlite3, 512-byte pages).
Deterministic (fixed seeds); needs numpy and OpenCV's Python module (cv2) for the image seeds.
Run from anywhere: python3 scripts/make_fuzz_seeds.py"""
import os
import sqlite3
import struct
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def put(harness, name, data):
    d = os.path.join(CORPUS, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def two_view(rng, n):
    """n matches of a random scene seen by two cameras (pixels), and the true F."""
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    X = rng.uniform([-2, -2, 4], [2, 2, 8], size=(n, 3))
    a = 0.1
    R = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    t = np.array([-1.0, 0.1, 0.05])
    x1 = (K @ X.T).T
    x2 = (K @ (R @ X.T + t[:, None])).T
    x1 = x1[:, :2] / x1[:, 2:]
    x2 = x2[:, :2] / x2[:, 2:]
    tx = np.array([[0, -t[2], t[1]], [t[2], 0, -t[0]], [-t[1], t[0], 0]])
    Ki = np.linalg.inv(K)
    F = Ki.T @ tx @ R @ Ki
    return x1 + rng.normal(0, 0.5, x1.shape), x2 + rng.normal(0, 0.5, x2.shape), F / np.linalg.norm(F)


def text_seeds(rng):
    x1, x2, F = two_view(rng, 12)
    lines = "".join(f"{a:.4f} {b:.4f} {c:.4f} {d:.4f}\n" for (a, b), (c, d) in zip(x1, x2))
    put("match_file", "matches_12.txt", "# x1 y1 x2 y2\n" + lines)
    put("match_file", "F.txt", "".join(" ".join(f"{v:.17g}" for v in row) + "\n" for row in F))
    put("match_file", "bad_line.txt", "1 2 3 4\n1 2 x 4  # comment\n")
    put("match_file", "nonfinite.txt", "1 2 3 4\nnan inf -inf 1e999\n")
    put("pairs_list", "two_pairs.txt", "# image pairs\na.png b.png\n/abs/c.jpg d.jpg\n\n")
    put("pairs_list", "bad_fields.txt", "one\na b c\n x.png  y.png  # trailing comment\n")
    put("bal", "valid_2x2.bal",
        "2 2 4\n0 0 1.5 -2.5\n0 1 3.0 4.0\n1 0 -1.0 0.5\n1 1 2.0 2.0\n"
        "0.01\n0.02\n0.03\n0.1\n0.2\n-5\n500\n0.001\n0.0001\n"
        "-0.01\n0.02\n-0.03\n-0.1\n0.2\n-5\n510\n0.002\n0.0002\n"
        "0.1 0.2 0.3\n-0.1 -0.2 0.4\n")
    put("bal", "absurd_header.bal", "10 1000 1000000000\n0 0 1 1\n")
    put("bal", "index_range.bal", "1 1 1\n0 3 1 1\n" + "0 " * 9 + "\n1 2 3\n")


def image_seeds():
    import cv2
    rng = np.random.default_rng(5)
    img = (rng.random((32, 32)) * 255).astype(np.uint8)
    img = cv2.GaussianBlur(img, (3, 3), 0)
    for name, ext, params in [("tiny.png", ".png", []), ("tiny.jpg", ".jpg", [cv2.IMWRITE_JPEG_QUALITY, 50]),
                              ("progressive.jpg", ".jpg", [cv2.IMWRITE_JPEG_PROGRESSIVE, 1, cv2.IMWRITE_JPEG_QUALITY, 40]),
                              ("restart.jpg", ".jpg", [cv2.IMWRITE_JPEG_RST_INTERVAL, 1, cv2.IMWRITE_JPEG_QUALITY, 40])]:
        ok, buf = cv2.imencode(ext, img, params)
        assert ok
        put("image_header", name, buf.tobytes())
    ok, buf = cv2.imencode(".png", img)
    put("image_header", "cut.png", buf.tobytes()[: len(buf) // 2])


def fixed(v):
    """Tag 2 (16-bit fixed point, 1/64 for the RFM harness): exact for values on the grid."""
    return bytes([2]) + struct.pack("<h", int(round(v * 64)))


def raw(v):
    return bytes([0]) + struct.pack("<d", v)


def kernel_seeds(rng):
    for k, (n, config) in enumerate([(16, 0x00), (24, 0x01), (12, 0x22), (9, 0x45), (20, 0x64)]):
        x1, x2, F = two_view(rng, n)
        # The kernel takes normalised coordinates (Hartley): centre and scale as the host does.
        def norm(x):
            c = x.mean(axis=0)
            s = np.sqrt(2) / np.mean(np.linalg.norm(x - c, axis=1))
            return (x - c) * s, np.array([[s, 0, -s * c[0]], [0, s, -s * c[1]], [0, 0, 1]])
        (m1, T1), (m2, T2) = norm(x1), norm(x2)
        body = b"".join(raw(v) for a, b in zip(m1, m2) for v in (*a, *b))
        Fn = np.linalg.inv(T2).T @ F @ np.linalg.inv(T1)  # F in the normalised coordinates
        Fn /= np.linalg.norm(Fn)
        F0 = Fn + rng.normal(0, 1e-3, F.shape)
        body += b"".join(raw(v) for v in F0.ravel())
        put("rfm_kernel", f"two_view_{k}.bin", bytes([config, 20, n]) + body)
    put("rfm_kernel", "nan.bin", bytes([0, 5, 8]) + raw(float("nan")) * 41)
    put("rfm_kernel", "small_ints.bin", bytes([0x80, 10, 10]) + b"".join(bytes([1, v % 251]) for v in range(49)))
    # BA: sizes, seed, options, then edits (which, index, tag, value).
    put("ba_kernel", "plain.bin", bytes([0, 3, 7, 0x30]))
    put("ba_kernel", "float_sparse.bin", bytes([1, 5, 9, 0x05]))
    put("ba_kernel", "kernel_fd.bin", bytes([2, 2, 11, 0x0B]))
    # config bit 6: PCG; bit 7: robust loss (Huber for an odd seed, Cauchy for an even one).
    put("ba_kernel", "pcg.bin", bytes([2, 5, 4, 0x70]))
    put("ba_kernel", "cauchy.bin", bytes([1, 5, 6, 0xB0]))
    put("ba_kernel", "pcg_huber_float.bin", bytes([2, 3, 7, 0xF4]) + bytes([0, 3, 0]) + struct.pack("<h", 3000))
    put("ba_kernel", "edits.bin", bytes([1, 4, 3, 0x20]) + bytes([1, 6, 1]) + struct.pack("<h", 640) +
        bytes([2, 1, 0]) + struct.pack("<d", float("inf")))


# --- COLMAP models: flags byte (bit 0 binary), then cameras, images, points3D separated by MODEL_SEP ------
MODEL_SEP = b"\n--\n"


def colmap_model(rng):
    """Two cameras, three images, five points seen by two or three images each (pixel coordinates)."""
    cameras = [(1, 2, "SIMPLE_RADIAL", 640, 480, [500.0, 320.0, 240.0, 0.01]),
               (2, 1, "PINHOLE", 640, 480, [510.0, 505.0, 321.0, 239.0])]
    images = []
    for i in range(3):
        a = 0.05 * (i + 1)
        q = [np.cos(a / 2), 0.0, np.sin(a / 2), 0.0]
        images.append([i + 1, q, [-0.5 * i, 0.1, 0.02 * i], 1 if i < 2 else 2, f"img{i + 1}.png", []])
    points = []
    for p in range(5):
        X = rng.uniform([-1, -1, 4], [1, 1, 6])
        track = []
        for im in images[: 2 + p % 2]:
            idx = len(im[5])
            im[5].append((float(round(rng.uniform(0, 640), 3)), float(round(rng.uniform(0, 480), 3)), p + 1))
            track.append((im[0], idx))
        images[0][5].append((12.5, 7.25, -1))  # a 2D point without a 3D point
        points.append((p + 1, [float(round(v, 4)) for v in X], (p * 40, 100, 200), 0.5 + 0.1 * p, track))
    return cameras, images, points


def model_text(cameras, images, points):
    cam = "# Camera list\n" + "".join(f"{c[0]} {c[2]} {c[3]} {c[4]} " + " ".join(repr(v) for v in c[5]) + "\n"
                                      for c in cameras)
    img = "# Image list\n"
    for i in images:
        img += f"{i[0]} " + " ".join(repr(float(v)) for v in i[1] + i[2]) + f" {i[3]} {i[4]}\n"
        img += " ".join(f"{x!r} {y!r} {pid}" for x, y, pid in i[5]) + "\n"
    pts = "# 3D point list\n" + "".join(
        f"{p[0]} " + " ".join(repr(v) for v in p[1]) + " " + " ".join(map(str, p[2])) + f" {p[3]!r} " +
        " ".join(f"{a} {b}" for a, b in p[4]) + "\n" for p in points)
    return cam.encode(), img.encode(), pts.encode()


def model_binary(cameras, images, points):
    cam = struct.pack("<Q", len(cameras)) + b"".join(
        struct.pack("<IiQQ", c[0], c[1], c[3], c[4]) + struct.pack(f"<{len(c[5])}d", *c[5]) for c in cameras)
    img = struct.pack("<Q", len(images))
    for i in images:
        img += struct.pack("<I7dI", i[0], *i[1], *i[2], i[3]) + i[4].encode() + b"\0" + struct.pack("<Q", len(i[5]))
        img += b"".join(struct.pack("<ddQ", x, y, pid if pid >= 0 else 2**64 - 1) for x, y, pid in i[5])
    pts = struct.pack("<Q", len(points)) + b"".join(
        struct.pack("<Q3d3Bd", p[0], *p[1], *p[2], p[3]) + struct.pack("<Q", len(p[4])) +
        b"".join(struct.pack("<II", a, b) for a, b in p[4]) for p in points)
    return cam, img, pts


def model_seeds(rng):
    cameras, images, points = colmap_model(rng)
    def put_model(name, flags, files):
        put("colmap_model", name, bytes([flags]) + MODEL_SEP.join(files))
    text, binary = model_text(cameras, images, points), model_binary(cameras, images, points)
    put_model("model.txt", 0, text)
    put_model("model.bin", 1, binary)
    put_model("crlf.txt", 0, [f.replace(b"\n", b"\r\n") for f in text])
    # A track element naming a 2D point of another point, and an OPENCV camera (refused by model_to_bal).
    put_model("bad_track.txt", 0, [text[0], text[1], text[2].replace(b" 2 0\n", b" 2 1\n", 1)])
    opencv = [(1, 4, "OPENCV", 640, 480, [500.0, 500.0, 320.0, 240.0, 0.01, 0.0, 0.0, 0.0]), cameras[1]]
    put_model("opencv.bin", 1, model_binary(opencv, images, points))
    put_model("cut.bin", 1, [binary[0], binary[1][: len(binary[1]) // 2], binary[2]])
    put_model("no_points.txt", 8, text[:2])


# --- COLMAP databases: the schema of `colmap database_creator` (3.8), white space collapsed ----------------
COLMAP_SCHEMA = """
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, model INTEGER NOT NULL,
  width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB, prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, name TEXT NOT NULL UNIQUE,
  camera_id INTEGER NOT NULL, prior_qw REAL, prior_qx REAL, prior_qy REAL, prior_qz REAL, prior_tx REAL,
  prior_ty REAL, prior_tz REAL, CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE UNIQUE INDEX index_name ON images(name);
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE descriptors (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
"""


def colmap_database(rng, journal="DELETE", schema=COLMAP_SCHEMA, rows=True):
    """The bytes of a small database: two cameras, three images with 6/5/4 keypoints, two matched pairs,
    one two-view geometry."""
    fd, path = tempfile.mkstemp(suffix=".db")
    os.close(fd)
    os.unlink(path)
    db = sqlite3.connect(path)
    db.execute("PRAGMA page_size=512")
    db.executescript(schema)
    if rows:
        db.execute("INSERT INTO cameras VALUES(1, 2, 640, 480, ?, 0)", (struct.pack("<4d", 500, 320, 240, 0.01),))
        db.execute("INSERT INTO cameras VALUES(2, 1, 640, 480, ?, 1)", (struct.pack("<4d", 510, 505, 321, 239),))
        counts = {1: 6, 2: 5, 3: 4}
        for i, n in counts.items():
            db.execute("INSERT INTO images(image_id, name, camera_id) VALUES(?, ?, ?)", (i, f"img{i}.png", 1 if i < 3 else 2))
            cols = 2 if i == 2 else 6
            kp = rng.uniform(0, 480, size=(n, cols)).astype("<f4")
            db.execute("INSERT INTO keypoints VALUES(?, ?, ?, ?)", (i, n, cols, kp.tobytes()))
            # Descriptors are not read by lmhls: a short blob keeps the file small.
            db.execute("INSERT INTO descriptors VALUES(?, ?, 128, ?)", (i, n, bytes(n * 128 // 16)))
        for a, b, m in [(1, 2, [(0, 1), (2, 2), (5, 4)]), (2, 3, [(0, 3), (4, 0)])]:
            pair = a * 2147483647 + b
            db.execute("INSERT INTO matches VALUES(?, ?, 2, ?)", (pair, len(m), struct.pack(f"<{2 * len(m)}I", *sum(m, ()))))
        F = struct.pack("<9d", 0, -0.1, 0.02, 0.1, 0, -0.3, -0.02, 0.3, 1)
        db.execute("INSERT INTO two_view_geometries VALUES(?, 1, 2, ?, 3, ?, NULL, NULL, NULL, NULL)",
                   (2147483647 + 2, struct.pack("<2I", 0, 1), F))
    db.commit()
    db.execute("VACUUM")
    db.execute(f"PRAGMA journal_mode={journal}")
    db.close()
    with open(path, "rb") as f:
        data = f.read()
    os.unlink(path)
    return data


def database_seeds(rng):
    valid = colmap_database(rng)
    put("colmap_database", "valid.db", valid)
    put("colmap_database", "wal.db", colmap_database(rng, journal="WAL"))
    put("colmap_database", "empty.db", colmap_database(rng, rows=False))
    put("colmap_database", "foreign.db", colmap_database(rng, schema="CREATE TABLE matches(id INTEGER, name TEXT);",
                                                                  rows=False))
    put("colmap_database", "cut.db", valid[: len(valid) // 2])
    # A page overwritten with a pattern (the header stays valid): a corrupt file quick_check must refuse.
    page = 512
    put("colmap_database", "bad_page.db", valid[: 3 * page] + bytes((0xA5 ^ (k * 131)) & 0xFF for k in range(page)) +
        valid[4 * page:])


if __name__ == "__main__":
    rng = np.random.default_rng(15)
    text_seeds(rng)
    image_seeds()
    kernel_seeds(rng)
    model_seeds(np.random.default_rng(16))
    database_seeds(np.random.default_rng(17))
    for h in sorted(os.listdir(CORPUS)):
        files = os.listdir(os.path.join(CORPUS, h))
        size = sum(os.path.getsize(os.path.join(CORPUS, h, f)) for f in files)
        print(f"{h}: {len(files)} seeds, {size} bytes")
