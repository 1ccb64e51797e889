"""
The defects a fuzzing session found in plan() and the API (issue 22), one test each.

plan() answers every bad request with level ERROR and a reason naming the argument, and
never serves a plan that is not finite; the API functions raise ValueError naming theirs.
No numpy warning reaches the caller on any of these paths.
"""

import math
import warnings

import numpy as np
import pytest
from so3_interp import (euler_to_matrix, gimbal_family, matrix_from_quaternion, plan,
                        PlanRequest, sample_times)
from so3_interp.rotations.matrices import check_rotation
from so3_interp.rotations.validation import Number
from so3_interp.trajectory.spline import RotationSpline

START = (0.0, 0.0, 0.0, 1.0)
GOAL = (0.0, 0.0, math.sin(0.6), math.cos(0.6))  # 1.2 rad about z
WAYPOINT = (math.sin(0.3), 0.0, 0.0, math.cos(0.3))
HUGE = 10**400  # a Python int beyond float range


def quiet(function, *args, **kwargs):
    """Call ``function``; fail if any warning escaped it."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        result = function(*args, **kwargs)
    assert not caught, [str(w.message) for w in caught]
    return result


def refused(**fields) -> str:
    """Plan a request of START to GOAL with ``fields``; assert it is refused; its reason."""
    result = quiet(plan, PlanRequest(**{'start': START, 'goal': GOAL, **fields}))
    assert result.level == 'ERROR', result.message
    assert len(result.quaternions) == 0 and dict(result.report)['error'] == result.message
    assert 'internal error' not in result.message
    return result.message


def served(**fields):
    """Plan a request of START to GOAL with ``fields``; assert it is served and finite."""
    result = quiet(plan, PlanRequest(**{'start': START, 'goal': GOAL, **fields}))
    assert result.ok, result.message
    for name in ('quaternions', 'tau', 'angular_velocity', 'angular_acceleration',
                 'linear_velocity', 'linear_acceleration', 'positions', 'distances'):
        assert np.all(np.isfinite(getattr(result, name))), name
    return result


# --- plan() raised ------------------------------------------------------------------------

@pytest.mark.parametrize('name', ['waypoints', 'times', 'waypoint_positions'])
def test_none_for_an_optional_sequence_is_an_empty_one(name):
    # They raised TypeError; None is how Python says "not given".
    result = served(**{name: None})
    assert np.array_equal(result.quaternions, served().quaternions)
    assert len(served(waypoints=[WAYPOINT], times=None, waypoint_positions=None).knots) == 3


@pytest.mark.parametrize('fields, named', [
    ({'start': (0.0, 0.0, 0.0, HUGE)}, 'start quaternion'),
    ({'duration': HUGE}, 'duration'),
    ({'max_angular_velocity': HUGE, 'timing': 'cubic'}, 'max_angular_velocity'),
    ({'max_angular_acceleration': -HUGE, 'timing': 'cubic'}, 'max_angular_acceleration'),
    ({'tolerance': HUGE}, 'tolerance'),
    ({'lock_tolerance': HUGE}, 'lock_tolerance'),
    ({'start_position': (HUGE, 0, 0)}, 'start position'),
    ({'times': [0, HUGE]}, 'times'),
])
def test_python_ints_beyond_float_range_are_refused_by_name(fields, named):
    # They raised OverflowError.
    reason = refused(**fields)
    assert reason.startswith(named) and 'integer of 401 digits' in reason


@pytest.mark.parametrize('limit', [1e-300, 1e-320, 5e-324, 1e-7])
def test_a_tiny_velocity_limit_is_refused_with_its_bound(limit):
    # 1e-300 raised OverflowError; 1e-320 served tau = nan.
    reason = refused(max_angular_velocity=limit, timing='cubic')
    assert reason == (f'max_angular_velocity must be rad/s in [1e-06, 1e+06], or 0: no limit,'
                      f' got {limit!r}')


def test_a_limit_in_range_that_needs_more_than_a_day_is_refused_by_name():
    # 1.2 rad at 1e-6 rad/s, at the cubic's peak 1.5 times the mean speed: 1.8e6 s.
    assert refused(max_angular_velocity=1e-6, timing='cubic') == (
        'max_angular_velocity 1e-06 needs a duration of 1.8e+06 s for this path, more than'
        ' 86400 s: raise the limit')
    reason = refused(max_angular_velocity=1e-5, parameterization='spline')
    assert reason.startswith('max_angular_velocity 1e-05 needs a duration of 120000 s')
    reason = refused(max_angular_velocity=2e-5, timing='cubic', waypoints=[WAYPOINT, START])
    assert 'need' in reason and 'more than 86400 s' in reason


# --- plans that were OK but not finite ------------------------------------------------------

@pytest.mark.parametrize('duration', [1e-300, 1e-320, 5e-324, 9.9e-7])
def test_a_duration_below_a_microsecond_is_refused(duration):
    assert refused(duration=duration, timing='quintic') == (
        f'duration must be seconds in [1e-06, 86400], got {duration!r}')


def test_the_shortest_duration_gives_finite_rates():
    result = served(duration=1e-6, timing='quintic', parameterization='ZYZ', combination='LLL')
    assert result.duration == 1e-6
    assert 1e6 < result.peak_angular_velocity < math.inf
    assert 1e12 < result.peak_angular_acceleration < math.inf


@pytest.mark.parametrize('parameterization', ['spline', 'geodesic', 'ZYX'])
def test_knot_times_closer_than_a_nanosecond_are_refused(parameterization):
    # The spline's quaternions were all NaN.
    reason = refused(times=[0.0, 1e-300], parameterization=parameterization)
    assert reason == ('times must be at least 1e-09 s apart, got times[0] = 0.0 then times[1]'
                      ' = 1e-300')
    assert refused(times=[0.0, 0.5, 0.5 + 5e-10], waypoints=[WAYPOINT],
                   parameterization=parameterization).startswith('times must be at least')
    served(times=[0.0, 1e-9], parameterization=parameterization)


def test_positions_beyond_a_million_kilometres_are_refused():
    # +-1e308 gave inf velocities.
    reason = refused(start_position=(1e308, 0.0, 0.0), goal_position=(-1e308, 0.0, 0.0))
    assert reason.startswith('start position must be metres within +-1e+09')
    assert refused(waypoints=[WAYPOINT], waypoint_positions=[(0.0, -2e9, 0.0)]).startswith(
        'waypoint_positions[0] must be metres within +-1e+09')
    result = served(start_position=(1e9, 0.0, 0.0), goal_position=(-1e9, 0.0, 0.0),
                    duration=1e-6, timing='cubic')
    assert np.all(np.isfinite(result.linear_acceleration))


# --- one rule for numbers -------------------------------------------------------------------

@pytest.mark.parametrize('fields, named', [
    ({'duration': '1'}, "duration must be seconds in [1e-06, 86400], got '1'"),
    ({'duration': True}, 'duration must be seconds in [1e-06, 86400], got True'),
    ({'samples': True}, 'samples must be an integer in [2, 100000], got True'),
    ({'samples': '100'}, "samples must be an integer in [2, 100000], got '100'"),
    ({'samples': 100.5}, 'samples must be an integer in [2, 100000], got 100.5'),
    ({'max_angular_velocity': '1'}, 'max_angular_velocity must be rad/s in [1e-06, 1e+06], or'
                                    " 0: no limit, got '1'"),
    ({'tolerance': False}, 'tolerance must be radians in [0, inf], got False'),
])
def test_strings_bools_and_fractions_are_not_numbers_anywhere(fields, named):
    assert refused(**fields) == named


def test_an_integral_float_is_an_integer_everywhere():
    # samples=100.0 was refused while duration=1 was taken.
    assert np.array_equal(served(samples=100.0).quaternions, served(samples=100).quaternions)
    assert served(samples=np.int64(7)).quaternions.shape == (7, 4)
    assert served(duration=np.float32(2.0), timing='cubic').duration == 2.0


@pytest.mark.parametrize('value, ok', [
    (2, True), (2.0, True), (np.int32(3), True), (np.float64(4.0), True), (np.array(5), True),
    (2.5, False), (True, False), ('3', False), (None, False), (HUGE, False), (1, False),
    (math.nan, False), (complex(3, 0), False),
])
def test_number_is_the_one_rule(value, ok):
    rule = Number(2, 10, integer=True)
    if ok:
        assert rule.check(value, 'n') == int(value) and type(rule.check(value, 'n')) is int
    else:
        with pytest.raises(ValueError, match=r'^n must be an integer in \[2, 10\], got '):
            rule.check(value, 'n')


def test_number_speaks_the_callers_unit():
    rule = Number(1e-6, 1e6, 'rad/s', off=True)
    assert rule.check(0, 'w') == 0.0 and rule.check(180.0, 'w', math.pi / 180) == math.pi
    with pytest.raises(ValueError, match=r'^--w must be deg/s in \[5\.72958e-05, 5\.72958e\+07\],'
                                         r' or 0: no limit, got 1e-300$'):
        rule.check(1e-300, '--w', math.pi / 180, 'deg/s')


def test_waypoint_positions_need_one_row_per_waypoint_with_or_without_times():
    # They were ignored without times and refused with them.
    expected = 'waypoint_positions must have shape (0, 3), one per waypoint, got shape (1, 3)'
    assert refused(waypoint_positions=[(1.0, 2.0, 3.0)]) == expected
    assert refused(waypoint_positions=[(1.0, 2.0, 3.0)], times=[0.0, 1.0]) == expected
    result = served(waypoints=[WAYPOINT], waypoint_positions=[(1.0, 2.0, 3.0)])
    assert any(np.allclose(p, (1.0, 2.0, 3.0)) for p in result.positions)


def test_a_ragged_quaternion_is_refused_naming_it():
    # numpy's own message named no argument.
    assert refused(start=[0, 0, [0], 1]) == 'start quaternion must be numeric, got [0, 0, [0], 1]'


# --- the API's functions ---------------------------------------------------------------------

@pytest.mark.parametrize('call, message', [
    (lambda: euler_to_matrix([HUGE, 0, 0], 'ZYZ'), 'angles must be finite'),
    (lambda: matrix_from_quaternion([0, 0, 0, HUGE]), 'q must be finite'),
    (lambda: sample_times(2.5), 'samples must be an integer in [2, 100000], got 2.5'),
    (lambda: sample_times(10**12), 'samples must be an integer in [2, 100000]'),
    (lambda: gimbal_family(None, 0.1), 'lock must be a GimbalLock'),
    (lambda: RotationSpline([0.0, 1e-300], np.stack([np.eye(3)] * 2)),
     'times must be at least 1e-09 s apart'),
    (lambda: check_rotation(np.diag([1e300, 1.0, 1.0])),
     'matrix is not orthonormal: an entry of magnitude 1e+300'),
])
def test_api_functions_raise_value_error_naming_the_argument(call, message):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        with pytest.raises(ValueError) as error:
            call()
    assert not caught, [str(w.message) for w in caught]
    assert str(error.value).startswith(message), str(error.value)
    assert len(str(error.value)) < 400


def test_a_huge_quaternion_is_normalized_without_overflow():
    result = served(start=(1e300, 1e300, 0.0, 0.0))
    assert np.allclose(result.quaternions[0], (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0))
    assert 'had norm 1.41421e+300 and was normalized' in result.message
