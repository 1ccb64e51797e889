"""
plan() under random and hostile requests: it never raises, and what it serves is finite.

Every field of a PlanRequest is drawn from a mix of sensible values and what a careless or
hostile caller sends: wrong types, wrong shapes, NaN, inf, tiny and huge numbers, Python ints
beyond float range, ragged lists.  The examples are the project's derandomized hypothesis
profile (test/conftest.py), so every run, CI's too, draws the same ones.
"""

import math
import warnings

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
from so3_interp.comparison.candidates import PARAMETERIZATIONS
from so3_interp.paths.lines import COMBINATIONS, TRANSITIONS
from so3_interp.paths.metrics import NORMS
from so3_interp.planner import Plan, plan, PlanRequest
from so3_interp.trajectory.timing import PROFILES

#: The fields of a served Plan that hold numbers, every one of which must be finite.
NUMERIC_FIELDS = ('t', 'quaternions', 'positions', 'angles', 'distances', 'tau',
                  'angular_velocity', 'angular_acceleration', 'linear_velocity',
                  'linear_acceleration', 'duration', 's', 'peak_angular_velocity',
                  'peak_angular_acceleration', 'peak_angular_jerk', 'peak_angle_rates',
                  'peak_angle_accelerations', 'knots')

extreme_floats = st.sampled_from([0.0, -0.0, 1e-320, 5e-324, 1e-300, 1e-12, 1e-9, 1e-6, 0.5,
                                  1.0, 2.0, 1e6, 1e12, 1e300, 1.7e308, -1.0, -1e-300, -1e300,
                                  math.nan, math.inf, -math.inf])
garbage = st.one_of(st.none(), st.booleans(), st.text(max_size=5),
                    st.sampled_from([10**400, -10**400, 2**1100, [], [[]], {}, object(),
                                     complex(1, 1), b'1', [1.0], (1.0, 2.0)]))
number = st.one_of(extreme_floats, st.floats(allow_nan=True, allow_infinity=True),
                   st.integers(-3, 10**6), garbage)
component = st.one_of(st.floats(-2.0, 2.0), extreme_floats, st.sampled_from([10**400, 3]))
quaternion = st.one_of(
    st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
        lambda q: math.hypot(*q) > 1e-3),
    st.lists(component, min_size=4, max_size=4),
    st.lists(component, min_size=0, max_size=6),
    st.sampled_from([[0.0, 0.0, [0.0], 1.0], 'xyzw', None, [[0.0, 0.0, 0.0, 1.0]]]))
valid_quaternion = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
    lambda q: math.hypot(*q) > 1e-3)


position = st.one_of(st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3),
                     st.lists(component, min_size=3, max_size=3),
                     st.lists(component, min_size=0, max_size=4), garbage)


def mostly(good, bad, odds: int = 30):
    """Draw from ``good``, and from ``bad`` about once in ``odds`` draws."""
    # Not 0 nor the top: hypothesis draws the ends of an integer range far more often.
    return st.integers(0, odds - 1).flatmap(lambda k: bad if k == odds // 2 else good)


def choice_of(allowed):
    """Mostly one of the ``allowed`` strings, now and then garbage or a near miss."""
    return mostly(st.sampled_from(allowed),
                  st.one_of(garbage, st.sampled_from(['', 'zyz', 'SSSS', ' 1'])))


times = st.one_of(
    st.lists(st.floats(0.0, 10.0), min_size=0, max_size=5).map(sorted),
    st.lists(st.one_of(extreme_floats, st.floats(0.0, 1e-8)), min_size=0, max_size=5),
    st.lists(st.floats(0.0, 1e-6), min_size=2, max_size=4).map(sorted))
requests = st.builds(
    PlanRequest,
    start=mostly(valid_quaternion, quaternion, 8), goal=mostly(valid_quaternion, quaternion, 8),
    parameterization=choice_of(PARAMETERIZATIONS + ('spline',)),
    combination=choice_of(COMBINATIONS + ('best',)),
    transition=choice_of(TRANSITIONS + ('best',)),
    samples=mostly(st.integers(2, 40), st.one_of(st.integers(-2, 3), st.just(40.0), number)),
    norm=choice_of(NORMS),
    tolerance=mostly(st.sampled_from([0.0, 0.1, 10.0]), number),
    start_position=mostly(st.just((0.0, 0.0, 0.0)), position),
    goal_position=mostly(st.just((1.0, 2.0, 3.0)), position),
    timing=choice_of(PROFILES),
    duration=mostly(st.floats(1e-3, 10.0), number, 8),
    max_angular_velocity=mostly(st.sampled_from([0.0, 1.0]), number, 8),
    max_angular_acceleration=mostly(st.sampled_from([0.0, 2.0]), number, 8),
    lock_tolerance=mostly(st.just(1e-6), number),
    waypoints=mostly(st.one_of(st.just(()), st.lists(mostly(valid_quaternion, quaternion),
                                                     max_size=3)), garbage, 10),
    times=mostly(st.one_of(st.just(()), st.just(()), times), garbage, 10),
    waypoint_positions=mostly(st.just(()), st.one_of(st.lists(position, max_size=3), garbage),
                              10))


def planned(request: PlanRequest) -> Plan:
    """Run plan() and return its answer; fail if it raised or let any warning out."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        result = plan(request)
    assert not caught, [str(w.message) for w in caught]
    return result


def check_answer(result: Plan) -> None:
    """Assert what every answer must be: a level, a one-line reason, finite when served."""
    assert result.level in ('OK', 'WARN', 'ERROR')
    assert result.message and '\n' not in result.message
    assert 'internal error' not in result.message, result.message
    if result.ok:
        for name in NUMERIC_FIELDS:
            value = getattr(result, name)
            assert value is None or np.all(np.isfinite(value)), (name, value)
        assert len(result.quaternions) >= 2
        assert np.allclose(np.linalg.norm(result.quaternions, axis=1), 1.0)
        assert result.duration > 0
    else:
        assert len(result.quaternions) == 0 and len(result.tau) == 0
        assert dict(result.report)['error'] == result.message


@settings(max_examples=800)
@given(requests)
def test_any_request_gets_an_answer_and_a_served_plan_is_finite(request):
    check_answer(planned(request))


@settings(max_examples=150)
@given(start=valid_quaternion, goal=valid_quaternion,
       parameterization=st.sampled_from(PARAMETERIZATIONS + ('spline',)),
       timing=st.sampled_from(PROFILES),
       duration=st.sampled_from([1e-6, 1e-3, 1.0, 86400.0]),
       velocity=st.sampled_from([0.0, 1e-6, 1e-3, 1.0, 1e6]),
       acceleration=st.sampled_from([0.0, 1e-6, 1e-3, 1.0, 1e6]),
       waypoints=st.lists(valid_quaternion, max_size=2))
def test_requests_at_the_documented_bounds_are_served_finite_or_refused_by_name(
        start, goal, parameterization, timing, duration, velocity, acceleration, waypoints):
    # Every number here is inside its documented range: a refusal must name the limit that
    # cannot be met (or the timing it needs), never be an internal error.
    result = planned(PlanRequest(
        start=start, goal=goal, parameterization=parameterization, samples=20, timing=timing,
        duration=duration, max_angular_velocity=velocity,
        max_angular_acceleration=acceleration, waypoints=waypoints))
    check_answer(result)
    if not result.ok:
        assert 'max_angular' in result.message or 'timing' in result.message, result.message
