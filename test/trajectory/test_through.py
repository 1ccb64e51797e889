"""A piecewise path through waypoints in time: knots, limits, rates and the jumps of omega."""

from functools import partial

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison.piecewise import best_piecewise
from so3_interp.paths.geodesic import sample_times
from so3_interp.paths.waypoints import knot_times, sample_grid, segment_samples
from so3_interp.trajectory.rates import candidate_path, candidate_rates
from so3_interp.trajectory.spline import RotationSpline
from so3_interp.trajectory.through import time_piecewise, time_spline
from so3_interp.trajectory.timing import ACCEL_FRACTION, profile, PROFILES, time_path

WAYPOINTS = Rotation.from_euler('ZYZ', [[30, 50, 70], [70, 150, 80], [-40, 100, 20],
                                        [10, 60, -90]], degrees=True).as_matrix()
PARAMETERIZATIONS = ('ZYZ', 'XYZ', 'geodesic', 'rotation_vector', 'quaternion')
#: The profiles of a fixed shape; optimal's law has corners of its own (test_optimal.py).
SHAPES = tuple(name for name in PROFILES if name != 'optimal')


def _through(parameterization, timing, samples=41, duration=3.0, **limits):
    knots = knot_times(WAYPOINTS, duration)
    counts = segment_samples(knots, samples)
    piecewise = best_piecewise(WAYPOINTS, parameterization, counts)
    return piecewise, knots, time_piecewise(piecewise, knots, timing, **limits)


def _rotation_at(piecewise, through, timing, tau):
    """R at time tau, rebuilt from the segment's line and its profile s(tau): no sampling."""
    k = min(int(np.searchsorted(through.knots, tau, side='right')) - 1, len(through.knots) - 2)
    span = through.knots[k + 1] - through.knots[k]
    s = profile(timing, np.array([(tau - through.knots[k]) / span]))[0]
    return candidate_path(piecewise.comparisons[k], piecewise.segments[k], s)[1][0]


@pytest.mark.parametrize('parameterization', PARAMETERIZATIONS)
@pytest.mark.parametrize('timing', SHAPES)
def test_every_waypoint_is_hit_at_its_time(parameterization, timing):
    limits = {} if timing == 'linear' else {'max_angular_velocity': 0.9}
    piecewise, _, through = _through(parameterization, timing, **limits)
    grid = sample_grid(through.knots, piecewise.counts)
    np.testing.assert_array_equal(through.tau[grid.knots], through.knots)
    np.testing.assert_allclose(through.matrices[grid.knots], WAYPOINTS, atol=1e-12)
    assert through.tau.shape == (41,) and np.all(np.diff(through.tau) > 0)


@pytest.mark.parametrize('parameterization', PARAMETERIZATIONS)
@pytest.mark.parametrize('timing', SHAPES)
def test_rates_agree_with_central_differences(parameterization, timing):
    piecewise, _, through = _through(parameterization, timing)
    # Small enough that the trapezoid's steps of alpha, where omega has a kink, cost < 1e-6.
    h = 1e-7
    segment = np.searchsorted(through.knots, through.tau, side='right') - 1
    u = (through.tau - through.knots[np.minimum(segment, 2)]) / np.diff(through.knots)[
        np.minimum(segment, 2)]
    corners = (ACCEL_FRACTION, 1 - ACCEL_FRACTION) if timing == 'trapezoidal' else ()
    inside = [i for i, tau in enumerate(through.tau)
              if np.min(np.abs(through.knots - tau)) > 1e-3
              and all(abs(u[i] - c) > 1e-3 for c in corners)]
    for i in inside:
        tau = through.tau[i]
        before, here, after = (_rotation_at(piecewise, through, timing, tau + d)
                               for d in (-h, 0.0, h))
        skew = (after - before) @ here.T / (2 * h)
        omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        scale = max(1.0, np.linalg.norm(omega))
        assert np.linalg.norm(omega - through.angular_velocity[i]) <= 1e-6 * scale
    # alpha from central differences of omega, on the rates of the segment's own formula.
    for i in inside:
        k = int(np.searchsorted(through.knots, through.tau[i], side='right')) - 1
        span = through.knots[k + 1] - through.knots[k]
        rates = partial(candidate_rates, piecewise.comparisons[k], piecewise.segments[k])

        def omega_at(tau):
            u = np.array([(tau - through.knots[k]) / span])
            s, speed, _ = profile(timing, u)
            return rates(s)[0][0] * speed[0] / span

        alpha = (omega_at(through.tau[i] + 1e3 * h)
                 - omega_at(through.tau[i] - 1e3 * h)) / (2e3 * h)
        scale = max(1.0, np.linalg.norm(alpha))
        assert np.linalg.norm(alpha - through.angular_acceleration[i]) <= 1e-5 * scale


@pytest.mark.parametrize('timing', ('cubic', 'quintic', 'trapezoidal'))
def test_rest_to_rest_profiles_stop_at_every_waypoint(timing):
    piecewise, _, through = _through('ZYZ', timing)
    grid = sample_grid(through.knots, piecewise.counts)
    np.testing.assert_allclose(through.angular_velocity[grid.knots], 0.0, atol=1e-12)
    np.testing.assert_array_equal(through.jumps, 0.0)


