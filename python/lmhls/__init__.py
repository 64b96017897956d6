"""lmhls from Python: the host library of the lmhls project on numpy arrays.

- :func:`refine_fundamental` refines a fundamental matrix on point matches with the RFM LM kernel
  (C-simulation), as ``lmhls refine --matches FILE`` does;
- :func:`refine_images` runs the image-pair pipeline of ``lmhls refine IMG1 IMG2`` (SIFT, FLANN, robust
  initial F, LM refinement, inlier re-selection) on two paths or two images in memory;
- :func:`bundle_adjust`, :func:`read_bal`, :func:`write_bal` are ``lmhls ba`` and its BAL I/O;
- :mod:`lmhls.batch` maps :func:`refine_images` over a Dask cluster.

Every call releases the GIL while the pipeline and the kernels run, so threads refine in parallel. Bad
input raises an :class:`lmhls.Error` (a :class:`ValueError`) carrying the CLI's one-line message; see
:mod:`lmhls.errors` for one class per CLI exit code.
"""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Optional, Union

import numpy as np

from . import _core
from . import errors as _errors
from .errors import *  # noqa: F401,F403 (the error classes, listed once in errors.__all__)

__version__: str = _core.__version__

__all__ = [
    "__version__",
    "refine_fundamental",
    "refine_images",
    "bundle_adjust",
    "read_bal",
    "write_bal",
    "RefineResult",
    "ImagePairResult",
    "BalProblem",
    "BundleAdjustResult",
]
__all__ += [name for name in _errors.__all__ if name != "error_class"]

ImageLike = Union[str, "os.PathLike[str]", np.ndarray]


@dataclass(frozen=True)
class RefineResult:
    """Result of :func:`refine_fundamental`.

    ``F`` is 3x3 with x2^T F x1 = 0, unit Frobenius norm, largest-magnitude entry positive, rank 2.
    ``status``: ``converged``, ``max_iterations`` or ``singular`` (the CLI exits with 1 on ``singular``).
    ``iterations``: LM passes; ``case1`` (accepted steps and the first pass) + ``case2`` (rejected).
    ``rms_initial_px`` / ``rms_final_px``: RMS of the chosen residual at F0 and F, pixels.
    ``residuals_px``: per-match residual at F. ``hw_model``: the modeled hardware cost (cycles, latency,
    DSP, per-stage cycles). ``report``: the object ``lmhls refine --matches ... --json`` prints.
    """

    F: np.ndarray
    status: str
    iterations: int
    case1: int
    case2: int
    matches: int
    rms_initial_px: float
    rms_final_px: float
    rank2_ratio: float
    arch: str
    precision: str
    hw_model: dict
    residuals_px: np.ndarray = field(repr=False)
    report: dict = field(repr=False)

    def to_dict(self) -> dict:
        """The CLI's JSON object (``lmhls refine --matches FILE --json`` without ``input`` / ``init``)."""
        return json.loads(json.dumps(self.report))


@dataclass(frozen=True)
class ImagePairResult:
    """Result of :func:`refine_images`: the fields of ``lmhls refine IMG1 IMG2 --json``.

    ``F`` / ``F_initial``: refined and robust initial F (3x3). ``inliers`` / ``inliers_initial``: counts.
    ``rms_initial_px`` / ``rms_final_px``: symmetric epipolar distance over the final inliers under
    F_initial / F. ``putative_matches``: (N, 4) x1 y1 x2 y2 of the SIFT matches in pixels of the images;
    ``inlier_mask``: (N,) bool, the final inliers among them. ``report``: the complete CLI JSON object
    (keypoints, timings_ms, hw_model of the last kernel run, ...).
    """

    F: np.ndarray
    F_initial: np.ndarray
    status: str
    inliers: int
    inliers_initial: int
    rms_initial_px: float
    rms_final_px: float
    hw_model: dict
    timings_ms: dict
    putative_matches: np.ndarray = field(repr=False)
    inlier_mask: np.ndarray = field(repr=False)
    report: dict = field(repr=False)

    def to_dict(self) -> dict:
        """The CLI's JSON object (what ``lmhls refine IMG1 IMG2 --json`` prints)."""
        return json.loads(json.dumps(self.report))


