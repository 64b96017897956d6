"""The backend choice in Python: ``backend="csim"`` runs the shipped top in C-simulation and returns the F of
the default (template) path, equal to the CLI's ``--backend csim``; ``backend="xrt"`` without a board raises
DeviceUnavailableError with the CLI's line; a top's maximum is enforced.

Tolerance: the two backends run the same kernel template on the same scalars (testbench/device explains why
they agree bit for bit); 1e-12 on the unit-norm F leaves room for a compiler's different rounding of one
operation, far below what a wrong argument would change."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import lmhls
from conftest import SAMPLE_MATCHES, cli_path, run_cli


def load(n: int) -> np.ndarray:
    return np.loadtxt(SAMPLE_MATCHES / f"matches_{n}.txt", comments="#", ndmin=2)


@pytest.mark.parametrize("options", [{}, {"arch": "seed", "precision": "float"}])
def test_csim_equals_template_and_the_cli(options):
    m = load(573)
    template = lmhls.refine_fundamental(m[:, :2], m[:, 2:], **options)
    csim = lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="csim", **options)
    np.testing.assert_allclose(csim.F, template.F, rtol=0, atol=1e-12)
    assert csim.hw_model["backend"] == "csim"
    assert csim.hw_model["top"] == template.hw_model["top"]
    assert csim.hw_model["top"].startswith("rfm_lm_")
    args = [f"--{k.replace('_', '-')}={v}" for k, v in options.items()]
    run = run_cli("refine", "--matches", str(SAMPLE_MATCHES / "matches_573.txt"), "--json", "--backend", "csim", *args)
    assert run.code == 0, run.err
    np.testing.assert_allclose(np.array(run.json()["F"]).reshape(3, 3), csim.F, rtol=0, atol=1e-12)


def test_csim_on_images(sample_pair):
    template = lmhls.refine_images(*sample_pair)
    csim = lmhls.refine_images(*sample_pair, backend="csim")
    np.testing.assert_allclose(csim.F, template.F, rtol=0, atol=1e-12)
    assert csim.report["hw_model"]["backend"] == "csim"


def test_more_matches_than_the_top_holds():
    rng = np.random.default_rng(5)
    m = load(573)
    x = np.concatenate([m] * 2)[:1025] + rng.normal(0, 0.1, (1025, 4))
    with pytest.raises(lmhls.DeviceUnavailableError, match="maximum of 1024"):
        lmhls.refine_fundamental(x[:, :2], x[:, 2:], backend="csim")
    assert lmhls.refine_fundamental(x[:, :2], x[:, 2:]).hw_model["top"] is None


def test_xrt_without_a_board(monkeypatch):
    monkeypatch.delenv("XILINX_XRT", raising=False)
    m = load(96)
    with pytest.raises(lmhls.DeviceUnavailableError, match="--xclbin"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="xrt")
    with pytest.raises(lmhls.DeviceUnavailableError, match="no XRT device|no XRT backend"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="xrt", xclbin=str(SAMPLE_MATCHES / "matches_96.txt"))


def test_bad_backend_is_a_usage_error():
    m = load(96)
    with pytest.raises(lmhls.UsageError, match="--backend 'fpga'"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="fpga")


def test_bundle_adjust_on_csim_matches_the_template(tmp_path):
    """150 cameras: several calls of the 64-camera S-tile top per step (testbench/device gives the
    tolerance: double S differs from the template's TermII-1 engine in its last bits only). Both with
    CHOLMOD: auto would run the template matrix-free, without S tiles to compare."""
    bal = tmp_path / "b150.bal"
    gen = run_cli_tool("lmhls_gen_bal", "--cameras", "150", "--points", "3000", "--out", str(bal))
    assert gen.returncode == 0, gen.stderr
    p = lmhls.read_bal(bal)
    t = lmhls.bundle_adjust(*p, max_iterations=20, solver="sparse")
    c = lmhls.bundle_adjust(*p, max_iterations=20, solver="sparse", backend="csim")
    assert c.final_cost == pytest.approx(t.final_cost, rel=1e-9)
    device = c.summary["hw_model"]["s_engine"]["device"]
    assert device["backend"] == "csim" and device["top"] == "sba_stile_ii13_double_c64"
    assert device["calls_per_step"] >= 3
    back_sub = c.summary["hw_model"]["back_substitution"]["device"]
    assert back_sub["top"] == "sba_backsub_double_p4096" and back_sub["calls_per_step"] == 1
    assert c.summary["hw_model"]["e_rhs"]["device"]["top"] == "sba_erhs_double_c4096"
    assert c.summary["hw_model"]["y_blocks"]["device"]["top"] == "sba_yblocks_double_o262144"
    assert c.summary["hw_model"]["v_inverse"]["device"]["top"] == "sba_vinv_double_p262144"
    assert c.summary["hw_model"]["camera_blocks"]["device"]["top"] == "sba_camblocks_double_c4096"
    assert c.summary["hw_model"]["point_blocks"]["device"]["top"] == "sba_ptblocks_double_p4096"



def test_bundle_adjust_with_pcg_on_the_u55c_solves_on_its_top(tmp_path):
    """solver="pcg" on the U55C's tops: the reduced solve is one call of its PCG top per step (on the
    KC705, whose design has none, the solve stays on the host). Double: the same steps as the template,
    whose S differs in its last bits only (testbench/device/pcg_top_test.cpp gives the tolerance)."""
    bal = tmp_path / "b120.bal"
    gen = run_cli_tool("lmhls_gen_bal", "--cameras", "120", "--points", "2400", "--out", str(bal))
    assert gen.returncode == 0, gen.stderr
    p = lmhls.read_bal(bal)
    t = lmhls.bundle_adjust(*p, max_iterations=4, solver="pcg", part="u55c")
    c = lmhls.bundle_adjust(*p, max_iterations=4, solver="pcg", backend="csim", part="u55c")
    assert c.final_cost == pytest.approx(t.final_cost, rel=1e-9)
    solve = c.summary["hw_model"]["s_solve_model"]
    assert solve["device"]["top"] == "sba_pcg_double_c10240" and solve["device"]["calls_per_step"] == 1
    assert solve["pcg"]["priced_as"] == "the shipped top's loops"
    k = lmhls.bundle_adjust(*p, max_iterations=4, solver="pcg", backend="csim")
    assert k.summary["hw_model"]["s_solve_model"]["device"]["top"] is None


def run_cli_tool(name: str, *args: str) -> subprocess.CompletedProcess:
    """A tool built beside the CLI (build/host/ba/lmhls_gen_bal)."""
    return subprocess.run([str(cli_path().parent / "ba" / name), *args], capture_output=True, text=True)


def test_the_part_is_priced_as_the_cli_prices_it():
    """part="u55c" changes the model's part (the F is the same arithmetic); a part the CLI does not know is
    the CLI's usage error."""
    m = load(96)
    kc705 = lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="csim")
    u55c = lmhls.refine_fundamental(m[:, :2], m[:, 2:], backend="csim", part="u55c")
    np.testing.assert_array_equal(u55c.F, kc705.F)
    assert kc705.hw_model["part"] == "xc7k325tffg900-2"
    assert u55c.hw_model["part"] == "xcu55c-fsvh2892-2L-e"
    assert u55c.hw_model["transfer"]["ms"] < kc705.hw_model["transfer"]["ms"]
    assert u55c.hw_model["transfer"]["to_device_bytes"] == kc705.hw_model["transfer"]["to_device_bytes"]
    with pytest.raises(lmhls.UsageError, match="--part: expected kc705 or u55c, got 'u280'"):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], part="u280")


def test_bundle_adjust_priced_on_the_u55c(tmp_path):
    bal = tmp_path / "b16.bal"
    gen = run_cli_tool("lmhls_gen_bal", "--cameras", "16", "--points", "400", "--out", str(bal))
    assert gen.returncode == 0, gen.stderr
    p = lmhls.read_bal(bal)
    k = lmhls.bundle_adjust(*p, max_iterations=1).summary["hw_model"]
    u = lmhls.bundle_adjust(*p, max_iterations=1, part="u55c").summary["hw_model"]
    assert u["fit"]["part"] == "xcu55c-fsvh2892-2L-e" and u["memory"]["channels"] == 32
    assert k["fit"]["part"] == "xc7k325tffg900-2" and k["memory"]["channels"] == 1
    assert u["per_iteration"]["total"]["cycles"] < k["per_iteration"]["total"]["cycles"]
