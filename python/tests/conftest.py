"""Shared helpers of the Python tests: the repository's sample data, the built CLI to compare against, and
a minimal PNG reader (so the tests need no OpenCV Python package to get pixels as numpy arrays)."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SAMPLE_PAIR = ROOT / "data" / "sample_pair"
SAMPLE_MATCHES = ROOT / "data" / "sample_matches"


def cli_path() -> Path:
    """The lmhls CLI these tests compare with: $LMHLS_CLI (scripts/test.sh sets it), else build/host/lmhls."""
    path = Path(os.environ.get("LMHLS_CLI", ROOT / "build" / "host" / "lmhls"))
    if not path.exists():
        pytest.fail(f"lmhls CLI not found at {path}: build it (scripts/build.sh) or set LMHLS_CLI")
    return path


class CliRun:
    def __init__(self, proc: subprocess.CompletedProcess):
        self.code = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr

    def json(self) -> dict:
        return json.loads(self.out)

    def json_lines(self) -> list[dict]:
        return [json.loads(line) for line in self.out.splitlines() if line.strip()]

    @property
    def message(self) -> str:
        """The one-line error without the "lmhls: " prefix."""
        assert self.err.startswith("lmhls: "), self.err
        return self.err[len("lmhls: "):].rstrip("\n")


def run_cli(*args: str, cwd: Path | None = None) -> CliRun:
    proc = subprocess.run([str(cli_path()), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)
    return CliRun(proc)


def without_timings(report: dict) -> dict:
    """A report without the wall-clock fields, which differ from run to run."""
    return {k: v for k, v in report.items() if k != "timings_ms"}


def read_png_gray(path: Path) -> np.ndarray:
    """Decodes an 8-bit grayscale, non-interlaced PNG (the bundled sample pair) into an (H, W) uint8 array."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 0, 0), "only 8-bit gray non-interlaced PNG"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    out = np.zeros((height, width), np.uint8)
    prev = np.zeros(width, np.int32)
    stride = width + 1
    for y in range(height):
        kind, row = raw[y * stride], np.frombuffer(raw, np.uint8, width, y * stride + 1).astype(np.int32)
        if kind == 0:
            cur = row
        elif kind == 2:
            cur = (row + prev) & 0xFF
        else:  # 1 Sub, 3 Average, 4 Paeth depend on the pixel to the left: decode serially
            cur = np.zeros(width, np.int32)
            for x in range(width):
                a = cur[x - 1] if x else 0
                b = prev[x]
                c = prev[x - 1] if x else 0
                if kind == 1:
                    p = a
                elif kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (row[x] + p) & 0xFF
        out[y] = cur
        prev = cur
    return out


@pytest.fixture(scope="session")
def sample_pair() -> tuple[Path, Path]:
    return SAMPLE_PAIR / "left.png", SAMPLE_PAIR / "right.png"


@pytest.fixture(scope="session")
def sample_arrays(sample_pair) -> tuple[np.ndarray, np.ndarray]:
    return read_png_gray(sample_pair[0]), read_png_gray(sample_pair[1])


@pytest.fixture(scope="session")
def cli_pair_report(sample_pair) -> dict:
    """`lmhls refine left.png right.png --json` on the bundled pair, run once per session."""
    run = run_cli("refine", *sample_pair, "--json")
    assert run.code == 0, run.err
    return run.json()
