"""Exceptions and warnings of cdpr_fast.

Every error a user can cause is one of these classes; each inherits from the builtin a user would
catch anyway (``ValueError`` for bad input, ``RuntimeError`` for a failed solve). Errors raised by
the Rust core carry the offending ``field`` and ``value`` (input errors) or the ``iterations`` and
``residual`` (convergence errors) as attributes.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar


class CdprError(Exception):
    """Base class of all cdpr_fast errors.

    Attributes
    ----------
    cables : tuple of int
        Indices of the cables the error is about (empty when it is about none, or unknown);
        the message names them.
    """

    cables: tuple[int, ...] = ()


class InvalidInputError(CdprError, ValueError):
    """An argument is NaN, infinite, of the wrong shape or outside its physical range.

    Attributes
    ----------
    field : str or None
        Name of the offending argument or field.
    value : float or None
        The offending value (first offending component of an array).
    """

    field: str | None = None
    value: float | None = None

    @classmethod
    def of(cls, field: str, message: str, value: float | None = None) -> InvalidInputError:
        """The error ``"<field>: <message>"`` with ``field`` (and ``value``) set."""
        err = cls(f"{field}: {message}")
        err.field = field
        err.value = value
        return err


class InvalidConfigError(CdprError, ValueError):
    """A robot description (file or dataclass) is malformed or non-physical."""


class ConvergenceError(CdprError, RuntimeError):
    """An iterative solve did not meet its tolerances.

    Attributes
    ----------
    iterations : int or None
        Iterations performed.
    residual : float or None
        Last residual, in the solve's normalised units.
    """

    iterations: int | None = None
    residual: float | None = None


class SlackCableError(CdprError, RuntimeError):
    """A cable cannot carry tension in the requested configuration."""


class InfeasiblePoseError(CdprError, RuntimeError):
    """No admissible tension distribution exists for the pose and wrench."""


class DegenerateConfigurationError(CdprError, RuntimeError):
    """A configuration the model cannot represent (e.g. a vertical cable folded on itself)."""


class ClusterError(CdprError, RuntimeError):
    """A Dask cluster could not finish a distributed computation (e.g. every worker lost)."""


class CdprWarning(UserWarning):
    """Base class of cdpr_fast warnings."""


class ConvergenceWarning(CdprWarning):
    """Some items of a batch failed to converge (or a result is poorly conditioned)."""


class ModelValidityWarning(CdprWarning):
    """A result leaves the validity range of a model assumption (e.g. no axial inertia)."""


class InvalidInputWarning(CdprWarning):
    """Some items of a batch had invalid inputs; their outputs are NaN."""


MAX_THREADS = 256
"""Most worker threads a call may ask for (``threads=``)."""

MAX_ITERATIONS = 10_000
"""Most iterations an iterative solve may be given (``max_iter=``)."""


def check_int(name: str, value: object, *, minimum: int = 1, maximum: int | None = None) -> int:
    """``value`` as an int within ``[minimum, maximum]``, or an error naming ``name``.

    Booleans and floats are refused (``True`` is not a count, ``2.0`` may be a typo).

    Raises
    ------
    InvalidInputError
        Naming ``name`` and the value.
    """
    import numpy as np

    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InvalidInputError.of(name, f"expected an integer, got {value!r}")
    v = int(value)
    if v < minimum or (maximum is not None and v > maximum):
        bound = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
        raise InvalidInputError.of(name, f"expected an integer {bound}, got {v}", float(v))
    return v


def check_threads(threads: object) -> int | None:
    """``threads=`` of a batch call: None (one per core) or ``1 <= threads <= MAX_THREADS``."""
    return None if threads is None else check_int("threads", threads, maximum=MAX_THREADS)


#: Status codes of batch outputs (``status`` arrays), as produced by the Rust core.
STATUS_OK = 0
STATUS_INVALID_INPUT = 1
STATUS_NOT_CONVERGED = 2
STATUS_SLACK = 3
STATUS_INFEASIBLE = 4
STATUS_DEGENERATE = 5
STATUS_INTERRUPTED = 6

STATUS_MESSAGES: dict[int, str] = {
    STATUS_OK: "ok",
    STATUS_INVALID_INPUT: "invalid input",
    STATUS_NOT_CONVERGED: "not converged",
    STATUS_SLACK: "slack cable",
    STATUS_INFEASIBLE: "infeasible",
    STATUS_DEGENERATE: "degenerate configuration",
    STATUS_INTERRUPTED: "interrupted",
}

__all__ = [
    "STATUS_DEGENERATE",
    "STATUS_INFEASIBLE",
    "STATUS_INTERRUPTED",
    "STATUS_INVALID_INPUT",
    "STATUS_MESSAGES",
    "STATUS_NOT_CONVERGED",
    "STATUS_OK",
    "STATUS_SLACK",
    "CdprError",
    "CdprWarning",
    "ConvergenceError",
    "ConvergenceWarning",
    "DegenerateConfigurationError",
    "InfeasiblePoseError",
    "InvalidConfigError",
    "InvalidInputError",
    "InvalidInputWarning",
    "ModelValidityWarning",
    "SlackCableError",
    "collect_warnings",
    "warn",
]


_COLLECTED: ContextVar[list[Warning] | None] = ContextVar("cdpr_fast_warnings", default=None)


def warn(message: str, category: type[Warning], stacklevel: int = 2) -> None:
    """Emit a cdpr_fast warning, or collect it inside :func:`collect_warnings`.

    The package's own warnings go through here instead of :func:`warnings.warn` so that a
    caller can gather them without touching the global warning filters
    (``warnings.catch_warnings`` is not thread-safe: warnings of other threads get lost).

    Parameters
    ----------
    message : str
    category : type of Warning
    stacklevel : int, optional
        As in :func:`warnings.warn`, counted from the caller of this function.
    """
    sink = _COLLECTED.get()
    if sink is not None:
        sink.append(category(message))
        return
    warnings.warn(message, category, stacklevel=stacklevel + 1)


@contextmanager
def collect_warnings() -> Iterator[list[Warning]]:
    """Gather the package's warnings emitted in this thread (and context) instead of emitting.

    Yields
    ------
    list of Warning
        The warnings, in order; ``str(w)`` is the message and ``type(w)`` the category.
    """
    sink: list[Warning] = []
    token = _COLLECTED.set(sink)
    try:
        yield sink
    finally:
        _COLLECTED.reset(token)