def test_linear_keeps_the_knot_times_and_reports_the_jumps():
    piecewise, knots, through = _through('ZYZ', 'linear')
    np.testing.assert_allclose(through.knots, knots, rtol=0, atol=1e-12)
    assert through.jumps[0] == through.jumps[-1] == 0.0
    h = 1e-6
    for k in (1, 2):
        sides = []
        for sign in (-1, 1):
            tau = knots[k] + sign * 2 * h
            before, after = (_rotation_at(piecewise, through, 'linear', tau + d)
                             for d in (-h, h))
            skew = (after - before) @ _rotation_at(piecewise, through, 'linear', tau).T / (2 * h)
            sides.append(np.array([skew[2, 1], skew[0, 2], skew[1, 0]]))
        assert through.jumps[k] == pytest.approx(np.linalg.norm(sides[1] - sides[0]), rel=1e-5)
        assert through.jumps[k] > 0.1  # these corners are sharp


@pytest.mark.parametrize('timing', ('cubic', 'quintic', 'trapezoidal'))
def test_each_segment_gets_its_shortest_duration_under_the_limits(timing):
    limit = 0.9
    piecewise, knots, through = _through('XYZ', timing, duration=0.5,
                                         max_angular_velocity=limit)
    shares, durations = np.diff(knots), np.diff(through.knots)
    assert np.all(durations >= shares - 1e-12)
    assert through.peak_angular_velocity == pytest.approx(limit, rel=1e-12)
    # Each segment is what two orientations get: its own shortest duration, here above its
    # share, so its peak is the limit.
    for comparison, line, n, share, duration in zip(piecewise.comparisons, piecewise.segments,
                                                    piecewise.counts, shares, durations):
        alone = time_path(partial(candidate_rates, comparison, line), timing,
                          sample_times(int(n) + 1), share, limit)
        assert alone.duration == pytest.approx(duration, rel=1e-12) and duration > share
        assert alone.peak_angular_velocity == pytest.approx(limit, rel=1e-12)


def test_two_waypoints_are_the_two_orientation_timing():
    pair = WAYPOINTS[:2]
    counts = segment_samples(knot_times(pair, 2.0), 30)
    piecewise = best_piecewise(pair, 'ZYZ', counts)
    through = time_piecewise(piecewise, [0.0, 2.0], 'quintic', max_angular_velocity=0.7)
    alone = time_path(partial(candidate_rates, piecewise.comparisons[0], piecewise.segments[0]),
                      'quintic', sample_times(30), 2.0, 0.7)
    np.testing.assert_array_equal(through.tau, alone.tau)
    np.testing.assert_array_equal(through.angular_velocity, alone.angular_velocity)
    assert through.duration == alone.duration
    assert through.peak_angular_velocity == alone.peak_angular_velocity


def test_knots_of_the_wrong_length_are_refused():
    piecewise, _, _ = _through('ZYZ', 'linear')
    with pytest.raises(ValueError, match='knots'):
        time_piecewise(piecewise, [0.0, 1.0], 'linear')
    with pytest.raises(ValueError, match='timing'):
        time_piecewise(piecewise, [0.0, 1.0, 2.0, 3.0], 'septic')


def _spline_through(**limits):
    knots = knot_times(WAYPOINTS, 3.0)
    grid = sample_grid(knots, segment_samples(knots, 61))
    spline = RotationSpline(knots, WAYPOINTS)
    return spline, grid, time_spline(spline, grid.tau, **limits)


def test_the_spline_keeps_its_knot_times_without_limits():
    spline, grid, through = _spline_through()
    np.testing.assert_array_equal(through.knots, spline.times)
    np.testing.assert_allclose(through.matrices[grid.knots], WAYPOINTS, atol=1e-12)
    np.testing.assert_array_equal(through.jumps, 0.0)
    np.testing.assert_array_equal(through.angular_velocity, spline(grid.tau)[1])


@pytest.mark.parametrize('limits', [
    {'max_angular_velocity': 0.5}, {'max_angular_acceleration': 0.4},
    {'max_angular_velocity': 0.8, 'max_angular_acceleration': 0.3}])
def test_the_spline_is_stretched_as_a_whole_to_reach_its_limits(limits):
    spline, grid, through = _spline_through(**limits)
    factor = through.duration / 3.0
    assert factor > 1
    np.testing.assert_allclose(through.knots, spline.times * factor, rtol=1e-15)
    np.testing.assert_allclose(through.matrices[grid.knots], WAYPOINTS, atol=1e-12)
    # The stretched spline on a dense grid and its knots, where |alpha| may have a corner:
    # within every limit, and at one of them (1e-6, the peak search's error).
    dense = np.union1d(np.linspace(0.0, 3.0, 60001), spline.times)
    _, omega, alpha = spline(dense)
    peaks = (np.linalg.norm(omega, axis=-1).max() / factor,
             np.linalg.norm(alpha, axis=-1).max() / factor**2)
    names = ('max_angular_velocity', 'max_angular_acceleration')
    ratios = [peak / limits[name] for peak, name in zip(peaks, names) if name in limits]
    assert max(ratios) == pytest.approx(1.0, abs=1e-6)


def test_a_loose_limit_never_shortens_the_spline():
    spline, _, through = _spline_through(max_angular_velocity=100.0)
    assert through.duration == 3.0
