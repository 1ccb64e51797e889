"""Axis-angle and rotation vectors (exp / log), against scipy and the thesis's (3.13)."""

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import so3_interp
from so3_interp.rotations.axis_angle import (axis_angle_from_matrix, DEFAULT_AXIS, exp, log,
                                             matrix_from_axis_angle)

coordinate = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
vectors = st.tuples(coordinate, coordinate, coordinate).map(np.array)
directions = vectors.filter(lambda v: np.linalg.norm(v) > 1e-3).map(
    lambda v: v / np.linalg.norm(v))
component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
rotations = st.tuples(component, component, component, component).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(Rotation.from_quat)
AXES = [np.array(a, dtype=float) / np.linalg.norm(a)
        for a in ([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 2, 2], [-3, 1, 0.5], [0.2, -0.1, -0.9])]
NEAR = [1e-12, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6]


def thesis_rot(axis, theta):
    """Build Rot(v, theta) of (3.13)-(3.14), typed in by hand."""
    vx, vy, vz = axis
    u, c, s = 1 - np.cos(theta), np.cos(theta), np.sin(theta)
    return np.array([[u * vx * vx + c, u * vx * vy - vz * s, u * vx * vz + vy * s],
                     [u * vx * vy + vz * s, u * vy * vy + c, u * vy * vz - vx * s],
                     [u * vx * vz - vy * s, u * vy * vz + vx * s, u * vz * vz + c]])


def assert_rotvec_close(got, expected, atol):
    """Compare rotation vectors; at theta = pi (within 1e-9) v and -v are the same rotation."""
    got, expected = np.asarray(got), np.asarray(expected)
    error = np.abs(got - expected).max()
    if np.pi - np.linalg.norm(expected) <= 1e-9:
        error = min(error, np.abs(got + expected).max())
    assert error <= atol, f'{got} vs {expected}: {error:.3g}'


# --- exp --------------------------------------------------------------------------------

@given(r=vectors)
def test_exp_matches_scipy(r):
    got = exp(r)
    assert got.shape == (3, 3)
    np.testing.assert_allclose(got, Rotation.from_rotvec(r).as_matrix(), atol=1e-14)


@given(axis=directions, theta=st.floats(1e-6, 12.0))
def test_exp_matches_the_thesis_rodrigues_formula(axis, theta):
    np.testing.assert_allclose(exp(theta * axis), thesis_rot(axis, theta), atol=1e-14)


def test_exp_of_zero_is_the_identity():
    np.testing.assert_array_equal(exp(np.zeros(3)), np.eye(3))
    np.testing.assert_array_equal(exp(np.zeros((2, 3))), np.broadcast_to(np.eye(3), (2, 3, 3)))


@pytest.mark.parametrize('theta', [1e-300, 1e-100, 1e-20, 1e-14] + NEAR)
@pytest.mark.parametrize('axis', AXES)
def test_exp_near_zero_matches_scipy(theta, axis):
    expected = Rotation.from_rotvec(theta * axis).as_matrix()
    got = exp(theta * axis)
    np.testing.assert_allclose(got, expected, atol=1e-16)
    # The skew part carries theta itself: relative accuracy, not just absolute.
    np.testing.assert_allclose(got[2, 1] - got[1, 2], 2 * np.sin(theta) * axis[0],
                               rtol=1e-12, atol=1e-300)


def test_exp_is_vectorized():
    r = np.linspace(-5.0, 5.0, 2 * 5 * 3).reshape(2, 5, 3)
    got = exp(r)
    assert got.shape == (2, 5, 3, 3)
    np.testing.assert_allclose(got.reshape(-1, 3, 3),
                               Rotation.from_rotvec(r.reshape(-1, 3)).as_matrix(), atol=1e-14)


@pytest.mark.parametrize('r, word', [([0.0, 0.0], 'shape'), (np.zeros((3, 2)), 'shape'),
                                     ([0.0, np.nan, 0.0], 'finite'),
                                     ([np.inf, 0.0, 0.0], 'finite'), ('xyz', 'numeric')])
