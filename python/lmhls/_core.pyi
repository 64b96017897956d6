"""lmhls host library bindings (use the lmhls package, not this module)"""

from typing import Annotated

from numpy.typing import NDArray


def refine_fundamental(x1: Annotated[NDArray, dict(device='cpu', writable=False)], x2: Annotated[NDArray, dict(device='cpu', writable=False)], F0: Annotated[NDArray, dict(device='cpu', writable=False)] | None = None, *, arch: str | None = None, precision: str | None = None, residual: str | None = None, loss: str | None = None, loss_scale: float | None = None, solver: str | None = None, max_iterations: int | None = None, backend: str | None = None, xclbin: str | None = None, part: str | None = None) -> dict:
    """
    Refines F on matches x1[i] <-> x2[i] with the RFM kernel; returns a dict (json, F, residuals_px). Use lmhls.refine_fundamental, which documents the options.
    """

def refine_max_matches() -> int:
    """Largest number of matches the host kernel instance holds."""

def refine_images(img1: str | Annotated[NDArray, dict(device='cpu', writable=False)], img2: str | Annotated[NDArray, dict(device='cpu', writable=False)], options: dict) -> dict:
    """
    Image-pair pipeline of `lmhls refine IMG1 IMG2`; options as a dict of CLI option names (underscores for dashes). Use lmhls.refine_images, which documents them.
    """

def check_image_options(options: dict) -> None:
    """
    Checks refine_images options as refine_images does before it opens an image (UsageError, TypeError).
    """

def read_pair_list(path: bytes) -> list:
    """
    The pairs of a `lmhls refine --pairs` list: (line, image1, image2, parse_error) tuples, paths as bytes.
    """

def image_option_help() -> str:
    """The CLI's help text of the image options."""

def set_opencv_threads(n: int) -> None:
    """
    Threads OpenCV uses inside one call (SIFT); the batch sets 1 per worker thread, as `lmhls refine --pairs`.
    """

def bundle_adjust(cameras: Annotated[NDArray, dict(device='cpu', writable=False)], points: Annotated[NDArray, dict(device='cpu', writable=False)], observations: Annotated[NDArray, dict(device='cpu', writable=False)], camera_index: Annotated[NDArray, dict(device='cpu', writable=False)], point_index: Annotated[NDArray, dict(device='cpu', writable=False)], *, max_iterations: int | None = None, solver: str | None = None, precision: str | None = None, jacobian: str | None = None, loss: str | None = None, loss_scale: float | None = None, pcg_tolerance: float | None = None, pcg_max_iterations: int | None = None, pcg_model_tolerance: float | None = None, function_tolerance: float | None = None, gradient_tolerance: float | None = None, parameter_tolerance: float | None = None, backend: str | None = None, xclbin: str | None = None, threads: int | None = None, part: str | None = None) -> dict:
    """
    Bundle adjustment of `lmhls ba`; returns a dict (summary, cameras, points). Use lmhls.bundle_adjust.
    """

def read_bal(path: str) -> dict:
    """Reads a BAL file into a dict of arrays. Use lmhls.read_bal."""

def write_bal(path: str, cameras: Annotated[NDArray, dict(device='cpu', writable=False)], points: Annotated[NDArray, dict(device='cpu', writable=False)], observations: Annotated[NDArray, dict(device='cpu', writable=False)], camera_index: Annotated[NDArray, dict(device='cpu', writable=False)], point_index: Annotated[NDArray, dict(device='cpu', writable=False)]) -> None:
    """Writes a BAL file atomically. Use lmhls.write_bal."""
