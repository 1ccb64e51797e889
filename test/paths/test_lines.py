"""Straight lines in a parameterization (thesis 3.4.3): short/long angle steps and the paths."""

from hypothesis import assume, given
from hypothesis import strategies as st
import numpy as np
from oracles import matlab_short_long
import pytest
from scipy.spatial.transform import Rotation, Slerp
import so3_interp
from so3_interp.paths.lines import (COMBINATIONS, euler_line, LONG_WAY, quaternion_line,
                                    rotation_vector_line, short_and_long, TRANSITIONS)
from test_candidate_lines import steps, transition_boundaries

TWO_PI = 2.0 * np.pi
normalized = st.floats(0.0, TWO_PI, exclude_max=True)
component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
rotations = st.tuples(component, component, component, component).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(Rotation.from_quat)


def test_combinations_and_transitions_in_thesis_order():
    # Table 3.1, rows alpha beta phi; transitions of Fig. 3.1 / Table 5.1.
    assert COMBINATIONS == ('SSS', 'SSL', 'SLS', 'SLL', 'LSS', 'LSL', 'LLS', 'LLL')
    assert TRANSITIONS == ('1A1B', '1A2B', '2A1B', '2A2B')
    assert so3_interp.COMBINATIONS == COMBINATIONS
    assert so3_interp.TRANSITIONS == TRANSITIONS
    np.testing.assert_array_equal(LONG_WAY, [[c == 'L' for c in name] for name in COMBINATIONS])


# --- short and long steps ---------------------------------------------------------------

@given(a=normalized, b=normalized)
def test_short_and_long_follow_the_thesis_rules(a, b):
    # The rules jump where the difference is 0 or +-pi; there rounding decides, and the
    # exact cases are checked by hand below.
    assume(abs(b - a) > 1e-9 and abs(abs(b - a) - np.pi) > 1e-9)
    short, long = short_and_long(np.array(a), np.array(b))
    expected_short, expected_long = matlab_short_long(a, b)
    assert float(short) == pytest.approx(expected_short, abs=1e-12)
    assert float(long) == pytest.approx(expected_long, abs=1e-12)


@given(a=normalized, b=normalized)
def test_short_and_long_properties(a, b):
    short, long = (float(x) for x in short_and_long(np.array(a), np.array(b)))
    assert -np.pi < short <= np.pi
    assert abs(short) + abs(long) == pytest.approx(TWO_PI, abs=1e-12)
    # Both end at b modulo 2 pi.
    for step in (short, long):
        assert abs(np.remainder(a + step - b + np.pi, TWO_PI) - np.pi) < 1e-12
    if short != 0:
        assert np.sign(long) == -np.sign(short)


@pytest.mark.parametrize('a, b, short, long', [
    (30, 70, 40, -320), (70, 30, -40, 320), (350, 30, 40, -320), (30, 350, -40, 320),
    (10, 300, -70, 290), (300, 10, 70, -290), (50, 310, -100, 260), (0, 180, 180, -180),
    (180, 0, 180, -180), (90, 270, 180, -180), (120, 120, 0, 360), (0, 0, 0, 360),
])
def test_short_and_long_by_hand(a, b, short, long):
    got_short, got_long = short_and_long(np.radians(a), np.radians(b))
    assert float(got_short) == pytest.approx(np.radians(short), abs=1e-12)
    assert float(got_long) == pytest.approx(np.radians(long), abs=1e-12)


def test_exact_pi_differences_in_radians():
    start = np.array([0.0, np.pi, 0.5, np.pi + 0.5])
    goal = np.array([np.pi, 0.0, np.pi + 0.5, 0.5])
    short, long = short_and_long(start, goal)
    np.testing.assert_array_equal(short, np.full(4, np.pi))
    np.testing.assert_array_equal(long, np.full(4, -np.pi))


def test_steps_pick_short_or_long_per_combination():
    a = np.radians(np.array([30.0, 50.0, 70.0]))
    b = np.radians(np.array([70.0, 150.0, 80.0]))
    start, goal = transition_boundaries(np.stack([a, a]), np.stack([b, b]))
    assert start.shape == goal.shape == (4, 8, 3)
    got = steps(start, goal)
    assert got.shape == (4, 8, 3)
    short = np.radians([40.0, 100.0, 10.0])
    long = np.radians([-320.0, -260.0, -350.0])
    for j, name in enumerate(COMBINATIONS):
        expected = [long[k] if way == 'L' else short[k] for k, way in enumerate(name)]
        np.testing.assert_allclose(got[:, j], np.broadcast_to(expected, (4, 3)), atol=1e-14)


