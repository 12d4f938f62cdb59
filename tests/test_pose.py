"""Tests of cdpr_fast.pose: Rodrigues/log maps against SciPy, conversions, errors, increments."""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle

import numpy as np
import pytest
from cdpr_fast.errors import InvalidInputError
from cdpr_fast.pose import Pose, rotation_matrix, rotation_vector, skew
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

TOL = 1e-12

finite = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(finite, finite, finite).map(np.array)
unit = vec3.filter(lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: v / np.linalg.norm(v))


@st.composite
def rotation_vectors(draw: st.DrawFn) -> np.ndarray:
    """Rotation vectors of any length, with extra weight on tiny angles and angles near pi."""
    axis = draw(unit)
    kind = draw(st.sampled_from(["any", "tiny", "near_pi", "big"]))
    if kind == "tiny":
        angle = draw(st.one_of(st.floats(1e-15, 1e-3), st.floats(0.0, 1e-300)))
    elif kind == "near_pi":
        angle = math.pi - draw(st.floats(1e-9, 1e-3))
    elif kind == "big":
        angle = draw(st.floats(math.pi, 20.0))
    else:
        angle = draw(st.floats(0.0, math.pi - 1e-3))
    return np.asarray(axis * angle)


def scipy_matrix(phi: np.ndarray) -> np.ndarray:
    return np.asarray(Rotation.from_rotvec(phi).as_matrix())


# -- construction and validation -------------------------------------------------------------


def test_default_pose_is_identity() -> None:
    pose = Pose()
    assert np.array_equal(pose.position, np.zeros(3))
    assert np.array_equal(pose.rotation, np.zeros(3))
    assert np.array_equal(pose.matrix, np.eye(3))
    assert np.array_equal(pose.homogeneous, np.eye(4))


def test_fields_are_readonly_float_copies() -> None:
    position = [1, 2, 3]
    pose = Pose(position, np.array([0.1, 0.0, 0.0]))
    assert pose.position.dtype == np.float64
    with pytest.raises(ValueError, match="read-only"):
        pose.position[0] = 5.0
    with pytest.raises(ValueError, match="read-only"):
        pose.matrix[0, 0] = 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        pose.position = np.zeros(3)  # type: ignore[misc]


def test_equality_hash_pickle_copy() -> None:
    a = Pose([1.0, -0.0, 2.0], [0.1, 0.2, 0.3])
    b = Pose([1.0, 0.0, 2.0], [0.1, 0.2, 0.3])
    assert a == b
    assert hash(a) == hash(b)
    assert a != Pose([1.0, 0.0, 2.0], [0.1, 0.2, 0.30000001])
    assert a != "pose"
    _ = a.matrix  # populate the cache, which must not be pickled
    assert pickle.loads(pickle.dumps(a)) == a
    assert copy.deepcopy(a) == a
    assert len({a, b}) == 1


@pytest.mark.parametrize(
    ("kwargs", "field", "message"),
    [
        ({"position": [0.0, float("nan"), 1.0]}, "position", "finite"),
        ({"position": [0.0, 1.0]}, "position", r"shape \(3,\)"),
        ({"position": [[0.0, 1.0, 2.0]]}, "position", r"shape \(3,\)"),
        ({"rotation": [0.0, 0.0, float("inf")]}, "rotation", "finite"),
        ({"rotation": ["a", "b", "c"]}, "rotation", "real numbers"),
        ({"rotation": [True, False, True]}, "rotation", "real numbers"),
        ({"position": [True, 0, 1]}, "position", "boolean"),  # an int array to numpy
        ({"rotation": [0.0, 0.0, np.False_]}, "rotation", "boolean"),
        ({"position": [1j, 0.0, 0.0]}, "position", "real numbers"),
        ({"position": None}, "position", "real numbers"),
        ({"position": [[1.0], [2.0, 3.0]]}, "position", "real numbers"),
    ],
)
def test_bad_fields_raise_invalid_input(
    kwargs: dict[str, object], field: str, message: str
) -> None:
    with pytest.raises(InvalidInputError, match=message) as info:
        Pose(**kwargs)  # type: ignore[arg-type]
    assert str(info.value).startswith(f"{field}:")
    assert info.value.field == field
    assert isinstance(info.value, ValueError)


