"""Independent reference implementations ("oracles") of the models cdpr_fast computes in Rust.

Each module writes one model directly from its equations in NumPy/SciPy, or wraps an
independent peer library, without calling cdpr_fast's solvers: cdpr_fast is used at most for
the *inputs* (a :class:`cdpr_fast.robot.Robot`'s arrays, a statics result's pose, forces and
lengths). ``tests/test_oracles.py`` checks every oracle against the core on a few cases, the
MoorPy tests (``tests/test_catenary_moorpy.py``, ``tests/test_statics_moorpy.py``) compare the
core with MoorPy through :mod:`.moorpy_harness`, and ``benches/bench_python.py`` times the core
against them.

Modules
-------
catenary_scipy
    The elastic catenary of one cable: Irvine's end-point equations in their direct form, their
    stable form with the analytic flexibility, an inverse solve with ``scipy.optimize.root``,
    and the random single-cable cases of the comparisons.
statics_slsqp
    Sag-aware inverse statics of a robot as one ``scipy.optimize.minimize(method="SLSQP")``
    problem.
dsm_numpy
    The robot dynamic stiffness matrix, the Wittrick–Williams counts and the bisection search
    for the natural frequencies, in NumPy.
pulley_scipy
    One cable over a swivelling exit pulley, straight (closed form) or as an elastic catenary
    (inverse and forward solves with ``scipy.optimize.root``); no core counterpart yet, checked
    by ``tests/test_pulley_oracle.py`` against its own limits.
moorpy_harness
    MoorPy (a mooring-line library) as a black-box peer: its single-line ``catenary`` and a
    whole-robot Body/Point/Line system solved by ``solveEquilibrium``.
"""
