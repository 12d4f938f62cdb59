"""The scalar fast paths of cdpr_fast.catenary: the same results and the same errors, cheaper.

A call of ``solve``, ``state``, ``endpoint``, ``flexibility`` or ``stiffness`` whose arguments are
all plain numbers takes a fast path (see the docstring of ``cdpr_fast.catenary``). These tests
hold it to two references:

* the scalar calls as they were before the fast paths (``old_*`` below: the same conversions
  and core calls, written out here so that a change of the package's helpers cannot move them):
  every outcome, a result or an error, must be the same, bit for bit and message for message;
* the one-element-array call of the same function: the same numbers bit for bit, and where the
  scalar call raises, a non-zero status of the matching kind (the array path never raises for
  one item, except for arguments that are not numbers at all, where it names the same field).

The fast paths of ``state`` and ``stiffness`` use the scalar binding functions
``_core.catenary_state`` and ``_core.catenary_spatial`` when the extension has them, else one item
of the batch functions; the ``binding`` fixture runs the tests both ways, the first with a
Python emulation of those functions when the extension lacks them.
"""

from __future__ import annotations

import dataclasses
import math
import pickle
import warnings
from collections.abc import Callable
from decimal import Decimal
from fractions import Fraction
from typing import Any

import cdpr_fast.catenary as cat
import numpy as np
import pytest
from cdpr_fast import _core
from cdpr_fast.errors import (
    MAX_ITERATIONS,
    STATUS_DEGENERATE,
    STATUS_INVALID_INPUT,
    STATUS_NOT_CONVERGED,
    STATUS_OK,
    STATUS_SLACK,
    CdprWarning,
    ConvergenceError,
    DegenerateConfigurationError,
    InvalidInputError,
    SlackCableError,
    check_int,
    check_threads,
)
from hypothesis import given, settings
from hypothesis import strategies as st

CABLE = ("l0", "weight", "ea")
SOLVE_ARGS = ("x", "z", *CABLE)
STATE_ARGS = ("fx", "fz", *CABLE)

NOT_SCALAR = object()
"""What a reference returns for a call that is not a scalar call (a batch of shape != ())."""


# --- the scalar calls as they were before their fast paths -----------------------------------


