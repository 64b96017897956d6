"""lmhls.refine_fundamental against `lmhls refine --matches FILE --json` on the bundled match sets, and
every class of bad input.

Equality is exact: the module calls the same host function on the same doubles (numpy's and the CLI's
decimal parsers both round correctly), so any difference would be a binding error, not rounding."""

from __future__ import annotations

import numpy as np
import pytest

import lmhls
from conftest import SAMPLE_MATCHES, run_cli


def load_matches(n: int) -> np.ndarray:
    return np.loadtxt(SAMPLE_MATCHES / f"matches_{n}.txt", comments="#", ndmin=2)


def cli_report(*args: str) -> dict:
    run = run_cli("refine", *args, "--json")
    assert run.code == 0, run.err
    report = run.json()
    report.pop("input")
    report.pop("init")
    return report


@pytest.mark.parametrize("n", [20, 96, 573])
@pytest.mark.parametrize(
    "options",
    [
        {},
        {"arch": "seed", "precision": "float"},
        {"residual": "sampson", "loss": "cauchy", "loss_scale": 2.0, "solver": "row-reduction"},
    ],
)
def test_equals_cli(n, options):
    m = load_matches(n)
    args = ["--matches", str(SAMPLE_MATCHES / f"matches_{n}.txt")]
    for key, value in options.items():
        args += ["--" + key.replace("_", "-"), str(value)]
    result = lmhls.refine_fundamental(m[:, :2], m[:, 2:], **options)
    assert result.to_dict() == cli_report(*args)
    assert result.F.shape == (3, 3) and result.F.dtype == np.float64
    np.testing.assert_array_equal(result.F.reshape(-1), np.array(result.report["F"]))
    assert result.residuals_px.shape == (n,)
    assert result.iterations == result.case1 + result.case2


def test_initial_f_and_float32_input_equal_cli():
    m = load_matches(96)
    F0 = np.loadtxt(SAMPLE_MATCHES / "F_true_96.txt").reshape(3, 3)
    result = lmhls.refine_fundamental(m[:, :2], m[:, 2:], F0, max_iterations=3)
    assert result.to_dict() == cli_report("--matches", str(SAMPLE_MATCHES / "matches_96.txt"),
                                          "--init", str(SAMPLE_MATCHES / "F_true_96.txt"), "--max-iterations", "3")
    # float32 coordinates are widened exactly, so they give the result of their float64 values.
    m32 = m.astype(np.float32)
    a = lmhls.refine_fundamental(m32[:, :2], m32[:, 2:])
    b = lmhls.refine_fundamental(m32[:, :2].astype(np.float64), m32[:, 2:].astype(np.float64))
    np.testing.assert_array_equal(a.F, b.F)


def test_strided_views_are_read_correctly():
    m = load_matches(96)
    wide = np.zeros((96, 8))
    wide[:, ::2] = m  # x1 y1 x2 y2 at columns 0 2 4 6: non-contiguous views
    a = lmhls.refine_fundamental(wide[:, 0:4:2], wide[:, 4:8:2])
    b = lmhls.refine_fundamental(np.ascontiguousarray(m[:, :2]), np.ascontiguousarray(m[:, 2:]))
    assert a.to_dict() == b.to_dict()


def test_option_errors_carry_the_cli_message():
    m = load_matches(20)
    path = str(SAMPLE_MATCHES / "matches_20.txt")
    for option, value in [("arch", "fpga"), ("precision", "half"), ("residual", "l1"), ("loss", "tukey"),
                          ("max_iterations", 0)]:
        with pytest.raises(lmhls.UsageError) as err:
            lmhls.refine_fundamental(m[:, :2], m[:, 2:], **{option: value})
        run = run_cli("refine", "--matches", path, "--" + option.replace("_", "-"), str(value))
        assert (run.code, run.message) == (err.value.exit_code, str(err.value))
    with pytest.raises(lmhls.UsageError, match="--loss-scale must be a positive"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], loss="huber", loss_scale=-1.0)


