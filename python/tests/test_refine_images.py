"""lmhls.refine_images against `lmhls refine IMG1 IMG2 --json` on the bundled sample pair, from paths and
from arrays in every layout, and every class of bad input with the CLI's message and exit code.

The image path is deterministic (seeded FLANN and robust estimator), so every field but the wall-clock
timings equals the CLI's exactly."""

from __future__ import annotations

import numpy as np
import pytest

import lmhls
from conftest import run_cli, without_timings


def array_report(result: lmhls.ImagePairResult) -> dict:
    """The report of an array run, comparable with a path run: names and the load step differ."""
    r = without_timings(result.report)
    r.pop("image1"), r.pop("image2")
    return r


def path_report(report: dict) -> dict:
    r = without_timings(report)
    r.pop("image1"), r.pop("image2")
    return r


def test_paths_equal_cli(sample_pair, cli_pair_report):
    result = lmhls.refine_images(*sample_pair)
    assert without_timings(result.report) == without_timings(cli_pair_report)
    np.testing.assert_array_equal(result.F.reshape(-1), cli_pair_report["F"])
    np.testing.assert_array_equal(result.F_initial.reshape(-1), cli_pair_report["F_initial"])
    assert result.putative_matches.shape == (cli_pair_report["matches"], 4)
    assert result.inlier_mask.dtype == np.bool_ and result.inlier_mask.sum() == cli_pair_report["inliers"]
    assert set(result.timings_ms) >= {"load", "sift", "match", "robust_init", "refine", "total"}


def test_options_equal_cli(sample_pair, tmp_path):
    options = {"max_size": 400, "mutual": True, "init_method": "ransac", "ransac_threshold": 1.5,
               "arch": "seed", "precision": "float", "loss": "huber", "rounds": 1}
    args = []
    for key, value in options.items():
        args += ["--" + key.replace("_", "-")] + ([] if value is True else [str(value)])
    run = run_cli("refine", *sample_pair, "--json", *args)
    assert run.code == 0, run.err
    result = lmhls.refine_images(*sample_pair, **options)
    assert without_timings(result.report) == without_timings(run.json())
    assert result.report["hw_model"]["arch"] == "seed" and result.report["hw_model"]["precision"] == "float"


def test_guided_equals_cli_and_its_arrays_are_of_the_guided_set(sample_pair):
    run = run_cli("refine", *sample_pair, "--json", "--guided")
    assert run.code == 0, run.err
    result = lmhls.refine_images(*sample_pair, guided=True)
    assert without_timings(result.report) == without_timings(run.json())
    guided = result.report["guided_matches"]
    # The mask and the match array are of the set the refinement ran on: the guided matches.
    assert result.putative_matches.shape == (guided, 4) and result.inlier_mask.shape == (guided,)
    assert result.inlier_mask.sum() == result.report["inliers"]
    assert result.report["matches"] > 0 and "guided" in result.timings_ms


def test_arrays_in_every_layout_equal_paths(sample_pair, sample_arrays, cli_pair_report):
    left, right = sample_arrays
    expected = path_report(cli_pair_report)
    # (H, W) gray, used in place; (H, W, 3) BGR with B = G = R, which OpenCV's BGR->gray maps back to the
    # same gray values exactly (its weights sum to 1 in fixed point); a path and an array mixed.
    bgr = np.ascontiguousarray(np.stack([right] * 3, axis=-1))
    result = lmhls.refine_images(left, bgr)
    assert array_report(result) == expected
    assert result.report["image1"] == "img1 (array)" and "load" not in result.timings_ms
    mixed = lmhls.refine_images(sample_pair[0], right)
    assert array_report(mixed) == expected and mixed.report["image1"] == str(sample_pair[0])
    # Layouts that cannot be viewed in place are copied: Fortran order, and BGR inside a BGRA buffer.
    fortran = np.asfortranarray(left)
    padded = np.zeros(right.shape + (4,), np.uint8)
    padded[..., :3] = right[..., None]
    assert not fortran.flags.c_contiguous and not padded[..., :3].flags.c_contiguous
    assert array_report(lmhls.refine_images(fortran, padded[..., :3])) == expected


def test_outputs_written(sample_pair, tmp_path):
    out, draw = tmp_path / "F.txt", tmp_path / "pair.png"
    result = lmhls.refine_images(*sample_pair, out=str(out), draw=str(draw), matches_out=str(tmp_path / "m.txt"))
    np.testing.assert_array_equal(np.loadtxt(out), result.F)
    assert draw.stat().st_size > 0
    assert len(np.loadtxt(tmp_path / "m.txt", ndmin=2)) == result.inliers


