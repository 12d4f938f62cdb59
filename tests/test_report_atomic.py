"""write_report writes a whole report or nothing: into a temporary sibling directory, moved into
place once complete; an error or Ctrl-C midway leaves the target as it was; a re-run replaces
the files of the previous report (report.html, report.json; the figure files and index.html of
an older version's report removed) and leaves other files alone."""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import pytest
from cdpr_fast import report as R
from cdpr_fast.errors import InvalidInputError
from cdpr_fast.report import MANIFEST, OLDER_REPORT_FILES, PAGE, report_files, write_report

WORKSPACE_FIGURES = {"workspace_frequency", "workspace_pose_error"}
"""Ids of the workspace figures in the page (embedded, so no file of their own)."""


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _write(robot, out, workspace_shape=None, loads=(1.0,)):
    return write_report(robot, out, loads=loads, n_modes=3, workspace_shape=workspace_shape)


def _snapshot(d: Path) -> dict[str, bytes]:
    """Every file under ``d`` with its bytes (directories as their file lists)."""
    return {
        p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()
    }


def _raise(exc):
    def fail(*args, **kwargs):
        raise exc

    return fail


def _figures(out: Path) -> set[str]:
    """Ids of the figures embedded in the page of ``out``."""
    return set(re.findall(r'<figure id="([^"]+)"', (out / PAGE).read_text()))


def _assert_complete(out: Path) -> set[str]:
    """``out`` holds one complete report: the page, its numbers and a manifest naming both;
    returns the ids of the page's figures (every one embedded)."""
    files = report_files(out)
    assert files == ["report.html", "report.json"]
    listed = json.loads((out / MANIFEST).read_text())["files"]
    assert sorted(listed) == files
    html = (out / PAGE).read_text()
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    figures = _figures(out)
    assert {"robot", "frf"} <= figures
    assert html.count('src="data:image/png;base64,') == len(figures)
    json.loads((out / "report.json").read_text())  # whole
    return figures


@pytest.fixture(scope="module")
def _template(tmp_path_factory, camera4):
    out = tmp_path_factory.mktemp("template") / "report"
    _write(camera4, out, workspace_shape=(2, 2))
    return out


@pytest.fixture
def old_report(tmp_path, _template):
    """A complete report with workspace maps, and a file of the user's beside it."""
    out = tmp_path / "report"
    shutil.copytree(_template, out)
    (out / "notes.txt").write_text("mine")
    return out


@pytest.mark.parametrize(
    ("exc", "where"),
    [(KeyboardInterrupt, "plot_robot"), (RuntimeError("disk on fire"), "plot_frf")],
)
def test_failure_into_a_new_directory_leaves_nothing(exc, where, tmp_path, camera4, monkeypatch):
    monkeypatch.setattr(R, where, _raise(exc))
    out = tmp_path / "a" / "b" / "report"
    with pytest.raises(type(exc) if isinstance(exc, BaseException) else exc):
        _write(camera4, out)
    assert list(tmp_path.iterdir()) == []  # no figure, no temporary directory, no parent


@pytest.mark.parametrize(
    ("exc", "where"),
    [
        (KeyboardInterrupt, "plot_frf"),
        (RuntimeError("disk on fire"), "plot_workspace_slice"),
        (KeyboardInterrupt, "_modes_section"),  # every figure drawn, the page not yet
    ],
)
def test_failed_rerun_keeps_the_old_report(exc, where, old_report, camera4, monkeypatch):
    before = _snapshot(old_report)
    monkeypatch.setattr(R, where, _raise(exc))
    with pytest.raises(type(exc) if isinstance(exc, BaseException) else exc):
        # Other loads: the pose-error figure (drawn before each failure) differs.
        _write(camera4, old_report, workspace_shape=(2, 2), loads=(2.0,))
    assert _snapshot(old_report) == before
    assert list(old_report.parent.iterdir()) == [old_report]  # the temporary one is gone


@pytest.mark.parametrize("exc", [KeyboardInterrupt, OSError(28, "No space left on device")])
def test_failure_writing_the_page_keeps_the_old_report(exc, old_report, camera4, monkeypatch):
    # The numbers are written into the temporary directory, the page fails: nothing moves.
    write_text = Path.write_text
    written = []

    def fail_on_the_page(self, *args, **kwargs):
        if self.name == PAGE and self.parent != old_report:
            raise exc
        written.append(self.name)
        return write_text(self, *args, **kwargs)

    before = _snapshot(old_report)
    monkeypatch.setattr(Path, "write_text", fail_on_the_page)
    with pytest.raises(type(exc) if isinstance(exc, BaseException) else exc):
        _write(camera4, old_report, loads=(2.0,))
    assert "report.json" in written
    assert _snapshot(old_report) == before
    assert list(old_report.parent.iterdir()) == [old_report]


def test_rerun_replaces_the_report_and_keeps_other_files(old_report, camera4):
    assert WORKSPACE_FIGURES <= _assert_complete(old_report)
    (old_report / "extra.png").write_bytes(b"user figure")
    (old_report / "sub").mkdir()
    (old_report / "sub" / "report.html").write_bytes(b"user's too")
    page = _write(camera4, old_report)  # no workspace maps this time
    assert page == old_report / PAGE
    figures = _assert_complete(old_report)
    assert not WORKSPACE_FIGURES & figures  # the new page, without the stale maps
    assert "Workspace maps skipped" in page.read_text()
    assert (old_report / "notes.txt").read_text() == "mine"
    assert (old_report / "extra.png").read_bytes() == b"user figure"
    assert (old_report / "sub" / "report.html").read_bytes() == b"user's too"
    assert list(old_report.parent.iterdir()) == [old_report]