def test_nan_value_attribute() -> None:
    with pytest.raises(InvalidInputError) as info:
        Pose([0.0, 0.0, -math.inf])
    assert info.value.value == -math.inf


# -- exponential and log maps ----------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(rotation_vectors())
def test_rodrigues_matches_scipy(phi: np.ndarray) -> None:
    r = Pose(rotation=phi).matrix
    np.testing.assert_allclose(r, scipy_matrix(phi), rtol=0, atol=TOL)
    np.testing.assert_allclose(r.T @ r, np.eye(3), rtol=0, atol=TOL)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=TOL)


@settings(max_examples=300, deadline=None)
@given(rotation_vectors())
def test_log_map_inverts_rodrigues_and_matches_scipy(phi: np.ndarray) -> None:
    theta = float(np.linalg.norm(phi))
    recovered = rotation_vector(rotation_matrix(phi))
    from_scipy = rotation_vector(scipy_matrix(phi))
    if theta < math.pi - 1e-9:
        np.testing.assert_allclose(recovered, phi, rtol=0, atol=TOL)
        np.testing.assert_allclose(from_scipy, phi, rtol=0, atol=TOL)
        scipy_log = Rotation.from_matrix(rotation_matrix(phi)).as_rotvec()
        np.testing.assert_allclose(recovered, scipy_log, rtol=0, atol=TOL)
    # Any angle: the recovered vector is principal and describes the same rotation.
    assert np.linalg.norm(recovered) <= math.pi + 1e-12
    np.testing.assert_allclose(rotation_matrix(recovered), rotation_matrix(phi), atol=TOL)


@pytest.mark.parametrize(
    "angle", [5e-324, 1e-310, 1e-300, 1e-200, 1e-16, 1e-12, 1e-8, 9.99e-5, 1e-4, 1e-2]
)
def test_tiny_angles_are_relatively_accurate(angle: float) -> None:
    phi = angle * np.array([0.6, -0.8, 0.0])
    r = rotation_matrix(phi)
    # The antisymmetric part carries the angle to full relative precision, however small.
    np.testing.assert_allclose(
        (r - r.T) / 2, skew(phi) * (math.sin(angle) / angle), rtol=1e-15, atol=1e-300
    )
    # (Subnormal angles keep only absolute precision: a few units of 5e-324.)
    np.testing.assert_allclose(rotation_vector(r), phi, rtol=1e-14, atol=1e-321)


@pytest.mark.parametrize("eps", [0.0, 1e-12, 1e-9, 1e-6])
def test_near_pi(eps: float) -> None:
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    phi = (math.pi - eps) * axis
    r = rotation_matrix(phi)
    np.testing.assert_allclose(r, scipy_matrix(phi), atol=TOL)
    back = rotation_vector(r)
    if eps == 0.0:  # at exactly pi both signs of the axis are valid
        assert np.allclose(back, phi, atol=1e-12) or np.allclose(back, -phi, atol=1e-12)
    else:
        np.testing.assert_allclose(back, phi, atol=TOL)


def test_rotations_of_exactly_pi_about_axes() -> None:
    for i in range(3):
        phi = np.zeros(3)
        phi[i] = math.pi
        r = rotation_matrix(phi)
        np.testing.assert_allclose(rotation_matrix(rotation_vector(r)), r, atol=TOL)
        assert np.linalg.norm(rotation_vector(r)) == pytest.approx(math.pi, abs=1e-15)


def test_skew_is_the_cross_product() -> None:
    a, b = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.7, -1.1])
    np.testing.assert_allclose(skew(a) @ b, np.cross(a, b), atol=1e-15)
    # A stack of vectors gives a stack of matrices.
    stack = np.stack([a, b, a + b])
    assert skew(stack).shape == (3, 3, 3)
    np.testing.assert_allclose(skew(stack) @ b, np.cross(stack, b), atol=1e-15)
    with pytest.raises(InvalidInputError, match="shape"):
        skew([1.0, 2.0])


