"""The mode search: regula falsi steps on isolated brackets, agreement with bisection on the count.

docs/dynamics.md#wittrick-williams.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from cdpr_fast import dynamics as D


def test_illinois_converges_on_known_roots():
    """Roots of x³ − c (c = 2, 10, 0.5) and of a steep exp − 1: to the requested width."""
    c = np.array([2.0, 10.0, 0.5, 1.0])

    def f(x, e):
        out = x**3 - c[e]
        out[e == 3] = np.expm1(50 * (x[e == 3] - 0.3))  # root 0.3, very curved
        return out

    lo, hi = np.zeros(4), np.full(4, 3.0)
    a, b = D.bracketed_roots(f, lo, hi, rtol=1e-12)
    truth = np.array([2 ** (1 / 3), 10 ** (1 / 3), 0.5 ** (1 / 3), 0.3])
    assert ((b - a) <= 1e-12 * b).all()
    # Within the width of the root (and an ulp: a zero hit exactly gives a == b).
    assert (np.abs(0.5 * (a + b) - truth) <= 1e-12 * truth + 4e-16).all()
    # The bracket still holds the sign change (or sits on an exact zero).
    every = np.arange(4)
    fa, fb = f(a, every), f(b, every)
    assert ((np.sign(fa) != np.sign(fb)) | (fa == 0) | (fb == 0)).all()


def test_illinois_counts_fewer_evaluations_than_bisection():
    """Superlinear: a near-linear function converges in far fewer steps than 40 halvings."""
    calls = []

    def f(x, e):
        calls.append(x.size)
        return 1.0 - x - 0.1 * x**2

    D.bracketed_roots(f, np.zeros(1), np.full(1, 2.0), rtol=1e-12)
    # Bisection needs log2(2 / 1e-12) = 41 steps; the regula falsi 7 (2 ends + 5 steps).
    assert len(calls) <= 12


@pytest.mark.parametrize("name", ["cogiro", "r8", "camera4", "fc8"])
def test_roots_equal_bisection_on_the_count(robots, home_statics, name):
    """The regula falsi search finds the frequencies that bisection on the count alone finds."""
    robot, st = robots[name], home_statics[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fast = D.natural_frequencies(robot, st, n_modes=120)
    core = D.dsm_core(robot, st)
    w = 2 * np.pi * fast.frequencies
    # Independent check: the count just below and just above each frequency (rtol 1e-10
    # brackets; 1e-9 either side is outside them) steps by the mode's multiplicity.
    k = np.arange(1, w.size + 1)
    j0, s = core.counts(np.ascontiguousarray(w * (1 - 1e-9)))
    below = j0 + s
    j0, s = core.counts(np.ascontiguousarray(w * (1 + 1e-9)))
    above = j0 + s
    assert (below < k).all() and (above >= k).all()
