"""Typed, named errors for hostile input: robot files, booleans, inertia, grids, sweep files.

Each test is the regression test of one defect found by a review of what a user can pass in;
the raw exceptions (``TypeError``, ``AttributeError``, ``OverflowError``, ``KeyError``,
``numpy.linalg.LinAlgError``, ``zipfile.BadZipFile``) they replace are named in the comments.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cdpr_fast import workspace as W
from cdpr_fast.errors import CdprError, InvalidConfigError, InvalidInputError
from cdpr_fast.pose import Pose, rotation_matrix, skew
from cdpr_fast.robot import Cable, Platform, Robot

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
R8_TEXT = (EXAMPLES / "r8.toml").read_text(encoding="utf-8")


def field_error(exc_type: type[CdprError], field: str, match: str) -> Any:
    """``pytest.raises`` of ``exc_type`` whose message starts with ``field:`` and matches."""
    return pytest.raises(exc_type, match=rf"^{field}: .*{match}")


# -- 1. robot files: the argument named, what was expected said ------------------------------


@pytest.mark.parametrize("bad", [3, None, 2.5, ["r8.toml"]])
def test_from_toml_rejects_a_non_path(bad: object) -> None:
    # Was: TypeError "expected str, bytes or os.PathLike object, not int".
    with pytest.raises(InvalidInputError, match=r"^path: expected a file path") as info:
        Robot.from_toml(bad)  # type: ignore[arg-type]
    assert info.value.field == "path"
    assert type(bad).__name__ in str(info.value)


def test_from_toml_given_content_instead_of_a_path() -> None:
    with pytest.raises(InvalidInputError, match=r"^path: .*bytes.*from_toml_string"):
        Robot.from_toml(R8_TEXT.encode())  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match=r"^path: .*text of \d+ lines.*from_toml_string"):
        Robot.from_toml(R8_TEXT)


def test_from_toml_missing_file_names_the_path(tmp_path: Path, monkeypatch: Any) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidConfigError, match=r"^missing\.toml: robot file not found") as info:
        Robot.from_toml("missing.toml")
    assert str(tmp_path / "missing.toml") in str(info.value)  # where it was looked for


def test_from_toml_string_accepts_utf8_bytes() -> None:
    # Was: TypeError "a bytes-like object is required, not 'str'" (backwards).
    robot = Robot.from_toml_string(R8_TEXT.encode("utf-8"), source="r8.toml")
    assert robot == Robot.from_toml_string(R8_TEXT)
    assert Robot.from_toml_string(bytearray(R8_TEXT.encode())) == robot
    with pytest.raises(InvalidConfigError, match=r"^r8\.toml: not UTF-8 text"):
        Robot.from_toml_string(b'name = "\xff"\n', source="r8.toml")


@pytest.mark.parametrize(("bad", "hint"), [(3, "int"), (None, "NoneType"), (Path("r.toml"), "")])
def test_from_toml_string_rejects_non_text(bad: object, hint: str) -> None:
    # Was: AttributeError "'int' object has no attribute 'replace'".
    with pytest.raises(InvalidInputError, match=r"^text: expected TOML text") as info:
        Robot.from_toml_string(bad)  # type: ignore[arg-type]
    assert info.value.field == "text"
    assert hint in str(info.value)
    if isinstance(bad, Path):
        assert "Robot.from_toml" in str(info.value)
    with pytest.raises(InvalidInputError, match=r"^source: expected a str"):
        Robot.from_toml_string(R8_TEXT, source=3)  # type: ignore[arg-type]


def test_to_toml_checks_its_path_and_writes_whole(tmp_path: Path) -> None:
    robot = Robot.from_toml_string(R8_TEXT)
    with pytest.raises(InvalidInputError, match=r"^path: expected a file path"):
        robot.to_toml(3)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match=r"^path: .*directory .* does not exist"):
        robot.to_toml(tmp_path / "no" / "r8.toml")  # was: FileNotFoundError
    out = tmp_path / "r8.toml"
    robot.to_toml(out)
    robot.to_toml(out)  # documented: overwritten
    assert Robot.from_toml(out) == robot
    assert os.listdir(tmp_path) == ["r8.toml"]  # no temporary file left


# -- 2. booleans are not numbers ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "where"),
    [
        ("mass = 10.0", "mass = true", "platform.mass"),
        ("linear_density = 0.1", "linear_density = true", "cable_defaults.linear_density"),
        ("gravity = 9.81", "gravity = false", "gravity"),
    ],
)
def test_robot_file_booleans_are_rejected(old: str, new: str, where: str) -> None:
    assert old in R8_TEXT
    with pytest.raises(InvalidConfigError, match=rf"^r8\.toml: {where}: expected a number"):
        Robot.from_toml_string(R8_TEXT.replace(old, new, 1), source="r8.toml")


def test_dataclass_booleans_are_rejected() -> None:
    ok = {"name": "c", "exit_point": [0.0, 0.0, 1.0], "axial_stiffness": 1e5}
    with pytest.raises(InvalidConfigError, match=r"linear_density: expected a number, got True"):
        Cable(**ok, linear_density=True)
    with pytest.raises(InvalidConfigError, match=r"exit_point: expected 3 numbers"):
        Cable(**{**ok, "exit_point": [True, 0, 1]}, linear_density=0.1)
    with pytest.raises(InvalidConfigError, match=r"^Platform: mass: expected a number"):
        Platform(kind="rigid", mass=True, inertia=np.eye(3))
    cable = Cable(**ok, linear_density=0.1)
    platform = Platform(kind="rigid", mass=1.0, inertia=np.eye(3))
    with pytest.raises(InvalidConfigError, match=r"home_pose: expected 6 numbers"):
        Robot(name="R", platform=platform, cables=[cable], home_pose=[True, 0, 1, 0, 0, 0])
    with pytest.raises(InvalidInputError, match=r"^position: .*boolean"):
        Robot(name="R", platform=platform, cables=[cable], home_pose=Pose([True, 0, 1]))


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: Pose([True, 0, 1]), "position"),  # was accepted as [1.0, 0.0, 1.0]
        (lambda: Pose([0, 0, 1], (0, False, 0)), "rotation"),
        (lambda: Pose(position=[np.True_, 0.0, 1.0]), "position"),
        (lambda: Pose.from_array([0, 0, 1, 0, 0, True]), "pose"),
        (lambda: Pose().compose_increment([True, 0, 0], [0, 0, 0]), "dp"),
        (lambda: Pose().transform([[0, 0, 0], [True, 0, 0]]), "points"),
        (lambda: rotation_matrix([0, True, 0]), "rotation"),
        (lambda: Pose.from_matrix([[True, 0, 0], [0, 1, 0], [0, 0, 1]]), "matrix"),
        (lambda: skew([True, 0, 0]), "v"),
    ],
)
def test_pose_booleans_are_rejected(build: Any, field: str) -> None:
    with pytest.raises(InvalidInputError, match=rf"^{field}: expected real numbers") as info:
        build()
    assert info.value.field == field


def test_pose_arrays_other_bad_input_is_named() -> None:
    # Were: ValueError from numpy (a ragged list, a string) inside transform and skew.
    with pytest.raises(InvalidInputError, match=r"^points: expected real numbers"):
        Pose().transform([[0, 0, 0], [1, 2]])
    with pytest.raises(InvalidInputError, match=r"^v: expected real numbers"):
        skew(["a", "b", "c"])
    # Numbers mixed as ints, numpy scalars and floats stay accepted.
    assert Pose([1, np.int64(0), np.float32(1.5)]) == Pose([1.0, 0.0, 1.5])
    np.testing.assert_array_equal(Pose([0, 0, 1]).transform([[1, 0, 0]]), [[1.0, 0.0, 1.0]])


# -- 3. a rigid platform's inertia is symmetric positive definite ------------------------------


@pytest.mark.parametrize(
    ("inertia", "smallest"),
    [
        (np.zeros((3, 3)), "0"),
        (np.diag([0.15, 0.15, 0.0]), "0"),
        ([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "0"),  # rank 2
        (np.diag([1.0, 1.0, 1e-12]), "1e-12"),  # below 1e-9 × max|I|
    ],
)
def test_singular_inertia_is_rejected(inertia: Any, smallest: str) -> None:
    # Was accepted, then numpy.linalg.LinAlgError ("leading minor ... not positive definite")
    # in every natural-frequency method.
    with pytest.raises(InvalidConfigError, match=r"^Platform: inertia: singular") as info:
        Platform(kind="rigid", mass=1.0, inertia=inertia)
    assert f"smallest eigenvalue {smallest}" in str(info.value)
    text = R8_TEXT.replace("0.15, 0.0, 0.0]", "0.0, 0.0, 0.0]", 1)
    assert text != R8_TEXT
    with pytest.raises(InvalidConfigError, match=r"^r8\.toml: platform\.inertia: singular") as info:
        Robot.from_toml_string(text, source="r8.toml")
    assert "smallest eigenvalue 0" in str(info.value)


def test_definite_inertias_and_point_platforms_stay_valid() -> None:
    Platform(kind="rigid", mass=1.0, inertia=np.diag([1.0, 1.0, 1e-6]))  # thin, but definite
    assert Platform(kind="point", mass=8.0).inertia is None  # camera4: no inertia at all
    with pytest.raises(InvalidConfigError, match=r"not positive semidefinite: smallest eigen"):
        Platform(kind="rigid", mass=1.0, inertia=np.diag([1.0, -1.0, 1.0]))


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_example_still_loads(path: Path) -> None:
    robot = Robot.from_toml(path)
    if robot.platform.kind == "rigid":
        assert robot.platform.inertia is not None
        assert np.linalg.eigvalsh(robot.platform.inertia).min() > 0.0


# -- 4. grids: bounds and sizes checked before anything is allocated --------------------------


@pytest.fixture(scope="module")
def r8() -> Robot:
    return Robot.from_toml_string(R8_TEXT)


@pytest.mark.parametrize(
    ("axes", "field", "match"),
    [
        ({"x": (0.0, math.nan, 3)}, "x", "upper bound must be finite"),
        ({"y": math.inf}, "y", "value must be finite"),
        ({"z": (-math.inf, 1.0, 2)}, "z", "lower bound must be finite"),
        ({"x": (0.0, 1e308, 3)}, "x", r"beyond ±1e\+06 m"),  # was: poses of inf and nan
        ({"x": (-(10**400), 0, 3)}, "x", r"beyond ±1e\+06 m"),  # was: OverflowError
        ({"x": (0, 1, 10**9)}, "x", "1000000000 points exceed max_poses = 10000000"),
        ({"y": (0, 1, 10**400)}, "y", "points exceed max_poses"),
        ({"x": (0, 1, 4000), "y": (0, 1, 3000)}, "x", r"4000 × 3000 × 1 = 12000000 poses"),
        ({"x": (0, 1, True)}, "x", "positive integer, got True"),
        ({"x": True}, "x", "got True \\(a boolean\\)"),
        ({"y": (False, 1.0, 3)}, "y", "lower bound must be a number"),
        ({"z": (0, "1", 3)}, "z", "upper bound must be a real number"),  # was: ValueError
        ({"z": None}, "z", "value must be a real number"),
        ({"x": (0, 1)}, "x", r"expected a value or \(lo, hi, n\)"),
    ],
)
def test_grid_bad_axes_are_named(r8: Robot, axes: dict[str, Any], field: str, match: str) -> None:
    spec: dict[str, Any] = {"x": 0.0, "y": 0.0, "z": 1.0, **axes}
    with field_error(InvalidInputError, field, match) as info:
        W.grid(r8, **spec)
    assert info.value.field == field


def test_grid_limit_can_be_raised_and_is_checked(r8: Robot) -> None:
    with field_error(InvalidInputError, "x", "more than max_poses = 100"):
        W.grid(r8, x=(0, 1, 11), y=(0, 1, 10), z=1.0, max_poses=100)
    assert W.grid(r8, x=(0, 1, 10), y=(0, 1, 10), z=1.0, max_poses=100).shape == (100, 6)
    assert W.MAX_POSES == 10**7
    for bad in (0, True, 1.5e7):
        with field_error(InvalidInputError, "max_poses", "expected an integer"):
            W.grid(r8, x=0.0, y=0.0, z=1.0, max_poses=bad)  # type: ignore[arg-type]
    with field_error(InvalidInputError, "rotation", "boolean"):
        W.grid(r8, x=0.0, y=0.0, z=1.0, rotation=(0, 0, True))
    with field_error(InvalidInputError, "robot", "expected a Robot"):
        W.grid("r8", x=0.0, y=0.0, z=1.0)  # type: ignore[arg-type]


def test_grid_poses_are_unchanged(r8: Robot) -> None:
    g = W.grid(r8, x=(-1.6, 1.6, 9), y=(-1.0, 1.0, 5), z=(0.6, 1.8, 3), rotation=(0.1, 0, -0.2))
    gx, gy, gz = np.meshgrid(
        np.linspace(-1.6, 1.6, 9),
        np.linspace(-1.0, 1.0, 5),
        np.linspace(0.6, 1.8, 3),
        indexing="ij",
    )
    rot = np.tile([0.1, 0.0, -0.2], (gx.size, 1))
    expected = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel(), rot])
    np.testing.assert_array_equal(np.asarray(g), expected)
    assert g.grid_shape == (9, 5, 3) and g.flags.c_contiguous
    fixed = W.grid(r8, x=np.float64(0.5), y=np.array(-0.25), z=(np.int64(1), 2, np.int32(3)))
    np.testing.assert_array_equal(
        fixed[:, :3], [[0.5, -0.25, 1.0], [0.5, -0.25, 1.5], [0.5, -0.25, 2]]
    )


# -- 5. sweep results: names checked, files written whole, read back or named -----------------


def small_result() -> W.SweepResult:
    """A 2 × 1 × 2 grid result with every kind of field: NaN, statuses, non-ASCII messages."""
    poses = np.array(
        [[x, 0.0, z, 0.0, 0.0, 0.0] for x in (-0.5, 0.5) for z in (1.0, 1.5)], dtype=np.float64
    )
    return W.SweepResult(
        poses=poses,
        status=np.array([0, 4, 0, 2], dtype=np.int32),
        messages=["", "infeasible: cable 'c2' at tension_min = 1 N", "", "λ² > 1: not converged"],
        data={
            "tensions": np.array([[1.0, 2.0], [np.nan, np.nan], [3.0, 4.5], [np.nan, np.nan]]),
            "max_lambda2": np.array([0.1, np.nan, 0.2, np.nan]),
            "frequency_status": np.array([0, 4, 0, 2], dtype=np.int32),
        },
        grid_shape=(2, 1, 2),
        axes={"x": np.array([-0.5, 0.5]), "y": np.array([0.0]), "z": np.array([1.0, 1.5])},
        cable_names=("c1", "c2"),
        load={"wrench": np.array([0.0, 0.0, -9.81, 0.0, 0.1, 0.0]), "added_mass": 0.0},
    )


def assert_same(back: W.SweepResult, res: W.SweepResult) -> None:
    np.testing.assert_array_equal(back.poses, res.poses)
    assert back.status.dtype == np.int32  # integer statuses stay integer
    np.testing.assert_array_equal(back.status, res.status)
    assert back.messages == res.messages
    assert back.data.keys() == res.data.keys()
    for key, v in res.data.items():
        assert back.data[key].dtype == v.dtype, key
        np.testing.assert_array_equal(back.data[key], v, err_msg=key)
    assert back.grid_shape == res.grid_shape and back.cable_names == res.cable_names
    assert back.axes.keys() == res.axes.keys()
    for key, v in res.axes.items():
        np.testing.assert_array_equal(back.axes[key], v)
    np.testing.assert_array_equal(back.load["wrench"], res.load["wrench"])
    assert back.load["added_mass"] == res.load["added_mass"]


def test_on_grid_unknown_name_lists_the_names() -> None:
    res = small_result()
    # Was: KeyError 'tension'.
    with field_error(InvalidInputError, "name", "unknown quantity 'tension'") as info:
        res.on_grid("tension")
    assert "tensions, max_lambda2, frequency_status, status, poses" in str(info.value)
    assert res.on_grid("tensions").shape == (2, 1, 2, 2)
    np.testing.assert_array_equal(res.on_grid("status"), [[[0, 4]], [[0, 2]]])
    assert res.on_grid("poses").shape == (2, 1, 2, 6)


@pytest.mark.parametrize("suffix", [".npz", ".nc"])
def test_round_trip_keeps_everything(tmp_path: Path, suffix: str) -> None:
    if suffix == ".nc":
        import xarray  # noqa: F401  (a test dependency: missing, the run fails)
    res = small_result()
    path = res.save(tmp_path / f"r{suffix}")
    assert_same(W.SweepResult.load_file(path), res)  # .nc: messages were dropped
    assert_same(W.SweepResult.load_file(str(path)), res)
    # Not on a grid.
    flat = W.SweepResult(
        poses=res.poses,
        status=res.status,
        messages=res.messages,
        data=res.data,
        cable_names=res.cable_names,
        load=res.load,
    )
    assert_same(W.SweepResult.load_file(flat.save(tmp_path / f"flat{suffix}")), flat)


@pytest.mark.parametrize("suffix", [".npz", ".nc"])
def test_save_refuses_to_overwrite(tmp_path: Path, suffix: str) -> None:
    if suffix == ".nc":
        import xarray  # noqa: F401  (a test dependency: missing, the run fails)
    res = small_result()
    path = tmp_path / f"r{suffix}"
    path.write_bytes(b"precious")
    # Was: silently overwritten.
    with field_error(InvalidInputError, "path", "the file exists .*overwrite=True"):
        res.save(path)
    assert path.read_bytes() == b"precious"
    assert res.save(path, overwrite=True) == path
    assert_same(W.SweepResult.load_file(path), res)
    assert sorted(os.listdir(tmp_path)) == [path.name]


def test_save_bad_paths_are_named(tmp_path: Path) -> None:
    res = small_result()
    # Was: FileNotFoundError from numpy's zipfile.
    with field_error(InvalidInputError, "path", "directory .* does not exist"):
        res.save(tmp_path / "missing" / "r.npz")
    with field_error(InvalidInputError, "path", r"expected a \.npz or \.nc file name"):
        res.save(tmp_path / "r.csv")
    with field_error(InvalidInputError, "path", "expected a file path"):
        res.save(3)  # type: ignore[arg-type]
    with field_error(InvalidInputError, "overwrite", "expected True or False"):
        res.save(tmp_path / "r.npz", overwrite="yes")  # type: ignore[arg-type]
    (tmp_path / "d.npz").mkdir()
    with field_error(InvalidInputError, "path", "cannot write the file"):
        res.save(tmp_path / "d.npz", overwrite=True)
    assert sorted(os.listdir(tmp_path)) == ["d.npz"]


def test_save_writes_whole_or_not_at_all(tmp_path: Path, monkeypatch: Any) -> None:
    res = small_result()
    path = res.save(tmp_path / "r.npz")
    before = path.read_bytes()

    def broken_savez(file: Any, **arrays: Any) -> None:
        file.write(b"PK\x03\x04 half a zip")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", broken_savez)
    with field_error(InvalidInputError, "path", "cannot write the file .No space left"):
        res.save(path, overwrite=True)
    with field_error(InvalidInputError, "path", "cannot write the file"):
        res.save(tmp_path / "new.npz")
    assert path.read_bytes() == before  # the old file is intact
    assert sorted(os.listdir(tmp_path)) == ["r.npz"]  # no partial file, no temporary left


def garbage_files(tmp_path: Path) -> dict[str, Path]:
    """Files that are not sweep results, by what they are."""
    res = small_result()
    good_npz = res.save(tmp_path / "good.npz").read_bytes()
    files = {
        "text.npz": b"poses,status\n0,0\n",
        "empty.npz": b"",
        "truncated.npz": good_npz[: len(good_npz) // 2],
    }
    np.savez(tmp_path / "other.npz", a=np.arange(3))
    bad_status = {f"data_{k}": v for k, v in res.data.items()}
    np.savez(
        tmp_path / "float_status.npz",
        poses=res.poses,
        status=res.status.astype(float),
        messages=np.array(res.messages),
        grid_shape=np.array(res.grid_shape),
        cable_names=np.array(res.cable_names),
        load_wrench=res.load["wrench"],
        load_added_mass=np.array(0.0),
        **bad_status,
    )
    np.savez(tmp_path / "pickled.npz", poses=np.array([{"a": 1}], dtype=object))
    out = {name: tmp_path / name for name in ("other.npz", "float_status.npz", "pickled.npz")}
    try:
        import xarray as xr
    except ImportError:  # pragma: no cover
        pass
    else:
        good_nc = res.save(tmp_path / "good.nc").read_bytes()
        files["text.nc"] = b"netcdf sweep {\n}\n"
        files["truncated.nc"] = good_nc[: len(good_nc) // 2]
        other = xr.Dataset({"a": (("q",), np.arange(3.0))})
        other.to_netcdf(tmp_path / "other.nc", engine="scipy")
        out["other.nc"] = tmp_path / "other.nc"
    for name, content in files.items():
        (tmp_path / name).write_bytes(content)
        out[name] = tmp_path / name
    return out


def test_load_file_garbage_is_named(tmp_path: Path) -> None:
    # Were: ValueError/pickle errors, zipfile.BadZipFile, KeyError 'poses', TypeError, ...
    for name, path in garbage_files(tmp_path).items():
        with pytest.raises(InvalidInputError) as info:
            W.SweepResult.load_file(path)
        message = str(info.value)
        assert isinstance(info.value, CdprError) and info.value.field == "path", name
        assert message.startswith(f"path: {path}: not a sweep result"), (name, message)
    with field_error(InvalidInputError, "path", "status: expected 4 integers"):
        W.SweepResult.load_file(tmp_path / "float_status.npz")
    with field_error(InvalidInputError, "path", "file not found"):
        W.SweepResult.load_file(tmp_path / "missing.npz")
    with field_error(InvalidInputError, "path", r"expected a \.npz or \.nc file name"):
        W.SweepResult.load_file(tmp_path / "good.txt")


def test_status_columns_are_integers_in_memory_and_old_float_files_still_load(tmp_path):
    """``*_status`` columns are int32 in memory as in files; an ``.npz`` of an older version,
    which kept them as whole floats, loads as int32, and a non-integral code is refused."""
    res = small_result()
    path = res.save(tmp_path / "new.npz")
    with np.load(path) as z:
        fields = {k: z[k] for k in z.files}
    assert fields["data_frequency_status"].dtype == np.int32
    old = dict(fields, data_frequency_status=np.array([0.0, 4.0, 0.0, 2.0]))
    np.savez(tmp_path / "old.npz", **old)
    back = W.SweepResult.load_file(tmp_path / "old.npz")
    assert back.data["frequency_status"].dtype == np.int32
    np.testing.assert_array_equal(back.data["frequency_status"], [0, 4, 0, 2])
    np.savez(tmp_path / "bad.npz", **dict(fields, data_frequency_status=np.array([0, 4.5, 0, 2])))
    with pytest.raises(InvalidInputError, match="frequency_status"):
        W.SweepResult.load_file(tmp_path / "bad.npz")
