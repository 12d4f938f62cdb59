"""Import of CASPR robot models and joint trajectories (XML), docs/caspr.md.

CASPR (Lau et al. 2016, the MATLAB toolbox ``darwinlau/CASPR``) describes a robot by a bodies
file (``<Name>_bodies.xml``: links, their joints and mass properties), a cables file
(``<Name>_cables.xml``: cable sets, each cable's force bounds and attachment points) and a
trajectories file (``<Name>_trajectories.xml``). This module reads the subset this package can
represent, a single rigid body on a ``SPATIAL_EULER_XYZ`` joint (a 6-DOF platform) or a
``T_XYZ`` joint (a 3-DOF point mass) held by ideal point-to-point cables, into the structure of
a robot file (:meth:`cdpr_fast.Robot.from_caspr` builds the robot from it). Every element it
cannot represent is an :class:`~cdpr_fast.errors.InvalidConfigError` naming the element and the
file; nothing is dropped silently.

Conventions read from CASPR's source (docs/caspr.md#conventions):

* ``SPATIAL_EULER_XYZ``: ``q = [x, y, z, α, β, γ]``, ``R = Rx(α) Ry(β) Rz(γ)`` (intrinsic XYZ
  Euler angles), mapping the body frame to the world frame; converted to rotation vectors.
* ``<inertia ref="com">`` is the inertia about the centre of mass, ``ref="joint"`` about the
  joint origin (converted with the parallel-axis theorem, ``I_G = I_O − m(|c|² I − c cᵀ)``); the
  entries ``Ixy``, ``Ixz``, ``Iyz`` are the off-diagonal entries of the matrix as written.
* ``attachment_reference="joint"``: attachment locations in the body frame from the joint
  origin (this package's platform frame); ``"com"``: from the centre of mass (the centre of mass
  is added).
* Gravity 9.81 m/s² along −z; ``force_min``/``force_max`` [N] are the tension bounds.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidConfigError, InvalidInputError
from .pose import rotation_matrix, rotation_vector

__all__ = [
    "CASPR_GRAVITY",
    "MATERIAL_KEYS",
    "CasprTrajectory",
    "euler_xyz_matrix",
    "model_files",
    "read_model",
    "read_trajectories",
]

FloatArray = NDArray[np.float64]

CASPR_GRAVITY = 9.81
"""CASPR's gravitational acceleration [m/s²] (``SystemModel.GRAVITY_CONSTANT``), along −z."""

MATERIAL_KEYS = ("linear_density", "axial_stiffness", "youngs_modulus", "diameter", "area")
"""Keys of the ``cable=`` material (CASPR cables are ideal: no mass, no stiffness)."""

JOINTS = {"SPATIAL_EULER_XYZ": "rigid", "T_XYZ": "point"}
"""CASPR joint types this package represents, and the platform kind of each."""

CABLE_PROPERTIES = ("force_min", "force_max", "diameter")
TRAJECTORY_KINDS = {
    "linear_spline_trajectory": "linear",
    "cubic_spline_trajectory": "cubic",
    "quintic_spline_trajectory": "quintic",
}
"""CASPR joint trajectories read, by element name."""

TIME_STEP_RTOL = 1e-9
"""Relative slack of the time grid ``t_s : dt : t_e`` (as MATLAB's colon, which tolerates
rounding of ``(t_e − t_s)/dt``): a last sample within ``1e-9 dt`` of ``t_e`` is kept."""


# -- XML helpers ------------------------------------------------------------------------------


