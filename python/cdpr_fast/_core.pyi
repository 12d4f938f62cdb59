"""Type stubs of the private Rust extension ``cdpr_fast._core`` (checked with mypy.stubtest)."""

from typing import Any, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "DsmCore",
    "RobotCore",
    "StaticsCore",
    "SweepCore",
    "__version__",
    "catenary_check_spatial",
    "catenary_check_state",
    "catenary_profile_batch",
    "catenary_solve",
    "catenary_solve_batch",
    "catenary_spatial",
    "catenary_spatial_batch",
    "catenary_state",
    "catenary_state_batch",
    "forward_statics",
    "forward_statics_each",
    "forward_statics_one",
    "inextensible_knee",
    "inverse_statics",
    "inverse_statics_one",
    "workspace_sweep",
]

__version__: str

_F = NDArray[np.float64]
_I = NDArray[np.int32]

def catenary_solve(
    x: float,
    z: float,
    l0: float,
    weight: float,
    ea: float,
    max_iter: int = 60,
    rtol_position: float = 1e-12,
    rtol_force: float = 1e-11,
) -> tuple[float, float, float, float, int, float]: ...
def catenary_solve_batch(
    x: _F,
    z: _F,
    l0: _F,
    weight: _F,
    ea: _F,
    *,
    parallel: bool = True,
    threads: int | None = None,
    max_iter: int = 60,
    rtol_position: float = 1e-12,
    rtol_force: float = 1e-11,
) -> dict[str, Any]: ...
def catenary_state(
    fx: float, fz: float, l0: float, weight: float, ea: float
) -> tuple[float, ...]: ...
def catenary_spatial(
    exit_point: list[float] | tuple[float, float, float],
    attachment: list[float] | tuple[float, float, float],
    l0: float,
    weight: float,
    ea: float,
) -> list[float]: ...
def catenary_check_state(fx: float, fz: float, l0: float, weight: float, ea: float) -> None: ...
def catenary_check_spatial(
    exit_point: _F | list[float],
    attachment: _F | list[float],
    l0: float,
    weight: float,
    ea: float,
) -> None: ...
def catenary_state_batch(
    fx: _F, fz: _F, l0: _F, weight: _F, ea: _F, *, parallel: bool = True
) -> dict[str, Any]: ...
def catenary_spatial_batch(
    exit_point: _F,
    attachment: _F,
    l0: _F,
    weight: _F,
    ea: _F,
    *,
    parallel: bool = True,
    max_iter: int = 60,
    rtol_position: float = 1e-12,
    rtol_force: float = 1e-11,
) -> dict[str, Any]: ...
def catenary_profile_batch(
    fx: _F, fz: _F, l0: _F, weight: _F, ea: _F, npts: int, *, parallel: bool = True
) -> tuple[_F, _I]: ...

@final
class RobotCore:
    """A validated robot, built once from the Python description and frozen."""

    def __new__(
        cls,
        exit_points: _F,
        attachments: _F,
        linear_density: _F,
        ea: _F,
        tension_min: _F,
        tension_max: _F,
        *,
        rigid: bool,
        mass: float,
        center_of_mass: list[float] | tuple[float, float, float],
        inertia: list[list[float]],
        gravity: float,
        cable_names: list[str],
    ) -> RobotCore: ...
    @property
    def m(self) -> int: ...
    @property
    def dof(self) -> int: ...
    @property
    def length_scale(self) -> float: ...

@final
class StaticsCore:
    """One solved statics state, kept on the Rust side."""

    def columns(self) -> dict[str, Any]: ...
    @property
    def model(self) -> str: ...
    def stiffness(self, model: str) -> _F: ...
    def mass_matrix(self) -> _F: ...

