"""CASPR import: models and joint trajectories (files of tests/data/caspr, written in CASPR's
format for these tests), against examples/cogiro.toml and independent rotations (SciPy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cdpr_fast import InvalidConfigError, InvalidInputError, Robot
from cdpr_fast.caspr import euler_xyz_matrix, read_trajectories
from cdpr_fast.pose import rotation_matrix
from scipy.spatial.transform import Rotation, Slerp

DATA = Path(__file__).resolve().parent / "data" / "caspr"
COGIRO = DATA / "CoGiRo"
STEEL = {"youngs_modulus": 100e9, "area": 8.2051e-6, "linear_density": 0.064}
"""The material of examples/cogiro.toml (CASPR's cables are ideal: it comes from the caller)."""
LIGHT = {"axial_stiffness": 1e5, "linear_density": 0.03}


@pytest.mark.parametrize("folder", ["CoGiRo", "Point4", "Offset"])
def test_every_model_imports(folder: str) -> None:
    robot = Robot.from_caspr(DATA / folder, cable=LIGHT)
    assert robot.name == folder
    assert robot.m in (4, 8)
    # the material is recorded in the robot and its file
    again = Robot.from_toml_string(robot.to_toml_string())
    assert again == robot
    assert np.all(robot.linear_density == 0.03)


def test_cogiro_equals_the_bundled_example() -> None:
    robot = Robot.from_caspr(
        COGIRO / "CoGiRo_bodies.xml", COGIRO / "CoGiRo_cables.xml", cable=STEEL
    )
    example = Robot.example("cogiro")
    np.testing.assert_array_equal(robot.exit_points, example.exit_points)
    np.testing.assert_array_equal(robot.attachments, example.attachments)
    np.testing.assert_array_equal(robot.tension_min, example.tension_min)
    np.testing.assert_array_equal(robot.tension_max, example.tension_max)
    assert robot.platform == example.platform  # mass, centre of mass, inertia
    assert robot.home_pose == example.home_pose
    assert robot == example  # and the cable names, material and gravity


def test_attachments_relative_to_the_centre_of_mass() -> None:
    joint = Robot.from_caspr(COGIRO, cable=STEEL)
    com = Robot.from_caspr(COGIRO, cable=STEEL, cable_set="com_reference")
    # the file holds b − c rounded to repr; adding c back is exact to one rounding
    np.testing.assert_allclose(com.attachments, joint.attachments, rtol=0, atol=1e-15)
    four = Robot.from_caspr(COGIRO, cable=STEEL, cable_set="four")
    assert four.cable_names == ("c1", "c3", "c5", "c7")


def test_inertia_about_the_joint_is_moved_to_the_centre_of_mass() -> None:
    robot = Robot.from_caspr(DATA / "Offset", cable=LIGHT)
    m, c = 4.0, np.array([0.1, -0.2, 0.3])
    i_joint = np.array([[1.0, -0.1, 0.2], [-0.1, 2.0, 0.05], [0.2, 0.05, 3.0]])
    # parallel axes by hand: I_O = I_G + m (|c|² I − c cᵀ)
    i_com = i_joint - m * (c @ c * np.eye(3) - np.outer(c, c))
    np.testing.assert_allclose(robot.platform.inertia, i_com, rtol=0, atol=1e-15)
    np.testing.assert_allclose(robot.attachments[0], [-0.3 + 0.1, -0.1 - 0.2, 0.0 + 0.3])
    np.testing.assert_allclose(
        robot.home_pose.matrix, Rotation.from_euler("XYZ", [0.1, -0.2, 0.3]).as_matrix(), atol=1e-15
    )


def test_point_mass_and_caspr_diameters() -> None:
    robot = Robot.from_caspr(
        DATA / "Point4", cable={"youngs_modulus": 1e11, "linear_density": 0.05}
    )
    assert robot.platform.kind == "point"
    np.testing.assert_allclose(robot.axial_stiffness, 1e11 * np.pi * 0.003**2 / 4, rtol=1e-15)
    np.testing.assert_array_equal(robot.home_pose.position, [0.5, -0.25, 1.0])


def test_known_euler_triple() -> None:
    a, b, g = 0.3, -0.7, 1.1
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
    np.testing.assert_allclose(euler_xyz_matrix([a, b, g]), rx @ ry @ rz, atol=1e-15)
    np.testing.assert_allclose(
        euler_xyz_matrix([a, b, g]), Rotation.from_euler("XYZ", [a, b, g]).as_matrix(), atol=1e-15
    )
    # a quarter turn about x then nothing: the body's y axis goes to the world's z
    np.testing.assert_allclose(
        euler_xyz_matrix([np.pi / 2, 0, 0]) @ [0, 1, 0], [0, 0, 1], atol=1e-15
    )


@pytest.fixture(scope="module")
def trajectories():
    return read_trajectories(
        COGIRO / "CoGiRo_trajectories.xml", bodies_xml=COGIRO / "CoGiRo_bodies.xml"
    )


@pytest.mark.parametrize("tid", ["line", "cubic", "quintic"])
def test_trajectory_passes_its_waypoints(trajectories, tid: str) -> None:
    tr = trajectories[tid]
    assert tr.kind == {"line": "linear"}.get(tid, tid)
    np.testing.assert_allclose(np.diff(tr.times), tr.time_step, rtol=1e-9)
    for t, q in zip(tr.waypoint_times, tr.waypoints, strict=True):
        k = int(np.argmin(np.abs(tr.times - t)))
        assert abs(tr.times[k] - t) < 1e-9
        np.testing.assert_allclose(tr.poses[k, :3], q[:3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            rotation_matrix(tr.poses[k, 3:]), rotation_matrix(q[3:]), rtol=0, atol=1e-12
        )


def test_trajectory_times_relative_and_absolute(trajectories) -> None:
    np.testing.assert_array_equal(trajectories["line"].waypoint_times, [0.0, 1.5, 3.5])
    np.testing.assert_array_equal(trajectories["cubic"].waypoint_times, [0.0, 2.0, 4.0])
    assert trajectories["quintic"].times.size == 401  # 0:0.01:2 and 2:0.01:4, 2.0 once


def test_orientation_follows_the_geodesic_with_the_spline_profile(trajectories) -> None:
    """Between two points the rotation is a slerp at the spline's fraction (SciPy's Slerp)."""
    tr = trajectories["quintic"]
    r0, r1 = (Rotation.from_rotvec(w[3:]) for w in tr.waypoints[:2])
    slerp = Slerp([0.0, 1.0], Rotation.concatenate([r0, r1]))
    for k in (50, 100, 150):  # t = 0.5, 1.0, 1.5 s of the first 2 s section
        s = tr.times[k] / 2.0
        fraction = 10 * s**3 - 15 * s**4 + 6 * s**5  # quintic with zero end rates
        np.testing.assert_allclose(
            rotation_matrix(tr.poses[k, 3:]), slerp([fraction]).as_matrix()[0], atol=1e-12
        )
    # linear: constant angular rate
    line = trajectories["line"]
    ra, rb = (Rotation.from_rotvec(w[3:]) for w in line.waypoints[:2])
    k = int(np.argmin(np.abs(line.times - 0.5)))
    expected = Slerp([0.0, 1.5], Rotation.concatenate([ra, rb]))([line.times[k]]).as_matrix()[0]
    np.testing.assert_allclose(rotation_matrix(line.poses[k, 3:]), expected, atol=1e-12)


def test_cubic_position_meets_the_point_velocity(trajectories) -> None:
    tr = trajectories["cubic"]
    k = int(np.argmin(np.abs(tr.times - 2.0)))
    p, dt = tr.poses[:, :3], tr.time_step
    # one-sided second-order differences inside each section (the acceleration jumps at the
    # knot): error dt²/3 max|x'''| < 1e-4 m/s here (|x'''| < 3 m/s³), far below the 1e-3 asserted
    before = (3 * p[k] - 4 * p[k - 1] + p[k - 2]) / (2 * dt)
    after = (-3 * p[k] + 4 * p[k + 1] - p[k + 2]) / (2 * dt)
    np.testing.assert_allclose(before, [0.5, 0.2, -0.1], atol=1e-3)
    np.testing.assert_allclose(after, [0.5, 0.2, -0.1], atol=1e-3)


def _variant(tmp_path: Path, name: str, old: str, new: str, count: int = 1) -> Path:
    src = COGIRO / name
    text = src.read_text(encoding="utf-8")
    assert old in text
    out = tmp_path / name
    out.write_text(text.replace(old, new, count), encoding="utf-8")
    return out


def test_unsupported_cable_type_is_named() -> None:
    with pytest.raises(
        InvalidConfigError, match=r"cable_linear_spring name='spring 1'.*not supported"
    ):
        Robot.from_caspr(COGIRO / "CoGiRo_bodies.xml", DATA / "unsupported_cables.xml", cable=LIGHT)


@pytest.mark.parametrize(
    ("file", "old", "new", "match"),
    [
        ("CoGiRo_bodies.xml", "SPATIAL_EULER_XYZ", "S_EULER_XYZ", "joint type 'S_EULER_XYZ'"),
        (
            "CoGiRo_bodies.xml",
            'type="SPATIAL_EULER_XYZ"',
            'type="SPATIAL_EULER_XYZ" actuated="true"',
            "actuated",
        ),
        (
            "CoGiRo_bodies.xml",
            "</link_rigid>\n",
            '</link_rigid>\n      <link_rigid num="2" name="arm"/>\n',
            "2 links",
        ),
        (
            "CoGiRo_cables.xml",
            "<attachment>\n          <link>0</link>\n          "
            "<location>-7.1775 -5.4361 5.3911</location>\n"
            "        </attachment>",
            "<base_rotating_pulley>\n          <link>0</link>\n          <location>-7.1775 -5.4361 "
            "5.3911</location>\n        </base_rotating_pulley>",
            "base_rotating_pulley",
        ),
        (
            "CoGiRo_cables.xml",
            "<force_max>5000.0</force_max>",
            "<force_max>5000.0</force_max>\n        <K>1</K>",
            "properties.K",
        ),
        (
            "CoGiRo_cables.xml",
            'attachment_reference="joint"',
            'attachment_reference="end"',
            "attachment_reference",
        ),
    ],
)
def test_unrepresentable_elements_are_named(tmp_path, file, old, new, match) -> None:
    bodies, cables = COGIRO / "CoGiRo_bodies.xml", COGIRO / "CoGiRo_cables.xml"
    changed = _variant(tmp_path, file, old, new)
    if file.endswith("_bodies.xml"):
        bodies = changed
    else:
        cables = changed
    with pytest.raises(InvalidConfigError, match=match):
        Robot.from_caspr(bodies, cables, cable=LIGHT)


def test_material_is_required_and_checked() -> None:
    with pytest.raises(InvalidInputError, match="cable material is required"):
        Robot.from_caspr(COGIRO, cable=None)  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match="linear_density") as err:
        Robot.from_caspr(COGIRO, cable={"axial_stiffness": 1e5})
    assert err.value.field == "cable.linear_density"
    with pytest.raises(InvalidInputError, match="unknown key"):
        Robot.from_caspr(COGIRO, cable={**LIGHT, "density": 7800})
    with pytest.raises(InvalidConfigError, match="axial_stiffness: must be > 0"):
        Robot.from_caspr(COGIRO, cable={"axial_stiffness": -1.0, "linear_density": 0.1})


def test_unknown_cable_set_lists_the_sets() -> None:
    with pytest.raises(InvalidConfigError, match="original, com_reference, four"):
        Robot.from_caspr(COGIRO, cable=LIGHT, cable_set="nine")


def test_unsupported_trajectory_kind_is_named(tmp_path) -> None:
    path = _variant(
        tmp_path,
        "CoGiRo_trajectories.xml",
        "cubic_spline_trajectory",
        "parabolic_blend_trajectory",
        2,
    )
    with pytest.raises(InvalidConfigError, match="parabolic_blend_trajectory id='cubic'"):
        read_trajectories(path, bodies_xml=COGIRO / "CoGiRo_bodies.xml")
    ok = read_trajectories(path, bodies_xml=COGIRO / "CoGiRo_bodies.xml", trajectory="quintic")
    assert list(ok) == ["quintic"]


def test_orientation_rates_at_a_point_are_refused(tmp_path) -> None:
    path = _variant(
        tmp_path,
        "CoGiRo_trajectories.xml",
        "<q_dot>0.5 0.2 -0.1 0 0 0</q_dot>",
        "<q_dot>0.5 0.2 -0.1 0.1 0 0</q_dot>",
    )
    with pytest.raises(InvalidConfigError, match="non-zero orientation rates"):
        read_trajectories(path, bodies_xml=COGIRO / "CoGiRo_bodies.xml", trajectory="cubic")


def test_cli_imports_a_caspr_folder(tmp_path, capsys) -> None:
    from cdpr_fast.cli import main

    out = tmp_path / "cogiro.toml"
    args = ["caspr", str(COGIRO), "--linear-density", "0.064", "--youngs-modulus", "100e9"]
    assert main([*args, "--area", "8.2051e-6", "--out", str(out)]) == 0
    assert Robot.from_toml(out) == Robot.example("cogiro")
    assert main([*args, "--out", str(out), "--overwrite"]) == 2  # no diameter/area: an error
    assert "area" in capsys.readouterr().err