class _Source:
    """One XML file being read; builds the errors that name it and the element."""

    def __init__(self, path: str | os.PathLike[str], what: str) -> None:
        if not isinstance(path, (str, os.PathLike)):
            raise InvalidInputError.of(
                what, f"expected a path (str or os.PathLike), got {type(path).__name__}"
            )
        self.path = Path(path)
        self.name = self.path.name
        try:
            self.root = ET.parse(self.path).getroot()
        except FileNotFoundError:
            raise InvalidConfigError(
                f"{self.path}: CASPR {what} file not found (looked for {self.path.absolute()})"
            ) from None
        except ET.ParseError as exc:
            raise InvalidConfigError(f"{self.path}: malformed XML: {exc}") from None
        except OSError as exc:
            raise InvalidConfigError(f"{self.path}: cannot read ({exc.strerror})") from None

    def error(self, where: str, detail: str) -> InvalidConfigError:
        return InvalidConfigError(f"{self.name}: {where}: {detail}")

    def child(self, element: ET.Element, tag: str, where: str) -> ET.Element:
        found = element.find(tag)
        if found is None:
            raise self.error(where, f"missing <{tag}>")
        return found

    def text(self, element: ET.Element, tag: str, where: str) -> str:
        found = self.child(element, tag, where)
        return (found.text or "").strip()

    def numbers(self, text: str | None, where: str, n: int | None = None) -> list[float]:
        try:
            values = [float(v) for v in (text or "").split()]
        except ValueError:
            raise self.error(where, f"expected numbers, got {text!r}") from None
        if n is not None and len(values) != n:
            raise self.error(where, f"expected {n} numbers, got {len(values)} ({text!r})")
        if not all(math.isfinite(v) for v in values):
            raise self.error(where, f"expected finite numbers, got {text!r}")
        return values

    def number(self, element: ET.Element, tag: str, where: str) -> float:
        return self.numbers(self.text(element, tag, where), f"{where}.{tag}", 1)[0]


def _elements(element: ET.Element) -> list[ET.Element]:
    """Child elements (comments and processing instructions skipped)."""
    return [c for c in element if isinstance(c.tag, str)]


# -- rotations --------------------------------------------------------------------------------


def euler_xyz_matrix(angles: Any) -> FloatArray:
    """Rotation matrix of CASPR's XYZ Euler angles ``(α, β, γ)``.

    Parameters
    ----------
    angles : array_like, shape (3,)
        ``α, β, γ`` [rad].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        ``Rx(α) Ry(β) Rz(γ)`` (CASPR's ``SphericalEulerXYZ.RelRotationMatrix``), the rotation of
        the body frame in the world frame: a point ``b`` of the body is at ``p + R b``.
    """
    a, b, g = (float(v) for v in np.asarray(angles, dtype=np.float64).reshape(3))
    ca, sa, cb, sb, cg, sg = (
        math.cos(a),
        math.sin(a),
        math.cos(b),
        math.sin(b),
        math.cos(g),
        math.sin(g),
    )
    rx = np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    ry = np.array([[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]])
    rz = np.array([[cg, -sg, 0.0], [sg, cg, 0.0], [0.0, 0.0, 1.0]])
    return rx @ ry @ rz


def _pose_of(q: list[float], kind: str) -> list[float]:
    """The pose ``[x, y, z, rx, ry, rz]`` (rotation vector) of CASPR joint coordinates ``q``."""
    if kind == "point":
        return [*q[:3], 0.0, 0.0, 0.0]
    return [*q[:3], *rotation_vector(euler_xyz_matrix(q[3:6])).tolist()]


# -- model files ------------------------------------------------------------------------------


def model_files(folder: str | os.PathLike[str]) -> tuple[Path, Path, Path | None]:
    """The bodies, cables and (if present) trajectories files of a CASPR model folder.

    Parameters
    ----------
    folder : str or os.PathLike
        A folder holding ``<Name>_bodies.xml`` and ``<Name>_cables.xml`` (as CASPR's
        ``data/model_config/models/...`` folders do).

    Returns
    -------
    (pathlib.Path, pathlib.Path, pathlib.Path or None)

    Raises
    ------
    InvalidConfigError
        If the folder does not hold exactly one file of each of the two required kinds.
    """
    root = Path(folder)
    if not root.is_dir():
        raise InvalidConfigError(f"{root}: not a folder (expected a CASPR model folder)")
    found: dict[str, list[Path]] = {}
    for kind in ("bodies", "cables", "trajectories"):
        found[kind] = sorted(root.glob(f"*_{kind}.xml"))
        if len(found[kind]) > 1:
            names = ", ".join(p.name for p in found[kind])
            raise InvalidConfigError(f"{root}: more than one *_{kind}.xml file ({names})")
        if not found[kind] and kind != "trajectories":
            raise InvalidConfigError(f"{root}: no *_{kind}.xml file (a CASPR model folder has one)")
    trajectories = found["trajectories"][0] if found["trajectories"] else None
    return found["bodies"][0], found["cables"][0], trajectories