def inverse_statics(
    robot: RobotCore,
    poses: _F,
    wrench: _F,
    added_mass: _F,
    *,
    model: str,
    parallel: bool = True,
    threads: int | None = None,
    max_iter: int = 100,
    rtol: float = 1e-12,
    warm: bool = False,
) -> dict[str, Any]: ...
def inextensible_knee(x: _F, z: _F, weight: _F) -> NDArray[np.float64]: ...
def inverse_statics_one(
    robot: RobotCore,
    pose: _F,
    wrench: _F,
    added_mass: float,
    *,
    model: str,
    max_iter: int = 100,
    rtol: float = 1e-12,
) -> StaticsCore: ...
def forward_statics_each(
    robot: RobotCore,
    unstrained_lengths: _F,
    initial_poses: _F,
    wrench: _F,
    added_mass: float,
    *,
    model: str,
    parallel: bool = True,
    threads: int | None = None,
    max_iter: int = 100,
    rtol: float = 1e-12,
) -> dict[str, Any]: ...
def forward_statics(
    robot: RobotCore,
    unstrained_lengths: _F,
    wrench: _F,
    added_mass: _F,
    initial: _F,
    *,
    model: str,
    parallel: bool = True,
    threads: int | None = None,
    max_iter: int = 100,
    rtol: float = 1e-12,
) -> dict[str, Any]: ...
def forward_statics_one(
    robot: RobotCore,
    unstrained_lengths: _F,
    wrench: _F,
    added_mass: float,
    initial: _F,
    *,
    model: str,
    max_iter: int = 100,
    rtol: float = 1e-12,
) -> StaticsCore: ...

@final
class DsmCore:
    """The robot DSM at one catenary statics state (optionally with FE chains)."""

    def __new__(cls, statics: StaticsCore, *, elements: int | None = None) -> DsmCore: ...
    @property
    def dof(self) -> int: ...
    def mass_matrix(self) -> _F: ...
    def cable_parameters(self) -> dict[str, _F]: ...
    def counts(
        self, omegas: _F, *, fe: bool = False, parallel: bool = True
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]: ...
    def eigenvalues(
        self, omegas: _F, index: NDArray[np.int64], *, fe: bool = False, parallel: bool = True
    ) -> NDArray[np.float64]: ...
    def undamped(self, omegas: _F, *, fe: bool = False, parallel: bool = True) -> _F: ...
    def damped(
        self,
        omegas: _F,
        *,
        loss_factor: float = 0.0,
        damp_tension: bool = False,
        viscous: float = 0.0,
        inverse: bool = False,
        parallel: bool = True,
    ) -> NDArray[np.complex128]: ...
    def cable_blocks(self, omegas: _F, *, fe: bool = False) -> _F: ...
    def slogdet(
        self,
        omegas: _F,
        *,
        loss_factor: float = 0.0,
        damp_tension: bool = False,
        viscous: float = 0.0,
    ) -> tuple[_F, _F]: ...

@final
class SweepCore:
    """A finished workspace sweep: per-pose columns and each pose's DSM."""

    def columns(self) -> dict[str, Any]: ...
    def counts(
        self, items: NDArray[np.int64], omegas: _F, *, parallel: bool = True
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]: ...
    def undamped(
        self, items: NDArray[np.int64], omegas: _F, *, parallel: bool = True
    ) -> NDArray[np.float64]: ...
    def cable_blocks(
        self, items: NDArray[np.int64], omegas: _F, *, parallel: bool = True
    ) -> NDArray[np.float64]: ...
    def eigenvalues(
        self,
        items: NDArray[np.int64],
        omegas: _F,
        index: NDArray[np.int64],
        *,
        parallel: bool = True,
    ) -> NDArray[np.float64]: ...
    def platform(
        self, items: NDArray[np.int64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...

def workspace_sweep(
    robot: RobotCore,
    poses: _F,
    wrench: _F,
    added_mass: float,
    *,
    stiffness: bool = True,
    pose_error: bool = True,
    frequency: bool = True,
    parallel: bool = True,
    threads: int | None = None,
) -> SweepCore: ...