def test_rerun_over_an_older_report_with_figure_files(tmp_path, camera4):
    # A report of the version that wrote index.html and its figures as PNG files, listed in its
    # manifest: they are all removed (the new page embeds its figures), the user's files kept.
    out = tmp_path / "older"
    out.mkdir()
    older = ["index.html", "report.json", "robot.png", "frf.png", "workspace_frequency.png"]
    for name in older:
        (out / name).write_bytes(b"old " + name.encode())
    (out / MANIFEST).write_text(json.dumps({"generator": "cdpr_fast", "files": older}))
    (out / "mine.png").write_bytes(b"keep")
    _write(camera4, out)
    _assert_complete(out)
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "mine.png", PAGE, "report.json"]
    assert set(older) - {"report.json"} <= set(OLDER_REPORT_FILES)


def test_rerun_over_a_report_without_manifest(tmp_path, camera4):
    # A report of an older version (no manifest): its known file names are replaced.
    out = tmp_path / "old"
    out.mkdir()
    (out / "index.html").write_text("<html>old</html>")
    (out / "report.html").write_text("<html>old too</html>")
    (out / "workspace_frequency.png").write_bytes(b"stale")
    (out / "mine.png").write_bytes(b"keep")
    _write(camera4, out)
    _assert_complete(out)
    assert (out / PAGE).read_text().startswith("<!DOCTYPE html>")
    assert not (out / "index.html").exists()
    assert not (out / "workspace_frequency.png").exists()
    assert (out / "mine.png").read_bytes() == b"keep"


def test_manifest_names_outside_the_directory_are_ignored(tmp_path, camera4):
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "victim.png"
    victim.write_bytes(b"not the report's")
    (out / MANIFEST).write_text(json.dumps({"files": ["../victim.png", "/etc/passwd", 3]}))
    _write(camera4, out)
    assert victim.read_bytes() == b"not the report's"
    _assert_complete(out)


@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_while_moving_files_in_is_held_until_the_report_is_whole(
    old_report, camera4, monkeypatch
):
    replace = os.replace
    calls = []

    def replace_then_interrupt(src, dst):
        if not calls:
            signal.raise_signal(signal.SIGINT)  # Ctrl-C after the first file is moved
        calls.append(dst)
        replace(src, dst)

    monkeypatch.setattr(R.os, "replace", replace_then_interrupt)
    with pytest.raises(KeyboardInterrupt):
        _write(camera4, old_report)
    assert len(calls) > 1
    figures = _assert_complete(old_report)  # the new report, whole
    assert not WORKSPACE_FIGURES & figures
    assert (old_report / "notes.txt").read_text() == "mine"
    assert list(old_report.parent.iterdir()) == [old_report]


@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_while_renaming_a_new_directory(tmp_path, camera4, monkeypatch):
    rename = os.rename

    def rename_then_interrupt(src, dst):
        signal.raise_signal(signal.SIGINT)
        rename(src, dst)

    monkeypatch.setattr(R.os, "rename", rename_then_interrupt)
    out = tmp_path / "new"
    with pytest.raises(KeyboardInterrupt):
        _write(camera4, out)
    _assert_complete(out)
    assert list(tmp_path.iterdir()) == [out]


def test_a_parent_without_write_permission(old_report, camera4, monkeypatch):
    # ``--out .`` in a home directory: the sibling cannot be made, the report goes inside.
    mkdir = Path.mkdir

    def refuse_siblings(self, *args, **kwargs):
        if self.parent == old_report.parent and self.name.startswith("."):
            raise PermissionError(13, "Permission denied", str(self))
        return mkdir(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", refuse_siblings)
    _write(camera4, old_report)
    assert not WORKSPACE_FIGURES & _assert_complete(old_report)
    assert sorted(p.name for p in old_report.iterdir() if p.is_dir()) == []
    assert (old_report / "notes.txt").read_text() == "mine"


def test_the_new_directory_has_ordinary_permissions(tmp_path, camera4):
    out = tmp_path / "perm"
    _write(camera4, out)
    probe = tmp_path / "probe"
    probe.mkdir()
    assert out.stat().st_mode == probe.stat().st_mode  # not the 0o700 of a mkdtemp


@pytest.mark.parametrize("bad", [None, 3, "", b"out"])
def test_bad_out_dir_is_an_input_error(bad, camera4):
    with pytest.raises(InvalidInputError, match="out_dir") as exc:
        write_report(camera4, bad)
    assert exc.value.field == "out_dir"


def test_out_dir_that_is_a_file(tmp_path, camera4):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(InvalidInputError, match=r"out_dir.*not a directory"):
        write_report(camera4, f)
    assert f.read_text() == "x" and list(tmp_path.iterdir()) == [f]


def test_a_directory_in_the_way_of_a_report_file(old_report, camera4):
    (old_report / "report.json").unlink()
    (old_report / "report.json").mkdir()
    before = _snapshot(old_report)
    with pytest.raises(InvalidInputError, match=r"report\.json"):
        _write(camera4, old_report)
    assert _snapshot(old_report) == before and (old_report / "report.json").is_dir()
    assert list(old_report.parent.iterdir()) == [old_report]