@dataclass(frozen=True)
class _Body:
    kind: str
    mass: float
    com: list[float]
    inertia: list[list[float]] | None
    q_initial: list[float]
    link: str


def _read_body(bodies: _Source) -> _Body:
    root = bodies.root
    if root.tag != "bodies_system":
        raise bodies.error(root.tag, "expected the root element <bodies_system>")
    links = bodies.child(root, "links", "bodies_system")
    items = _elements(links)
    for item in items:
        if item.tag != "link_rigid":
            raise bodies.error(f"links/<{item.tag}>", "link type not supported (only link_rigid)")
    if len(items) != 1:
        raise bodies.error(
            "links",
            f"{len(items)} links: only a single-body manipulator (one <link_rigid>, the platform) "
            "can be represented, not multi-link bodies",
        )
    link = items[0]
    where = f"link_rigid[num={link.get('num')}]"
    joint = bodies.child(link, "joint", where)
    jtype = joint.get("type", "")
    if jtype not in JOINTS:
        raise bodies.error(
            f"{where}.joint",
            f"joint type {jtype!r} not supported (supported: {', '.join(JOINTS)}: a spatial "
            "platform or a point mass)",
        )
    if joint.get("actuated", "false").strip().lower() == "true":
        raise bodies.error(f"{where}.joint", "actuated joints cannot be represented")
    if joint.get("axis") is not None:
        raise bodies.error(f"{where}.joint.axis", "joint axes cannot be represented")
    kind = JOINTS[jtype]
    n_q = 6 if kind == "rigid" else 3
    q_initial = bodies.numbers(joint.get("q_initial"), f"{where}.joint.q_initial", n_q)
    parent = link.find("parent")
    if parent is not None:
        num = bodies.text(parent, "num", f"{where}.parent")
        location = bodies.numbers(
            bodies.text(parent, "location", f"{where}.parent"), f"{where}.parent.location", 3
        )
        if num != "0" or any(location):
            raise bodies.error(
                f"{where}.parent",
                f"the platform must hang from the base (num 0) at its origin, got num {num} at "
                f"{location}",
            )
    physical = bodies.child(link, "physical", where)
    mass = bodies.number(physical, "mass", f"{where}.physical")
    com = bodies.numbers(
        bodies.text(physical, "com_location", f"{where}.physical"),
        f"{where}.physical.com_location",
        3,
    )
    inertia: list[list[float]] | None = None
    if kind == "rigid":
        inertia = _read_inertia(bodies, physical, f"{where}.physical", mass, com)
    name = bodies.name.removesuffix(".xml").removesuffix("_bodies") or link.get("name", "robot")
    return _Body(kind, mass, com, inertia, q_initial, name)


def _read_inertia(
    bodies: _Source, physical: ET.Element, where: str, mass: float, com: list[float]
) -> list[list[float]]:
    inertia = bodies.child(physical, "inertia", where)
    ref = inertia.get("ref")
    if ref not in ("com", "joint"):
        raise bodies.error(f"{where}.inertia.ref", f"expected 'com' or 'joint', got {ref!r}")
    v = {k: bodies.number(inertia, k, f"{where}.inertia") for k in ("Ixx", "Iyy", "Izz")}
    v |= {k: bodies.number(inertia, k, f"{where}.inertia") for k in ("Ixy", "Ixz", "Iyz")}
    matrix = np.array(
        [
            [v["Ixx"], v["Ixy"], v["Ixz"]],
            [v["Ixy"], v["Iyy"], v["Iyz"]],
            [v["Ixz"], v["Iyz"], v["Izz"]],
        ]
    )
    if ref == "joint":  # parallel-axis theorem, to the centre of mass (as CASPR's BodyModelRigid)
        c = np.asarray(com)
        matrix = matrix - mass * (float(c @ c) * np.eye(3) - np.outer(c, c))
    return [[float(x) + 0.0 for x in row] for row in matrix]


