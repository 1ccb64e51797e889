"""
Through K waypoints: knot times, samples per segment, the grid and the piecewise geodesic.

The oracles are scipy's: the angles between waypoints are Rotation magnitudes, each
segment's geodesic is a Slerp between its two waypoints; the shares of samples are worked
out by hand in the comments.
"""

from hypothesis import assume, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp
from so3_interp.paths.waypoints import (knot_times, piecewise_geodesic,
                                        piecewise_geodesic_quaternions, sample_grid,
                                        segment_parameters, segment_samples)
from so3_interp.rotations.quaternions import matrix_from_quaternion

seeds = st.integers(0, 2 ** 32 - 1)
# The documented rule: a segment is timed as if its angle were at least this share of the
# mean segment angle (typed in here, not read from the module).
MIN_SHARE = 0.05


def random_waypoints(seed, count):
    return Rotation.random(count, random_state=seed).as_matrix()


def magnitudes(matrices):
    """Geodesic angles between consecutive waypoints, by scipy."""
    rotations = Rotation.from_matrix(matrices)
    return (rotations[:-1].inv() * rotations[1:]).magnitude()


def slerp_samples(matrices, counts):
    """Each segment's Slerp on s = i / n_k, the knot samples once: the oracle's grid."""
    out = []
    for k, n in enumerate(counts):
        slerp = Slerp([0.0, 1.0], Rotation.from_matrix(matrices[k:k + 2]))
        s = np.arange(n + 1) / n
        out.append(slerp(s if k == len(counts) - 1 else s[:-1]).as_matrix())
    return np.concatenate(out)


def knot_indices(counts):
    return np.concatenate([[0], np.cumsum(counts)])


# --- knot_times ---------------------------------------------------------------------------

@given(seeds, st.integers(2, 8), st.floats(0.1, 100.0))
def test_knots_are_spaced_in_proportion_to_the_angles(seed, count, duration):
    matrices = random_waypoints(seed, count)
    angles = magnitudes(matrices)
    assume(np.min(angles) > 1.01 * MIN_SHARE * np.mean(angles))
    knots = knot_times(matrices, duration)
    assert knots.shape == (count,)
    assert knots[0] == 0.0 and knots[-1] == duration
    np.testing.assert_allclose(np.diff(knots), duration * angles / np.sum(angles),
                               rtol=1e-9, atol=1e-12)


def test_two_waypoints_have_knots_at_zero_and_the_duration():
    np.testing.assert_array_equal(knot_times(random_waypoints(1, 2), 4.0), [0.0, 4.0])


def test_a_repeated_waypoint_is_a_short_dwell():
    a, b, c = random_waypoints(2, 3)
    matrices = np.stack([a, b, b, c])
    angles = magnitudes(matrices)
    assert angles[1] == 0.0
    # By hand: the middle segment is timed as if its angle were 5 % of the mean angle.
    weights = np.array([angles[0], MIN_SHARE * np.mean(angles), angles[2]])
    expected = np.concatenate([[0.0], 6.0 * np.cumsum(weights) / np.sum(weights)])
    knots = knot_times(matrices, 6.0)
    np.testing.assert_allclose(knots, expected, rtol=1e-12, atol=1e-12)
    assert np.all(np.diff(knots) > 0)


def test_a_tiny_segment_gets_the_same_share_as_a_repeat():
    # The rule is continuous: a segment far below the floor is timed like a repeat.
    a, b, c = random_waypoints(3, 3)
    tiny = b @ Rotation.from_rotvec([1e-9, 0.0, 0.0]).as_matrix()
    repeat = knot_times(np.stack([a, b, b, c]), 1.0)
    np.testing.assert_allclose(knot_times(np.stack([a, b, tiny, c]), 1.0), repeat,
                               rtol=1e-8, atol=1e-9)