def test_data_errors():
    m = load_matches(96)
    with pytest.raises(lmhls.TooFewDataError, match="x1, x2: 7 matches, at least 8 are needed") as err:
        lmhls.refine_fundamental(m[:7, :2], m[:7, 2:])
    assert err.value.exit_code == 5
    # Collinear points in image 1: the host's message, as the CLI prints it for the same matches.
    line = m.copy()
    line[:, 1] = 2 * line[:, 0] + 1
    with pytest.raises(lmhls.DegenerateError, match="collinear") as err:
        lmhls.refine_fundamental(line[:, :2], line[:, 2:])
    assert err.value.exit_code == 6
    bad = m.copy()
    bad[3, 2] = np.nan
    with pytest.raises(lmhls.InputMalformedError, match="x1, x2: row 3: non-finite coordinate"):
        lmhls.refine_fundamental(bad[:, :2], bad[:, 2:])
    with pytest.raises(lmhls.InputMalformedError, match="F0: the matrix is zero"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], np.zeros((3, 3)))
    with pytest.raises(lmhls.TooFewDataError, match="exceed the kernel maximum"):
        big = np.tile(m, (lmhls._core.refine_max_matches() // 96 + 1, 1))
        lmhls.refine_fundamental(big[:, :2], big[:, 2:])


def test_collinear_message_equals_cli(tmp_path):
    m = load_matches(20)
    m[:, 1] = 2 * m[:, 0] + 1
    path = tmp_path / "line.txt"
    np.savetxt(path, m)
    run = run_cli("refine", "--matches", path, "--init", SAMPLE_MATCHES / "F_true_20.txt")
    with pytest.raises(lmhls.DegenerateError) as err:
        lmhls.refine_fundamental(np.loadtxt(path)[:, :2], np.loadtxt(path)[:, 2:],
                                 np.loadtxt(SAMPLE_MATCHES / "F_true_20.txt").reshape(3, 3))
    # The CLI names the match file it read; the arrays have no name, so the rest of the line is the same.
    assert (run.code, run.message) == (err.value.exit_code, f"{path}: {err.value}")


@pytest.mark.parametrize(
    "x1, x2, F0, message",
    [
        (np.zeros((20, 3)), np.zeros((20, 2)), None, r"x1: expected .* shape \(N, 2\).*got float64 array of shape \(20, 3\)"),
        (np.zeros(40), np.zeros((20, 2)), None, r"x1: .*got float64 array of shape \(40,\)"),
        (np.zeros((20, 2), np.int64), np.zeros((20, 2)), None, r"x1: expected a float64 \(or float32\).*got int64"),
        (np.zeros((20, 2)), np.zeros((19, 2)), None, r"x2: .*N = 20.*shape \(19, 2\)"),
        (np.zeros((20, 2)), np.zeros((20, 2), np.complex128), None, r"x2: .*got complex128"),
        (np.zeros((20, 2)), np.zeros((20, 2)), np.eye(4), r"F0: expected .* shape \(3, 3\).*\(4, 4\)"),
    ],
)
def test_wrong_shape_or_dtype_is_refused(x1, x2, F0, message):
    with pytest.raises(lmhls.ArrayError, match=message) as err:
        lmhls.refine_fundamental(x1, x2, F0)
    assert isinstance(err.value, ValueError) and isinstance(err.value, TypeError)


def test_version_is_the_cli_version():
    from importlib import metadata

    run = run_cli("--version")
    assert run.out.strip() == f"lmhls {lmhls.__version__}"
    assert metadata.version("lmhls") == lmhls.__version__  # pyproject reads it from CMakeLists.txt


def test_type_stub_is_current(tmp_path):
    """python/lmhls/_core.pyi is what nanobind's stub generator makes of the built module."""
    import subprocess
    import sys
    from pathlib import Path

    out = tmp_path / "_core.pyi"
    subprocess.run([sys.executable, "-m", "nanobind.stubgen", "-q", "-m", "lmhls._core", "-o", str(out)], check=True)
    shipped = Path(lmhls.__file__).with_name("_core.pyi")
    assert shipped.exists(), "the installed package lacks _core.pyi"
    assert out.read_text() == shipped.read_text(), "regenerate python/lmhls/_core.pyi with nanobind.stubgen"
