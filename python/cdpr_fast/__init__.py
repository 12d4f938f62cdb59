"""cdpr_fast: static and dynamic stiffness of cable-driven parallel robots with sagging cables.

A Rust core (elastic-catenary solves, robot statics, stiffness) under a Python front end.
Units are SI throughout: m, N, kg, kg/m, N/m, rad; frequencies in Hz.

Modules
-------
catenary
    The elastic catenary of one heavy, extensible cable (end point, flexibility, inverse solve,
    3×3 stiffness, profiles), batched.
errors
    Exception and warning classes, batch status codes.
"""

from __future__ import annotations

from . import catenary, errors
from ._core import __version__
from .errors import (
    CdprError,
    CdprWarning,
    ConvergenceError,
    ConvergenceWarning,
    DegenerateConfigurationError,
    InfeasiblePoseError,
    InvalidConfigError,
    InvalidInputError,
    InvalidInputWarning,
    SlackCableError,
)

__all__ = [
    "CdprError",
    "CdprWarning",
    "ConvergenceError",
    "ConvergenceWarning",
    "DegenerateConfigurationError",
    "InfeasiblePoseError",
    "InvalidConfigError",
    "InvalidInputError",
    "InvalidInputWarning",
    "SlackCableError",
    "__version__",
    "catenary",
    "errors",
]
