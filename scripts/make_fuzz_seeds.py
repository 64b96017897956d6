#!/usr/bin/env python3
"""Writes the seed corpora of the libFuzzer harnesses (fuzz/corpus/<harness>/): small valid inputs of each
format, and for the kernel harnesses encoded problems (layout in fuzz/harness/fuzz_*_kernel.cpp).
Deterministic (fixed seeds); needs numpy and OpenCV's Python module (cv2) for the image seeds.
Run from anywhere: python3 scripts/make_fuzz_seeds.py"""
import os
import struct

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


if __name__ == "__main__":
    rng = np.random.default_rng(15)
    text_seeds(rng)
    image_seeds()
    kernel_seeds(rng)
    for h in sorted(os.listdir(CORPUS)):
        files = os.listdir(os.path.join(CORPUS, h))
        size = sum(os.path.getsize(os.path.join(CORPUS, h, f)) for f in files)
        print(f"{h}: {len(files)} seeds, {size} bytes")