def test_identical_waypoints_are_equally_spaced():
    matrices = np.repeat(random_waypoints(4, 1), 5, axis=0)
    np.testing.assert_allclose(knot_times(matrices, 2.0), np.linspace(0.0, 2.0, 5),
                               rtol=0, atol=1e-15)


def test_antipodal_quaternions_are_one_waypoint():
    q = Rotation.random(random_state=5).as_quat()
    other = Rotation.random(random_state=6)
    matrices = np.stack([matrix_from_quaternion(q), matrix_from_quaternion(-q),
                         other.as_matrix()])
    theta = (Rotation.from_quat(q).inv() * other).magnitude()
    # By hand: angles (0, theta), mean theta / 2, so the first weighs 0.05 theta / 2.
    weights = np.array([MIN_SHARE * theta / 2, theta])
    expected = [0.0, weights[0] / np.sum(weights), 1.0]
    np.testing.assert_allclose(knot_times(matrices, 1.0), expected, rtol=1e-12, atol=1e-15)


def test_given_times_are_shifted_to_start_at_zero():
    matrices = random_waypoints(7, 4)
    times = [100.0, 100.5, 102.0, 103.0]
    np.testing.assert_array_equal(knot_times(matrices, None, times), [0.0, 0.5, 2.0, 3.0])
    np.testing.assert_array_equal(knot_times(matrices, 3.0, times), [0.0, 0.5, 2.0, 3.0])


def test_given_times_may_repeat_a_waypoint():
    a, b = random_waypoints(8, 2)
    knots = knot_times(np.stack([a, a, b]), None, [0.0, 2.0, 3.0])
    np.testing.assert_array_equal(knots, [0.0, 2.0, 3.0])


@pytest.mark.parametrize('times, words', [
    ([0.0, 1.0, 1.0, 2.0], ['times', 'strictly increasing', '[0., 1., 1., 2.]']),
    ([0.0, 2.0, 1.0, 3.0], ['times', 'strictly increasing', '[0., 2., 1., 3.]']),
    ([0.0, np.nan, 1.0, 2.0], ['times', 'finite']),
    ([0.0, 1.0, 2.0], ['times', 'shape (4,)']),
    ([1e300, 1e300 + 1.0, 2e300, 3e300], ['times', 'strictly increasing']),
])
def test_bad_times_are_refused(times, words):
    with pytest.raises(ValueError) as info:
        knot_times(random_waypoints(9, 4), None, times)
    for word in words:
        assert word in str(info.value)


@pytest.mark.parametrize('duration, times, word', [
    (0.0, None, 'duration'), (-1.0, None, 'duration'), (np.nan, None, 'duration'),
    (None, None, 'duration'), (2.0, [0.0, 1.0, 3.0], 'duration 2.0 differs'),
])
def test_bad_durations_are_refused(duration, times, word):
    with pytest.raises(ValueError, match=word):
        knot_times(random_waypoints(10, 3), duration, times)


@pytest.mark.parametrize('matrices, word', [
    (np.eye(3), 'shape'), (np.eye(3)[None], 'K >= 2'), (np.full((2, 3, 3), np.nan), 'finite'),
    (np.stack([np.eye(3), 2 * np.eye(3)]), 'orthonormal'),
    (np.stack([np.eye(3), -np.eye(3)]), 'not a rotation'),
])
def test_bad_waypoints_are_refused(matrices, word):
    for call in (lambda: knot_times(matrices, 1.0),
                 lambda: piecewise_geodesic(matrices, [2]),
                 lambda: piecewise_geodesic_quaternions(matrices, [2])):
        with pytest.raises(ValueError) as info:
            call()
        assert 'matrices' in str(info.value) and word in str(info.value)


# --- segment_samples ----------------------------------------------------------------------