def _material(cable: object) -> dict[str, Any]:
    if not isinstance(cable, Mapping):
        raise InvalidInputError.of(
            "cable",
            "the cable material is required (CASPR cables are ideal): a mapping with "
            "linear_density [kg/m] and axial_stiffness [N] (or youngs_modulus [Pa] with "
            f"diameter [m] or area [m²]), got {type(cable).__name__}",
        )
    for key in cable:
        if key not in MATERIAL_KEYS:
            raise InvalidInputError.of(
                f"cable.{key}", f"unknown key (expected one of: {', '.join(MATERIAL_KEYS)})"
            )
    if "linear_density" not in cable:
        raise InvalidInputError.of("cable.linear_density", "required (kg per unstrained metre)")
    if "axial_stiffness" not in cable and "youngs_modulus" not in cable:
        raise InvalidInputError.of(
            "cable.axial_stiffness",
            "required: axial_stiffness [N], or youngs_modulus [Pa] with diameter [m] or area [m²]",
        )
    return dict(cable)


def read_model(
    bodies_xml: str | os.PathLike[str],
    cables_xml: str | os.PathLike[str],
    *,
    cable: Mapping[str, Any],
    cable_set: str | None = None,
) -> dict[str, Any]:
    """A CASPR model as the mapping of a robot file (``Robot.from_dict`` builds the robot).

    Parameters
    ----------
    bodies_xml, cables_xml : str or os.PathLike
        CASPR's ``<Name>_bodies.xml`` and ``<Name>_cables.xml``.
    cable : mapping
        The cable material, required (CASPR's cables are ideal): ``linear_density`` [kg/m] and
        ``axial_stiffness`` [N], or ``youngs_modulus`` [Pa] with ``diameter`` [m] or ``area``
        [m²]. With ``youngs_modulus`` alone, each cable's CASPR ``<diameter>`` is used. It goes
        into ``cable_defaults``, so it is recorded in the robot file.
    cable_set : str, optional
        The ``<cable_set id=...>`` to read (default: the file's ``default_cable_set``).

    Returns
    -------
    dict
        ``name`` (the file name without ``_bodies.xml``), ``gravity`` (9.81), ``home_pose``
        (``q_initial``), ``platform``, ``cable_defaults``, ``cables``.

    Raises
    ------
    InvalidConfigError
        A missing or malformed file, or an element that cannot be represented (more than one
        link, another joint type, an actuated joint, a cable type other than ``cable_ideal``, a
        pulley or other attachment kind, a cable of more than two attachments), naming it.
    InvalidInputError
        A missing or unknown material key (``field`` ``cable.<key>``).
    """
    material = _material(cable)
    bodies = _Source(bodies_xml, "bodies_xml")
    cables = _Source(cables_xml, "cables_xml")
    body = _read_body(bodies)
    root = cables.root
    if root.tag != "cables":
        raise cables.error(root.tag, "expected the root element <cables>")
    sets = {s.get("id", ""): s for s in root.findall("cable_set")}
    for item in _elements(root):
        if item.tag != "cable_set":
            raise cables.error(f"<{item.tag}>", "unknown element (expected <cable_set>)")
    chosen = cable_set if cable_set is not None else root.get("default_cable_set")
    if chosen not in sets:
        what = "cable_set" if cable_set is not None else "default_cable_set"
        raise cables.error(what, f"no cable set {chosen!r} (cable sets: {', '.join(sets)})")
    entries = []
    for i, item in enumerate(_elements(sets[chosen])):
        entries.append(_read_cable(cables, item, f"cable_set[{chosen}][{i}]", body, material))
    if not entries:
        raise cables.error(f"cable_set[{chosen}]", "no cables")
    platform: dict[str, Any] = {"kind": body.kind, "mass": body.mass}
    if body.kind == "rigid":
        platform["center_of_mass"] = body.com
        platform["inertia"] = body.inertia
    defaults = {k: v for k, v in material.items()}
    return {
        "name": body.link,
        "gravity": CASPR_GRAVITY,
        "home_pose": _pose_of(body.q_initial, body.kind),
        "platform": platform,
        "cable_defaults": defaults,
        "cables": entries,
    }


