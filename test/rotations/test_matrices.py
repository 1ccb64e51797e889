"""SO(3) basics: elementary rotations, the rotation check, projection, the angle metric."""

from hypothesis import assume, given
from hypothesis import strategies as st
import numpy as np
from oracles import thesis_elementary
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.rotations.matrices import (check_rotation, elementary, entries_relative_angle,
                                           project_to_so3, relative_angle)

finite = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
angles = st.floats(-20.0, 20.0, allow_nan=False, allow_infinity=False)


def quaternion_rotation(q):
    """Build a scipy rotation from a 4-tuple, the zero-ish ones replaced by the identity."""
    q = np.asarray(q, dtype=float)
    if np.linalg.norm(q) < 1e-3:
        q = np.array([0.0, 0.0, 0.0, 1.0])
    return Rotation.from_quat(q)


rotations = st.tuples(finite, finite, finite, finite).map(quaternion_rotation)


# --- elementary -------------------------------------------------------------------------

@pytest.mark.parametrize('axis', ['X', 'Y', 'Z'])
@given(angle=angles)
def test_elementary_matches_thesis_and_scipy(axis, angle):
    got = elementary(axis, angle)
    assert got.shape == (3, 3)
    np.testing.assert_allclose(got, thesis_elementary(axis, angle), atol=1e-15)
    np.testing.assert_allclose(got, Rotation.from_euler(axis, angle).as_matrix(), atol=1e-15)


def test_elementary_quarter_turns_are_exact():
    np.testing.assert_allclose(elementary('Z', np.pi / 2), [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
                               atol=1e-16)
    np.testing.assert_allclose(elementary('X', np.pi), np.diag([1.0, -1.0, -1.0]), atol=1e-15)
    np.testing.assert_array_equal(elementary('Y', 0.0), np.eye(3))


def test_elementary_broadcasts_over_angle_shape():
    grid = np.linspace(-4.0, 4.0, 12).reshape(3, 4)
    got = elementary('Y', grid)
    assert got.shape == (3, 4, 3, 3)
    for index in np.ndindex(3, 4):
        np.testing.assert_allclose(got[index], thesis_elementary('Y', grid[index]), atol=1e-15)


@pytest.mark.parametrize('axis', ['x', 'W', '', 'XY', None, 0])
def test_elementary_rejects_unknown_axes(axis):
    with pytest.raises(ValueError, match='axis'):
        elementary(axis, 0.5)


@pytest.mark.parametrize('angle', [np.nan, np.inf, -np.inf, 'abc'])
def test_elementary_rejects_bad_angles(angle):
    with pytest.raises(ValueError, match='angle'):
        elementary('X', angle)


# --- check_rotation ---------------------------------------------------------------------

@given(rotation=rotations)
def test_check_rotation_accepts_rotations_and_returns_float64(rotation):
    matrix = rotation.as_matrix()
    got = check_rotation(matrix.tolist())
    assert isinstance(got, np.ndarray)
    assert got.dtype == np.float64
    np.testing.assert_array_equal(got, matrix)


def test_check_rotation_accepts_batches_and_small_noise():
    batch = Rotation.from_rotvec([[0.1, 0.2, 0.3], [3.0, 0.0, 0.0]]).as_matrix()
    assert check_rotation(batch).shape == (2, 3, 3)
    assert check_rotation(np.eye(3) + 1e-9).shape == (3, 3)


@pytest.mark.parametrize('bad, condition', [
    (np.eye(3) * 2.0, 'orthonormal'),
    (np.eye(3) + 1e-4, 'orthonormal'),
    (np.ones((3, 3)), 'orthonormal'),
    (np.zeros((3, 3)), 'orthonormal'),
    (np.diag([1.0, 1.0, -1.0]), 'det'),
    (-np.eye(3), 'det'),
    (np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), 'det'),
    (np.full((3, 3), np.nan), 'finite'),
    (np.diag([1.0, np.inf, 1.0]), 'finite'),
    (np.eye(2), 'shape'),
    (np.eye(4), 'shape'),
    (np.ones(3), 'shape'),
    (np.ones((3, 4)), 'shape'),
    ('not a matrix', 'numeric'),
])
def test_check_rotation_says_which_condition_failed(bad, condition):
    with pytest.raises(ValueError) as info:
        check_rotation(bad, name='start')
    message = str(info.value)
    assert message.startswith('start ')
    assert condition in message


def test_check_rotation_rejects_a_batch_with_one_bad_member():
    batch = np.stack([np.eye(3), np.diag([1.0, -1.0, 1.0]), np.eye(3)])
    with pytest.raises(ValueError, match='det'):
        check_rotation(batch, name='goal')


def test_check_rotation_names_the_value():
    with pytest.raises(ValueError) as info:
        check_rotation(np.diag([1.0, 1.0, -1.0]), name='goal')
    assert '-1' in str(info.value)


# --- project_to_so3 ---------------------------------------------------------------------