class BalProblem(NamedTuple):
    """A BAL problem as arrays (host/ba/bal_problem.hpp): ``cameras`` (C, 9) w[3] t[3] f k1 k2,
    ``points`` (P, 3), ``observations`` (O, 2) pixels, ``camera_index`` / ``point_index`` (O,) int32.
    A tuple in the order :func:`bundle_adjust` takes: ``bundle_adjust(*read_bal(path))``."""

    cameras: np.ndarray
    points: np.ndarray
    observations: np.ndarray
    camera_index: np.ndarray
    point_index: np.ndarray


@dataclass(frozen=True)
class BundleAdjustResult:
    """Result of :func:`bundle_adjust`: refined ``cameras`` (C, 9) and ``points`` (P, 3), and the run's
    ``summary`` (the fields of ``lmhls ba --json``: costs, iterations, status, times, solver, hw_model,
    plus ``log``, one dict per iteration as the CLI's iteration log)."""

    cameras: np.ndarray
    points: np.ndarray
    status: str
    initial_cost: float
    final_cost: float
    iterations: int
    summary: dict = field(repr=False)


def refine_fundamental(
    x1: np.ndarray,
    x2: np.ndarray,
    F0: Optional[np.ndarray] = None,
    *,
    arch: Optional[str] = None,
    precision: Optional[str] = None,
    residual: Optional[str] = None,
    loss: Optional[str] = None,
    loss_scale: Optional[float] = None,
    solver: Optional[str] = None,
    max_iterations: Optional[int] = None,
    backend: Optional[str] = None,
    xclbin: Optional[str] = None,
    part: Optional[str] = None,
) -> RefineResult:
    """Refines a fundamental matrix on matches ``x1[i] <-> x2[i]`` with the RFM LM kernel (C-simulation).

    The same computation as ``lmhls refine --matches FILE [--init F0]``: Hartley normalisation, the kernel
    in the chosen architecture and precision, F denormalised and reported in pixels of the inputs.

    Args:
        x1, x2: (N, 2) float64 or float32 arrays of pixel coordinates, N >= 8 (at most
            ``lmhls._core.refine_max_matches()``). Copied once into the host's match list.
        F0: initial 3x3 F (x2^T F0 x1 = 0); None: the normalised 8-point estimate, as the CLI.
        arch: ``"stream"`` (default) or ``"seed"``. precision: ``"double"`` (default) or ``"float"``.
        residual: ``"symmetric"`` (default, the seed's eq. 11) or ``"sampson"``.
        loss: ``"none"`` (default), ``"huber"`` or ``"cauchy"``; loss_scale: its scale in pixels (1).
        solver: stage-7 solver, ``"ldlt"`` (default) or ``"row-reduction"``.
        max_iterations: LM iteration limit (200).
        backend: where the kernel runs: ``"template"`` (default, the C++ kernel on this CPU), ``"csim"``
            (the shipped top of this arch and precision in C-simulation, with the buffers its ports take;
            at most its MaxMatches matches) or ``"xrt"`` (that top on a board, ``xclbin`` its FPGA binary).
            ``hw_model["top"]`` names the top the hardware figures are for.
        part: the board ``hw_model`` prices, ``"kc705"`` (default, the seed's) or ``"u55c"`` (Alveo U55C).

    Raises:
        ArrayError: x1, x2 or F0 of the wrong dtype or shape.
        UsageError: an option value the CLI rejects. TooFewDataError: fewer than 8 matches.
        DegenerateError: collinear or coincident points. InputMalformedError: non-finite input.
        DeviceUnavailableError: the backend cannot run it (more matches than the top holds; for xrt no
            runtime, device, xclbin or kernel).
    """
    d = _core.refine_fundamental(
        x1, x2, F0, arch=arch, precision=precision, residual=residual, loss=loss,
        loss_scale=loss_scale, solver=solver, max_iterations=max_iterations, backend=backend, xclbin=xclbin,
        part=part,
    )
    report = json.loads(d["json"])
    it = report["iterations"]
    return RefineResult(
        F=d["F"], status=report["status"], iterations=it["total"], case1=it["case1"], case2=it["case2"],
        matches=report["matches"], rms_initial_px=report["rms_initial_px"], rms_final_px=report["rms_final_px"],
        rank2_ratio=report["rank2_ratio"], arch=report["arch"], precision=report["precision"],
        hw_model=report["hw_model"], residuals_px=d["residuals_px"], report=report,
    )


