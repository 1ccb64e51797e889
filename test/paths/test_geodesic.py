"""The geodesic R_a Rot(v, t theta) (thesis 3.38-3.39), against scipy's Slerp."""

from hypothesis import assume, given
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp
import so3_interp
from so3_interp.paths.geodesic import (ANTIPODAL_TOL, geodesic, geodesic_entries,
                                       geodesic_path, is_antipodal, relative_rotation_vector,
                                       sample_times)
from so3_interp.rotations.matrices import from_entries

component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
rotations = st.tuples(component, component, component, component).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(Rotation.from_quat)
times = st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10).map(np.array)


def slerp_oracle(start, goal, t):
    return Slerp([0.0, 1.0], Rotation.concatenate([start, goal]))(t).as_matrix()


def test_geodesic_is_public():
    assert so3_interp.geodesic is geodesic
    assert so3_interp.sample_times is sample_times


@pytest.mark.parametrize('samples, expected', [
    (2, [0.0, 1.0]), (3, [0.0, 0.5, 1.0]), (5, [0.0, 0.25, 0.5, 0.75, 1.0]),
])
def test_sample_times_by_hand(samples, expected):
    np.testing.assert_allclose(sample_times(samples), expected, atol=0.0)


def test_sample_times_are_i_over_n_minus_one():
    t = sample_times(100)
    assert t.shape == (100,)
    np.testing.assert_allclose(t, np.arange(100) / 99.0, atol=1e-16)
    assert t[0] == 0.0 and t[-1] == 1.0
    assert t[1] == pytest.approx(1.0 / 99.0, abs=1e-17)


@given(start=rotations, goal=rotations, t=times)
def test_geodesic_matches_scipy_slerp(start, goal, t):
    # Away from antipodal boundaries, where the shortest path is not unique.
    assume((start.inv() * goal).magnitude() < np.pi - 1e-6)
    got = geodesic(start.as_matrix(), goal.as_matrix(), t)
    assert got.shape == (t.size, 3, 3)
    np.testing.assert_allclose(got, slerp_oracle(start, goal, t), atol=1e-12)


@given(start=rotations, goal=rotations)
def test_geodesic_endpoints_and_constant_speed(start, goal):
    ra, rb = start.as_matrix(), goal.as_matrix()
    t = sample_times(7)
    path = geodesic(ra, rb, t)
    np.testing.assert_allclose(path[0], ra, atol=1e-14)
    np.testing.assert_allclose(path[-1], rb, atol=1e-12)
    theta = (start.inv() * goal).magnitude()
    # Each sample lies t theta from the start and (1 - t) theta from the goal.
    along = (start.inv() * Rotation.from_matrix(path)).magnitude()
    to_go = (goal.inv() * Rotation.from_matrix(path)).magnitude()
    np.testing.assert_allclose(along, t * theta, atol=1e-12)
    np.testing.assert_allclose(to_go, (1 - t) * theta, atol=1e-12)


@given(start=rotations)
def test_identical_boundaries_give_a_constant_path(start):
    ra = start.as_matrix()
    path = geodesic(ra, ra, sample_times(11))
    np.testing.assert_allclose(path, np.broadcast_to(ra, (11, 3, 3)), atol=1e-15)


def test_geodesic_from_the_identity_is_rot_v_t_theta():
    # Thesis (2.11): R(t) = rot(v, t theta) from I_3.
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    goal = Rotation.from_rotvec(2.0 * axis).as_matrix()
    t = np.array([0.0, 0.25, 0.5, 1.0])
    expected = Rotation.from_rotvec(2.0 * t[:, None] * axis).as_matrix()
    np.testing.assert_allclose(geodesic(np.eye(3), goal, t), expected, atol=1e-14)


def test_thesis_example_geodesic_endpoints():
    ra = Rotation.from_euler('ZYZ', [30, 50, 70], degrees=True).as_matrix()
    rb = Rotation.from_euler('ZYZ', [70, 150, 80], degrees=True).as_matrix()
    path = geodesic(ra, rb, sample_times(100))
    assert path.shape == (100, 3, 3)
    printed_a = [[-0.2795, -0.6941, 0.6634], [0.9237, -0.0058, 0.3830],
                 [-0.2620, 0.7198, 0.6428]]
    printed_b = [[-0.9769, 0.1285, 0.1710], [0.1955, 0.8608, 0.4698],
                 [-0.0868, 0.4924, -0.8660]]
    np.testing.assert_allclose(path[0], printed_a, atol=5e-5)
    np.testing.assert_allclose(path[-1], printed_b, atol=5e-5)
    np.testing.assert_allclose(path[0], ra, atol=1e-14)
    np.testing.assert_allclose(path[-1], rb, atol=1e-12)