@pytest.mark.parametrize('times, samples, expected', [
    # Quotas 10 (1, 2, 3.5) / 6.5 = (1.54, 3.08, 5.38): floors (1, 3, 5), the one left
    # to the largest remainder, 0.54.
    ([0.0, 1.0, 3.0, 6.5], 11, [2, 3, 5]),
    # Equal quotas 3.33: the one left goes to the earliest.
    ([0.0, 1.0, 2.0, 3.0], 11, [4, 3, 3]),
    # Quotas (0.05, 4.95, 5.0): the first gets 1; 9 left, quotas 9 (9.9, 10) / 19.9 =
    # (4.48, 4.52): floors (4, 4), the one left to the last.
    ([0.0, 0.1, 10.0, 20.0], 11, [1, 4, 5]),
    # Quotas 4 (0.2, 1.1, 3) / 4.3 = (0.19, 1.02, 2.79): the first gets 1; then 3 left,
    # quotas 3 (1.1, 3) / 4.1 = (0.80, 2.20): the second gets 1 too, the last 2.
    ([0.0, 0.2, 1.3, 4.3], 5, [1, 1, 2]),
    # N = K: one interval each.
    ([0.0, 5.0, 5.5, 9.0], 4, [1, 1, 1]),
    ([2.0, 3.0], 100, [99]),
])
def test_segment_samples_by_hand(times, samples, expected):
    counts = segment_samples(times, samples)
    np.testing.assert_array_equal(counts, expected)
    assert counts.dtype.kind == 'i'


@given(st.lists(st.floats(1e-3, 10.0), min_size=1, max_size=12), st.integers(0, 200))
def test_segment_samples_share_out_every_interval(durations, extra):
    times = np.concatenate([[0.0], np.cumsum(durations)])
    assume(np.all(np.diff(times) > 0))
    samples = len(times) + extra
    counts = segment_samples(times, samples)
    assert counts.shape == (len(durations),)
    assert np.sum(counts) == samples - 1 and np.all(counts >= 1)
    quotas = (samples - 1) * np.diff(times) / times[-1]
    if np.all(quotas >= 1):
        # Largest remainder keeps every share within one interval of its quota.
        assert np.all(np.abs(counts - quotas) < 1 + 1e-9)


@pytest.mark.parametrize('times, samples, word', [
    ([0.0, 1.0, 2.0], 2, 'samples must be an integer >= 3'),
    ([0.0, 1.0, 2.0], 5.0, 'samples'), ([0.0, 1.0, 2.0], True, 'samples'),
    ([0.0, 2.0, 1.0], 5, 'times must be strictly increasing'),
    ([0.0], 5, 'times'), ([0.0, np.inf], 5, 'times'),
])
def test_segment_samples_refuses(times, samples, word):
    with pytest.raises(ValueError, match=word):
        segment_samples(times, samples)


# --- the grid -----------------------------------------------------------------------------

@given(st.lists(st.floats(1e-2, 10.0), min_size=1, max_size=8), st.integers(0, 40),
       st.floats(-1e3, 1e3))
def test_every_knot_time_is_a_sample(durations, extra, offset):
    times = offset + np.concatenate([[0.0], np.cumsum(durations)])
    assume(np.all(np.diff(times) > 0))
    counts = segment_samples(times, len(times) + extra)
    grid = sample_grid(times, counts)
    knots = knot_indices(counts)
    np.testing.assert_array_equal(grid.knots, knots)
    shifted = times - times[0]
    assert grid.tau.shape == (np.sum(counts) + 1,)
    np.testing.assert_array_equal(grid.tau[knots], shifted)
    assert np.all(np.diff(grid.tau) > 0)
    assert np.all((grid.s >= 0) & (grid.s <= 1))
    for k, n in enumerate(counts):
        inside = slice(knots[k], knots[k + 1] + 1)
        assert np.all(grid.segment[knots[k]:knots[k + 1]] == k)
        # Uniform in time: n equal steps of the segment's duration.
        np.testing.assert_allclose(np.diff(grid.tau[inside]), np.diff(shifted)[k] / n,
                                   rtol=1e-9, atol=1e-12)
    assert grid.segment[-1] == len(counts) - 1 and grid.s[-1] == 1.0


