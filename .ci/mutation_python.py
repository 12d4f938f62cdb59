"""Mutation testing of the Python physics modules with mutmut 3 (run by hand, not in CI).

``python .ci/mutation_python.py [--modules pose,statics,...] [--only PATTERN] [--work DIR]``

mutmut imports the mutated code from ``./``, ``src/`` or ``source/`` only, and this project
keeps its package in ``python/``; so the script copies the repository (the working tree,
compiled extension included) into ``--work``, moves ``python/cdpr_fast`` to
``src/cdpr_fast`` there, writes the ``[tool.mutmut]`` table (the modules to mutate and the
test files that exercise them) into the copy's ``pyproject.toml``, runs ``mutmut run`` in it
and prints, per module, the killed and surviving mutants and the survivors sorted into:

* ``error path``: the mutant changes only lines inside a ``raise`` or a call that reports a
  problem (the field or message of an error, a warning's text);
* ``dtype``: ``dtype=np.float64`` dropped where the value is already float64 (equivalent);
* ``other``: everything else, listed with its diff for a look by hand.

Needs ``pip install mutmut`` (3.x) and a built extension (``pip install -e .``).
"""

from __future__ import annotations

import argparse
import ast
import shutil
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

TESTS: dict[str, list[str]] = {
    "pose": [
        "tests/test_pose.py",
        "tests/test_pose_error_truths.py",
        "tests/test_input_checks.py",
        "tests/test_mutation_survivors.py",
    ],
    "statics": [
        "tests/test_statics.py",
        "tests/test_pose_error_truths.py",
        "tests/test_trajectory.py",
        "tests/test_infeasible_reasons.py",
        "tests/test_mutation_survivors.py",
    ],
    "dynamics": [
        "tests/test_dynamics.py",
        "tests/test_dynamics_truths.py",
        "tests/test_modal.py",
        "tests/test_mode_search.py",
        "tests/test_frf.py",
        "tests/test_headlines.py",
        "tests/test_mutation_survivors.py",
    ],
    "workspace": [
        "tests/test_workspace.py",
        "tests/test_headlines.py",
        "tests/test_input_checks.py",
        "tests/test_mutation_survivors.py",
    ],
}
"""The test files that exercise each module (mutmut runs, per mutant, those of them that
cover the mutated function)."""

REPORTING = {"warn", "_input_error", "_invalid", "of", "InvalidInputError", "_warn", "fail"}
"""Calls whose arguments only report a problem (an error's field and message, a warning)."""


def _copy(work: Path) -> None:
    if work.exists():
        shutil.rmtree(work)
    ignore = shutil.ignore_patterns("target", "mutants", ".git", "__pycache__", "*.egg-info")
    shutil.copytree(ROOT, work, ignore=ignore)
    (work / "src").mkdir()
    shutil.move(str(work / "python" / "cdpr_fast"), str(work / "src" / "cdpr_fast"))
    if not list((work / "src" / "cdpr_fast").glob("_core*.so")):
        sys.exit("no compiled extension in python/cdpr_fast: run `pip install -e .` first")


def _configure(work: Path, modules: list[str]) -> None:
    tests = sorted({t for m in modules for t in TESTS[m]})
    sources = [f"src/cdpr_fast/{m}.py" for m in modules]

    def toml_list(items: list[str]) -> str:
        return "[" + ", ".join(f'"{i}"' for i in items) + "]"

    table = (
        "\n[tool.mutmut]\n"
        f"source_paths = {toml_list(sources)}\n"
        f"pytest_add_cli_args_test_selection = {toml_list(tests)}\n"
        'also_copy = ["src/cdpr_fast", "tests", "examples"]\n'
        'pytest_add_cli_args = ["-q", "-p", "no:cacheprovider", "-x"]\n'
        # mutmut's default forks each mutant from the process that ran the stats pass, whose
        # rayon thread pool does not survive the fork: a mutant reaching a parallel Rust call
        # then hangs on the pool's lock until mutmut calls it a timeout. A fork server that
        # only imports and collects (no Rust call) gives every mutant a fresh pool.
        'process_isolation = "forkserver"\n'
    )
    with open(work / "pyproject.toml", "a", encoding="utf-8") as fh:
        fh.write(table)


