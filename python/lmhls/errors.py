"""Exceptions of lmhls: one class per exit code of the ``lmhls`` CLI (host/common/errors.hpp).

Every error the host reports for bad input is an :class:`Error`, which is a :class:`ValueError`; its
message is the CLI's one-line message naming the input and the problem, and ``exit_code`` is the code the
CLI would exit with.
"""

from __future__ import annotations

__all__ = [
    "Error",
    "KernelFailureError",
    "UsageError",
    "InputMissingError",
    "InputMalformedError",
    "ArrayError",
    "TooFewDataError",
    "DegenerateError",
    "OutputUnwritableError",
    "ImageUnusableError",
    "IdenticalInputsError",
    "DeviceUnavailableError",
    "error_class",
]


class Error(ValueError):
    """Base class of lmhls's errors. ``exit_code``: the CLI's exit code for this class."""

    exit_code: int = 1


class KernelFailureError(Error, RuntimeError):
    """The kernel ran but produced no usable result (CLI exit code 1)."""

    exit_code = 1


class UsageError(Error):
    """An option has a wrong value or options conflict (CLI exit code 2)."""

    exit_code = 2


class InputMissingError(Error, FileNotFoundError):
    """A named input file does not exist or cannot be opened (CLI exit code 3)."""

    exit_code = 3


class InputMalformedError(Error):
    """The input exists but its content is not valid (CLI exit code 4)."""

    exit_code = 4


class ArrayError(InputMalformedError, TypeError):
    """An array argument has the wrong dtype or shape (exit code 4 as malformed input)."""


class TooFewDataError(Error):
    """Fewer matches, inliers or features than the problem needs (CLI exit code 5)."""

    exit_code = 5


class DegenerateError(Error):
    """The data cannot determine the model: collinear points, a planar scene (CLI exit code 6)."""

    exit_code = 6


class OutputUnwritableError(Error):
    """An output path cannot be written (CLI exit code 7)."""

    exit_code = 7


class ImageUnusableError(Error):
    """An image decodes but is too small or has too few features (CLI exit code 9)."""

    exit_code = 9


class IdenticalInputsError(Error):
    """The two images are the same picture: no epipolar geometry (CLI exit code 10)."""

    exit_code = 10


class DeviceUnavailableError(Error):
    """The chosen backend cannot run the problem: no XRT runtime, device, xclbin or kernel, or the problem
    exceeds the shipped top's maxima (CLI exit code 11)."""

    exit_code = 11


_BY_CODE = {
    cls.exit_code: cls
    for cls in (
        KernelFailureError,
        UsageError,
        InputMissingError,
        InputMalformedError,
        TooFewDataError,
        DegenerateError,
        OutputUnwritableError,
        ImageUnusableError,
        IdenticalInputsError,
        DeviceUnavailableError,
    )
}


def error_class(exit_code: int) -> type[Error]:
    """The exception class of a CLI exit code (:class:`Error` for a code without its own class)."""
    return _BY_CODE.get(exit_code, Error)