def test_the_grid_by_hand():
    grid = sample_grid([10.0, 11.0, 13.0], [2, 4])
    np.testing.assert_allclose(grid.tau, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0], atol=1e-15)
    np.testing.assert_array_equal(grid.segment, [0, 0, 1, 1, 1, 1, 1])
    np.testing.assert_allclose(grid.s, [0.0, 0.5, 0.0, 0.25, 0.5, 0.75, 1.0], atol=1e-16)
    np.testing.assert_array_equal(grid.knots, [0, 2, 6])


def test_local_parameters_are_the_segments_own_grids():
    segment, s = segment_parameters([3, 1, 7])
    assert segment.shape == s.shape == (12,)
    np.testing.assert_allclose(s[:3], np.arange(3) / 3, atol=1e-16)
    np.testing.assert_allclose(s[4:], np.arange(8) / 7, atol=1e-16)
    assert s[3] == 0.0


@pytest.mark.parametrize('counts', [[2], [2, 0], [2, -1], [2.0, 3.0], [], [[2, 3]]])
def test_bad_counts_are_refused(counts):
    with pytest.raises(ValueError, match='counts'):
        sample_grid([0.0, 1.0, 2.0], counts)
    with pytest.raises(ValueError, match='counts'):
        piecewise_geodesic(random_waypoints(11, 3), counts)


# --- the piecewise geodesic ---------------------------------------------------------------

@settings(max_examples=20)
@given(seeds, st.lists(st.integers(1, 9), min_size=1, max_size=6))
def test_the_piecewise_geodesic_is_slerp_segment_by_segment(seed, counts):
    matrices = random_waypoints(seed, len(counts) + 1)
    assume(np.max(magnitudes(matrices)) < np.pi - 1e-6)  # a half turn has two geodesics
    path = piecewise_geodesic(matrices, counts)
    assert path.shape == (np.sum(counts) + 1, 3, 3)
    np.testing.assert_allclose(path, slerp_samples(matrices, counts), rtol=0, atol=1e-12)
    knots = knot_indices(counts)
    np.testing.assert_array_equal(path[knots[:-1]], matrices[:-1])
    np.testing.assert_allclose(path[knots], matrices, rtol=0, atol=1e-12)


@settings(max_examples=20)
@given(seeds, st.lists(st.integers(1, 9), min_size=1, max_size=6))
def test_geodesic_quaternions_follow_on_without_sign_jumps(seed, counts):
    matrices = random_waypoints(seed, len(counts) + 1)
    q = piecewise_geodesic_quaternions(matrices, counts)
    assert q.shape == (np.sum(counts) + 1, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert q[0, 3] >= 0
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) >= -1e-12)
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(),
                               piecewise_geodesic(matrices, counts), rtol=0, atol=1e-12)


def test_a_half_turn_segment_keeps_the_quaternions_in_one_hemisphere():
    a = Rotation.random(random_state=12)
    b = a * Rotation.from_rotvec([0.0, np.pi, 0.0])
    c = b * Rotation.from_rotvec([0.3, 0.2, -0.1])
    matrices = Rotation.concatenate([a, b, c]).as_matrix()
    q = piecewise_geodesic_quaternions(matrices, [1, 3])
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) >= -1e-12)
    np.testing.assert_allclose(Rotation.from_quat(q[[0, 1, 4]]).as_matrix(), matrices,
                               rtol=0, atol=1e-12)


def test_a_repeated_waypoint_is_a_constant_segment():
    a, b = random_waypoints(13, 2)
    path = piecewise_geodesic(np.stack([a, b, b]), [2, 3])
    np.testing.assert_allclose(path[2:], np.broadcast_to(b, (4, 3, 3)), rtol=0, atol=1e-15)