def test_transition_boundaries_pair_the_sets():
    start_sets = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    goal_sets = np.array([[7.0, 8.0, 9.0], [10.0, 11.0, 12.0]])
    start, goal = transition_boundaries(start_sets, goal_sets)
    for i, (s, g) in enumerate([(0, 0), (0, 1), (1, 0), (1, 1)]):
        np.testing.assert_array_equal(start[i], np.broadcast_to(start_sets[s], (8, 3)))
        np.testing.assert_array_equal(goal[i], np.broadcast_to(goal_sets[g], (8, 3)))


# --- Euler lines ------------------------------------------------------------------------

def test_thesis_short_alpha_samples():
    # Thesis 4.2.1: short alpha from 30 to 70 degrees, N = 100, printed to four decimals.
    printed = [30, 30.404, 30.8081, 31.2121, 31.6162, 32.0202, 32.4242, 32.8283, 33.2323,
               33.6364, 34.0404]
    t = np.arange(100) / 99.0
    start = np.radians([30.0, 50.0, 70.0])
    step = np.radians([40.0, 100.0, 10.0])
    angles, matrices = euler_line(start, step, t, 'ZYZ')
    assert angles.shape == (100, 3) and matrices.shape == (100, 3, 3)
    np.testing.assert_allclose(np.degrees(angles[:11, 0]), printed, atol=5e-5)


def test_thesis_lll_matrices():
    # Thesis 4.2.2 prints Rti(1)..Rti(5) for its final branch: 1A1B, all angles the long way.
    printed = [
        [[-0.2795, -0.6941, 0.6634], [0.9237, -0.0058, 0.3830], [-0.2620, 0.7198, 0.6428]],
        [[-0.1715, -0.7342, 0.6569], [0.9404, 0.0769, 0.3314], [-0.2938, 0.6746, 0.6772]],
        [[-0.0592, -0.7615, 0.6454], [0.9454, 0.1647, 0.2811], [-0.3204, 0.6269, 0.7102]],
        [[0.0555, -0.7754, 0.6290], [0.9382, 0.2560, 0.2327], [-0.3415, 0.5773, 0.7417]],
        [[0.1711, -0.7753, 0.6080], [0.9183, 0.3490, 0.1867], [-0.3570, 0.5264, 0.7717]],
    ]
    t = np.arange(100) / 99.0
    start = np.radians([30.0, 50.0, 70.0])
    step = np.radians([-320.0, -260.0, -350.0])
    _, matrices = euler_line(start, step, t, 'ZYZ')
    np.testing.assert_allclose(matrices[:5], printed, atol=5e-5)


def test_intermediate_angles_are_normalized():
    # Thesis: from 350 to 30 degrees 360 becomes 0 and 380 becomes 20.
    t = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    start = np.radians([350.0, 10.0, 0.0])
    step = np.radians([40.0, -20.0, 360.0])
    angles, _ = euler_line(start, step, t, 'XYZ')
    np.testing.assert_allclose(np.degrees(angles[:, 0]), [350, 0, 10, 20, 30], atol=1e-9)
    np.testing.assert_allclose(np.degrees(angles[:, 1]), [10, 5, 0, 355, 350], atol=1e-9)
    np.testing.assert_allclose(np.degrees(angles[:, 2]), [0, 90, 180, 270, 0], atol=1e-9)
    assert np.all((angles >= 0) & (angles < TWO_PI))


@pytest.mark.parametrize('extrinsic', [False, True])
@pytest.mark.parametrize('sequence', ['ZYZ', 'XYZ', 'YXY', 'ZXY'])
@given(start=st.tuples(normalized, normalized, normalized), goal=st.tuples(
    normalized, normalized, normalized))