def _read_cable(
    cables: _Source, item: ET.Element, where: str, body: _Body, material: Mapping[str, Any]
) -> dict[str, Any]:
    name = item.get("name")
    where = f"{where} <{item.tag} name={name!r}>"
    if item.tag != "cable_ideal":
        raise cables.error(
            where,
            "cable type not supported (only cable_ideal: the material comes from cable=, and "
            "pulleys and entry vectors are not modelled)",
        )
    if not name:
        raise cables.error(where, "missing the name attribute")
    ref = item.get("attachment_reference")
    if ref not in ("joint", "com"):
        raise cables.error(
            f"{where}.attachment_reference", f"expected 'joint' or 'com', got {ref!r}"
        )
    props = cables.child(item, "properties", where)
    for p in _elements(props):
        if p.tag not in CABLE_PROPERTIES:
            raise cables.error(f"{where}.properties.{p.tag}", "property not supported")
    entry: dict[str, Any] = {
        "name": name,
        "tension_min": cables.number(props, "force_min", f"{where}.properties"),
        "tension_max": cables.number(props, "force_max", f"{where}.properties"),
    }
    if (
        props.find("diameter") is not None
        and "youngs_modulus" in material
        and "diameter" not in material
        and "area" not in material
    ):
        entry["diameter"] = cables.number(props, "diameter", f"{where}.properties")
    points = _elements(cables.child(item, "attachments", where))
    for p in points:
        if p.tag != "attachment":
            raise cables.error(
                f"{where}.attachments.{p.tag}",
                "attachment kind not supported (only fixed point attachments; pulleys are not "
                "modelled)",
            )
    if len(points) != 2:
        raise cables.error(
            f"{where}.attachments",
            f"{len(points)} attachments: only a straight run from the base to the platform (2) "
            "can be represented",
        )
    located: dict[str, list[float]] = {}
    for p in points:
        link = cables.text(p, "link", f"{where}.attachment")
        loc = cables.numbers(
            cables.text(p, "location", f"{where}.attachment"), f"{where}.attachment.location", 3
        )
        if link not in ("0", "1") or link in located:
            raise cables.error(
                f"{where}.attachment.link",
                f"expected one attachment on link 0 (the base) and one on link 1, got {link!r}",
            )
        located[link] = loc
    attachment = located["1"]
    if ref == "com":
        attachment = [a + c for a, c in zip(attachment, body.com, strict=True)]
    entry["exit_point"] = located["0"]
    if body.kind == "rigid":
        entry["attachment"] = [float(a) + 0.0 for a in attachment]
    elif any(attachment):
        raise cables.error(
            f"{where}.attachment",
            f"a T_XYZ (point-mass) platform needs every cable at its joint origin, got "
            f"{attachment} (relative to the joint)",
        )
    return entry


# -- trajectories -----------------------------------------------------------------------------