def _image_argument(img: Any, name: str) -> Any:
    if isinstance(img, (str, os.PathLike)):
        return os.fspath(img)
    if hasattr(img, "__array_interface__") or hasattr(img, "__dlpack__") or hasattr(img, "__array__"):
        return img if isinstance(img, np.ndarray) else np.asarray(img)
    raise ArrayError(f"{name}: expected an image path or a uint8 image array, got {type(img).__name__}")


def refine_images(img1: ImageLike, img2: ImageLike, **options: Any) -> ImagePairResult:
    """Refines F between two images with the pipeline of ``lmhls refine IMG1 IMG2``.

    Args:
        img1, img2: paths (any format OpenCV reads) or uint8 arrays, (H, W) grayscale or (H, W, 3) BGR as
            ``cv2.imread`` returns them ((H, W, 4) BGRA too). Arrays with the usual row-major layout are
            used in place (no copy); colour is converted to gray with OpenCV as the CLI's loader does.
        **options: the CLI's options of ``lmhls refine`` for images, named with underscores, same defaults
            and checks: ``max_size``, ``features``, ``ratio``, ``mutual`` (bool), ``guided`` (bool: guided
            matching; ``putative_matches`` and ``inlier_mask`` are then of the guided set), ``init_method``,
            ``ransac_threshold``, ``confidence``, ``seed`` (the robust estimator's draw; 0, the default, is
            the CLI's default draw), ``refine_on``, ``inlier_threshold``, ``rounds``, the core's
            ``arch``, ``precision``, ``residual``, ``loss`` (default ``"cauchy"`` on images),
            ``loss_scale``, ``solver``, ``max_iterations``, and the outputs ``out`` (F file),
            ``matches_out``, ``draw`` (picture), ``draw_lines``. ``lmhls._core.image_option_help()`` prints
            the CLI's help of the image options.

    Raises:
        InputMissingError, InputMalformedError, ImageUnusableError, IdenticalInputsError, TooFewDataError,
        DegenerateError: with the CLI's message naming the image (``img1 (array)`` for an array).
        UsageError: an option value the CLI rejects. TypeError: an unknown option.
        ArrayError: an array that is not a uint8 image.
    """
    d = _core.refine_images(_image_argument(img1, "img1"), _image_argument(img2, "img2"), options)
    report = json.loads(d["json"])
    return ImagePairResult(
        F=d["F"], F_initial=d["F_initial"], status=report["status"], inliers=report["inliers"],
        inliers_initial=report["inliers_initial"], rms_initial_px=report["rms_initial_px"],
        rms_final_px=report["rms_final_px"], hw_model=report["hw_model"], timings_ms=report["timings_ms"],
        putative_matches=d["matches"], inlier_mask=d["inlier"].view(np.bool_), report=report,
    )


