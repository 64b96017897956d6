"""lmhls.batch on a Dask LocalCluster of 2 workers: the same lines as `lmhls refine --pairs` (minus
wall-clock timings), broken pairs reported while the batch goes on, resuming a partial output without
re-running what it holds, retrying failed pairs, and the `python -m lmhls.batch --scheduler` command line.

The pairs are the bundled sample pair in both orders, downscaled to 320 px (--max-size) to keep the test
quick; a missing image and a malformed line are the broken ones."""

from __future__ import annotations

import io
import json
import shutil
import subprocess
import sys

import distributed  # scripts/setup_python.sh installs it: missing, the tests fail rather than skip
import pytest

import lmhls
import lmhls.batch
from conftest import SAMPLE_PAIR, run_cli, without_timings

OPTIONS = {"max_size": 320}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                       host="127.0.0.1", dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture
def pair_dir(tmp_path):
    for name in ("left.png", "right.png"):
        shutil.copy(SAMPLE_PAIR / name, tmp_path / name)
    (tmp_path / "list.txt").write_text(
        "# sample pair both ways, one missing image, one malformed line\n"
        "left.png right.png\n\n"
        "right.png left.png\n"
        "left.png later.png   # missing until a test creates it\n"
        "just_one_field.png\n"
        f"{tmp_path / 'right.png'} left.png\n"
    )
    return tmp_path


def lines(text: str) -> list[dict]:
    return [without_timings(json.loads(line)) for line in text.splitlines() if line.strip()]


@pytest.fixture
def cli_lines(pair_dir):
    run = run_cli("refine", "--pairs", pair_dir / "list.txt", "--jobs", "2", "--max-size", "320")
    assert run.code == 8, run.err
    return lines(run.out)


def test_equals_cli_batch(client, pair_dir, cli_lines):
    out = io.StringIO()
    summary = lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, progress=None, **OPTIONS)
    got = lines(out.getvalue())
    assert got == cli_lines
    assert [g["pair"] for g in got] == [0, 1, 2, 3, 4]
    assert got[2]["exit_code"] == 3 and got[2]["error"].endswith("later.png: cannot open image: no such file")
    assert got[3]["exit_code"] == 4 and "expected two image paths" in got[3]["error"]
    assert (summary.pairs, summary.computed, summary.failed, summary.exit_code) == (5, 5, 2, 8)


def test_resume_skips_what_is_done(client, pair_dir, cli_lines):
    out = pair_dir / "out.jsonl"
    full = lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, progress=None, **OPTIONS)
    assert full.computed == 5
    text = out.read_text()
    first, second = text.splitlines(keepends=True)[:2]
    out.write_text(first + second[: len(second) // 2])  # interrupted while writing pair 1
    summary = lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, resume=True, progress=None,
                                    **OPTIONS)
    assert (summary.kept, summary.computed, summary.failed) == (1, 4, 2)
    resumed = out.read_text()
    assert resumed.startswith(first)  # the kept line is untouched, byte for byte
    assert lines(resumed) == cli_lines
    # Nothing left to do: no pair runs again.
    again = lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, resume=True, progress=None,
                                  **OPTIONS)
    assert (again.kept, again.computed, again.exit_code) == (5, 0, 8)
    assert out.read_text() == resumed


def test_retry_failed_reruns_only_failures(client, pair_dir):
    out = pair_dir / "out.jsonl"
    lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, progress=None, **OPTIONS)
    before = out.read_text().splitlines()
    shutil.copy(pair_dir / "right.png", pair_dir / "later.png")  # the missing image appears
    summary = lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, resume=True,
                                    retry_failed=True, progress=None, **OPTIONS)
    assert (summary.kept, summary.computed, summary.failed) == (3, 2, 1)  # the malformed line fails again
    after = out.read_text().splitlines()
    assert [after[k] for k in (0, 1, 4)] == [before[k] for k in (0, 1, 4)]
    assert "error" not in json.loads(after[2]) and json.loads(after[2])["pair"] == 2
    assert not (pair_dir / "out.jsonl.retry").exists()


def test_refuses_foreign_or_existing_output(client, pair_dir):
    out = pair_dir / "out.jsonl"
    out.write_text(json.dumps({"pair": 0, "line": 2, "image1": "a.png", "image2": "b.png", "error": "x",
                               "exit_code": 3}) + "\n")
    with pytest.raises(lmhls.UsageError, match="exists; pass --resume"):
        lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, progress=None)
    with pytest.raises(lmhls.UsageError, match="not an output of this list"):
        lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=out, resume=True, progress=None)
    assert "a.png" in out.read_text()  # left as it was
    with pytest.raises(lmhls.UsageError, match="--ratio"):
        lmhls.batch.run_batch(pair_dir / "list.txt", client=client, out=pair_dir / "new.jsonl", ratio=7,
                              progress=None)
    assert not (pair_dir / "new.jsonl").exists()
    with pytest.raises(lmhls.InputMissingError, match="nope.txt: cannot open pairs list: no such file"):
        lmhls.batch.run_batch(pair_dir / "nope.txt", client=client, progress=None)


def test_command_line_with_scheduler(client, pair_dir, cli_lines):
    address = client.scheduler.address
    out = pair_dir / "cli.jsonl"
    proc = subprocess.run([sys.executable, "-m", "lmhls.batch", str(pair_dir / "list.txt"), "--scheduler", address,
                           "--out", str(out), "--max-size", "320"], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 8, proc.stderr
    assert lines(out.read_text()) == cli_lines
    assert "5/5 pairs, 2 failed" in proc.stderr
    bad = subprocess.run([sys.executable, "-m", "lmhls.batch", str(pair_dir / "list.txt"), "--scheduler", address,
                          "--ratio", "2"], capture_output=True, text=True, timeout=600)
    assert bad.returncode == 2 and "--ratio" in bad.stderr
