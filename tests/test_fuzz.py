"""Fuzzing: every entry point, given garbage, raises a typed error or returns; nothing worse.

A seeded generator calls every function and method of the private extension ``_core`` and the
main public functions with random shapes, dtypes, sizes (up to ``2**62``) and values (NaN, inf,
huge, negative, zero, booleans, strings, None). Allowed outcomes: a normal return, a
``CdprError`` subclass, or the ``TypeError``/``ValueError``/``OverflowError`` of argument
parsing (a float where an int is required, an int beyond 64 bits). Not allowed: a Rust panic
(``PanicException``, a ``BaseException``), any other exception, or a crash of the interpreter
(which fails the whole run). Non-finite outputs must come with a non-zero status.

``CDPR_FUZZ_CALLS`` sets the number of calls (default 10 000, about 2 s); the seed is fixed per
test so a failure reproduces.
"""

from __future__ import annotations

import collections
import os
import warnings
from collections.abc import Callable
from typing import Any

import cdpr_fast as cf
import numpy as np
import pytest
from cdpr_fast import _core, catenary, dynamics
from cdpr_fast import statics as S
from cdpr_fast.errors import CdprError

CALLS = int(os.environ.get("CDPR_FUZZ_CALLS", "10000"))
ALLOWED = (CdprError, TypeError, ValueError, OverflowError)
"""Typed errors, and the argument-parsing errors of pyo3 and numpy."""

SPECIAL = np.array([0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, -1e300, np.nan, np.inf, -np.inf, 5e-324])
SIZES = [0, 1, 2, 3, 5, 6]
HUGE_INTS = [-1, 0, 1, 2, 3, 50, 2**31, 2**40, 2**62, 2**63 - 1, 2**64, 2**70]


class Garbage:
    """Random arguments: mostly plausible, often broken."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def number(self) -> Any:
        r = self.rng.random()
        if r < 0.5:
            return float(self.rng.normal(0.0, 10.0) * 10 ** self.rng.integers(-3, 4))
        if r < 0.8:
            return float(self.rng.choice(SPECIAL))
        if r < 0.9:
            return int(self.rng.choice(HUGE_INTS[:-2]))
        return self.rng.choice([True, "x", None, 1j, [1.0, 2.0]])

    def integer(self) -> Any:
        r = self.rng.random()
        if r < 0.7:
            return int(self.rng.choice(HUGE_INTS))
        if r < 0.85:
            return int(self.rng.integers(0, 20))
        return self.rng.choice([2.5, None, True, "3", -7])

    def array(self, shape: tuple[int, ...] | None = None) -> Any:
        if shape is None or self.rng.random() < 0.25:
            ndim = int(self.rng.integers(0, 4))
            shape = tuple(int(self.rng.choice(SIZES)) for _ in range(ndim))
        values = self.rng.normal(0.0, 5.0, size=shape)
        if values.size and self.rng.random() < 0.4:
            idx = self.rng.integers(0, values.size, size=max(1, values.size // 3))
            values.reshape(-1)[idx] = self.rng.choice(SPECIAL, size=idx.size)
        with np.errstate(all="ignore"):
            return self._typed(values)

    def _typed(self, values: np.ndarray) -> Any:
        r = self.rng.random()
        if r < 0.75:
            out = values
        elif r < 0.82:
            out = values.astype(np.float32)
        elif r < 0.87:
            out = values.astype(np.int64)
        elif r < 0.9:
            out = values > 0
        elif r < 0.93:
            out = values.astype(np.complex128)
        elif r < 0.96:
            out = np.asarray(values, dtype=object)
        else:
            out = values.T if values.ndim > 1 else values[::-1] if values.ndim else values
        if self.rng.random() < 0.1 and out.ndim:
            out = out[::2]  # non-contiguous
        return out

    def vector(self, n: int) -> Any:
        return self.array((n,)) if self.rng.random() < 0.8 else self.array()

    def word(self, good: tuple[str, ...]) -> Any:
        r = self.rng.random()
        if r < 0.8:
            return str(self.rng.choice(good))
        return self.rng.choice(["", "Catenary", "spring ", None, 3])

    def flag(self) -> Any:
        return bool(self.rng.random() < 0.5) if self.rng.random() < 0.9 else "yes"


def outcome(call: Callable[[], Any]) -> str:
    """Run ``call``; the name of its outcome, or raise if it is not allowed."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            call()
    except ALLOWED as exc:
        return type(exc).__name__
    except BaseException as exc:  # a PanicException is a BaseException
        if isinstance(exc, KeyboardInterrupt):
            raise
        raise AssertionError(f"{type(exc).__name__} escaped: {exc}") from exc
    return "ok"


@pytest.fixture(scope="module")
def cores(robots: dict[str, cf.Robot], home_statics: dict[str, S.StaticsResult]) -> dict[str, Any]:
    r8 = robots["r8"]
    st = home_statics["r8"]
    return {
        "robot": S.core_robot(r8),
        "m": r8.m,
        "statics": st.core,
        "dsm": dynamics.dsm_core(r8, st),
        "sweep": _core.workspace_sweep(
            S.core_robot(r8), np.array([r8.home_pose.as_array()]), np.zeros(6), 1.0
        ),
    }