def old_as_float_array(name: str, value: Any) -> np.ndarray:
    try:
        arr = np.asarray(value)
        if arr.dtype.kind not in "iuf":
            raise TypeError(f"dtype {arr.dtype}")
        return np.asarray(arr, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError.of(name, f"expected real numbers, got {value!r} ({exc})") from None


def old_check_tolerance(name: str, value: Any) -> float:
    v = old_as_float_array(name, value)
    if v.ndim != 0 or not (1e-16 <= float(v) <= 0.1):
        raise InvalidInputError.of(name, f"expected a number in [1e-16, 0.1], got {value!r}")
    return float(v)


def old_columns(scalars: dict[str, Any], vectors: dict[str, Any] | None = None) -> Any:
    """The old ``_broadcast`` for calls of shape (): ``None`` for any other shape."""
    arrays = {k: old_as_float_array(k, v) for k, v in scalars.items()}
    vecs = {k: old_as_float_array(k, v) for k, v in (vectors or {}).items()}
    for k, v in vecs.items():
        if v.ndim == 0 or v.shape[-1] != 3:
            raise InvalidInputError.of(k, f"expected shape (..., 3), got {v.shape}")
    try:
        shape = np.broadcast_shapes(
            *(a.shape for a in arrays.values()), *(v.shape[:-1] for v in vecs.values())
        )
    except ValueError as exc:
        names = ", ".join([*arrays, *vecs])
        raise InvalidInputError(f"{names}: shapes do not broadcast ({exc})") from None
    if shape != ():
        return None
    out = {k: np.require(a.reshape(-1), np.float64, ["C", "A"]) for k, a in arrays.items()}
    for k, v in vecs.items():
        out[k] = np.require(v.reshape(-1), np.float64, ["C", "A"])
    return out


def old_solve(
    x: Any,
    z: Any,
    l0: Any,
    weight: Any,
    ea: Any,
    *,
    threads: Any = None,
    max_iter: Any = 60,
    rtol_position: Any = 1e-12,
    rtol_force: Any = 1e-11,
) -> Any:
    max_iter = check_int("max_iter", max_iter, maximum=MAX_ITERATIONS)
    threads = check_threads(threads)
    rtol_position = old_check_tolerance("rtol_position", rtol_position)
    rtol_force = old_check_tolerance("rtol_force", rtol_force)
    values = (x, z, l0, weight, ea)
    if not (all(np.ndim(v) == 0 for v in values) and threads is None):
        return NOT_SCALAR
    args = [float(old_as_float_array(k, v)) for k, v in zip(SOLVE_ARGS, values, strict=True)]
    fx, fz, tb, ta, it, res = _core.catenary_solve(
        *args, max_iter=max_iter, rtol_position=rtol_position, rtol_force=rtol_force
    )
    f = np.float64
    return cat.SolveResult(
        fx=np.asarray(f(fx)),
        fz=np.asarray(f(fz)),
        tension_platform=np.asarray(f(tb)),
        tension_exit=np.asarray(f(ta)),
        residual=np.asarray(f(res)),
        iterations=np.asarray(it, dtype=np.int32),
        status=np.asarray(STATUS_OK, dtype=np.int32),
    )


def old_state(fx: Any, fz: Any, l0: Any, weight: Any, ea: Any) -> Any:
    a = old_columns(dict(zip(STATE_ARGS, (fx, fz, l0, weight, ea), strict=True)))
    if a is None:
        return NOT_SCALAR
    out = _core.catenary_state_batch(*(a[k] for k in STATE_ARGS))
    if out["status"][0] != STATUS_OK:
        _core.catenary_check_state(*(float(a[k][0]) for k in STATE_ARGS))
        raise AssertionError("the batch failed where the check did not")
    return cat.CableState(
        endpoint=out["endpoint"].reshape(2),
        flexibility=out["flexibility"].reshape(2, 2),
        dendpoint_dl0=out["dendpoint_dl0"].reshape(2),
        tension_platform=out["tension_platform"].reshape(()),
        tension_exit=out["tension_exit"].reshape(()),
        strained_length=out["strained_length"].reshape(()),
        status=out["status"].reshape(()),
    )


def old_endpoint(*args: Any) -> Any:
    s = old_state(*args)
    return s if s is NOT_SCALAR else (s.endpoint[..., 0], s.endpoint[..., 1])


def old_flexibility(*args: Any) -> Any:
    s = old_state(*args)
    return s if s is NOT_SCALAR else (s.flexibility, s.dendpoint_dl0)


def old_stiffness(exit_point: Any, attachment: Any, l0: Any, weight: Any, ea: Any) -> Any:
    a = old_columns(
        dict(zip(CABLE, (l0, weight, ea), strict=True)),
        {"exit_point": exit_point, "attachment": attachment},
    )
    if a is None:
        return NOT_SCALAR
    out = _core.catenary_spatial_batch(
        a["exit_point"], a["attachment"], a["l0"], a["weight"], a["ea"]
    )
    if out["status"][0] != STATUS_OK:
        _core.catenary_check_spatial(
            a["exit_point"], a["attachment"], *(float(a[k][0]) for k in CABLE)
        )
        raise AssertionError("the batch failed where the check did not")
    return cat.CableStiffness(
        stiffness=out["stiffness"].reshape(3, 3), force=out["force"].reshape(3)
    )


OLD: dict[str, Callable[..., Any]] = {
    "solve": old_solve,
    "state": old_state,
    "endpoint": old_endpoint,
    "flexibility": old_flexibility,
    "stiffness": old_stiffness,
}
NEW: dict[str, Callable[..., Any]] = {
    "solve": cat.solve,
    "state": cat.state,
    "endpoint": cat.endpoint,
    "flexibility": cat.flexibility,
    "stiffness": cat.stiffness,
}


# --- the scalar binding functions of the fast paths -----------------------------------------

STATE_OUTPUTS = (
    "endpoint",
    "flexibility",
    "dendpoint_dl0",
    "tension_platform",
    "tension_exit",
    "strained_length",
)


def emulated_catenary_state(fx: float, fz: float, l0: float, weight: float, ea: float) -> tuple:
    """What ``_core.catenary_state`` is to do: one item of the batch, or the check's error."""
    args = (fx, fz, l0, weight, ea)
    assert all(type(v) is float for v in args), args  # the fast path passes floats only
    _core.catenary_check_state(*args)
    out = _core.catenary_state_batch(*(np.array([v]) for v in args))
    assert out["status"][0] == STATUS_OK
    return tuple(np.concatenate([out[k] for k in STATE_OUTPUTS]).tolist())


def emulated_catenary_spatial(
    exit_point: list[float], attachment: list[float], l0: float, weight: float, ea: float
) -> tuple:
    """What ``_core.catenary_spatial`` is to do: one item of the batch, or the check's error."""
    for p in (exit_point, attachment):
        assert type(p) is list and len(p) == 3 and all(type(v) is float for v in p), p
    assert all(type(v) is float for v in (l0, weight, ea))
    _core.catenary_check_spatial(exit_point, attachment, l0, weight, ea)
    out = _core.catenary_spatial_batch(
        np.array(exit_point), np.array(attachment), *(np.array([v]) for v in (l0, weight, ea))
    )
    assert out["status"][0] == STATUS_OK
    return tuple(np.concatenate([out["stiffness"], out["force"]]).tolist())


@pytest.fixture(params=["scalar binding", "extension as built"])
def binding(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Run a test with the scalar binding functions (emulated if absent), then as built."""
    if request.param == "scalar binding":
        if getattr(_core, "catenary_state", None) is None:
            monkeypatch.setattr(cat, "_core_state", emulated_catenary_state)
        if getattr(_core, "catenary_spatial", None) is None:
            monkeypatch.setattr(cat, "_core_spatial", emulated_catenary_spatial)
    return str(request.param)


# --- comparing outcomes ------------------------------------------------------------------


def outcome(func: Callable[..., Any], *args: Any, **kwargs: Any) -> tuple[str, Any]:
    """``("ok", result)`` or ``("raised", exception)``; warnings are errors."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return "ok", func(*args, **kwargs)
        except Exception as exc:
            return "raised", exc


def error_signature(exc: BaseException) -> tuple[Any, ...]:
    """Class, message and data attributes of an error (NaN-aware: values by ``repr``)."""
    data = tuple(
        repr(getattr(exc, a, None)) for a in ("field", "value", "iterations", "residual", "cables")
    )
    return (type(exc), exc.args, data)


def leaves(result: Any) -> list[np.ndarray]:
    """The arrays of a result, in field order (dataclasses, named tuples and tuples)."""
    if dataclasses.is_dataclass(result):
        return [getattr(result, f.name) for f in dataclasses.fields(result)]
    assert isinstance(result, tuple), type(result)
    return list(result)


def assert_identical(got: Any, ref: Any) -> None:
    """Same result type, and every array of the same type, dtype, shape, flags and bytes."""
    assert type(got) is type(ref)
    g, r = leaves(got), leaves(ref)
    assert len(g) == len(r)
    for a, b in zip(g, r, strict=True):
        assert type(a) is np.ndarray and type(b) is np.ndarray, (type(a), type(b))
        assert (a.dtype, a.shape) == (b.dtype, b.shape)
        assert a.flags.writeable == b.flags.writeable
        assert a.tobytes() == b.tobytes(), (a, b)
        np.testing.assert_array_equal(a, b)  # == on the values, as well as the bits


def assert_same_outcome(name: str, *args: Any, **kwargs: Any) -> tuple[str, Any]:
    """The new call has the outcome of the old one; returns it."""
    ref = outcome(OLD[name], *args, **kwargs)
    if ref[0] == "ok" and ref[1] is NOT_SCALAR:
        return ref  # a batch: not what these tests are about
    got = outcome(NEW[name], *args, **kwargs)
    assert got[0] == ref[0], (name, args, kwargs, got, ref)
    if ref[0] == "raised":
        assert error_signature(got[1]) == error_signature(ref[1]), (args, kwargs)
    else:
        assert_identical(got[1], ref[1])
    return got


STATUS_OF = {
    InvalidInputError: STATUS_INVALID_INPUT,
    ConvergenceError: STATUS_NOT_CONVERGED,
    SlackCableError: STATUS_SLACK,
    DegenerateConfigurationError: STATUS_DEGENERATE,
}


def one_element(name: str, args: tuple[Any, ...], kwargs: dict[str, Any]) -> tuple[str, Any]:
    """The call with every argument as an array of one item (points: shape (1, 3))."""
    arrays = tuple(np.array([v]) for v in args)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = NEW[name](*arrays, **kwargs)
        except Exception as exc:
            return "raised", exc
    assert all(issubclass(w.category, CdprWarning) for w in caught)
    return "ok", result


def assert_matches_one_element(
    name: str, args: tuple[Any, ...], kwargs: dict[str, Any], scalar: tuple[str, Any]
) -> None:
    """The one-element-array call agrees with the scalar call's outcome ``scalar``."""
    kind, res = one_element(name, args, kwargs)
    if scalar[0] == "ok":
        assert kind == "ok", res
        # Drop the batch axis: a one-element call is the scalar call with shape (1, ...).
        batch = [np.asarray(a[0]) for a in leaves(res)]
        for a, b in zip(leaves(scalar[1]), batch, strict=True):
            assert (a.dtype, a.shape, a.tobytes()) == (b.dtype, b.shape, b.tobytes())
        return
    err = scalar[1]
    if kind == "raised":  # not numbers at all: both name the same argument
        assert type(res) is type(err) and res.field == err.field, (res, err)
        return
    status = res.status if name in ("solve", "state") else None
    if status is None:  # endpoint, flexibility, stiffness: NaN where the item failed
        assert all(np.isnan(a).all() for a in leaves(res)), res
    else:
        assert int(status[0]) == STATUS_OF[type(err)], (status, err)


# --- random valid (and some failing) cables ------------------------------------------------


class Real(float):
    """A float subclass (numpy converts it; the fast path leaves it to the general path)."""


def random_states(n: int, seed: int) -> list[tuple[float, ...]]:
    """``(fx, fz, l0, weight, ea)`` of CDPR-range cables (as in test_catenary.random_cases).

    Spans 0.2-50 m, w 0 (1 %) or 1e-4-50 N/m, EA 1e3-1e8 N, sag ratios 1e-6-0.3, rising and
    falling cables, 10 % near-vertical and 1 % vertical ones (fx = 0, taut).
    """
    rng = np.random.default_rng(seed)
    out: list[tuple[float, ...]] = []
    while len(out) < n:
        l0 = 10 ** rng.uniform(np.log10(0.2), np.log10(50))
        w = 0.0 if rng.uniform() < 0.01 else 10 ** rng.uniform(-4, np.log10(50))
        ea = 10 ** rng.uniform(3, 8)
        tau = max(w, 1e-3) * l0 / 10 ** rng.uniform(-6, np.log10(0.3))
        u = rng.uniform()
        if u < 0.01:
            fx, fz = 0.0, tau + w * l0
        else:
            ang = (
                rng.choice([-1, 1]) * rng.uniform(1.55, 1.5707)
                if u < 0.1
                else rng.uniform(-1.45, 1.45)
            )
            fx, fz = tau * np.cos(ang), tau * np.sin(ang) + 0.5 * w * l0
        if not 1e-6 <= max(np.hypot(fx, fz), np.hypot(fx, fz - w * l0)) / ea < 0.05:
            continue
        out.append(tuple(float(v) for v in (fx, fz, l0, w, ea)))
    return out


def mixed_types(values: tuple[float, ...], rng: np.random.Generator) -> tuple[Any, ...]:
    """Mostly the floats themselves; sometimes ints, numpy scalars, 0-d arrays, a subclass."""

    def as_int(v: float) -> Any:
        return round(v) if round(v) != 0 else v  # an int zero would be another cable

    def as_int64(v: float) -> Any:
        return np.int64(round(v)) if round(v) != 0 else v

    kinds: list[Callable[[float], Any]] = [as_int, as_int64, np.float64, np.float32, np.array, Real]
    return tuple(
        v if rng.uniform() < 0.8 else kinds[int(rng.integers(len(kinds)))](v) for v in values
    )


CASES = 4000


@pytest.mark.parametrize("name", ["state", "endpoint", "flexibility"])
def test_state_family_matches_the_old_scalar_call_and_the_array_call(name, binding):
    rng = np.random.default_rng(11)
    for i, case in enumerate(random_states(CASES, seed=10)):
        args = case if i % 4 else mixed_types(case, rng)
        got = assert_same_outcome(name, *args)
        assert_matches_one_element(name, args, {}, got)


def endpoints(states: list[tuple[float, ...]]) -> list[tuple[float, ...]]:
    """``(x, z, l0, weight, ea)`` of the states (their end points, from one batch call)."""
    cols = [np.array(c) for c in zip(*states, strict=True)]
    e = _core.catenary_state_batch(*cols)["endpoint"].reshape(-1, 2)
    return [(float(p[0]), float(p[1]), *s[2:]) for p, s in zip(e, states, strict=True)]


def test_solve_matches_the_old_scalar_call_and_the_array_call():
    rng = np.random.default_rng(21)
    raised = 0
    for i, case in enumerate(endpoints(random_states(CASES, seed=20))):
        args = case if i % 4 else mixed_types(case, rng)
        kwargs: dict[str, Any] = {}
        if i % 7 == 0:
            kwargs = {"max_iter": int(rng.integers(1, 8)), "rtol_force": 1e-9}
        got = assert_same_outcome("solve", *args, **kwargs)
        raised += got[0] == "raised"
        assert_matches_one_element("solve", args, kwargs, got)
    assert 0 < raised < CASES // 10  # mostly solved; the small max_iter fails some


def test_stiffness_matches_the_old_scalar_call_and_the_array_call(binding):
    rng = np.random.default_rng(31)
    cases = endpoints(random_states(CASES // 2, seed=30))
    for i, (x, z, *cable) in enumerate(cases):
        a = rng.uniform(-5, 5, 3)
        h = rng.uniform(0, 2 * np.pi)
        b = a + np.array([x * np.cos(h), x * np.sin(h), z])
        points: tuple[Any, Any] = (a, b)
        if i % 3 == 1:
            points = (a.tolist(), b.tolist())
        elif i % 3 == 2:
            points = (tuple(a.tolist()), [round(float(v)) for v in b])
        args = (*points, *(cable if i % 4 else mixed_types(tuple(cable), rng)))
        got = assert_same_outcome("stiffness", *args)
        assert_matches_one_element("stiffness", args, {}, got)


def test_special_valid_cases(binding):
    """Vertical, weightless, -0.0 and integer inputs take the fast path with the old results."""
    for args in [
        (0.0, -2.0, 1.99, 2.0, 1e4),  # vertical, taut
        (-0.0, -2.0, 1.99, 2.0, 1e4),
        (3.0, -4.0, 4.99, 0.0, 1e5),  # weightless, taut
        (8, -3, 9, 5, 100000),
        (8.0, -3.0, 9.0, 4.9, 2**62),
        (np.float64(8.0), -3.0, 9.0, np.float64(4.9), 1e5),
    ]:
        got = assert_same_outcome("solve", *args)
        assert got[0] == "ok"
        assert_matches_one_element("solve", args, {}, got)
        fx, fz = float(got[1].fx), float(got[1].fz)
        for name in ("state", "endpoint", "flexibility"):
            got_s = assert_same_outcome(name, fx, fz, *args[2:])
            assert got_s[0] == "ok"
            assert_matches_one_element(name, (fx, fz, *args[2:]), {}, got_s)


# --- bad inputs ------------------------------------------------------------------------------


NOT_NUMBERS = [
    True,
    False,
    np.True_,
    "a",
    "1.0",
    b"1",
    None,
    1j,
    complex(2.0, 0.0),
    np.complex128(1.0),
    Fraction(1, 2),
    Decimal("1.5"),
    object(),
    np.array("a"),
    2**64,  # beyond numpy's integers: an object array
    -(2**63) - 1,
]
NON_FINITE = [math.nan, -math.nan, math.inf, -math.inf, np.float64("nan"), np.array(math.inf)]
EDGES = [0.0, -0.0, -1.0, -1e-300, 5e-324, 1e308, -1e308, 2**63 - 1, 2**63, -(2**63), 0, -1]
BAD_SCALARS = NOT_NUMBERS + NON_FINITE + EDGES
"""Values for each argument: mostly invalid, some valid in one place and not another."""

GOOD = {
    "solve": {"x": 8.0, "z": -3.0, "l0": 9.0, "weight": 4.9, "ea": 1e5},
    "state": {"fx": 30.0, "fz": 8.0, "l0": 9.0, "weight": 4.9, "ea": 1e5},
    "stiffness": {
        "exit_point": [0.0, 0.0, 3.0],
        "attachment": [1.2, -0.5, 1.0],
        "l0": 2.3,
        "weight": 1.0,
        "ea": 1e5,
    },
}
BAD_POINTS = [
    [1.0, 2.0],
    [1.0, 2.0, 3.0, 4.0],
    1.0,
    [],
    [[1.0, 2.0, 3.0]],  # a batch of one: fine, not scalar
    [[1.0], [1.0, 2.0]],  # ragged
    [1.0, None, 2.0],
    [1.0, "a", 2.0],
    [1.0, math.nan, 2.0],
    (1.0, math.inf, 2.0),
    [True, 0.0, 1.0],
    [1j, 0.0, 1.0],
    np.array([1.0, 2.0]),
    np.array([1.0, 2.0, 3.0], dtype=np.float32),
    np.array([1.0, 2.0, 3.0], dtype=">f8"),
    np.array([1, 2, 3]),
    np.array([[1.0, 2.0, 3.0]]),
    np.array([np.nan, 0.0, 0.0]),
    np.array(["a", "b", "c"]),
    np.array([1 + 0j, 0, 0]),
    np.zeros((3, 1)),
    None,
    "abc",
]


def bad_cases() -> list[tuple[str, str, Any]]:
    out = []
    for name, good in GOOD.items():
        for field in good:
            values = BAD_POINTS if field in ("exit_point", "attachment") else BAD_SCALARS
            out.extend((name, field, v) for v in values)
    return out


@pytest.mark.parametrize(("name", "field", "value"), bad_cases(), ids=repr)
def test_bad_input_raises_what_the_old_scalar_call_raised(name, field, value):
    args = {**GOOD[name], field: value}
    names = ["state", "endpoint", "flexibility"] if name == "state" else [name]
    for fn in names:
        got = assert_same_outcome(fn, *args.values())
        if field not in ("exit_point", "attachment"):
            assert_matches_one_element(fn, tuple(args.values()), {}, got)


def test_bad_input_errors_name_the_argument():
    """Every invalid number of the table is an InvalidInputError naming its argument."""
    for name, good in GOOD.items():
        for field in good:
            if field in ("exit_point", "attachment"):
                continue
            for value in NOT_NUMBERS + NON_FINITE:
                kind, err = outcome(NEW[name], **{**good, field: value})
                assert kind == "raised" and isinstance(err, InvalidInputError), (field, value)
                assert err.field == field and field in str(err)


BAD_OPTIONS = {
    "max_iter": [0, -1, MAX_ITERATIONS + 1, True, 2.0, "60", None, np.int64(0), np.int64(5), 1, 7],
    "rtol_position": [math.nan, 0.0, 1.0, 1, 0, True, "1e-12", None, -1e-12, np.float64(1e-10)],
    "rtol_force": [math.inf, 1e-17, 0.2, 1e-16, 0.1, np.array(1e-9), np.array([1e-9]), 1j],
    "threads": [0, True, 257, "2", 1.0, np.int64(0)],
}


@pytest.mark.parametrize(
    ("option", "value"), [(k, v) for k, vs in BAD_OPTIONS.items() for v in vs], ids=repr
)
def test_solve_options_are_checked_as_before(option, value):
    for args in (GOOD["solve"], {**GOOD["solve"], "x": math.nan}, {**GOOD["solve"], "l0": "a"}):
        assert_same_outcome("solve", *args.values(), **{option: value})


def test_threads_with_scalars_is_a_batch_of_shape_nothing():
    """``threads=`` sends scalars to the batch path, as before: 0-d arrays, a warning, no error."""
    fast = cat.solve(*GOOD["solve"].values())
    batch = cat.solve(*GOOD["solve"].values(), threads=1)
    assert_identical(batch, fast)
    with pytest.warns(CdprWarning):
        bad = cat.solve(math.nan, -3.0, 9.0, 4.9, 1e5, threads=1)
    assert bad.fx.shape == () and int(bad.status) == STATUS_INVALID_INPUT


def test_scalar_failures_of_the_core_are_the_old_errors(binding):
    for name, args in [
        ("solve", (0.0, 0.0, 1.0, 1.0, 1e5)),  # coincident
        ("solve", (3.0, -4.0, 5.0, 0.0, 1e5)),  # slack
        ("solve", (0.0, -2.0, 3.0, 1.0, 1e5)),  # vertical, folded
        ("endpoint", (0.0, 1.0, 1.0, 2.0, 1e5)),  # vertical with a slack point
        ("state", (0.0, 0.5, 1.0, 2.0, 1e5)),  # vertical, slack at B
        ("flexibility", (1e-300, 1e300, 1.0, 2.0, 1e5)),
        ("stiffness", ([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], 1.0, 1.0, 1e5)),  # coincident
        ("stiffness", (np.zeros(3), np.array([3.0, 0.0, -4.0]), 5.0, 0.0, 1e5)),  # slack
    ]:
        got = assert_same_outcome(name, *args)
        assert got[0] == "raised", (name, args)
        assert_matches_one_element(name, args, {}, got)
    got = assert_same_outcome("solve", *GOOD["solve"].values(), max_iter=1)
    assert isinstance(got[1], ConvergenceError) and got[1].iterations == 1


# --- property test: anything goes ----------------------------------------------------------

anything = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-20.0, 20.0),
    st.floats(0.0, 1e6),
    st.integers(-(2**65), 2**65),
    st.sampled_from([*NOT_NUMBERS, np.float64(2.5), np.float32(1.5), np.int64(3), Real(2.0)]),
)
point = st.one_of(
    st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3),
    st.lists(anything, min_size=0, max_size=4),
    st.tuples(st.floats(-10.0, 10.0), st.integers(-10, 10), st.floats(allow_nan=True)),
    st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3).map(np.array),
    anything,
)


