"""Segments through waypoints timed together, against time_path one segment at a time."""

from functools import partial

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp.comparison.piecewise import best_piecewise
from so3_interp.paths.geodesic import sample_times
from so3_interp.paths.waypoints import knot_times, segment_samples
from so3_interp.trajectory.rates import candidate_path, candidate_rates
from so3_interp.trajectory.through import time_piecewise
from so3_interp.trajectory.timing import angle_names, speed_bounds, time_path

TOLERANCE = 1e-12
FIELDS = ('tau', 'knots', 's', 'speed', 'acceleration', 'angles', 'matrices',
          'angular_velocity', 'angular_acceleration', 'jumps', 'peak_angular_velocity',
          'peak_angular_acceleration', 'peak_angular_jerk', 'segment_peaks')


def _one_by_one(piecewise, knots, timing, max_angular_velocity=0.0,
                max_angular_acceleration=0.0, max_angular_jerk=0.0, max_angle_rate=0.0,
                max_angle_acceleration=0.0):
    """Each segment by time_path and candidate_path, joined: the fields of a Through."""
    parts, ends = [], [0.0]
    for comparison, line, n, share in zip(piecewise.comparisons, piecewise.segments,
                                          piecewise.counts, np.diff(knots)):
        timed = time_path(partial(candidate_rates, comparison, line), timing,
                          sample_times(int(n) + 1), float(share), max_angular_velocity,
                          max_angular_acceleration, max_angular_jerk,
                          *speed_bounds(line.step, max_angle_rate, max_angle_acceleration),
                          angle_names(max_angle_rate, max_angle_acceleration))
        angles, matrices = candidate_path(comparison, line, timed.s)
        parts.append((timed, angles, matrices, ends[-1]))
        ends.append(ends[-1] + timed.duration)

    def joined(values):
        return np.concatenate([v[:-1] for v in values] + [values[-1][-1:]])

    timed = [part[0] for part in parts]
    omegas = [one.angular_velocity for one in timed]
    jumps = np.zeros(len(knots))
    jumps[1:-1] = [np.linalg.norm(b[0] - a[-1]) for a, b in zip(omegas[:-1], omegas[1:])]
    return {'tau': joined([one.tau + start for one, _, _, start in parts]),
            'knots': np.array(ends), 's': joined([one.s for one in timed]),
            'speed': joined([one.speed for one in timed]),
            'acceleration': joined([one.acceleration for one in timed]),
            'angles': None if parts[0][1] is None else joined([p[1] for p in parts]),
            'matrices': joined([p[2] for p in parts]), 'angular_velocity': joined(omegas),
            'angular_acceleration': joined([one.angular_acceleration for one in timed]),
            'jumps': jumps,
            'peak_angular_velocity': max(one.peak_angular_velocity for one in timed),
            'peak_angular_acceleration': max(one.peak_angular_acceleration for one in timed),
            'peak_angular_jerk': max(one.peak_angular_jerk for one in timed),
            'segment_peaks': np.array([(one.peak_speed, one.peak_speed_rate)
                                       for one in timed])}


def _piecewise(parameterization):
    matrices = Rotation.random(15, random_state=11).as_matrix()
    matrices[4] = np.eye(3)  # locked in ZYZ: the angles may jump there
    matrices[9] = matrices[8]  # a dwell
    knots = knot_times(matrices, 7.0)
    piecewise = best_piecewise(matrices, parameterization, segment_samples(knots, 90))
    assert len(set(piecewise.counts.tolist())) < len(piecewise.counts)  # groups of several
    return piecewise, knots


def _check(through, expected):
    for name in FIELDS:
        value, wanted = getattr(through, name), expected[name]
        if wanted is None:
            assert value is None, name
            continue
        value, wanted = np.asarray(value), np.asarray(wanted)
        assert value.shape == wanted.shape, name
        error = np.abs(value - wanted)
        assert np.all(error <= TOLERANCE * np.maximum(1.0, np.abs(wanted))), name


@pytest.mark.parametrize('parameterization', ['ZYZ', 'YXZ', 'geodesic', 'rotation_vector',
                                              'quaternion'])
@pytest.mark.parametrize('timing', ['linear', 'cubic', 'quintic', 'trapezoidal'])
def test_time_piecewise_without_limits_is_each_segment_timed(parameterization, timing):
    piecewise, knots = _piecewise(parameterization)
    _check(time_piecewise(piecewise, knots, timing), _one_by_one(piecewise, knots, timing))


@pytest.mark.parametrize('parameterization', ['ZYZ', 'XZY', 'quaternion'])
@pytest.mark.parametrize('timing, limits', [
    ('linear', {'max_angular_velocity': 0.5}),
    ('linear', {'max_angle_rate': 1.0}),
    ('cubic', {'max_angular_velocity': 0.5, 'max_angular_acceleration': 0.3}),
    ('quintic', {'max_angular_acceleration': 0.7, 'max_angle_rate': 1.0}),
    ('quintic', {'max_angular_jerk': 2.0}),
    ('trapezoidal', {'max_angular_velocity': 0.5}),
    ('trapezoidal', {'max_angle_acceleration': 2.0}),
    ('trapezoidal', {'max_angular_velocity': 0.5, 'max_angular_acceleration': 0.3}),
    ('optimal', {'max_angular_acceleration': 0.3}),
])
def test_time_piecewise_with_limits_is_each_segment_timed(parameterization, timing, limits):
    piecewise, knots = _piecewise(parameterization)
    _check(time_piecewise(piecewise, knots, timing, **limits),
           _one_by_one(piecewise, knots, timing, **limits))


@pytest.mark.parametrize('limits, named', [
    ({'max_angular_velocity': 1e-6}, 'max_angular_velocity 1e-06'),
    ({'max_angle_rate': 1e-6}, 'max_angle_rate 1e-06')])
def test_a_refusal_names_the_limit(limits, named):
    piecewise, knots = _piecewise('ZYZ')
    with pytest.raises(ValueError) as refused:
        time_piecewise(piecewise, knots, 'cubic', **limits)
    with pytest.raises(ValueError) as expected:
        _one_by_one(piecewise, knots, 'cubic', **limits)
    assert str(refused.value) == str(expected.value) and named in str(refused.value)