def test_exp_rejects_bad_input(r, word):
    with pytest.raises(ValueError) as info:
        exp(r)
    assert 'rotation_vector' in str(info.value)
    assert word in str(info.value)


# --- log --------------------------------------------------------------------------------

@given(rotation=rotations)
def test_log_matches_scipy(rotation):
    matrix = rotation.as_matrix()
    got = log(matrix)
    assert got.shape == (3,)
    assert np.linalg.norm(got) <= np.pi + 1e-15
    assert_rotvec_close(got, Rotation.from_matrix(matrix).as_rotvec(), atol=1e-12)
    np.testing.assert_allclose(exp(got), matrix, atol=1e-14)


@given(axis=directions, theta=st.floats(0.0, np.pi - 1e-6))
def test_log_inverts_exp_below_pi(axis, theta):
    np.testing.assert_allclose(log(exp(theta * axis)), theta * axis, atol=1e-13)


@given(axis=directions, theta=st.floats(np.pi + 1e-6, 2 * np.pi - 1e-6))
def test_log_wraps_angles_above_pi(axis, theta):
    # Rot(v, theta) = Rot(-v, 2 pi - theta), the representative with angle in [0, pi].
    np.testing.assert_allclose(log(exp(theta * axis)), -(2 * np.pi - theta) * axis, atol=1e-12)


@pytest.mark.parametrize('theta', [1e-300, 1e-100, 1e-20, 1e-14] + NEAR)
@pytest.mark.parametrize('axis', AXES)
def test_log_near_zero(theta, axis):
    matrix = Rotation.from_rotvec(theta * axis).as_matrix()
    got = log(matrix)
    # Relative accuracy: the angle is recovered, not lost in 1 - cos.
    np.testing.assert_allclose(got, theta * axis, rtol=1e-10, atol=1e-300)
    np.testing.assert_allclose(got, Rotation.from_matrix(matrix).as_rotvec(), rtol=1e-10,
                               atol=1e-300)


@pytest.mark.parametrize('gap', [0.0] + NEAR + [1e-4])
@pytest.mark.parametrize('axis', AXES)
def test_log_near_pi(gap, axis):
    theta = np.pi - gap
    matrix = Rotation.from_rotvec(theta * axis).as_matrix()
    got = log(matrix)
    assert np.linalg.norm(got) == pytest.approx(theta, abs=1e-12)
    assert_rotvec_close(got, Rotation.from_matrix(matrix).as_rotvec(), atol=1e-12)
    assert_rotvec_close(got, theta * axis, atol=1e-12)
    np.testing.assert_allclose(exp(got), matrix, atol=1e-14)


@pytest.mark.parametrize('gap', NEAR)
@pytest.mark.parametrize('axis', AXES)
def test_log_just_beyond_pi(gap, axis):
    # theta = pi + gap about v is pi - gap about -v.
    matrix = Rotation.from_rotvec((np.pi + gap) * axis).as_matrix()
    assert_rotvec_close(log(matrix), -(np.pi - gap) * axis, atol=1e-12)


@pytest.mark.parametrize('matrix, expected', [
    (np.diag([1.0, -1.0, -1.0]), [np.pi, 0, 0]),
    (np.diag([-1.0, 1.0, -1.0]), [0, np.pi, 0]),
    (np.diag([-1.0, -1.0, 1.0]), [0, 0, np.pi]),
    ([[-1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]],
     [0, np.pi / np.sqrt(2), -np.pi / np.sqrt(2)]),
])
def test_log_at_exactly_pi_is_deterministic(matrix, expected):
    # The half-turn axis sign: the canonical quaternion's, first nonzero component positive.
    np.testing.assert_allclose(log(matrix), expected, atol=1e-15)


