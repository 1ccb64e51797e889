"""plan() from a moving start: the request's start rates, their refusals and the report."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from so3_interp.planner import plan, PlanRequest

START = Rotation.from_euler('ZYZ', [30, 50, 70], degrees=True).as_quat()
GOAL = Rotation.from_euler('ZYZ', [70, 150, 80], degrees=True).as_quat()
LIMITS = {'timing': 'optimal', 'max_angular_velocity': 1.0, 'max_angular_acceleration': 2.0}


def request(**fields):
    return PlanRequest(**{'start': START, 'goal': GOAL, **LIMITS, **fields})


@pytest.mark.parametrize('jerk', [0.0, 10.0])
def test_leaves_in_the_start_state_and_arrives_at_rest(jerk):
    omega, alpha = np.array([0.3, -0.6, 0.2]), np.array([0.5, 0.2, -0.4])
    result = plan(request(start_angular_velocity=omega, start_angular_acceleration=alpha,
                          max_angular_jerk=jerk, samples=400))
    assert result.level == 'OK', result.message
    assert np.allclose(result.angular_velocity[0], omega, atol=1e-12)
    if jerk:
        assert np.allclose(result.angular_acceleration[0], alpha, atol=1e-6)
    assert (Rotation.from_quat(GOAL).inv()
            * Rotation.from_quat(result.quaternions[-1])).magnitude() < 1e-9
    assert np.allclose(result.angular_velocity[-1], 0.0, atol=1e-12)
    assert result.tau[0] == 0.0 and result.tau[-1] == pytest.approx(result.duration)
    assert np.max(np.linalg.norm(result.angular_velocity, axis=-1)) <= 1.0 + 1e-9
    assert result.peak_angular_acceleration <= 2.0 * (1 + 1e-9)
    report = dict(result.report)
    assert report['path'] == 'chart curve'
    assert report['start_angular_velocity'] == ' '.join(repr(float(v)) for v in omega)
    assert float(report['duration']) == result.duration
    assert float(report['max_angle_deviation']) > 0.0


def test_along_the_geodesic_the_report_names_it_and_it_does_not_stray():
    axis = (Rotation.from_quat(GOAL) * Rotation.from_quat(START).inv()).as_rotvec()
    result = plan(request(start_angular_velocity=0.5 * axis / np.linalg.norm(axis)))
    assert dict(result.report)['path'] == 'geodesic'
    assert float(dict(result.report)['max_angle_deviation']) < 1e-9
    # Faster than from rest: it is already moving towards the goal.
    assert result.duration < plan(request()).duration


def test_zero_start_rates_are_the_plan_from_rest():
    moving = plan(request(start_angular_velocity=(0.0, 0.0, 0.0),
                          start_angular_acceleration=[0, 0, 0]))
    rest = plan(request())
    assert moving.report == rest.report
    assert np.array_equal(moving.quaternions, rest.quaternions)


@pytest.mark.parametrize('fields, words', [
    ({'timing': 'quintic'}, 'needs timing optimal: timing quintic starts at rest'),
    ({'parameterization': 'ZYZ'}, 'needs parameterization geodesic or spline'),
    ({'parameterization': 'quaternion'}, 'needs parameterization geodesic or spline'),
    ({'start_angular_velocity': (2.0, 0.0, 0.0)}, 'more than max_angular_velocity 1.0'),
    ({'start_angular_acceleration': (0.0, 3.0, 0.0)}, 'more than max_angular_acceleration'),
    ({'start_angular_velocity': (math.nan, 0.0, 0.0)}, 'start_angular_velocity'),
    ({'start_angular_velocity': (1.0, 0.0)}, 'start_angular_velocity'),
    ({'start_angular_velocity': 'fast'}, 'start_angular_velocity'),
    ({'start_angular_velocity': (0.1, 0.0, 0.0), 'tolerance': 1e-6}, 'deviates'),
])
def test_refusals_name_the_reason(fields, words):
    result = plan(request(**{'start_angular_velocity': (0.1, 0.2, 0.0), **fields}))
    assert result.level == 'ERROR'
    assert words in result.message
    assert result.quaternions.shape == (0, 4)


def test_a_moving_start_needs_an_acceleration_limit():
    result = plan(request(start_angular_velocity=(0.1, 0.0, 0.0), max_angular_acceleration=0.0))
    assert result.level == 'ERROR'
    assert 'max_angular_acceleration' in result.message


def test_positions_follow_the_path_to_the_goal_position():
    result = plan(request(start_angular_velocity=(0.2, 0.1, 0.0), start_position=(0, 0, 0),
                          goal_position=(1.0, 2.0, 3.0)))
    assert np.allclose(result.positions[0], 0.0)
    assert np.allclose(result.positions[-1], (1.0, 2.0, 3.0))


WAYPOINTS = [Rotation.from_euler('ZYZ', angles, degrees=True).as_quat()
             for angles in ([-40, 100, 20], [10, 60, -90])]


def test_the_spline_leaves_its_first_waypoint_in_the_start_state():
    omega = np.array([0.2, -0.4, 0.3])
    result = plan(request(parameterization='spline', waypoints=WAYPOINTS,
                          start_angular_velocity=omega, samples=300))
    assert result.level == 'OK', result.message
    assert np.allclose(result.angular_velocity[0], omega, atol=1e-12)
    assert np.allclose(result.angular_velocity[-1], 0.0, atol=1e-12)
    assert (Rotation.from_quat(GOAL).inv()
            * Rotation.from_quat(result.quaternions[-1])).magnitude() < 1e-9
    assert np.max(np.linalg.norm(result.angular_velocity, axis=-1)) <= 1.0 * (1 + 1e-9)
    assert dict(result.report)['start_angular_velocity'] == ' '.join(
        repr(float(v)) for v in omega)
    # Through each waypoint, at its knot time.
    for waypoint, knot in zip(WAYPOINTS, result.knots[1:-1]):
        at = int(np.argmin(np.abs(result.tau - knot)))
        near = Rotation.from_quat(result.quaternions[at])
        assert (Rotation.from_quat(waypoint).inv() * near).magnitude() < 1.0 * abs(
            result.tau[at] - knot) + 1e-9


@pytest.mark.parametrize('fields, words', [
    ({'parameterization': 'geodesic', 'waypoints': WAYPOINTS}, 'needs parameterization spline'),
    ({'parameterization': 'spline', 'max_angular_jerk': 10.0}, 'on the geodesic only'),
])
def test_moving_starts_through_waypoints_that_are_refused(fields, words):
    result = plan(request(start_angular_velocity=(0.1, 0.2, 0.0), **fields))
    assert result.level == 'ERROR'
    assert words in result.message


@pytest.mark.parametrize('norm', ['1', 'angle'])
def test_the_report_measures_the_path_as_scipy_does(norm):
    result = plan(request(start_angular_velocity=(0.3, -0.2, 0.5), norm=norm))
    report = dict(result.report)
    rotations = Rotation.from_quat(result.quaternions)
    steps = (rotations[1:] * rotations[:-1].inv()).magnitude()
    assert float(report['path_length']) == pytest.approx(np.sum(steps), rel=1e-9)
    turn = (Rotation.from_quat(GOAL) * Rotation.from_quat(START).inv()).as_rotvec()
    geodesic = Rotation.from_rotvec(np.clip(result.s, 0, 1)[:, None] * turn) * \
        Rotation.from_quat(START)
    deviation = (rotations * geodesic.inv()).magnitude()
    assert float(report['max_angle_deviation']) == pytest.approx(np.max(deviation), rel=1e-9)
    if norm == 'angle':
        assert np.allclose(result.distances, deviation, atol=1e-12)


def test_a_start_acceleration_with_a_jerk_limit_on_the_spline_is_refused_by_its_name():
    result = plan(request(parameterization='spline', waypoints=WAYPOINTS, max_angular_jerk=10.0,
                          start_angular_acceleration=(0.5, 0.0, 0.0)))
    assert result.level == 'ERROR'
    assert result.message.startswith('start_angular_acceleration')
    through = plan(request(parameterization='geodesic', waypoints=WAYPOINTS,
                           start_angular_acceleration=(0.5, 0.0, 0.0)))
    assert through.message.startswith('start_angular_acceleration [0.5')