def bundle_adjust(
    cameras: np.ndarray,
    points: np.ndarray,
    observations: np.ndarray,
    camera_index: np.ndarray,
    point_index: np.ndarray,
    *,
    max_iterations: Optional[int] = None,
    solver: Optional[str] = None,
    precision: Optional[str] = None,
    jacobian: Optional[str] = None,
    loss: Optional[str] = None,
    loss_scale: Optional[float] = None,
    pcg_tolerance: Optional[float] = None,
    pcg_max_iterations: Optional[int] = None,
    pcg_model_tolerance: Optional[float] = None,
    function_tolerance: Optional[float] = None,
    gradient_tolerance: Optional[float] = None,
    parameter_tolerance: Optional[float] = None,
    backend: Optional[str] = None,
    xclbin: Optional[str] = None,
    threads: Optional[int] = None,
    part: Optional[str] = None,
) -> BundleAdjustResult:
    """Bundle adjustment of a BAL problem with the SBA kernels (C-simulation), as ``lmhls ba``.

    Args:
        cameras: (C, 9) float64, per camera w[3] (angle-axis), t[3], f, k1, k2 (BAL convention).
        points: (P, 3) float64. observations: (O, 2) float64 pixels (BAL: centred, y up).
        camera_index, point_index: (O,) integer arrays; every camera and point needs an observation.
        max_iterations: LM limit (50). solver: ``"auto"`` (default), ``"dense"``, ``"sparse"`` (CHOLMOD),
            ``"pcg"`` (Schur-Jacobi PCG), ``"matrix-free"`` (the same PCG without forming S) or ``"kernel"``
            (the HLS Cholesky). precision: ``"double"`` (default)
            or ``"float"``. jacobian: ``"analytic"`` (default) or ``"fd"``.
        loss: ``"none"`` (default, least squares), ``"huber"`` or ``"cauchy"``; loss_scale: its scale in
            pixels (1). Costs reported are then the robust ones.
        pcg_tolerance, pcg_max_iterations, pcg_model_tolerance: the PCG stop tests (1e-3, 500, 0.1), as
            ``lmhls ba --pcg-*``. *_tolerance (function, gradient, parameter): the LM stop tests.
        backend: where U, W, eps_a, V and eps_b, V*^-1, Y, the S tiles, e and the back substitution are
            computed: ``"template"`` (default), ``"csim"`` (the shipped SBA tops of this precision in
            C-simulation, as many calls as the problem needs; the summary's ``hw_model["s_engine"]["device"]``, ``hw_model["v_inverse"]["device"]``
            and so on give the calls and their transfers) or ``"xrt"`` (those tops on a board, ``xclbin`` their
            FPGA binary).
        threads: threads for the steps that split, as ``lmhls ba --threads`` (default 0: every hardware thread); the
            result is the same for every count.
        part: the board the summary's ``hw_model`` prices (its memory, DSP48/BRAM/URAM budgets, host link),
            ``"kc705"`` (default) or ``"u55c"`` (Alveo U55C, HBM), as ``lmhls ba --part``.

    With ``precision="float"`` on values float cannot evaluate faithfully (the double cost of the result
    above that of the start), the start is returned and a ``RuntimeWarning`` says so (``summary`` has it as
    ``precision_warning``).

    The inputs are copied into the host's problem; the refined arrays are handed over without a copy.

    Raises:
        ArrayError: wrong dtype or shape. InputMalformedError: an index out of range, a camera or point
        without an observation, a non-finite value, a problem larger than the kernels' maxima.
        UsageError: an option value the CLI rejects. DeviceUnavailableError: the backend cannot run it (a
        camera with more observations than the top's row buffer; for xrt no runtime, device or xclbin).
    """
    d = _core.bundle_adjust(
        cameras, points, observations, camera_index, point_index, max_iterations=max_iterations,
        solver=solver, precision=precision, jacobian=jacobian, loss=loss, loss_scale=loss_scale,
        pcg_tolerance=pcg_tolerance, pcg_max_iterations=pcg_max_iterations,
        pcg_model_tolerance=pcg_model_tolerance, function_tolerance=function_tolerance,
        gradient_tolerance=gradient_tolerance, parameter_tolerance=parameter_tolerance, backend=backend,
        xclbin=xclbin, threads=threads, part=part,
    )
    s = d["summary"]
    if "precision_warning" in s:
        warnings.warn("bundle_adjust: " + s["precision_warning"], RuntimeWarning, stacklevel=2)
    return BundleAdjustResult(
        cameras=d["cameras"], points=d["points"], status=s["status"], initial_cost=s["initial_cost"],
        final_cost=s["final_cost"], iterations=s["iterations"], summary=s,
    )


def read_bal(path: Union[str, "os.PathLike[str]"]) -> BalProblem:
    """Reads a BAL file (the reader of ``lmhls ba``, with its checks and messages)."""
    d = _core.read_bal(os.fspath(path))
    return BalProblem(d["cameras"], d["points"], d["observations"], d["camera_index"], d["point_index"])


def write_bal(path: Union[str, "os.PathLike[str]"], problem: BalProblem) -> None:
    """Writes ``problem`` (a :class:`BalProblem` or the same five arrays as a tuple) as BAL text with 17
    significant digits, atomically: a failed write leaves no partial file."""
    cameras, points, observations, camera_index, point_index = problem
    _core.write_bal(os.fspath(path), cameras, points, observations, camera_index, point_index)