@dataclass(frozen=True)
class CasprTrajectory:
    """A CASPR joint trajectory, sampled at its time step, as poses of this package.

    Attributes
    ----------
    id : str
        The trajectory's ``id``.
    kind : {"linear", "cubic", "quintic"}
        The spline of each section.
    time_step : float
        CASPR's ``time_step`` [s].
    times : numpy.ndarray, shape (n,)
        Sample times [s], from 0 (CASPR's ``t_s : time_step : t_e`` per section, the first
        sample of each later section dropped).
    poses : numpy.ndarray, shape (n, 6)
        ``[x, y, z, rx, ry, rz]`` (m, rotation vector in rad) at ``times``.
    waypoint_times : numpy.ndarray, shape (k,)
        Absolute times of the XML's points [s].
    waypoints : numpy.ndarray, shape (k, 6)
        The XML's points as poses.
    """

    id: str
    kind: str
    time_step: float
    times: FloatArray
    poses: FloatArray
    waypoint_times: FloatArray
    waypoints: FloatArray


def _section_times(t_s: float, t_e: float, dt: float) -> FloatArray:
    """MATLAB's ``t_s:dt:t_e``."""
    n = math.floor((t_e - t_s) / dt * (1.0 + TIME_STEP_RTOL) + TIME_STEP_RTOL)
    return t_s + dt * np.arange(n + 1, dtype=np.float64)


def _spline(
    kind: str, start: tuple[float, ...], end: tuple[float, ...], u: FloatArray
) -> FloatArray:
    """CASPR's ``Spline.*Interpolation`` on ``u = t − t_s`` over ``[0, u[-1]]``.

    ``start``/``end``: ``(x,)``, ``(x, ẋ)`` or ``(x, ẋ, ẍ)`` for linear, cubic and quintic.
    """
    duration = float(u[-1])
    if duration <= 0.0:
        return np.full(u.shape, start[0])
    order = {"linear": 1, "cubic": 2, "quintic": 3}[kind]
    rows = []
    for point in (0.0, duration):
        for d in range(order):  # the d-th derivative of Σ a_k u^k at this point
            rows.append(
                [
                    (math.factorial(k) / math.factorial(k - d)) * point ** (k - d)
                    if k >= d
                    else 0.0
                    for k in range(2 * order)
                ]
            )
    coeffs = np.linalg.solve(np.array(rows), np.array([*start[:order], *end[:order]]))
    return np.asarray(np.polynomial.polynomial.polyval(u, coeffs), dtype=np.float64)


def read_trajectories(
    trajectories_xml: str | os.PathLike[str],
    *,
    bodies_xml: str | os.PathLike[str],
    trajectory: str | None = None,
) -> dict[str, CasprTrajectory]:
    """CASPR joint trajectories as sampled poses with times.

    As CASPR's ``JointTrajectory``: each section between two points is sampled at
    ``t_s : time_step : t_e``; the position follows a linear, cubic or quintic spline per
    coordinate (with the points' ``q_dot``, ``q_ddot``); the orientation turns about the fixed
    axis of ``R_sᵀ R_e`` by an angle following the same spline from 0 with zero end rates
    (CASPR's quaternion interpolation, which requires zero orientation rates at the points).

    Parameters
    ----------
    trajectories_xml : str or os.PathLike
        ``<Name>_trajectories.xml``.
    bodies_xml : str or os.PathLike
        The model's bodies file (its joint says how to read ``q``).
    trajectory : str, optional
        Read only the trajectory of this ``id`` (default: every one).

    Returns
    -------
    dict of str to CasprTrajectory
        By ``id``, in file order.

    Raises
    ------
    InvalidConfigError
        An unsupported trajectory kind (parabolic blend, file, average-velocity cubic), a point
        with the wrong number of coordinates, non-zero orientation rates at a point of a cubic
        or quintic spline, or an unknown ``trajectory`` id, naming the element.
    """
    body = _read_body(_Source(bodies_xml, "bodies_xml"))
    src = _Source(trajectories_xml, "trajectories_xml")
    joint = src.root.find("joint_trajectories")
    items = _elements(joint) if joint is not None else []
    if trajectory is not None:
        items = [t for t in items if t.get("id") == trajectory]
        if not items:
            ids = [t.get("id", "") for t in (_elements(joint) if joint is not None else [])]
            raise src.error("joint_trajectories", f"no trajectory {trajectory!r} (ids: {ids})")
    out: dict[str, CasprTrajectory] = {}
    for item in items:
        tr = _read_trajectory(src, item, body.kind)
        out[tr.id] = tr
    return out