def test_euler_line_samples_are_scipy_matrices_of_the_angles(sequence, extrinsic, start, goal):
    start, goal = np.array(start), np.array(goal)
    short, _ = short_and_long(start, goal)
    t = np.arange(6) / 5.0
    angles, matrices = euler_line(start, short, t, sequence, extrinsic)
    name = sequence.lower() if extrinsic else sequence
    np.testing.assert_allclose(matrices, Rotation.from_euler(name, angles).as_matrix(),
                               atol=1e-14)
    np.testing.assert_allclose(matrices[0], Rotation.from_euler(name, start).as_matrix(),
                               atol=1e-14)
    np.testing.assert_allclose(matrices[-1], Rotation.from_euler(name, goal).as_matrix(),
                               atol=1e-12)


# --- rotation-vector and quaternion lines ------------------------------------------------

@given(start=rotations, goal=rotations)
def test_rotation_vector_line_matches_an_oracle(start, goal):
    # Away from pi the rotation vector (scipy's) is unique.
    assume(start.magnitude() < np.pi - 1e-6 and goal.magnitude() < np.pi - 1e-6)
    t = np.arange(7) / 6.0
    ra, rb = start.as_rotvec(), goal.as_rotvec()
    expected = Rotation.from_rotvec(ra + t[:, None] * (rb - ra)).as_matrix()
    got = rotation_vector_line(start.as_matrix(), goal.as_matrix(), t)
    np.testing.assert_allclose(got, expected, atol=1e-12)


@given(goal=rotations)
def test_rotation_vector_line_from_the_identity_is_the_geodesic(goal):
    assume(goal.magnitude() < np.pi - 1e-6)
    t = np.arange(5) / 4.0
    got = rotation_vector_line(np.eye(3), goal.as_matrix(), t)
    expected = Slerp([0, 1], Rotation.concatenate([Rotation.identity(), goal]))(t)
    np.testing.assert_allclose(got, expected.as_matrix(), atol=1e-12)


def nlerp_oracle(start, goal, t):
    """Lerp the scipy quaternions in the shortest hemisphere and normalize."""
    qa, qb = start.as_quat(), goal.as_quat()
    if np.dot(qa, qb) < 0:
        qb = -qb
    q = qa + t[:, None] * (qb - qa)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


@given(start=rotations, goal=rotations)
def test_quaternion_line_matches_an_nlerp_oracle(start, goal):
    assume((start.inv() * goal).magnitude() < np.pi - 1e-6)
    t = np.arange(9) / 8.0
    q = nlerp_oracle(start, goal, t)
    # The oracle's quaternions never leave one hemisphere: neighbours agree in sign.
    assert np.all(np.sum(q[1:] * q[:-1], axis=-1) > 0)
    got = quaternion_line(start.as_matrix(), goal.as_matrix(), t)
    np.testing.assert_allclose(got, Rotation.from_quat(q).as_matrix(), atol=1e-12)
    # nlerp runs along the geodesic arc (only the speed differs), meeting it halfway.
    slerp = Slerp([0, 1], Rotation.concatenate([start, goal]))(t).as_matrix()
    np.testing.assert_allclose(got[4], slerp[4], atol=1e-12)
    theta = (start.inv() * goal).magnitude()
    along = (start.inv() * Rotation.from_matrix(got)).magnitude()
    assert np.all(np.diff(along) >= -1e-12)
    steps_taken = (Rotation.from_matrix(got[:-1]).inv() * Rotation.from_matrix(got[1:]))
    assert np.sum(steps_taken.magnitude()) == pytest.approx(theta, abs=1e-9)


def test_quaternion_line_takes_the_short_way_for_any_input_sign():
    # q and -q are one rotation; the line must not go the long way round.
    start = Rotation.from_quat([0.0, 0.0, np.sin(0.1), np.cos(0.1)])
    goal = Rotation.from_quat([0.0, 0.0, -np.sin(1.4), -np.cos(1.4)])
    t = np.arange(5) / 4.0
    got = quaternion_line(start.as_matrix(), goal.as_matrix(), t)
    # About z from 0.2 rad to 2.8 rad (via 1.5 rad halfway), not the long way through 0.
    expected_halfway = Rotation.from_rotvec([0.0, 0.0, 1.5]).as_matrix()
    np.testing.assert_allclose(got[2], expected_halfway, atol=1e-12)
