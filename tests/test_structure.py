"""Structure of the repository: self-contained references and an acyclic Python import graph.

Neither test imports cdpr_fast or needs the compiled extension: they read the source files.
"""

from __future__ import annotations

import ast
import itertools
import re
import shutil
import subprocess
import unicodedata
from collections.abc import Iterable, Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
THIS_FILE = Path(__file__).resolve()
PACKAGE = "cdpr_fast"
PACKAGE_DIR = ROOT / "python" / PACKAGE

SCANNED_SUFFIXES = {".py", ".rs", ".pyi", ".toml", ".md", ".txt", ".cfg"}
SCANNED_NAMES = {".ci/run"}
EXCLUDED_NAMES = {"Cargo.lock"}

FORBIDDEN = re.compile(r"physics notes|physics\.md|\.\./shared|\bissue [0-9]+|notes §", re.I)
"""References to documents outside the repository: the theory is cited from docs/ instead."""

DOCS_CITATION = re.compile(r"(?<![\w-])docs/(?P<page>[\w.-]+?\.md)(?:#(?P<anchor>[\w-]+))?")
"""A citation such as ``docs/statics.md#forward-problem`` (the anchor is optional)."""

MARKDOWN_LINK = re.compile(r"\[[^\[\]]*\]\((?P<target>[^)\s]+)\)")
FENCE = re.compile(r"^\s*(```|~~~)")
ATX_HEADING = re.compile(r"^ {0,3}#{1,6}[ \t]+(?P<text>.*?)(?:[ \t]+#+)?[ \t]*$")
HTML_ANCHOR = re.compile(r"<a\s+(?:id|name)=\"(?P<anchor>[^\"]+)\"", re.I)
INLINE_CODE = re.compile(r"`(?:[^`\n]|\n(?![ \t]*\n))*`")
"""A code span, possibly wrapped over lines of one paragraph."""


# -- files --------------------------------------------------------------------------------


def repository_files() -> list[Path]:
    """The scanned files git tracks, or would track (untracked but not ignored), under ROOT."""
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    proc = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        pytest.skip(f"not a git checkout: {proc.stderr.decode(errors='replace').strip()}")
    out = []
    for name in sorted(set(proc.stdout.decode().split("\0"))):
        if not name:
            continue
        path = ROOT / name
        if path.name in EXCLUDED_NAMES or path.resolve() == THIS_FILE or not path.is_file():
            continue
        if path.suffix in SCANNED_SUFFIXES or name in SCANNED_NAMES:
            out.append(path)
    return out


def numbered_lines(path: Path) -> Iterator[tuple[int, str]]:
    text = path.read_text(encoding="utf-8", errors="replace")
    yield from enumerate(text.splitlines(), start=1)


def rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


# -- GitHub heading anchors -----------------------------------------------------------------