def test_log_is_vectorized_and_public():
    assert so3_interp.log is log and so3_interp.exp is exp
    rotations = Rotation.from_rotvec(np.linspace(-1.5, 1.5, 12).reshape(4, 3))
    got = log(rotations.as_matrix().reshape(2, 2, 3, 3))
    assert got.shape == (2, 2, 3)
    np.testing.assert_allclose(got.reshape(-1, 3), rotations.as_rotvec(), atol=1e-14)


@pytest.mark.parametrize('matrix, word', [(np.eye(2), 'shape'), (np.full((3, 3), np.nan),
                                                                 'finite')])
def test_log_rejects_bad_input(matrix, word):
    with pytest.raises(ValueError) as info:
        log(matrix)
    assert 'matrix' in str(info.value)
    assert word in str(info.value)


@pytest.mark.parametrize('matrix', [np.diag([1.0, 1.0, -1.0]), 2.0 * np.eye(3)])
def test_log_rejects_non_rotation_matrices(matrix):
    # The issue: non-rotation matrices are bad input and raise ValueError naming the argument.
    with pytest.raises(ValueError, match='matrix'):
        log(matrix)


# --- axis-angle pairs -------------------------------------------------------------------

def test_axis_angle_of_the_identity_is_the_default_axis():
    axis, angle = axis_angle_from_matrix(np.eye(3))
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(DEFAULT_AXIS, [1.0, 0.0, 0.0])
    assert angle == 0.0


@given(rotation=rotations)
def test_axis_angle_from_matrix_matches_scipy(rotation):
    matrix = rotation.as_matrix()
    axis, angle = axis_angle_from_matrix(matrix)
    assert 0.0 <= angle <= np.pi + 1e-15  # exactly [0, pi]: see the half-turn test below
    assert np.linalg.norm(axis) == pytest.approx(1.0, abs=1e-14)
    assert_rotvec_close(angle * axis, Rotation.from_matrix(matrix).as_rotvec(), atol=1e-12)
    np.testing.assert_allclose(thesis_rot(axis, angle), matrix, atol=1e-13)


@pytest.mark.parametrize('axis', [[0.0, 1.0, 0.5], [1.0, 1.0, 1.0]])
def test_half_turn_angle_does_not_exceed_pi(axis):
    # Documented range [0, pi]; a half turn must not come back as pi + 1 ulp.
    matrix = Rotation.from_quat(list(axis) + [0.0]).as_matrix()
    _, angle = axis_angle_from_matrix(matrix)
    assert angle <= np.pi
    assert np.linalg.norm(log(matrix)) <= np.pi


@given(axis=directions, theta=st.floats(-20.0, 20.0))
def test_matrix_from_axis_angle_matches_the_thesis(axis, theta):
    got = matrix_from_axis_angle(axis, theta)
    np.testing.assert_allclose(got, thesis_rot(axis, theta), atol=1e-13)
    # (v, theta) and (-v, 2 pi - theta) are one rotation.
    np.testing.assert_allclose(matrix_from_axis_angle(-axis, 2 * np.pi - theta), got,
                               atol=1e-13)


def test_matrix_from_axis_angle_is_vectorized():
    axes = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    angles = np.array([0.1, 0.2, 0.3])
    got = matrix_from_axis_angle(axes, angles)
    assert got.shape == (3, 3, 3)
    for k in range(3):
        np.testing.assert_allclose(got[k], thesis_rot(axes[k], angles[k]), atol=1e-15)


@pytest.mark.parametrize('axis, angle, word', [
    ([0.0, 0.0, 2.0], 1.0, 'axis'), ([0.0, 0.0, 0.0], 1.0, 'axis'), ([1.0, 0.0], 1.0, 'axis'),
    ([np.nan, 0.0, 1.0], 1.0, 'axis'), ([0.0, 0.0, 1.0], np.nan, 'angle'),
    ([0.0, 0.0, 1.0], np.inf, 'angle'),
])
def test_matrix_from_axis_angle_rejects_bad_input(axis, angle, word):
    with pytest.raises(ValueError) as info:
        matrix_from_axis_angle(axis, angle)
    assert str(info.value).startswith(word)
