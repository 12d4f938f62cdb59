"""Type stubs of the private Rust extension ``cdpr_fast._core`` (checked with mypy.stubtest)."""

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "__version__",
    "catenary_check_spatial",
    "catenary_check_state",
    "catenary_profile_batch",
    "catenary_solve",
    "catenary_solve_batch",
    "catenary_spatial_batch",
    "catenary_state_batch",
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
) -> dict[str, NDArray[np.float64] | NDArray[np.int32]]: ...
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
) -> dict[str, NDArray[np.float64] | NDArray[np.int32]]: ...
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
) -> dict[str, NDArray[np.float64] | NDArray[np.int32]]: ...
def catenary_profile_batch(
    fx: _F, fz: _F, l0: _F, weight: _F, ea: _F, npts: int, *, parallel: bool = True
) -> tuple[_F, _I]: ...
