"""Result datasets and files: to_xarray, save, load_file, from_xarray, and the CLI's --out.

Round trips are exact: netCDF holds the float64 bits, and the CSV and JSON files write each
float as Python's shortest round-trip decimal (``repr``), so every value read back equals the
one written (NaN where NaN), and the tests compare with ``array_equal``.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import cdpr_fast
import numpy as np
import pytest
import xarray as xr  # a test dependency (pyproject.toml [test]): missing, the run fails
from cdpr_fast import datasets as DS
from cdpr_fast import dynamics as D
from cdpr_fast import statics as S
from cdpr_fast import workspace as W
from cdpr_fast.cli import main
from cdpr_fast.errors import CdprError, InvalidInputError
from cdpr_fast.pose import Pose
from cdpr_fast.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
KINDS = (
    "statics",
    "batch",
    "forward_batch",
    "pose_error",
    "modes",
    "platform_modes",
    "frf",
    "sweep",
)
STATUS_VARIABLES = {"batch", "forward_batch", "pose_error", "sweep"}


def _quiet(f: Any, *args: Any, **kwargs: Any) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the batches warn about their failed items
        return f(*args, **kwargs)


def _results(robot: Robot, st: S.StaticsResult) -> dict[str, Any]:
    home = robot.home_pose
    p = home.as_array()[: robot.dof]
    far = p.copy()
    far[0] += 50.0  # outside the frame: infeasible, a non-zero status and a message
    load = [0.0, 0.0, -5.0, 0.0, 0.1, 0.0][: robot.dof]
    g = W.grid(robot, x=(-0.2, 0.2, 2), y=0.0, z=(home.position[2], home.position[2] + 0.1, 2))
    return {
        "statics": st,
        "batch": _quiet(S.inverse_statics_batch, robot, [p, far]),
        "forward_batch": S.forward_statics_batch(
            robot, st.unstrained_lengths, added_masses=[0.0, 1.0, 2.0], initial_pose=home
        ),
        "pose_error": S.pose_error(robot, home, [0.0, 1.0, load]),
        "modes": D.natural_frequencies(robot, st, n_modes=6),
        "platform_modes": D.natural_frequencies(robot, st, platform_modes=2),
        "frf": D.frequency_response(robot, st, np.linspace(0.0, 3.0, 7)),
        "sweep": _quiet(W.sweep, robot, g, quantities=("statics", "frequency")),
    }


@pytest.fixture(scope="module")
def results(robots: dict[str, Robot], home_statics: dict[str, S.StaticsResult]) -> Any:
    """The results of R8 (rigid, 6 DOF) and Camera4 (point, 3 DOF), by robot and kind."""
    return {name: _results(robots[name], home_statics[name]) for name in ("r8", "camera4")}


def _save(obj: Any, path: Path, **kwargs: Any) -> Path:
    if isinstance(obj, W.SweepResult) and path.suffix == ".csv":  # save refuses .csv
        return DS.write(obj.to_xarray(), path, **kwargs)
    return obj.save(path, **kwargs)


def assert_same(back: Any, orig: Any, where: str = "") -> None:
    """Every field equal, exactly (NaN where NaN), with the same kind of dtype."""
    if isinstance(orig, Pose):
        assert back == orig, where
    elif isinstance(orig, np.ndarray):
        back = np.asarray(back)
        assert back.dtype.kind == orig.dtype.kind, (where, back.dtype, orig.dtype)
        if orig.dtype.names:
            assert back.dtype == orig.dtype, where
            for name in orig.dtype.names:
                np.testing.assert_array_equal(back[name], orig[name], err_msg=where)
        else:
            assert back.shape == orig.shape, (where, back.shape, orig.shape)
            assert np.array_equal(back, orig, equal_nan=orig.dtype.kind in "fc"), where
    elif isinstance(orig, dict):
        assert back.keys() == orig.keys(), where
        for k in orig:
            assert_same(back[k], orig[k], f"{where}.{k}")
    elif isinstance(orig, (list, tuple)):
        assert len(back) == len(orig), where
        for i, (b, o) in enumerate(zip(back, orig, strict=True)):
            assert_same(b, o, f"{where}[{i}]")
    elif isinstance(orig, float) and np.isnan(orig):
        assert isinstance(back, float) and np.isnan(back), where
    else:
        assert type(back) is type(orig) and back == orig, (where, back, orig)


def assert_same_result(back: Any, orig: Any) -> None:
    assert type(back) is type(orig)
    if isinstance(orig, W.SweepResult):  # only the quantities asked for are written
        groups = {"statics", *orig.quantities}
        kept = {k: v for k, v in orig.data.items() if DS.SWEEP_QUANTITIES[k][0] in groups}
        assert back.data.keys() == kept.keys() and len(kept) < len(orig.data)
        orig = dataclasses.replace(orig, data=kept)
    for f in dataclasses.fields(orig):
        if f.name in ("core", "robot", "quantities"):
            continue
        if f.name == "loads":  # as given: numbers stay numbers, wrenches become arrays
            for b, o in zip(back.loads, orig.loads, strict=True):
                np.testing.assert_array_equal(b, o)
            continue
        assert_same(getattr(back, f.name), getattr(orig, f.name), f.name)
    assert back.robot == orig.robot


# -- round trips -----------------------------------------------------------------------------


@pytest.mark.parametrize("ext", DS.FORMATS)
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ["r8", "camera4"])
def test_round_trip_every_result_and_format(results, tmp_path, name, kind, ext):
    obj = results[name][kind]
    path = _save(obj, tmp_path / f"{kind}{ext}")
    assert path == tmp_path / f"{kind}{ext}" and sorted(os.listdir(tmp_path)) == [path.name]
    back = type(obj).load_file(path)
    assert_same_result(back, obj)
    # The file holds the dataset itself: values, dims, coordinates, attributes.
    ds = obj.to_xarray()
    read = DS.read(path)
    assert read.identical(ds)
    for n, var in read.variables.items():
        assert var.dtype == ds[n].dtype or var.dtype.kind == ds[n].dtype.kind == "U", n
    assert_same_result(type(obj).from_xarray(ds), obj)


@pytest.mark.parametrize("kind", KINDS)
def test_every_variable_has_units_and_a_long_name(results, tmp_path, kind):
    for name in ("r8", "camera4"):
        ds = results[name][kind].to_xarray()
        raw = xr.load_dataset(_save(results[name][kind], tmp_path / f"{name}.nc"), engine="scipy")
        for d in (ds, raw):
            for n, var in d.variables.items():
                assert isinstance(var.attrs.get("units"), str) and var.attrs["units"], n
                assert isinstance(var.attrs.get("long_name"), str), n


def test_units_are_si_and_blocks_name_the_components(results):
    r8, cam = results["r8"], results["camera4"]
    st = r8["statics"].to_xarray()
    assert st["tensions"].attrs["units"] == "N" and st["unstrained_lengths"].attrs["units"] == "m"
    assert st["pose"].attrs["units"] == "m (x y z); rad (rx ry rz)"
    assert st["wrench"].attrs["units"] == "N (x y z); N m (rx ry rz)"
    assert st["added_mass"].attrs["units"] == "kg" and st["success"].attrs["units"] == "1"
    assert r8["modes"].to_xarray()["frequencies"].attrs["units"] == "Hz"
    h = r8["frf"].to_xarray()["receptance"].attrs["units"]
    assert DS.element_unit(h, "x", "x") == "m/N"
    assert DS.element_unit(h, "x", "rz") == "m/(N m)"
    assert DS.element_unit(h, "ry", "z") == "rad/N"
    assert DS.element_unit(h, "rx", "ry") == "rad/(N m)"
    assert cam["frf"].to_xarray()["receptance"].attrs["units"] == "m/N"
    assert cam["statics"].to_xarray()["pose"].attrs["units"] == "m"
    assert r8["frf"].to_xarray()["frequency"].attrs["units"] == "Hz"


def test_dimensions_and_coordinates(results, r8):
    res = results["r8"]
    st = res["statics"].to_xarray()
    assert st["forces"].dims == ("cable", "axis") and st["pose"].dims == ("component",)
    assert list(st["cable"].values) == list(r8.cable_names)
    assert list(st["component"].values) == ["x", "y", "z", "rx", "ry", "rz"]
    assert list(st["axis"].values) == ["x", "y", "z"]
    assert res["batch"].to_xarray()["tensions"].dims == ("pose", "cable")
    fb = res["forward_batch"].to_xarray()
    assert fb["tensions"].dims == ("load", "cable") and res["forward_batch"].items == "load"
    assert res["pose_error"].to_xarray()["position_error"].dims == ("load", "axis")
    md = res["modes"].to_xarray()
    assert md["mode_shapes"].dims == ("mode", "component")
    assert md["mass_matrix"].dims == ("component", "component_j")
    assert list(md["mode"].values) == [1, 2, 3, 4, 5, 6]
    frf = res["frf"].to_xarray()
    assert frf["receptance"].dims == ("frequency", "component", "component_j")
    np.testing.assert_array_equal(frf["frequency"].values, res["frf"].frequencies)
    assert frf["receptance"].dtype == np.complex128
    sw = res["sweep"].to_xarray()
    assert sw["tensions"].dims == ("x", "y", "z", "cable")
    assert sw["poses"].dims == ("x", "y", "z", "component")


def test_status_variables_are_int32_with_flags(results, tmp_path):
    for kind in sorted(STATUS_VARIABLES):
        obj = results["r8"][kind]
        ds = obj.to_xarray()
        statuses = [n for n in ds.data_vars if str(n).endswith("status")]
        assert "status" in statuses, kind
        for ext in DS.FORMATS:
            path = _save(obj, tmp_path / f"{kind}{ext}")
            read = DS.read(path)
            for n in statuses:
                assert read[n].dtype == np.int32, (kind, ext, n)
                assert read[n].attrs["flag_meanings"].split()[:2] == ["ok", "invalid_input"]
                np.testing.assert_array_equal(read[n].attrs["flag_values"], np.arange(7))
            back = type(obj).load_file(path)
            assert back.status.dtype == np.int32, (kind, ext)
    assert (results["r8"]["batch"].status != 0).any()  # a failure is among them


def test_booleans_are_int8_flags_and_strings_text_in_the_file(results, tmp_path):
    st = results["r8"]["batch"]
    path = st.save(tmp_path / "batch.nc")
    raw = xr.load_dataset(path, engine="scipy")  # without cdpr_fast's decoding
    assert raw["at_min"].dtype == np.int8 and raw["stable"].dtype == np.int8
    assert raw["stable"].attrs["flag_meanings"] == "false true"
    np.testing.assert_array_equal(raw["stable"].attrs["flag_values"], [0, 1])
    assert [str(m) for m in raw["messages"].values] == st.messages and st.messages[1]
    read = DS.read(path)
    assert read["stable"].dtype == bool and "flag_meanings" not in read["stable"].attrs
    doc = json.loads(st.save(tmp_path / "batch.json").read_text())  # strict JSON: NaN is null
    assert doc["data_vars"]["stable"]["dtype"] == "int8"
    assert doc["data_vars"]["tensions"]["data"][1][0] is None


def test_robot_and_version_attributes(results, robots):
    for name in ("r8", "camera4"):
        for kind, obj in results[name].items():
            attrs = obj.to_xarray().attrs
            assert Robot.from_toml_string(attrs["robot"]) == robots[name], kind
            assert attrs["cdpr_fast_version"] == cdpr_fast.__version__
            assert attrs["cdpr_fast_result"] == type(obj).__name__


def test_point_platform_has_three_components(results, tmp_path):
    cam = results["camera4"]
    for kind, obj in cam.items():
        ds = obj.to_xarray()
        if "component" in ds.dims:
            assert list(ds["component"].values) == ["x", "y", "z"], kind
            for n, var in ds.data_vars.items():
                if "component" in var.dims and var.dtype.kind == "f" and kind != "sweep":
                    assert not np.isnan(var.values).all(), (kind, n)
    pe = cam["pose_error"].to_xarray()
    assert "rotation_error" not in pe and pe["wrench"].shape == (3, 3)
    assert cam["frf"].to_xarray()["receptance"].shape == (7, 3, 3)
    back = S.PoseErrorResult.load_file(cam["pose_error"].save(tmp_path / "pe.nc"))
    np.testing.assert_array_equal(back.rotation_error, cam["pose_error"].rotation_error)
    assert back.wrench.shape == (3, 6) and isinstance(back.loads[0], float)


def test_quantities_not_asked_are_not_written(results, r8):
    sw = results["r8"]["sweep"].to_xarray()
    assert "tensions" in sw and "first_frequency_dsm" in sw and "frequency_status" in sw
    for name in ("pose_error_catenary", "pose_error_status", "min_translational_stiffness"):
        assert name not in sw
    assert sw.attrs["quantities"] == "statics frequency"
    # A result built by hand (no quantities recorded) writes all its data.
    full = dataclasses.replace(results["r8"]["sweep"], quantities=None)
    assert "pose_error_status" in full.to_xarray()


def test_csv_is_a_table_with_units_in_the_header(results, tmp_path):
    r8 = results["r8"]
    path = r8["batch"].save(tmp_path / "batch.csv")
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[0].startswith("# ") and json.loads(lines[0][2:])["rows"] == ["pose"]
    header = lines[1].split(",")
    assert header[0] == "pose [1]" and "tensions_c1 [N]" in header
    assert "poses_rx [rad]" in header and "poses_x [m]" in header and "status [1]" in header
    assert len(lines) == 2 + 2  # the metadata, the header, one row per pose
    frf = r8["frf"].save(tmp_path / "frf.csv").read_text(encoding="utf-8").splitlines()
    assert "receptance_x_rx_real [m/(N m)]" in frf[1] and len(frf) == 2 + 7
    modes = r8["modes"].save(tmp_path / "modes.csv").read_text(encoding="utf-8").splitlines()
    assert "frequencies [Hz]" in modes[1].split(",") and len(modes) == 2 + 6


# -- files: refusal, errors ------------------------------------------------------------------


@pytest.mark.parametrize("ext", DS.FORMATS)
def test_save_refuses_to_overwrite(results, tmp_path, ext):
    obj = results["r8"]["pose_error"]
    path = tmp_path / f"pe{ext}"
    path.write_bytes(b"precious")
    with pytest.raises(InvalidInputError, match=r"the file exists .*overwrite=True") as info:
        obj.save(path)
    assert info.value.field == "path" and path.read_bytes() == b"precious"
    assert obj.save(path, overwrite=True) == path
    assert_same_result(S.PoseErrorResult.load_file(path), obj)
    assert sorted(os.listdir(tmp_path)) == [path.name]  # no temporary file left


def test_save_bad_paths_are_named(results, tmp_path):
    obj = results["r8"]["statics"]
    with pytest.raises(InvalidInputError, match=r"ending in \.nc, \.csv or \.json") as info:
        obj.save(tmp_path / "r.txt")
    assert info.value.field == "path"
    with pytest.raises(InvalidInputError, match="does not exist"):
        obj.save(tmp_path / "missing" / "r.nc")
    with pytest.raises(InvalidInputError, match="expected True or False"):
        obj.save(tmp_path / "r.nc", overwrite="yes")  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="expected a file path"):
        obj.save(3)  # type: ignore[arg-type]
    assert os.listdir(tmp_path) == []


def test_load_of_the_wrong_file_is_named(results, tmp_path):
    modes = results["r8"]["modes"].save(tmp_path / "modes.nc")
    with pytest.raises(InvalidInputError, match=r"not a StaticsResult \(it holds a Modes") as info:
        S.StaticsResult.load_file(modes)
    assert info.value.field == "path" and str(modes) in str(info.value)
    with pytest.raises(InvalidInputError, match="file not found"):
        D.Modes.load_file(tmp_path / "missing.nc")
    for name, content in {"a.nc": b"CDF garbage", "a.csv": b"x,y\n1,2\n", "a.json": b"[1]"}.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(InvalidInputError, match="not a cdpr_fast result file") as info:
            D.Modes.load_file(tmp_path / name)
        assert isinstance(info.value, CdprError)
    with pytest.raises(InvalidInputError, match="not a Modes") as info:
        D.Modes.from_xarray(xr.Dataset({"a": ("q", np.arange(3.0))}))
    assert info.value.field == "dataset"


def test_a_loaded_statics_result_cannot_give_the_stiffness(results, tmp_path, r8):
    st = results["r8"]["statics"]
    back = S.StaticsResult.load_file(st.save(tmp_path / "st.json"))
    assert isinstance(back.core, DS.DetachedCore)
    for call in (
        lambda: S.stiffness_matrix(back.robot, back),
        lambda: D.natural_frequencies(back.robot, back, n_modes=1),
        lambda: D.mass_matrix(back.robot, back),
    ):
        with pytest.raises(InvalidInputError, match=r"holds no solved state.*solve it again") as e:
            call()
        assert e.value.field == "statics" and "st.json" in str(e.value)
    again = S.inverse_statics(back.robot, back.pose, model=back.model, wrench=back.wrench)
    np.testing.assert_array_equal(again.tensions, st.tensions)
    np.testing.assert_array_equal(S.stiffness_matrix(r8, again), S.stiffness_matrix(r8, st))


def test_loaded_modes_work_with_the_modal_tools(results, tmp_path):
    res = results["r8"]
    spring = D.natural_frequencies(res["statics"].robot, res["statics"], method="spring")
    sel = res["platform_modes"]
    a = D.Modes.load_file(spring.save(tmp_path / "spring.csv"))
    b = D.Modes.load_file(sel.save(tmp_path / "sel.json"))
    assert [p.as_dict() for p in D.match_modes(a, b)] == [
        p.as_dict() for p in D.match_modes(spring, sel)
    ]
    np.testing.assert_array_equal(b.effective_mass_sum(), sel.effective_mass_sum())


def test_empty_results_round_trip(results, tmp_path):
    st = results["r8"]["statics"]
    none = D.natural_frequencies(st.robot, st, fmax=0.01)  # below the first mode
    assert none.frequencies.size == 0
    three = D.natural_frequencies(st.robot, st, n_modes=3)
    both = DS.stack({"none": none.to_xarray(), "three": three.to_xarray()}, "modes")
    for ext in DS.FORMATS:
        assert_same_result(D.Modes.load_file(none.save(tmp_path / f"none{ext}")), none)
        empty = DS.stack({"a": none.to_xarray(), "b": none.to_xarray()}, "modes")
        read = DS.read(DS.write(empty, tmp_path / f"zero_rows{ext}"))
        assert read.identical(empty) and list(read["modes"].values) == ["a", "b"], ext
        read = DS.read(DS.write(both, tmp_path / f"both{ext}"))
        assert_same_result(D.Modes.from_xarray(read.sel(modes="none")), none)


def test_stack_pads_and_gives_each_member_back(results, tmp_path):
    res = results["r8"]
    spring = D.natural_frequencies(res["statics"].robot, res["statics"], method="spring")
    members = {"spring": spring, "dsm": res["modes"], "dsm-platform": res["platform_modes"]}
    ds = DS.stack({k: m.to_xarray() for k, m in members.items()}, "modes")
    assert list(ds["mode_count"].values) == [6, 6, 2]
    assert ds["frequencies"].dims == ("modes", "mode")
    for ext in DS.FORMATS:
        read = DS.read(DS.write(ds, tmp_path / f"stack{ext}"))
        assert read.identical(ds), ext
        for key, md in members.items():
            assert_same_result(D.Modes.from_xarray(read.sel(modes=key)), md)
        with pytest.raises(InvalidInputError, match="3 results along 'modes'"):
            D.Modes.load_file(tmp_path / f"stack{ext}")
    with pytest.raises(InvalidInputError, match="one type"):
        DS.stack({"a": spring.to_xarray(), "b": res["statics"].to_xarray()}, "modes")


def test_sweep_files_of_every_format(results, tmp_path):
    sw = results["r8"]["sweep"]
    with pytest.raises(InvalidInputError, match=r"expected a \.npz or \.nc file name"):
        sw.save(tmp_path / "sw.csv")  # the CSV table is datasets.write's (the assertion kept)
    for ext in (".npz", ".nc", ".json"):
        back = W.SweepResult.load_file(sw.save(tmp_path / f"sw{ext}"))
        assert back.status.dtype == np.int32 and back.messages == sw.messages
        assert (back.robot is None) == (ext == ".npz")


def test_xarray_stays_optional(results, monkeypatch, tmp_path):
    code = (
        "import sys, cdpr_fast, cdpr_fast.datasets, cdpr_fast.cli; print('xarray' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"  # imported by the functions that need it only
    monkeypatch.setitem(sys.modules, "xarray", None)  # as if not installed
    with pytest.raises(DS.MissingDependencyError, match="pip install") as info:
        results["r8"]["statics"].to_xarray()
    assert isinstance(info.value, CdprError) and isinstance(info.value, ImportError)
    with pytest.raises(DS.MissingDependencyError):
        results["r8"]["modes"].save(tmp_path / "m.nc")
    assert main(["statics", str(EXAMPLES / "r8.toml"), "--out", str(tmp_path / "s.nc")]) == 2
    assert os.listdir(tmp_path) == []


# -- the command line ------------------------------------------------------------------------

CLI = {
    "statics": ("r8", []),
    "stiffness": ("r8", []),
    "modes": ("camera4", ["--n-modes", "4", "--platform-modes", "1"]),
    "frf": ("camera4", ["--n", "40"]),
    "workspace": ("camera4", ["--n", "2"]),
}


HEADERS = {
    "statics": r"τ_B cat \[N\]",
    "stiffness": r"\s+unit\s+catenary",
    "modes": r"DSM \[Hz\]",
    "frf": r"frequency \[Hz\]",
    "workspace": r"quantity\s+unit\s+finite",
}


@pytest.mark.parametrize("ext", DS.FORMATS)
@pytest.mark.parametrize("command", list(CLI))
def test_cli_out_writes_each_format(command, ext, tmp_path, capsys, robots, home_statics):
    robot_name, extra = CLI[command]
    path = tmp_path / f"{command}{ext}"
    args = [command, str(EXAMPLES / f"{robot_name}.toml"), *extra, "--out", str(path)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(args) == 0
    out = capsys.readouterr().out
    assert out.rstrip().endswith(f"wrote {path}")
    assert re.search(HEADERS[command], out)  # the summary still prints, units in its header
    ds = DS.read(path)
    robot, st = robots[robot_name], home_statics[robot_name]
    assert Robot.from_toml_string(ds.attrs["robot"]) == robot
    for n, var in ds.variables.items():
        assert var.attrs.get("units"), n
    if command == "statics":
        assert list(ds["model"].values) == ["catenary", "spring"]
        back = S.StaticsResult.from_xarray(ds.sel(model="catenary"))
        np.testing.assert_array_equal(back.tensions, st.tensions)
    elif command == "stiffness":
        assert list(ds["model"].values) == ["catenary", "spring", "spring-geometric"]
        np.testing.assert_array_equal(
            ds["stiffness"].sel(model="catenary").values, S.stiffness_matrix(robot, st)
        )
    elif command == "modes":
        assert list(ds["modes"].values) == [
            "spring",
            "spring-geometric",
            "sag-static",
            "dsm",
            "dsm-platform",
        ]
        dsm = D.Modes.from_xarray(ds.sel(modes="dsm"))
        np.testing.assert_array_equal(
            dsm.frequencies, D.natural_frequencies(robot, st, n_modes=4).frequencies
        )
    elif command == "frf":
        frf = D.FrequencyResponse.from_xarray(ds)
        assert frf.receptance.shape == (40, 3, 3) and ds["peak_frequency"].dims == ("peak",)
    else:
        sweep = W.SweepResult.from_xarray(ds)
        assert sweep.grid_shape == (2, 2, 1) and sweep.status.dtype == np.int32


def test_cli_out_refuses_an_existing_file(tmp_path, capsys):
    path = tmp_path / "s.csv"
    path.write_text("precious")
    args = ["statics", str(EXAMPLES / "r8.toml"), "--out", str(path)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("cdpr-fast statics: error: --out: ") and err.count("\n") == 1
    assert "--overwrite" in err and path.read_text() == "precious"
    assert main([*args, "--overwrite", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["out"] == str(path) and DS.read(path).attrs["cdpr_fast_result"] == "StaticsResult"
    assert sorted(os.listdir(tmp_path)) == ["s.csv"]


@pytest.mark.parametrize(
    ("out", "needle"),
    [("s.txt", "ending in .nc, .csv or .json"), ("missing/s.nc", "does not exist")],
)
def test_cli_out_errors_are_one_line_before_any_work(out, needle, tmp_path, capsys, monkeypatch):
    from cdpr_fast import analysis

    def never(*a: Any, **k: Any) -> Any:
        raise AssertionError("solved before --out was checked")

    monkeypatch.setattr(analysis.PoseAnalysis, "solve", classmethod(never))
    for command in CLI:
        args = [command, str(EXAMPLES / "camera4.toml"), "--out", str(tmp_path / out)]
        assert main(args) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"cdpr-fast {command}: error: --out: "), err
        assert needle in err and err.count("\n") == 1
    assert os.listdir(tmp_path) == []