@settings(max_examples=1500, deadline=None)
@given(st.sampled_from(["solve", "state", "endpoint", "flexibility"]), st.tuples(*[anything] * 5))
def test_property_any_scalars_give_the_old_outcome(name, args):
    assert_same_outcome(name, *args)


@settings(max_examples=500, deadline=None)
@given(point, point, st.tuples(*[anything] * 3))
def test_property_any_points_give_the_old_outcome(a, b, cable):
    assert_same_outcome("stiffness", a, b, *cable)


def test_bad_numbers_through_the_scalar_binding(binding):
    """The table of bad numbers once more, with the scalar binding functions (emulated)."""
    for name, good in GOOD.items():
        names = ["state", "endpoint", "flexibility"] if name == "state" else [name]
        for field in good:
            values = BAD_POINTS if field in ("exit_point", "attachment") else BAD_SCALARS
            for value in values:
                for fn in names:
                    assert_same_outcome(fn, *{**good, field: value}.values())


@settings(max_examples=300, deadline=None)
@given(st.integers(-(2**64), 2**64), st.sampled_from(range(5)))
def test_property_ints_convert_as_numpy_converts_them(value, position):
    """An int argument is the float numpy makes of it (int64 rounding), or the old error."""
    for name, good in (("solve", GOOD["solve"]), ("state", GOOD["state"])):
        args = list(good.values())
        args[position] = value
        assert_same_outcome(name, *args)
    for big in (2**53 + 1, 2**62 + 2**9 + 1, 2**63 - 1, 2**63, 3 * 2**61 + 2**9):
        assert_same_outcome("solve", 8.0, -3.0, 9.0, 4.9, big)


def test_fast_results_are_ordinary_results(binding):
    """Built without ``__init__``, the results still copy, pickle, replace and print alike."""
    for name, args in [
        ("solve", tuple(GOOD["solve"].values())),
        ("state", tuple(GOOD["state"].values())),
    ]:
        fast = NEW[name](*args)
        slow = NEW[name](*(np.array(v) for v in args))  # 0-d arrays: the general path
        assert_identical(fast, slow)
        assert repr(fast) == repr(slow)
        assert_identical(pickle.loads(pickle.dumps(fast)), slow)
        assert_identical(dataclasses.replace(fast), slow)
        with pytest.raises(dataclasses.FrozenInstanceError):
            fast.status = None
        fast_fields = leaves(fast)
        fast_fields[0][...] = -1.0  # the arrays are the result's own
        assert_identical(NEW[name](*args), slow)