def core_calls(g: Garbage, c: dict[str, Any]) -> list[Callable[[], Any]]:
    """One random call of every ``_core`` function and method."""
    n = int(g.rng.choice(SIZES))
    m = c["m"]
    cols = [g.vector(n) for _ in range(5)]
    models = ("catenary", "spring")
    kmodels = ("catenary", "spring", "spring-geometric")
    return [
        lambda: _core.catenary_solve(
            *(g.number() for _ in range(5)),
            max_iter=g.integer(),
            rtol_position=g.number(),
            rtol_force=g.number(),
        ),
        lambda: _core.catenary_check_state(*(g.number() for _ in range(5))),
        lambda: _core.catenary_check_spatial(
            [g.number() for _ in range(3)],
            [g.number() for _ in range(3)],
            *(g.number() for _ in range(3)),
        ),
        lambda: _core.catenary_solve_batch(*cols, parallel=g.flag(), max_iter=g.integer()),
        lambda: _core.catenary_state_batch(*cols, parallel=g.flag()),
        lambda: _core.catenary_spatial_batch(g.vector(3 * n), g.vector(3 * n), *cols[2:]),
        lambda: _core.catenary_profile_batch(*cols, g.integer()),
        lambda: _core.RobotCore(
            g.array((m, 3)),
            g.array((m, 3)),
            *(g.vector(m) for _ in range(4)),
            rigid=g.flag(),
            mass=g.number(),
            center_of_mass=[g.number() for _ in range(3)],
            inertia=[[g.number() for _ in range(3)] for _ in range(3)],
            gravity=g.number(),
            cable_names=[f"c{i}" for i in range(int(g.rng.choice([m, m - 1])))],
        ),
        lambda: _core.inverse_statics(
            c["robot"], g.array((n, 6)), g.array((n, 6)), g.vector(n), model=g.word(models)
        ),
        lambda: _core.inverse_statics_one(
            c["robot"],
            g.vector(6),
            g.vector(6),
            g.number(),
            model=g.word(models),
            max_iter=g.integer(),
        ),
        lambda: _core.forward_statics(
            c["robot"], g.vector(m), g.array((n, 6)), g.vector(n), g.vector(6), model=g.word(models)
        ),
        lambda: _core.forward_statics_one(
            c["robot"], g.vector(m), g.vector(6), g.number(), g.vector(6), model=g.word(models)
        ),
        lambda: c["statics"].stiffness(g.word(kmodels)),
        lambda: c["statics"].columns(),
        lambda: _core.DsmCore(c["statics"], elements=g.integer()),
        lambda: c["dsm"].counts(g.vector(n), fe=g.flag()),
        lambda: c["dsm"].undamped(g.vector(n)),
        lambda: c["dsm"].damped(
            g.vector(n), loss_factor=g.number(), viscous=g.number(), inverse=g.flag()
        ),
        lambda: c["dsm"].slogdet(g.vector(n), loss_factor=g.number()),
        lambda: c["dsm"].cable_blocks(g.vector(n)),
        lambda: _core.workspace_sweep(
            c["robot"], g.array((min(n, 2), 6)), g.vector(6), g.number(), frequency=g.flag()
        ),
        lambda: c["sweep"].counts(
            np.asarray(g.rng.choice([-1, 0, 1, 2**40], size=n), dtype=np.int64), g.vector(n)
        ),
    ]


def api_calls(g: Garbage, r8: cf.Robot, st: S.StaticsResult) -> list[Callable[[], Any]]:
    """One random call of the main public functions."""
    n = int(g.rng.choice(SIZES))

    def checked_state() -> None:
        s = catenary.state(*(g.vector(n) for _ in range(5)))
        ok = (np.asarray(s.status) == 0).reshape(-1)
        for v in (s.endpoint, s.flexibility, s.strained_length, s.tension_platform):
            v = np.asarray(v).reshape(ok.size, -1)
            assert np.isfinite(v[ok]).all(), "non-finite output with status 0"

    def checked_solve() -> None:
        s = catenary.solve(*(g.vector(n) for _ in range(5)), max_iter=g.integer())
        ok = (np.asarray(s.status) == 0).reshape(-1)
        assert np.isfinite(np.asarray(s.fx).reshape(-1)[ok]).all(), (
            "non-finite output with status 0"
        )

    return [
        checked_state,
        checked_solve,
        lambda: catenary.profile(*(g.number() for _ in range(5)), n=g.integer()),
        lambda: catenary.stiffness(g.vector(3), g.vector(3), *(g.number() for _ in range(3))),
        lambda: S.inverse_statics(r8, g.vector(6), wrench=g.vector(6), added_mass=g.number()),
        lambda: S.forward_statics(r8, g.vector(r8.m), wrench=g.vector(6)),
        lambda: S.stiffness_matrix(r8, st, model=g.word(("catenary", "spring"))),
        lambda: dynamics.natural_frequencies(r8, st, n_modes=g.integer(), fmax=g.number()),
        lambda: dynamics.frequency_response(r8, st, g.vector(n), damping=g.number()),
    ]


def test_fuzz_core_and_api(robots, home_statics, cores):
    r8, st = robots["r8"], home_statics["r8"]
    g = Garbage(seed=20261215)
    counts: collections.Counter[str] = collections.Counter()
    done = 0
    while done < CALLS:
        batch = core_calls(g, cores) + api_calls(g, r8, st)
        for call in batch:
            counts[outcome(call)] += 1
        done += len(batch)
    # Most calls are broken on purpose, and some must get through: both kinds are exercised.
    assert counts["ok"] > 0.05 * done and counts["InvalidInputError"] > 0.2 * done, counts
    print(f"fuzz: {done} calls: {dict(counts.most_common())}")
