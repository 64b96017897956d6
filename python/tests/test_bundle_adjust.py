"""lmhls.bundle_adjust, read_bal and write_bal against `lmhls ba PROBLEM --json --out` on a small
synthetic BAL problem, and the bad-input classes of arrays, files and options.

Equality is exact: write_bal prints 17 significant digits, so the CLI reads back the very doubles the
module was given, and both run the same adjuster."""

from __future__ import annotations

import numpy as np
import pytest

import lmhls
from conftest import run_cli


def rotate(w: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Rodrigues rotation of the rows of X by the angle-axis vectors w (one per row)."""
    theta = np.linalg.norm(w, axis=1, keepdims=True)
    k = w / np.where(theta > 0, theta, 1)
    c, s = np.cos(theta), np.sin(theta)
    return X * c + np.cross(k, X) * s + k * np.sum(k * X, axis=1, keepdims=True) * (1 - c)


def project(cameras: np.ndarray, points: np.ndarray, cam: np.ndarray, pt: np.ndarray) -> np.ndarray:
    """BAL camera model: P = R(w) X + t, p = -P_xy / P_z, x = f (1 + k1 |p|^2 + k2 |p|^4) p."""
    c = cameras[cam]
    P = rotate(c[:, 0:3], points[pt]) + c[:, 3:6]
    p = -P[:, :2] / P[:, 2:3]
    r2 = np.sum(p * p, axis=1, keepdims=True)
    return c[:, 6:7] * (1 + c[:, 7:8] * r2 + c[:, 8:9] * r2 * r2) * p


def synthetic_problem(cameras_n=5, points_n=60, seed=7) -> lmhls.BalProblem:
    rng = np.random.default_rng(seed)
    cams = np.zeros((cameras_n, 9))
    cams[:, 0:3] = rng.normal(0, 0.05, (cameras_n, 3))
    cams[:, 3:6] = np.c_[rng.normal(0, 0.5, (cameras_n, 2)), np.full(cameras_n, -6.0)]
    cams[:, 6] = 500.0
    cams[:, 7] = 1e-3
    points = rng.uniform(-1, 1, (points_n, 3))
    cam_idx, pt_idx = np.meshgrid(np.arange(cameras_n), np.arange(points_n), indexing="ij")
    cam_idx, pt_idx = cam_idx.ravel().astype(np.int32), pt_idx.ravel().astype(np.int32)
    obs = project(cams, points, cam_idx, pt_idx) + rng.normal(0, 0.5, (cam_idx.size, 2))
    cams[:, 3:6] += rng.normal(0, 0.02, (cameras_n, 3))
    points += rng.normal(0, 0.02, points.shape)
    return lmhls.BalProblem(cams, points, obs, cam_idx, pt_idx)


def test_equals_cli(tmp_path):
    problem = synthetic_problem()
    path, out = tmp_path / "problem.bal", tmp_path / "refined.bal"
    lmhls.write_bal(path, problem)
    run = run_cli("ba", path, "--json", "--quiet", "--out", out)
    assert run.code == 0, run.err
    cli = run.json()
    result = lmhls.bundle_adjust(*problem)
    for key in ("status", "initial_cost", "final_cost", "iterations", "successful_iterations", "solver",
                "precision", "jacobian", "cameras", "points", "observations"):
        assert result.summary[key] == cli[key], key
    assert result.summary["hw_model"]["per_iteration"] == cli["hw_model"]["per_iteration"]
    assert result.summary["hw_model"]["s_engine"] == cli["hw_model"]["s_engine"]
    refined = lmhls.read_bal(out)
    np.testing.assert_array_equal(result.cameras, refined.cameras)
    np.testing.assert_array_equal(result.points, refined.points)
    assert result.final_cost < 0.5 * result.initial_cost
    assert len(result.summary["log"]) == result.iterations


def test_options_equal_cli(tmp_path):
    problem = synthetic_problem(seed=3)
    path = tmp_path / "p.bal"
    lmhls.write_bal(path, problem)
    run = run_cli("ba", path, "--json", "--quiet", "--precision", "float", "--solver", "dense",
                  "--max-iterations", "4", "--jacobian", "fd")
    assert run.code == 0, run.err
    cli = run.json()
    s = lmhls.bundle_adjust(*problem, precision="float", solver="dense", max_iterations=4, jacobian="fd").summary
    for key in ("status", "final_cost", "iterations", "solver", "precision", "jacobian"):
        assert s[key] == cli[key], key


def test_loss_and_pcg_options_equal_cli(tmp_path):
    problem = synthetic_problem(seed=4)
    path = tmp_path / "p.bal"
    lmhls.write_bal(path, problem)
    run = run_cli("ba", path, "--json", "--quiet", "--solver", "pcg", "--loss", "cauchy", "--loss-scale", "2",
                  "--pcg-tolerance", "1e-4", "--pcg-max-iterations", "40", "--pcg-model-tolerance", "0")
    assert run.code == 0, run.err
    cli = run.json()
    s = lmhls.bundle_adjust(*problem, solver="pcg", loss="cauchy", loss_scale=2.0, pcg_tolerance=1e-4,
                            pcg_max_iterations=40, pcg_model_tolerance=0.0).summary
    for key in ("status", "initial_cost", "final_cost", "iterations", "solver", "linear_iterations", "loss",
                "loss_scale_px"):
        assert s[key] == cli[key], key
    # The robust cost is below the squared one (Cauchy: rho(s) = a^2 log(1 + s / a^2) < s).
    plain = lmhls.bundle_adjust(*problem, solver="pcg", max_iterations=0).summary
    assert s["initial_cost"] < plain["initial_cost"]


def test_read_write_round_trip(tmp_path):
    problem = synthetic_problem()
    lmhls.write_bal(tmp_path / "a.bal", problem)
    back = lmhls.read_bal(tmp_path / "a.bal")
    for a, b in zip(problem, back):
        np.testing.assert_array_equal(a, b)
    assert back.camera_index.dtype == np.int32 and back.cameras.shape == (5, 9)


def test_file_errors_carry_the_cli_message(tmp_path):
    missing = tmp_path / "none.bal"
    with pytest.raises(lmhls.InputMissingError) as err:
        lmhls.read_bal(missing)
    run = run_cli("ba", missing)
    assert (run.code, run.message) == (err.value.exit_code, str(err.value))
    bad = tmp_path / "bad.bal"
    bad.write_text("1 1 1\n0 0 1.0 2.0\n" + "0\n" * 9 + "1 x 3\n")
    with pytest.raises(lmhls.InputMalformedError) as err:
        lmhls.read_bal(bad)
    run = run_cli("ba", bad)
    assert (run.code, run.message) == (err.value.exit_code, str(err.value))
    with pytest.raises(lmhls.OutputUnwritableError):
        lmhls.write_bal(tmp_path / "no" / "dir" / "x.bal", synthetic_problem())


def test_option_errors_carry_the_cli_message(tmp_path):
    problem = synthetic_problem()
    path = tmp_path / "p.bal"
    lmhls.write_bal(path, problem)
    for option, value in [("precision", "half"), ("jacobian", "numeric"), ("solver", "magic"), ("max_iterations", -1),
                          ("loss", "tukey"), ("loss_scale", -1.0), ("pcg_tolerance", 1.5),
                          ("pcg_max_iterations", 0), ("pcg_model_tolerance", 1.0)]:
        with pytest.raises(lmhls.UsageError) as err:
            lmhls.bundle_adjust(*problem, **{option: value})
        run = run_cli("ba", path, "--" + option.replace("_", "-"), str(value))
        assert (run.code, run.message) == (err.value.exit_code, str(err.value))


def test_array_errors():
    cams, points, obs, ci, pi = synthetic_problem()
    with pytest.raises(lmhls.ArrayError, match=r"cameras: expected .* \(C, 9\).*shape \(5, 8\)"):
        lmhls.bundle_adjust(cams[:, :8], points, obs, ci, pi)
    with pytest.raises(lmhls.ArrayError, match=r"points: .*got int64"):
        lmhls.bundle_adjust(cams, points.astype(np.int64), obs, ci, pi)
    with pytest.raises(lmhls.ArrayError, match=r"camera_index: expected an integer array of shape \(300,\), got float64"):
        lmhls.bundle_adjust(cams, points, obs, ci.astype(np.float64), pi)
    with pytest.raises(lmhls.ArrayError, match=r"point_index: .*shape \(299,\)"):
        lmhls.bundle_adjust(cams, points, obs, ci, pi[:-1])
    bad = ci.copy()
    bad[17] = 5
    with pytest.raises(lmhls.InputMalformedError, match=r"camera_index\[17\]: camera index 5 out of range \[0, 5\)"):
        lmhls.bundle_adjust(cams, points, obs, bad, pi)
    keep = pi != 59
    with pytest.raises(lmhls.InputMalformedError, match="point 59 has no observation"):
        lmhls.bundle_adjust(cams, points, obs[keep], ci[keep], pi[keep])
    nan = obs.copy()
    nan[4, 1] = np.inf
    with pytest.raises(lmhls.InputMalformedError, match=r"observations\[4\]: non-finite value"):
        lmhls.bundle_adjust(cams, points, nan, ci, pi)


def test_float_unfaithful_returns_start_with_a_warning():
    """Values float cannot evaluate faithfully (a rotation of 1.1e16 rad): float's steps raise the double
    cost, so the start comes back (rounded to float) with a RuntimeWarning, as `lmhls ba` warns."""
    from conftest import ROOT

    p = lmhls.read_bal(ROOT / "testbench" / "reliability" / "data" / "float_unfaithful.bal")
    with pytest.warns(RuntimeWarning, match="float cannot evaluate this problem's cost faithfully"):
        r = lmhls.bundle_adjust(*p, precision="float", max_iterations=3)
    assert r.final_cost == r.initial_cost
    assert "precision_warning" in r.summary
    np.testing.assert_array_equal(r.cameras, p.cameras.astype(np.float32).astype(np.float64))
    np.testing.assert_array_equal(r.points, p.points.astype(np.float32).astype(np.float64))
