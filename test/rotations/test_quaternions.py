"""Unit quaternions in ROS order (x, y, z, w), checked against scipy (scalar-last too)."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import so3_interp
from so3_interp.rotations.quaternions import (canonical_quaternion, matrix_from_quaternion,
                                              normalize_quaternion, quaternion_from_matrix,
                                              same_hemisphere)

component = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)
quaternions = st.tuples(component, component, component, component).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 1e-3)
unit = st.tuples(component, component, component, component).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(lambda q: q / np.linalg.norm(q))


def same_up_to_sign(got, expected, atol):
    got, expected = np.asarray(got), np.asarray(expected)
    return min(np.abs(got - expected).max(), np.abs(got + expected).max()) <= atol


def thesis_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# --- matrix_from_quaternion -------------------------------------------------------------

@given(q=quaternions)
def test_matrix_from_quaternion_matches_scipy(q):
    got = matrix_from_quaternion(q)
    assert got.shape == (3, 3)
    np.testing.assert_allclose(got, Rotation.from_quat(q).as_matrix(), atol=1e-14)


def test_matrix_from_quaternion_by_hand():
    theta = 0.7
    np.testing.assert_allclose(matrix_from_quaternion([0, 0, np.sin(theta / 2),
                                                       np.cos(theta / 2)]),
                               thesis_z(theta), atol=1e-15)
    np.testing.assert_array_equal(matrix_from_quaternion([0, 0, 0, 1]), np.eye(3))
    np.testing.assert_allclose(matrix_from_quaternion([1, 0, 0, 0]), np.diag([1, -1, -1]),
                               atol=1e-16)
    # A non-unit quaternion is normalized first: 5 * (0, 0, 0, 1) is the identity.
    np.testing.assert_allclose(matrix_from_quaternion([0, 0, 0, 5.0]), np.eye(3), atol=1e-16)
    # q and -q are the same rotation.
    q = np.array([0.1, -0.5, 0.3, 0.8])
    np.testing.assert_allclose(matrix_from_quaternion(-q), matrix_from_quaternion(q),
                               atol=1e-15)


def test_matrix_from_quaternion_is_vectorized():
    q = np.array([[[0, 0, 0, 1.0], [1, 0, 0, 0]], [[0.5, 0.5, 0.5, 0.5], [0, 1, 0, 1.0]]])
    got = matrix_from_quaternion(q)
    assert got.shape == (2, 2, 3, 3)
    np.testing.assert_allclose(got.reshape(-1, 3, 3),
                               Rotation.from_quat(q.reshape(-1, 4)).as_matrix(), atol=1e-15)


@pytest.mark.parametrize('q, word', [
    ([0, 0, 0, 0], 'zero'), ([1e-300, 0, 0, 0], 'zero'), ([0, 0, 1], 'shape'),
    ([[0, 0, 1]], 'shape'), ([0, 0, np.nan, 1], 'finite'), ([np.inf, 0, 0, 1], 'finite'),
    ('wxyz', 'numeric'),
])
def test_matrix_from_quaternion_rejects_bad_input(q, word):
    with pytest.raises(ValueError) as info:
        matrix_from_quaternion(q)
    assert word in str(info.value)
    assert str(info.value).startswith('q ')


# --- quaternion_from_matrix -------------------------------------------------------------

@given(q=unit)
def test_quaternion_from_matrix_matches_scipy(q):
    matrix = Rotation.from_quat(q).as_matrix()
    got = quaternion_from_matrix(matrix)
    assert got.shape == (4,)
    assert got[3] >= 0.0
    assert np.linalg.norm(got) == pytest.approx(1.0, abs=1e-15)
    assert same_up_to_sign(got, Rotation.from_matrix(matrix).as_quat(), atol=1e-14)
    assert same_up_to_sign(got, q, atol=1e-13)
    np.testing.assert_allclose(matrix_from_quaternion(got), matrix, atol=1e-14)


def test_public_quaternion_api():
    assert so3_interp.quaternion_from_matrix is quaternion_from_matrix
    assert so3_interp.matrix_from_quaternion is matrix_from_quaternion
    # ROS order: the scalar is last.
    np.testing.assert_array_equal(quaternion_from_matrix(np.eye(3)), [0, 0, 0, 1])


@pytest.mark.parametrize('matrix, expected', [
    (np.diag([1.0, -1.0, -1.0]), [1, 0, 0, 0]),
    (np.diag([-1.0, 1.0, -1.0]), [0, 1, 0, 0]),
    (np.diag([-1.0, -1.0, 1.0]), [0, 0, 1, 0]),
    # pi about (0, 1, -1)/sqrt 2: -I + 2 v v^T; the first nonzero component made positive.
    ([[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]], [0, 2 ** -0.5, -2 ** -0.5, 0]),
    # pi about (-1, 1, 0)/sqrt 2.
    ([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]], [2 ** -0.5, -2 ** -0.5, 0, 0]),
    # pi/2 about z, by hand: (0, 0, sin(pi/4), cos(pi/4)).
    ([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [0, 0, 2 ** -0.5, 2 ** -0.5]),
])
def test_quaternion_from_matrix_by_hand_including_half_turns(matrix, expected):
    np.testing.assert_allclose(quaternion_from_matrix(matrix), expected, atol=1e-15)


@pytest.mark.parametrize('gap', [0.0, 1e-12, 1e-9, 1e-6, 1e-3])
@pytest.mark.parametrize('axis', [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 2, 2], [-3, 1, 0.5]])
def test_quaternion_from_matrix_near_half_turn(gap, axis):
    axis = np.array(axis, dtype=float) / np.linalg.norm(axis)
    rotation = Rotation.from_rotvec((np.pi - gap) * axis)
    got = quaternion_from_matrix(rotation.as_matrix())
    assert got[3] >= 0.0
    assert same_up_to_sign(got, rotation.as_quat(), atol=1e-15)
    # w = cos((pi - gap) / 2) = sin(gap / 2), to full absolute accuracy.
    assert got[3] == pytest.approx(np.sin(gap / 2), abs=1e-15)


@pytest.mark.parametrize('theta', [0.0, 1e-14, 1e-12, 1e-9, 1e-6])
def test_quaternion_from_matrix_near_identity(theta):
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    got = quaternion_from_matrix(Rotation.from_rotvec(theta * axis).as_matrix())
    np.testing.assert_allclose(got[:3], np.sin(theta / 2) * axis, atol=1e-16)
    assert got[3] == pytest.approx(np.cos(theta / 2), abs=1e-16)


def test_quaternion_from_matrix_is_vectorized():
    # Flat for scipy: before 1.16 a Rotation holds one axis of rotations at most.
    rotations = Rotation.from_rotvec(np.linspace(-3.0, 3.0, 24).reshape(-1, 3))
    got = quaternion_from_matrix(rotations.as_matrix().reshape(2, 4, 3, 3))
    assert got.shape == (2, 4, 4)
    assert np.all(got[..., 3] >= 0)
    expected = rotations.as_quat().reshape(2, 4, 4)
    for index in np.ndindex(2, 4):
        assert same_up_to_sign(got[index], expected[index], atol=1e-14)


@pytest.mark.parametrize('matrix, word', [(np.eye(2), 'shape'), (np.ones(3), 'shape'),
                                          (np.full((3, 3), np.nan), 'finite')])
def test_quaternion_from_matrix_rejects_bad_input(matrix, word):
    with pytest.raises(ValueError) as info:
        quaternion_from_matrix(matrix)
    assert 'matrix' in str(info.value)
    assert word in str(info.value)


@pytest.mark.parametrize('matrix', [np.diag([1.0, 1.0, -1.0]), 2.0 * np.eye(3),
                                    np.ones((3, 3))])
def test_quaternion_from_matrix_rejects_non_rotation_matrices(matrix):
    # The issue: non-rotation matrices are bad input and raise ValueError naming the argument.
    with pytest.raises(ValueError, match='matrix'):
        quaternion_from_matrix(matrix)


# --- canonical sign, normalization, hemispheres -----------------------------------------

@given(q=unit)
def test_canonical_quaternion_has_non_negative_w(q):
    got = canonical_quaternion(q)
    assert got[3] >= 0.0
    assert same_up_to_sign(got, q, atol=0.0)


def test_canonical_quaternion_at_w_zero_makes_the_first_nonzero_positive():
    q = np.array([[0.0, -0.6, 0.8, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0],
                  [0.6, -0.8, 0.0, 0.0]])
    np.testing.assert_array_equal(canonical_quaternion(q),
                                  [[0.0, 0.6, -0.8, 0.0], [1.0, 0.0, 0.0, 0.0],
                                   [0.0, 0.0, 1.0, 0.0], [0.6, -0.8, 0.0, 0.0]])


@given(q=quaternions)
def test_normalize_quaternion(q):
    got = normalize_quaternion(q)
    assert np.linalg.norm(got) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(got * np.linalg.norm(q), q, atol=1e-14)


def test_normalize_quaternion_names_the_argument():
    with pytest.raises(ValueError, match='goal quaternion has zero length'):
        normalize_quaternion([0, 0, 0, 0], 'goal quaternion')


@given(stream=st.lists(unit, min_size=1, max_size=12))
def test_same_hemisphere_makes_neighbours_agree(stream):
    stream = np.array(stream)
    got = same_hemisphere(stream)
    assert got.shape == stream.shape
    np.testing.assert_array_equal(got[0], stream[0])
    for before, after, original in zip(got[:-1], got[1:], stream[1:]):
        assert np.dot(before, after) >= 0.0
        assert same_up_to_sign(after, original, atol=0.0)


def test_same_hemisphere_flips_an_alternating_stream():
    q = np.array([[0, 0, 0, 1.0], [0, 0, 0.1, -0.99], [0, 0, -0.2, 0.98]])
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    got = same_hemisphere(q)
    np.testing.assert_array_equal(got, q * np.array([[1.0], [-1.0], [1.0]]))
    # The input is not modified in place.
    assert q[1, 3] < 0


def test_same_hemisphere_leaves_orthogonal_neighbours():
    # A zero dot product needs no flip; only a negative one does.
    q = np.array([[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0], [0.0, -0.6, 0.8, 0.0]])
    np.testing.assert_array_equal(same_hemisphere(q), q)