def test_geodesic_is_vectorized_over_boundary_pairs():
    starts = Rotation.from_rotvec([[0.1, 0.2, 0.3], [1.0, -1.0, 0.0], [0.0, 0.0, 3.0]])
    goals = Rotation.from_rotvec([[-0.4, 0.2, 1.0], [0.0, 2.0, 0.0], [0.5, 0.5, 0.5]])
    t = sample_times(6)
    got = geodesic(starts.as_matrix(), goals.as_matrix(), t)
    assert got.shape == (3, 6, 3, 3)
    for k in range(3):
        np.testing.assert_allclose(got[k], slerp_oracle(starts[k], goals[k], t), atol=1e-12)


# --- antipodal boundaries ---------------------------------------------------------------

@pytest.mark.parametrize('axis', [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 2, 2], [0, 1, -1],
                                  [-1, 1, 0], [0.3, -0.4, 0.5]])
def test_antipodal_boundaries_are_flagged_and_resolved(axis):
    axis = np.array(axis, dtype=float) / np.linalg.norm(axis)
    start = Rotation.from_rotvec([0.3, -1.1, 0.4])
    ra = start.as_matrix()
    rb = (start * Rotation.from_rotvec(np.pi * axis)).as_matrix()
    rotation_vector = relative_rotation_vector(ra, rb)
    assert np.linalg.norm(rotation_vector) == pytest.approx(np.pi, abs=1e-12)
    assert bool(is_antipodal(rotation_vector))
    t = sample_times(9)
    path = geodesic(ra, rb, t)
    # Deterministic: the same call twice gives the same path, bit for bit.
    np.testing.assert_array_equal(geodesic(ra, rb, t), path)
    np.testing.assert_allclose(path[-1], rb, atol=1e-12)
    # It is one of the two shortest paths, about +v or -v.
    plus = (start * Rotation.from_rotvec(np.pi * t[:, None] * axis)).as_matrix()
    minus = (start * Rotation.from_rotvec(-np.pi * t[:, None] * axis)).as_matrix()
    assert min(np.abs(path - plus).max(), np.abs(path - minus).max()) < 1e-12


@pytest.mark.parametrize('gap, flagged', [(0.0, True), (1e-12, True), (0.5 * ANTIPODAL_TOL, True),
                                          (1e-8, False), (1e-6, False), (1.0, False),
                                          (np.pi, False)])
def test_is_antipodal_threshold(gap, flagged):
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    assert bool(is_antipodal((np.pi - gap) * axis)) is flagged


def test_is_antipodal_is_vectorized():
    got = is_antipodal(np.array([[np.pi, 0, 0], [0, 1.0, 0], [0, 0, -np.pi]]))
    np.testing.assert_array_equal(got, [True, False, True])


# --- bad input --------------------------------------------------------------------------

@pytest.mark.parametrize('start, goal, name', [
    (np.diag([1.0, 1.0, -1.0]), np.eye(3), 'start'), (np.eye(3), 2 * np.eye(3), 'goal'),
    (np.eye(2), np.eye(3), 'start'), (np.eye(3), np.full((3, 3), np.nan), 'goal'),
])
def test_geodesic_rejects_bad_boundaries(start, goal, name):
    with pytest.raises(ValueError) as info:
        geodesic(start, goal, [0.0, 1.0])
    assert str(info.value).startswith(name)


@pytest.mark.parametrize('t, word', [([[0.0, 1.0]], 'one-dimensional'), (0.5, 'one-dimensional'),
                                     ([0.0, np.nan], 'finite'), ([0.0, np.inf], 'finite'),
                                     ('t', 'numeric')])
def test_geodesic_rejects_bad_times(t, word):
    with pytest.raises(ValueError) as info:
        geodesic(np.eye(3), np.eye(3), t)
    assert str(info.value).startswith('t ')
    assert word in str(info.value)


def test_one_geodesic_through_its_quaternions_equals_the_entries_and_scipys_slerp():
    # A plan's single geodesic is sampled through quaternions: equal to rounding.
    rotations = Rotation.random(60, random_state=5)
    t = np.linspace(0.0, 1.0, 37)
    for a, b in zip(rotations[::2], rotations[1::2]):
        start, goal = a.as_matrix(), b.as_matrix()
        r = relative_rotation_vector(start, goal)
        one = geodesic_path(start, r, t)
        assert np.max(np.abs(one - from_entries(geodesic_entries(start, r, t)))) < 4e-15
        oracle = Slerp([0.0, 1.0], Rotation.concatenate([a, b]))(t).as_matrix()
        assert np.max(np.abs(one - oracle)) < 1e-14


def test_sample_times_are_a_fresh_array_each_call():
    first = sample_times(5)
    first[:] = -1.0
    assert np.array_equal(sample_times(5), np.linspace(0.0, 1.0, 5))