# -- conversions -----------------------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(rotation_vectors(), vec3)
def test_from_matrix_round_trip(phi: np.ndarray, p: np.ndarray) -> None:
    pose = Pose(p, phi)
    again = Pose.from_matrix(pose.matrix, pose.position)
    assert np.array_equal(again.position, pose.position)
    np.testing.assert_allclose(again.matrix, pose.matrix, atol=TOL)
    if np.linalg.norm(phi) < math.pi - 1e-9:
        np.testing.assert_allclose(again.rotation, pose.rotation, atol=TOL)


def test_from_matrix_default_position_and_homogeneous() -> None:
    r = scipy_matrix(np.array([0.3, -0.2, 1.0]))
    pose = Pose.from_matrix(r)
    assert np.array_equal(pose.position, np.zeros(3))
    t = Pose.from_matrix(r, [1.0, 2.0, 3.0]).homogeneous
    np.testing.assert_allclose(t[:3, :3], r, atol=TOL)
    assert np.array_equal(t[:3, 3], [1.0, 2.0, 3.0])
    assert np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0])


@pytest.mark.parametrize(
    ("matrix", "message"),
    [
        (np.diag([1.0, 1.0, -1.0]), "det"),
        (np.eye(3) * (1 + 1e-6), "orthonormal"),
        (np.eye(3) + 1e-7 * np.ones((3, 3)), "orthonormal"),
        (np.eye(2), r"shape \(3, 3\)"),
        (np.full((3, 3), np.nan), "finite"),
        ([["1", "0", "0"]] * 3, "real numbers"),
    ],
)
def test_from_matrix_rejects_non_rotations(matrix: object, message: str) -> None:
    with pytest.raises(InvalidInputError, match=message) as info:
        Pose.from_matrix(matrix)  # type: ignore[arg-type]
    assert info.value.field == "matrix"


def test_from_matrix_accepts_rounding_noise() -> None:
    r = scipy_matrix(np.array([0.1, 0.2, 0.3])) + 1e-12
    pose = Pose.from_matrix(r)
    np.testing.assert_allclose(pose.rotation, [0.1, 0.2, 0.3], atol=1e-11)


def test_from_matrix_bad_position() -> None:
    with pytest.raises(InvalidInputError, match="position"):
        Pose.from_matrix(np.eye(3), [0.0, np.nan, 0.0])


@settings(max_examples=100, deadline=None)
@given(rotation_vectors(), vec3)
def test_scipy_rotation_round_trip(phi: np.ndarray, p: np.ndarray) -> None:
    pose = Pose.from_rotation(Rotation.from_rotvec(phi), p)
    np.testing.assert_allclose(pose.matrix, scipy_matrix(phi), atol=TOL)
    np.testing.assert_allclose(pose.to_rotation().as_matrix(), pose.matrix, atol=TOL)
    assert np.array_equal(pose.position, p)


def test_from_rotation_rejects_stacks_and_other_types() -> None:
    with pytest.raises(InvalidInputError, match="single rotation") as info:
        Pose.from_rotation(Rotation.from_rotvec(np.zeros((2, 3))))
    assert info.value.field == "rotation"
    with pytest.raises(InvalidInputError, match="scipy Rotation"):
        Pose.from_rotation(np.eye(3))  # type: ignore[arg-type]
    assert Pose.from_rotation(Rotation.identity()) == Pose()


def test_array_round_trip_and_validation() -> None:
    pose = Pose([1.0, 2.0, 3.0], [0.1, -0.2, 0.3])
    x = pose.as_array()
    assert x.shape == (6,)
    assert Pose.from_array(x) == pose
    x[0] = 99.0  # as_array returns a new, writable array
    assert pose.position[0] == 1.0
    with pytest.raises(InvalidInputError, match=r"pose: expected shape \(6,\)"):
        Pose.from_array([1.0, 2.0, 3.0])
    with pytest.raises(InvalidInputError, match="finite"):
        Pose.from_array([1.0, 2.0, 3.0, 0.0, np.nan, 0.0])


