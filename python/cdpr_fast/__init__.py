"""cdpr_fast: static and dynamic stiffness of cable-driven parallel robots with sagging cables.

A Rust core (elastic-catenary solves, robot statics, stiffness) under a Python front end.
Units are SI throughout: m, N, kg, kg/m, N/m, rad; frequencies in Hz.

Modules
-------
catenary
    The elastic catenary of one heavy, extensible cable (end point, flexibility, inverse solve,
    3×3 stiffness, profiles), batched.
robot, pose
    Robot descriptions (TOML files, dataclasses) and platform poses.
statics
    Inverse and forward statics with sagging cables, Cartesian stiffness, pose error.
dynamics
    Dynamic stiffness, natural frequencies (Wittrick–Williams), FRFs, mode shapes.
cable_modes
    The deflected shape of each cable along its arc in a mode (closed-form cable DSM).
workspace
    Sweeps over many poses (grids, Dask), with per-pose status.
datasets
    Every result as an xarray dataset and a file (.nc, .csv, .json), and back.
analysis
    What the command line prints and the report shows, computed once.
plotting, report, cli
    Figures, the HTML report and the ``cdpr-fast`` command line.
errors
    Exception and warning classes, batch status codes.

The layers and the data flow are described in ``docs/architecture.md``.
"""

from __future__ import annotations

from . import catenary, dynamics, errors, statics
from ._core import __version__
from .errors import (
    CdprError,
    CdprWarning,
    ClusterError,
    ConvergenceError,
    ConvergenceWarning,
    DegenerateConfigurationError,
    InfeasiblePoseError,
    InvalidConfigError,
    InvalidInputError,
    InvalidInputWarning,
    ModelValidityWarning,
    SlackCableError,
)
from .pose import Pose
from .robot import Cable, Platform, Robot

__all__ = [
    "Cable",
    "CdprError",
    "CdprWarning",
    "ClusterError",
    "ConvergenceError",
    "ConvergenceWarning",
    "DegenerateConfigurationError",
    "InfeasiblePoseError",
    "InvalidConfigError",
    "InvalidInputError",
    "InvalidInputWarning",
    "ModelValidityWarning",
    "Platform",
    "Pose",
    "Robot",
    "SlackCableError",
    "__version__",
    "catenary",
    "dynamics",
    "errors",
    "statics",
]