def _read_trajectory(src: _Source, item: ET.Element, kind: str) -> CasprTrajectory:
    tid = item.get("id", "")
    where = f"<{item.tag} id={tid!r}>"
    if item.tag not in TRAJECTORY_KINDS:
        raise src.error(
            where,
            f"trajectory kind not supported (supported: {', '.join(TRAJECTORY_KINDS)})",
        )
    spline = TRAJECTORY_KINDS[item.tag]
    dt = src.numbers(item.get("time_step"), f"{where}.time_step", 1)[0]
    if not dt > 0:
        raise src.error(f"{where}.time_step", f"must be > 0, got {dt}")
    definition = item.get("time_definition")
    if definition not in ("relative", "absolute"):
        raise src.error(
            f"{where}.time_definition", f"expected 'relative' or 'absolute', got {definition!r}"
        )
    n_q = 6 if kind == "rigid" else 3
    points = _elements(src.child(item, "points", where))
    if len(points) < 2:
        raise src.error(f"{where}.points", f"at least 2 points needed, got {len(points)}")
    qs, rates, accs, times = [], [], [], []
    for k, point in enumerate(points):
        here = f"{where}.points[{k}]"
        qs.append(src.numbers(src.text(point, "q", here), f"{here}.q", n_q))
        zero = [0.0] * n_q
        rates.append(
            src.numbers(src.text(point, "q_dot", here), f"{here}.q_dot", n_q)
            if spline != "linear"
            else zero
        )
        accs.append(
            src.numbers(src.text(point, "q_ddot", here), f"{here}.q_ddot", n_q)
            if spline == "quintic"
            else zero
        )
        if kind == "rigid" and (any(rates[-1][3:]) or any(accs[-1][3:])):
            raise src.error(
                here,
                "non-zero orientation rates at a point cannot be interpolated (CASPR's "
                "spherical-joint splines require zero q_dot and q_ddot for the angles)",
            )
        if k == 0:
            times.append(0.0)
        else:
            t = src.numbers(point.get("time"), f"{here}.time", 1)[0]
            times.append(t if definition == "absolute" else times[-1] + t)
            if not times[-1] >= times[-2]:
                raise src.error(f"{here}.time", f"times must not decrease, got {times}")
    all_t: list[FloatArray] = []
    all_p: list[FloatArray] = []
    for k in range(len(points) - 1):
        t_sec = _section_times(times[k], times[k + 1], dt)
        u = t_sec - t_sec[0]
        pos = np.stack(
            [
                _spline(
                    spline,
                    (qs[k][i], rates[k][i], accs[k][i]),
                    (qs[k + 1][i], rates[k + 1][i], accs[k + 1][i]),
                    u,
                )
                for i in range(3)
            ],
            axis=1,
        )
        rot = np.zeros((u.size, 3))
        if kind == "rigid":
            r_s = euler_xyz_matrix(qs[k][3:])
            phi = rotation_vector(r_s.T @ euler_xyz_matrix(qs[k + 1][3:]))
            angle = float(np.linalg.norm(phi))
            if angle > 0.0:
                theta = _spline(spline, (0.0, 0.0, 0.0), (angle, 0.0, 0.0), u)
                axis = phi / angle
                rot = np.array([rotation_vector(r_s @ rotation_matrix(th * axis)) for th in theta])
            else:
                rot = np.tile(rotation_vector(r_s), (u.size, 1))
        section = np.concatenate([pos, rot], axis=1)
        if k > 0:
            t_sec, section = t_sec[1:], section[1:]
        all_t.append(t_sec)
        all_p.append(section)
    waypoints = np.array([_pose_of(q, kind) for q in qs])
    return CasprTrajectory(
        id=tid,
        kind=spline,
        time_step=dt,
        times=np.concatenate(all_t),
        poses=np.concatenate(all_p),
        waypoint_times=np.array(times),
        waypoints=waypoints,
    )