def nearest_rotation_oracle(matrix):
    """Solve min ||M - R||_F with scipy's Kabsch (align_vectors): columns of M onto e_i."""
    rotation, _ = Rotation.align_vectors(np.asarray(matrix).T, np.eye(3))
    return rotation.as_matrix()


@given(rotation=rotations)
def test_project_to_so3_keeps_rotations(rotation):
    matrix = rotation.as_matrix()
    np.testing.assert_allclose(project_to_so3(matrix), matrix, atol=1e-14)


@given(entries=st.lists(finite, min_size=9, max_size=9))
def test_project_to_so3_is_the_frobenius_nearest_rotation(entries):
    matrix = np.array(entries).reshape(3, 3)
    singular_values = np.linalg.svd(matrix, compute_uv=False)
    # Away from ties between the two smallest singular values (with det < 0) and from
    # rank deficiency the nearest rotation is unique.
    assume(singular_values[1] >= 1e-3 * max(singular_values[0], 1.0))
    assume(np.linalg.det(matrix) > 0 or singular_values[1] - singular_values[2] >= 1e-3)
    got = project_to_so3(matrix)
    np.testing.assert_allclose(got @ got.T, np.eye(3), atol=1e-13)
    assert np.linalg.det(got) == pytest.approx(1.0, abs=1e-13)
    np.testing.assert_allclose(got, nearest_rotation_oracle(matrix), atol=1e-8)


def test_project_to_so3_of_noisy_rotations_and_reflections():
    rotation = Rotation.from_rotvec([0.4, -1.0, 2.0]).as_matrix()
    noise = 1e-3 * np.arange(9.0).reshape(3, 3)
    np.testing.assert_allclose(project_to_so3(rotation + noise),
                               nearest_rotation_oracle(rotation + noise), atol=1e-12)
    # A reflection diag(1, 1, -1) scaled unevenly: the nearest rotation flips the smallest axis.
    reflection = np.diag([3.0, 2.0, -1.0])
    np.testing.assert_allclose(project_to_so3(reflection), np.eye(3), atol=1e-15)
    batch = project_to_so3(np.stack([rotation + noise, reflection]))
    assert batch.shape == (2, 3, 3)


@pytest.mark.parametrize('bad', [np.zeros((3, 3)), np.diag([1.0, 0.0, 0.0]),
                                 np.outer([1.0, 2.0, 3.0], [0.5, -1.0, 2.0])])
def test_project_to_so3_rejects_rank_below_two(bad):
    with pytest.raises(ValueError, match='rank'):
        project_to_so3(bad)


@pytest.mark.parametrize('bad, word', [(np.full((3, 3), np.nan), 'finite'),
                                       (np.eye(2), 'shape')])
def test_project_to_so3_rejects_bad_input(bad, word):
    with pytest.raises(ValueError, match=word):
        project_to_so3(bad)


# --- relative_angle ---------------------------------------------------------------------

def entries(matrices):
    """Entry-first (9, ...) copies of matrices (..., 3, 3)."""
    return np.moveaxis(np.asarray(matrices).reshape(np.shape(matrices)[:-2] + (9,)), -1, 0)


#: The angle metric of matrices, and of the same matrices given entry-first.
ANGLES = [relative_angle, lambda r1, r2: entries_relative_angle(entries(r1), entries(r2))]


@pytest.mark.parametrize('angle', ANGLES, ids=['matrices', 'entries'])
@given(first=rotations, second=rotations)
def test_relative_angle_matches_scipy(angle, first, second):
    got = angle(first.as_matrix(), second.as_matrix())
    expected = (first.inv() * second).magnitude()
    assert 0.0 <= got <= np.pi
    assert got == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize('angle', ANGLES, ids=['matrices', 'entries'])
@pytest.mark.parametrize('theta', [0.0, 1e-14, 1e-12, 1e-9, 1e-6, 0.5, np.pi - 1e-6,
                                   np.pi - 1e-9, np.pi - 1e-12, np.pi])
def test_relative_angle_is_accurate_near_zero_and_pi(angle, theta):
    start = Rotation.from_rotvec([0.3, -0.2, 1.0])
    axis = np.array([1.0, 2.0, -2.0]) / 3.0
    goal = start * Rotation.from_rotvec(theta * axis)
    got = angle(start.as_matrix(), goal.as_matrix())
    assert got == pytest.approx(theta, rel=1e-6, abs=1e-14)


def test_entries_relative_angle_broadcasts_like_relative_angle():
    rng = np.random.default_rng(7)
    first = Rotation.random(5, random_state=rng).as_matrix()[:, None]  # (5, 1, 3, 3)
    second = Rotation.random(4, random_state=rng).as_matrix()  # (4, 3, 3)
    got = entries_relative_angle(entries(first), entries(second))
    assert got.shape == (5, 4)
    np.testing.assert_allclose(got, relative_angle(first, second), atol=1e-15)


def test_relative_angle_broadcasts():
    start = Rotation.from_rotvec([[0.1, 0.0, 0.0], [0.0, 0.2, 0.0]]).as_matrix()
    got = relative_angle(start, np.eye(3))
    np.testing.assert_allclose(got, [0.1, 0.2], atol=1e-15)