def github_slug(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading (the rule of github-slugger).

    The rendered text (link text kept, code-span backticks and emphasis stars dropped) is
    lower-cased; every character that is not a letter, a mark, a number, a connector (``_``), a
    hyphen or a space is removed, whatever the script (so ``Wittrick–Williams`` with an en dash
    becomes ``wittrickwilliams``, and ``λ²`` stays ``λ²``); each space becomes a hyphen (runs
    are not collapsed: ``a + b`` gives ``a--b``).
    """
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = text.replace("`", "").replace("*", "").strip().lower()
    kept = [
        ch
        for ch in text
        if ch in " -" or unicodedata.category(ch)[0] in "LMN" or unicodedata.category(ch) == "Pc"
    ]
    return "".join(kept).replace(" ", "-")


def outside_fences(lines: Iterable[str]) -> Iterator[tuple[int, str]]:
    """``(line number, line)`` of a Markdown text, skipping fenced code blocks."""
    fence: str | None = None
    for number, line in enumerate(lines, start=1):
        m = FENCE.match(line)
        if m:
            if fence is None:
                fence = m.group(1)
            elif m.group(1) == fence:
                fence = None
            continue
        if fence is None:
            yield number, line


def markdown_links(path: Path) -> Iterator[tuple[int, str]]:
    """``(line number, target)`` of the links of a Markdown page, wrapped over lines or not.

    Fenced code blocks and code spans are skipped.
    """
    lines = path.read_text(encoding="utf-8").splitlines()
    kept = dict(outside_fences(lines))
    text = "\n".join(kept.get(n, "") for n in range(1, len(lines) + 1))
    text = INLINE_CODE.sub(lambda m: "\n" * m.group(0).count("\n"), text)
    for m in MARKDOWN_LINK.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group("target")


def markdown_anchors(path: Path) -> set[str]:
    """Every anchor of a Markdown page: its headings' slugs (duplicates numbered) and HTML ids."""
    anchors: set[str] = set()
    seen: dict[str, int] = {}
    lines = path.read_text(encoding="utf-8").splitlines()
    for _, line in outside_fences(lines):
        anchors.update(m.group("anchor") for m in HTML_ANCHOR.finditer(line))
        m = ATX_HEADING.match(line)
        if not m:
            continue
        slug = github_slug(m.group("text"))
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        anchors.add(slug if n == 0 else f"{slug}-{n}")
    return anchors


@pytest.mark.parametrize(
    ("heading", "slug"),
    [
        ("Stable evaluation", "stable-evaluation"),
        ("Flexibility and length sensitivity", "flexibility-and-length-sensitivity"),
        ("Natural frequencies: Wittrick–Williams", "natural-frequencies-wittrickwilliams"),
        ("Wittrick-Williams", "wittrick-williams"),
        ("Errors, warnings and status codes", "errors-warnings-and-status-codes"),
        ("Inverse problem: pose + load → tensions", "inverse-problem-pose--load--tensions"),
        ("Irvine's parameter λ²", "irvines-parameter-λ²"),
        ("The `sweep()` of R8", "the-sweep-of-r8"),
        ("3×3 stiffness at B", "33-stiffness-at-b"),
        ("snake_case and [a link](x.md)", "snake_case-and-a-link"),
    ],
)
def test_github_slug(heading: str, slug: str) -> None:
    assert github_slug(heading) == slug


# -- a. references ---------------------------------------------------------------------------


def check_target(source: Path, line: int, target: Path, anchor: str | None, cited: str) -> str:
    """An error message if the cited page or its anchor does not exist, else ``""``."""
    where = f"{rel(source)}:{line}: {cited}"
    if not target.is_file():
        return f"{where}: no such file"
    if anchor is not None and target.suffix == ".md" and anchor not in markdown_anchors(target):
        return f"{where}: no heading of {rel(target)} has the anchor #{anchor}"
    return ""


def test_no_references_outside_the_repository() -> None:
    """No citation of documents outside the repository; every docs/ citation resolves.

    Scans the tracked (and not ignored) .py, .rs, .pyi, .toml, .md, .txt, .cfg files and
    .ci/run for the forbidden patterns; checks every ``docs/<page>.md#<anchor>`` in them (page
    and heading anchor) and every relative link of the Markdown files (target file, anchor).
    """
    forbidden: list[str] = []
    broken: list[str] = []
    for path in repository_files():
        for number, line in numbered_lines(path):
            if FORBIDDEN.search(line):
                forbidden.append(f"{rel(path)}:{number}: {line.strip()}")
            for m in DOCS_CITATION.finditer(line):
                target = ROOT / "docs" / m.group("page")
                broken.append(check_target(path, number, target, m.group("anchor"), m.group(0)))
        if path.suffix != ".md":
            continue
        for number, link in markdown_links(path):
            if re.match(r"[a-z][a-z0-9+.-]*:", link, re.I):
                continue  # a URL (https:, mailto:, ...): not checked here
            page, _, anchor = link.partition("#")
            target = (path.parent / page).resolve() if page else path
            broken.append(check_target(path, number, target, anchor or None, link))
    broken = [b for b in broken if b]
    assert not forbidden, "references outside the repository:\n" + "\n".join(forbidden)
    assert not broken, "broken docs citations:\n" + "\n".join(broken)


# -- b. import graph -------------------------------------------------------------------------


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE_DIR.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_type_checking(test: ast.expr) -> bool:
    """``TYPE_CHECKING`` or ``typing.TYPE_CHECKING`` (possibly combined with ``and``)."""
    if isinstance(test, ast.Name):
        return test.id == "TYPE_CHECKING"
    if isinstance(test, ast.Attribute):
        return test.attr == "TYPE_CHECKING"
    if isinstance(test, ast.BoolOp) and isinstance(test.op, ast.And):
        return any(is_type_checking(v) for v in test.values)
    return False


def runtime_imports(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement that can run: module level, in functions, classes, ``try``...

    Imports in the body of ``if TYPE_CHECKING:`` are skipped (never executed, so they cannot
    form a cycle at run time); its ``else`` branch is kept.
    """
    stack: list[ast.AST] = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
            continue
        if isinstance(node, ast.If) and is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        stack.extend(ast.iter_child_nodes(node))


def import_targets(
    node: ast.Import | ast.ImportFrom, module: str, is_package: bool, modules: set[str]
) -> set[str]:
    """The modules of the package that an import statement of ``module`` loads by name.

    ``import cdpr_fast.a`` and ``from cdpr_fast.a import x`` load ``cdpr_fast.a``;
    ``from . import a`` loads ``cdpr_fast.a`` if that is a module, else the package itself
    (``a`` is then a name of ``__init__``). The implicit import of the parent packages is not an
    edge: every submodule has it, and it is not a dependency on the package's contents.
    """
    found: set[str] = set()
    if isinstance(node, ast.Import):
        for alias in node.names:
            if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                found.add(alias.name)
        return found & modules
    if node.level:
        package = module if is_package else module.rpartition(".")[0]
        parts = package.split(".")
        if node.level - 1 >= len(parts):
            return set()  # beyond the top-level package
        base = ".".join(parts[: len(parts) - (node.level - 1)])
        source = f"{base}.{node.module}" if node.module else base
    else:
        source = node.module or ""
    if not (source == PACKAGE or source.startswith(PACKAGE + ".")):
        return set()
    for alias in node.names:
        sub = f"{source}.{alias.name}"
        found.add(sub if sub in modules else source)
    return found & modules


def import_graph() -> dict[str, dict[str, list[str]]]:
    """``{module: {imported module: ["file:line", ...]}}`` of the package's runtime imports."""
    files = sorted(PACKAGE_DIR.rglob("*.py"))
    modules = {module_name(f) for f in files}
    # Compiled or stub-only modules (the extension ``_core``) are leaves of the graph.
    modules |= {module_name(f) for f in PACKAGE_DIR.rglob("*.pyi")}
    graph: dict[str, dict[str, list[str]]] = {m: {} for m in modules}
    for f in files:
        module = module_name(f)
        tree = ast.parse(f.read_text(encoding="utf-8"), filename=str(f))
        for node in runtime_imports(tree):
            for target in import_targets(node, module, f.name == "__init__.py", modules):
                if target != module:
                    graph[module].setdefault(target, []).append(f"{rel(f)}:{node.lineno}")
    return graph


def find_cycle(graph: dict[str, dict[str, list[str]]]) -> list[str] | None:
    """One cycle ``[a, b, ..., a]`` of the graph, or None (iterative depth-first search)."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for start in sorted(graph):
        if start in state:
            continue
        path = [start]
        iters = [iter(sorted(graph[start]))]
        state[start] = 1
        while iters:
            nxt = next(iters[-1], None)
            if nxt is None:
                state[path.pop()] = 2
                iters.pop()
            elif state.get(nxt) == 1:
                return [*path[path.index(nxt) :], nxt]
            elif nxt not in state:
                state[nxt] = 1
                path.append(nxt)
                iters.append(iter(sorted(graph[nxt])))
    return None


def test_find_cycle_on_small_graphs() -> None:
    assert find_cycle({"a": {"b": []}, "b": {"c": []}, "c": {}}) is None
    assert find_cycle({"a": {"b": []}, "b": {"c": []}, "c": {"a": []}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {}, "b": {"c": []}, "c": {"b": []}}) == ["b", "c", "b"]


def test_import_targets_resolve_relative_and_absolute_imports() -> None:
    modules = {"cdpr_fast", "cdpr_fast.a", "cdpr_fast.b", "cdpr_fast._core"}
    code = """
from . import a, version
from .b import thing
import cdpr_fast.a
from cdpr_fast import b
from typing import TYPE_CHECKING
import numpy
def f():
    from ._core import g
if TYPE_CHECKING:
    from .b import only_for_typing
else:
    from . import b
"""
    found: set[str] = set()
    for node in runtime_imports(ast.parse(code)):
        found |= import_targets(node, "cdpr_fast.a", False, modules)
    assert found == {"cdpr_fast", "cdpr_fast.a", "cdpr_fast.b", "cdpr_fast._core"}
    skipped = ast.parse("if TYPE_CHECKING:\n    from . import b\n")
    assert list(runtime_imports(skipped)) == []


def test_python_import_graph_has_no_cycles() -> None:
    """The intra-package imports of python/cdpr_fast form no cycle.

    Counted: absolute (``cdpr_fast.x``) and relative (``.x``) imports anywhere in a module,
    including imports inside functions (a lazy import still closes the cycle when the function
    runs, and hides a layering problem). Not counted: imports under ``if TYPE_CHECKING:``, which
    never run and so cannot cycle at run time.
    """
    graph = import_graph()
    assert f"{PACKAGE}.statics" in graph, "the package sources were not found"
    cycle = find_cycle(graph)
    if cycle is not None:
        steps = [f"  {a} -> {b} ({', '.join(graph[a][b])})" for a, b in itertools.pairwise(cycle)]
        pytest.fail("import cycle in python/cdpr_fast:\n" + "\n".join(steps))


# -- Rust module graph and the binding ------------------------------------------------------

CORE_SRC = ROOT / "rust" / "cdpr-core" / "src"
BINDING_SRC = ROOT / "rust" / "cdpr-py" / "src"
RUST_PATH = re.compile(r"\b(?P<root>crate|super)::(?P<path>(?:\{[^}]*\}|[\w:{}, ]+))")
"""A path into the crate: ``crate::a::b``, ``super::x``, ``crate::{a, b::c}``."""


def rust_module(path: Path, src: Path) -> str:
    """``catenary`` for ``src/catenary/mod.rs``, ``catenary::batch`` for its ``batch.rs``."""
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return "::".join(parts) or "crate"


def rust_code(path: Path) -> str:
    """The code of a Rust file without comments, string literals and its test module."""
    text = path.read_text(encoding="utf-8")
    text = text.split("#[cfg(test)]", 1)[0]
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    return re.sub(r"//[^\n]*", "", text)


def rust_graph(src: Path) -> dict[str, dict[str, list[str]]]:
    """``{module: {module it uses: ["file:line", ...]}}`` from ``crate::`` and ``super::`` paths."""
    files = sorted(src.rglob("*.rs"))
    modules = {rust_module(f, src) for f in files}
    graph: dict[str, dict[str, list[str]]] = {m: {} for m in modules}
    for f in files:
        me = rust_module(f, src)
        for lineno, line in enumerate(rust_code(f).splitlines(), 1):
            for hit in RUST_PATH.finditer(line):
                if hit["root"] == "super":
                    base = me.rsplit("::", 1)[0] if "::" in me else "crate"
                    heads = [base] if base != "crate" else []
                else:
                    # crate::a::b or crate::{a, b::c}: the first segment of each path is a module.
                    body = hit["path"].strip("{} ")
                    heads = [p.strip().split("::")[0] for p in body.split(",") if p.strip()]
                for head in heads:
                    for target in (head, *(m for m in modules if m.startswith(f"{head}::"))):
                        used = target == head or f"{target.split('::', 1)[1]}" in hit["path"]
                        if used and target in modules and target != me and target != "crate":
                            graph[me].setdefault(target, []).append(f"{f.name}:{lineno}")
    return graph


def test_rust_graph_reads_crate_and_super_paths(tmp_path: Path) -> None:
    (tmp_path / "lib.rs").write_text("pub mod a;\npub mod b;\n")
    (tmp_path / "a.rs").write_text("use crate::b::X;\n// use crate::c;\nfn f() {}\n")
    (tmp_path / "b.rs").write_text('use crate::{a, c::Y};\nconst S: &str = "crate::a";\n')
    (tmp_path / "c.rs").write_text("pub struct Y;\n#[cfg(test)]\nmod t { use crate::a; }\n")
    graph = rust_graph(tmp_path)
    assert set(graph["a"]) == {"b"}
    assert set(graph["b"]) == {"a", "c"}
    assert graph["c"] == {}
    assert find_cycle(graph) == ["a", "b", "a"]


def test_rust_core_modules_have_no_cycles() -> None:
    """The core's modules use each other in one direction (children may use their parent)."""
    graph = rust_graph(CORE_SRC)
    assert {"statics", "stiffness", "dsm", "catenary"} <= set(graph), "core sources not found"
    # A submodule using its parent (``super::``) is the parent's implementation, not a cycle.
    for m in graph:
        if "::" in m:
            graph[m].pop(m.rsplit("::", 1)[0], None)
    cycle = find_cycle(graph)
    if cycle is not None:
        steps = [
            f"  {a} -> {b} ({', '.join(graph[a][b][:3])})" for a, b in itertools.pairwise(cycle)
        ]
        pytest.fail("module cycle in rust/cdpr-core:\n" + "\n".join(steps))


ITEM_LOOP = re.compile(
    r"^\s*for\s+(?!\(\s*name\b)|\bwhile\b(?!\s+let\s+Err\(mpsc::)|\bloop\b|\bmap_indexed\b|"
    r"\bpar_iter\b|"
    r"\.iter\(\)\.map\(|\.into_iter\(\)|\.unzip\(\)|\.collect\b"
)
"""A loop over items in the binding. Allowed: ``for (name, column) in [...]`` over field names,
the wait for a worker that polls for Ctrl-C (``while let Err(mpsc::...)``), and in
``arrays.rs`` the checks over an input's (at most 3) dimensions."""

PHYSICS_IN_BINDING = re.compile(
    r"\bsqrt\b|\bPI\b|\bcholesky\b|\btry_inverse\b|\b(?:sin|cos|tan|asinh|ln|exp)\(|"
    r"\b\d+\.\d*e[-+]?\d+\b"
)
"""Numerics or tolerances in the binding (conversion only: these belong to the core)."""


def test_binding_only_converts() -> None:
    """The pyo3 binding has no loop over items and no numerics: the core does both."""
    problems = []
    for f in sorted(BINDING_SRC.rglob("*.rs")):
        checks = [(PHYSICS_IN_BINDING, "numerics")]
        if f.name != "arrays.rs":
            checks.append((ITEM_LOOP, "item loop"))
        for lineno, line in enumerate(rust_code(f).splitlines(), 1):
            for pattern, what in checks:
                hit = pattern.search(line)
                if hit:
                    problems.append(f"{rel(f)}:{lineno}: {what} {hit.group(0)!r}: {line.strip()}")
    assert problems == [], "the binding computes:\n" + "\n".join(problems)


def test_no_private_name_crosses_a_module() -> None:
    """A name shared between modules of the package is public in the module it belongs to."""
    problems = []
    for f in sorted(PACKAGE_DIR.rglob("*.py")):
        tree = ast.parse(f.read_text(encoding="utf-8"), filename=str(f))
        for node in ast.walk(tree):
            if not isinstance(node, ast.ImportFrom):
                continue
            internal = node.level > 0 or (node.module or "").startswith(PACKAGE)
            if not internal:
                continue
            for alias in node.names:
                private = alias.name.startswith("_") and not alias.name.startswith("__")
                if private and alias.name != "_core":  # the extension module itself
                    problems.append(f"{rel(f)}:{node.lineno}: imports {alias.name}")
    assert problems == [], "private names imported across modules:\n" + "\n".join(problems)