def test_transform_points() -> None:
    pose = Pose([1.0, 2.0, 3.0], [0.0, 0.0, math.pi / 2])
    np.testing.assert_allclose(pose.transform([1.0, 0.0, 0.0]), [1.0, 3.0, 3.0], atol=1e-15)
    pts = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(pose.transform(pts), [[1.0, 3.0, 3.0], [1.0, 2.0, 4.0]], atol=1e-15)
    with pytest.raises(InvalidInputError, match="points"):
        pose.transform([1.0, 2.0])
    with pytest.raises(InvalidInputError, match="points"):
        pose.transform([[np.nan, 0.0, 0.0]])


# -- errors and increments -------------------------------------------------------------------


@settings(max_examples=200, deadline=None)
@given(rotation_vectors(), vec3, vec3, rotation_vectors())
def test_error_of_composed_increment(
    phi: np.ndarray, p: np.ndarray, dp: np.ndarray, dtheta: np.ndarray
) -> None:
    nominal = Pose(p, phi)
    moved = nominal.compose_increment(dp, dtheta)
    # World-axes increment: R_new = exp([dθ]×) R.
    np.testing.assert_allclose(moved.matrix, rotation_matrix(dtheta) @ nominal.matrix, atol=TOL)
    assert np.linalg.norm(moved.rotation) <= math.pi + 1e-12
    e_p, e_theta = moved.error(nominal)
    np.testing.assert_allclose(e_p, dp, atol=1e-14 * (1 + np.abs(p).max()))
    if np.linalg.norm(dtheta) < math.pi - 1e-6:
        np.testing.assert_allclose(e_theta, dtheta, atol=1e-11)
    # Composing the error back onto the nominal pose reproduces the pose.
    back = nominal.compose_increment(e_p, e_theta)
    np.testing.assert_allclose(back.matrix, moved.matrix, atol=1e-11)
    np.testing.assert_allclose(back.position, moved.position, atol=1e-13)


def test_error_definition_and_zero_error() -> None:
    nominal = Pose([0.0, 0.0, 1.0], [0.2, -0.1, 0.4])
    pose = Pose([0.1, 0.0, 1.0], [0.25, -0.1, 0.4])
    dp, dtheta = pose.error(nominal)
    np.testing.assert_allclose(dp, [0.1, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(
        dtheta, Rotation.from_matrix(pose.matrix @ nominal.matrix.T).as_rotvec(), atol=TOL
    )
    zero_p, zero_theta = nominal.error(nominal)
    assert np.array_equal(zero_p, np.zeros(3))
    np.testing.assert_allclose(zero_theta, np.zeros(3), atol=1e-16)
    with pytest.raises(InvalidInputError, match="nominal"):
        pose.error(np.zeros(6))  # type: ignore[arg-type]


def test_small_increment_moves_points_to_first_order() -> None:
    """δB = δp + δθ × (R b) (docs/conventions.md) for an increment of size h → 0."""
    pose = Pose([0.3, -0.2, 1.5], [0.4, 0.1, -0.7])
    b = np.array([0.15, -0.15, 0.15])
    dp, dtheta = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.2, -0.4])
    h = 1e-6
    plus = pose.compose_increment(h * dp, h * dtheta).transform(b)
    minus = pose.compose_increment(-h * dp, -h * dtheta).transform(b)
    derivative = (plus - minus) / (2 * h)
    np.testing.assert_allclose(derivative, dp + np.cross(dtheta, pose.matrix @ b), atol=1e-8)


def test_compose_increment_validates() -> None:
    with pytest.raises(InvalidInputError, match="dtheta") as info:
        Pose().compose_increment(np.zeros(3), [0.0, np.inf, 0.0])
    assert info.value.field == "dtheta"
    with pytest.raises(InvalidInputError, match="dp"):
        Pose().compose_increment([0.0, 0.0], np.zeros(3))