def _reporting_lines(source: Path) -> set[str]:
    """The stripped source lines inside a ``raise`` or a reporting call (:data:`REPORTING`)."""
    text = source.read_text(encoding="utf-8")
    lines = text.splitlines()
    spans: set[int] = set()
    for node in ast.walk(ast.parse(text)):
        func = node.func if isinstance(node, ast.Call) else None
        name = getattr(func, "attr", None) or getattr(func, "id", None)
        if isinstance(node, ast.Raise) or name in REPORTING:
            spans.update(range(node.lineno, (node.end_lineno or node.lineno) + 1))
    return {lines[i - 1].strip() for i in spans}


def _survivor_kind(diff: str, reporting: set[str]) -> str:
    removed = [ln[1:].strip() for ln in diff.splitlines() if ln[:1] == "-" and ln[:3] != "---"]
    added = [ln[1:] for ln in diff.splitlines() if ln[:1] == "+" and ln[:3] != "+++"]
    if removed and all(ln in reporting for ln in removed):
        return "error path"
    if added and all("dtype" in ln for ln in added + removed):
        return "dtype"
    return "other"


def report(work: Path) -> int:
    """Print the kill rates and the survivors of the last run in ``work``.

    Returns the number of ``other`` survivors (0 when every survivor is an error-path or
    dtype mutant).
    """
    out = subprocess.run(
        ["mutmut", "results", "--all", "true"], cwd=work, capture_output=True, text=True
    ).stdout
    status: dict[str, Counter[str]] = defaultdict(Counter)
    survivors: list[tuple[str, str]] = []
    for line in out.splitlines():
        name, _, state = line.strip().rpartition(": ")
        if not name.startswith("cdpr_fast."):
            continue
        module = name.split(".")[1]
        status[module][state] += 1
        if state == "survived":
            survivors.append((module, name))
    kinds: dict[str, Counter[str]] = defaultdict(Counter)
    others: list[tuple[str, str]] = []
    reporting = {m: _reporting_lines(work / "src" / "cdpr_fast" / f"{m}.py") for m in status}
    for module, name in survivors:
        diff = subprocess.run(
            ["mutmut", "show", name], cwd=work, capture_output=True, text=True
        ).stdout
        kind = _survivor_kind(diff, reporting[module])
        kinds[module][kind] += 1
        if kind == "other":
            others.append((name, diff))
    for module, c in sorted(status.items()):
        tested = c["killed"] + c["survived"] + c["timeout"]
        rate = (c["killed"] + c["timeout"]) / tested if tested else float("nan")
        k = kinds[module]
        print(
            f"{module}: {sum(c.values())} mutants, {tested} tested, {c['killed']} killed, "
            f"{c['timeout']} timeout, {c['survived']} survived ({k['error path']} error path, "
            f"{k['dtype']} dtype, {k['other']} other), {c['no tests']} without a covering "
            f"test, {c['not checked']} not checked: kill rate {100 * rate:.1f} %"
        )
    for name, diff in others:
        print(f"\n== {name}")
        print("\n".join(ln for ln in diff.splitlines() if ln[:1] in "+-" and ln[:3] != "+++"))
    return len(others)


def main() -> int:
    """Copy, configure and run mutmut on the chosen modules, then print the report."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--modules", default=",".join(TESTS), help="comma-separated")
    parser.add_argument("--work", type=Path, default=Path("/tmp/cdpr_fast_mutmut"))
    parser.add_argument("--children", type=int, default=2, help="mutmut --max-children")
    parser.add_argument("--report-only", action="store_true", help="no run: the last results")
    parser.add_argument(
        "--only",
        action="append",
        default=[],
        help="mutants to run (fnmatch pattern, e.g. 'cdpr_fast.dynamics.x_cable_energy*')",
    )
    args = parser.parse_args()
    modules = [m.strip() for m in args.modules.split(",") if m.strip()]
    unknown = sorted(set(modules) - set(TESTS))
    if unknown:
        parser.error(f"unknown modules {unknown}; choose from {list(TESTS)}")
    if not args.report_only:
        _copy(args.work)
        _configure(args.work, modules)
        subprocess.run(
            ["mutmut", "run", "--max-children", str(args.children), *args.only],
            cwd=args.work,
            check=False,
        )
    report(args.work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