def corrupt_png(tmp_path):
    path = tmp_path / "corrupt.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 64)
    return path


def tiny_png(tmp_path, sample_pair):
    # A valid 16x16 PNG: the first bytes of the sample's encoder output would not do, so write one by hand.
    import struct
    import zlib

    raw = b"".join(b"\0" + bytes(16) for _ in range(16))
    chunk = lambda kind, body: struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 16, 16, 8, 0, 0, 0, 0)) + \
        chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    path = tmp_path / "tiny.png"
    path.write_bytes(data)
    return path


@pytest.mark.parametrize(
    "case, error",
    [
        ("missing", lmhls.InputMissingError),
        ("directory", lmhls.InputMissingError),
        ("corrupt", lmhls.InputMalformedError),
        ("empty", lmhls.InputMalformedError),
        ("tiny", lmhls.ImageUnusableError),
        ("identical", lmhls.IdenticalInputsError),
        ("ratio", lmhls.UsageError),
        ("refine_on", lmhls.UsageError),
        ("init_method", lmhls.UsageError),
        ("max_size", lmhls.UsageError),
        ("unwritable", lmhls.OutputUnwritableError),
    ],
)
def test_bad_input_raises_with_cli_message(case, error, sample_pair, tmp_path):
    left, right = map(str, sample_pair)
    images, options, flags = [left, right], {}, []
    if case == "missing":
        images[0] = str(tmp_path / "nope.png")
    elif case == "directory":
        images[1] = str(tmp_path)
    elif case == "corrupt":
        images[0] = str(corrupt_png(tmp_path))
    elif case == "empty":
        (tmp_path / "empty.png").write_bytes(b"")
        images[1] = str(tmp_path / "empty.png")
    elif case == "tiny":
        images[0] = str(tiny_png(tmp_path, sample_pair))
    elif case == "identical":
        images[1] = left
    elif case == "ratio":
        options = {"ratio": 1.5}
    elif case == "refine_on":
        options = {"refine_on": "outliers"}
    elif case == "init_method":
        options = {"init_method": "guess"}
    elif case == "max_size":
        options = {"max_size": -1}
    elif case == "unwritable":
        options = {"draw": str(tmp_path / "no" / "such" / "dir" / "x.png")}
    for key, value in options.items():
        flags += ["--" + key.replace("_", "-"), str(value)]
    with pytest.raises(error) as err:
        lmhls.refine_images(*images, **options)
    assert isinstance(err.value, ValueError)
    run = run_cli("refine", *images, *flags)
    assert (run.code, run.message) == (err.value.exit_code, str(err.value))


def test_featureless_array_and_identical_arrays(sample_arrays):
    left, right = sample_arrays
    with pytest.raises(lmhls.ImageUnusableError, match=r"img1 \(array\)"):
        lmhls.refine_images(np.full((200, 200), 128, np.uint8), right)
    with pytest.raises(lmhls.IdenticalInputsError, match="identical images"):
        lmhls.refine_images(left, left.copy())
    with pytest.raises(lmhls.ImageUnusableError, match="too small"):
        lmhls.refine_images(left[:20, :20], right)


@pytest.mark.parametrize(
    "image, message",
    [
        (np.zeros((64, 64), np.float32), r"img1: expected a uint8 image .* got float32 array of shape \(64, 64\)"),
        (np.zeros((64, 64, 2), np.uint8), r"got uint8 array of shape \(64, 64, 2\)"),
        (np.zeros((2, 64, 64, 3), np.uint8), r"got uint8 array of shape \(2, 64, 64, 3\)"),
        (np.zeros(64, np.uint8), r"got uint8 array of shape \(64,\)"),
        ([[1, 2], [3, 4]], r"img1: expected an image path or a uint8 image array, got list"),
        (42, r"img1: expected an image path or a uint8 image array, got int"),
    ],
)
def test_wrong_image_arrays_are_refused(image, message, sample_arrays):
    with pytest.raises(lmhls.ArrayError, match=message):
        lmhls.refine_images(image, sample_arrays[1])


def test_unknown_and_mistyped_options(sample_pair):
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        lmhls.refine_images(*sample_pair, colour=True)
    with pytest.raises(TypeError, match="mutual is a flag"):
        lmhls.refine_images(*sample_pair, mutual="yes")
    with pytest.raises(TypeError, match="ratio takes a value"):
        lmhls.refine_images(*sample_pair, ratio=True)
    with pytest.raises(lmhls.UsageError, match="lmhls.batch"):
        lmhls.refine_images(*sample_pair, pairs="list.txt")
    with pytest.raises(lmhls.UsageError, match="--features"):
        lmhls.refine_images(*sample_pair, features="many")
