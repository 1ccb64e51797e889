"""The planner through K >= 2 orientations: waypoints, knot times, the spline, the report."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from so3_interp import plan, PlanRequest

#: The thesis pair and three viewpoints between them, as quaternions (x, y, z, w).
EULER = [[30, 50, 70], [-40, 100, 20], [10, 60, -90], [120, 30, 45], [70, 150, 80]]
QUATS = Rotation.from_euler('ZYZ', EULER, degrees=True).as_quat()
ALL = ('ZYZ', 'XYZ', 'ZXZ', 'geodesic', 'rotation_vector', 'quaternion', 'spline')


def _through(parameterization, **options):
    return plan(PlanRequest(QUATS[0], QUATS[-1], parameterization, waypoints=QUATS[1:-1],
                            **options))


def _same_rotation(q, r, atol=1e-12):
    return min(np.abs(q - r).max(), np.abs(q + r).max()) <= atol


@pytest.mark.parametrize('parameterization', ('ZYZ', 'XYZ', 'geodesic', 'rotation_vector',
                                              'quaternion'))
@pytest.mark.parametrize('timing, limit', [('linear', 0.0), ('quintic', 0.9),
                                           ('trapezoidal', 0.0), ('cubic', 2.0)])
def test_two_orientations_with_times_are_the_plan_without(parameterization, timing, limit):
    request = {'start': QUATS[0], 'goal': QUATS[-1], 'parameterization': parameterization,
               'timing': timing, 'max_angular_velocity': limit, 'samples': 37}
    before = plan(PlanRequest(**request, duration=2.5))
    after = plan(PlanRequest(**request, times=[10.0, 12.5]))
    assert before.level == after.level == 'OK'
    for name in ('t', 'quaternions', 'positions', 'distances', 'tau', 'angular_velocity',
                 'angular_acceleration', 'linear_velocity', 'linear_acceleration', 's'):
        np.testing.assert_allclose(getattr(after, name), getattr(before, name), rtol=0,
                                   atol=1e-12, err_msg=name)
    if before.angles is not None:
        np.testing.assert_allclose(after.angles, before.angles, rtol=0, atol=1e-12)
    assert after.duration == before.duration
    old, new = dict(before.report), dict(after.report)
    for key, value in old.items():
        if key.startswith('table.'):
            continue  # the two-orientation table; through waypoints, each segment's choice
        try:
            assert float(new[key]) == pytest.approx(float(value), rel=1e-12, abs=1e-12), key
        except ValueError:
            assert new[key] == value, key


@pytest.mark.parametrize('parameterization', ALL)
def test_every_waypoint_is_passed_at_its_knot_time(parameterization):
    result = _through(parameterization, samples=61, duration=4.0)
    assert result.level == 'OK', result.message
    assert result.knots.shape == (5,) and result.knots[0] == 0 and result.duration == 4.0
    at = [int(np.flatnonzero(result.tau == knot)[0]) for knot in result.knots]
    for index, q in zip(at, QUATS):
        assert _same_rotation(result.quaternions[index], q)
    assert np.all(np.sum(result.quaternions[1:] * result.quaternions[:-1], axis=1) >= 0)
    assert np.dot(result.quaternions[0], QUATS[0]) > 0
    assert result.quaternions.shape == (61, 4) and result.distances.shape == (61,)


def test_given_times_are_the_knots():
    result = _through('ZYZ', samples=41, times=[1.0, 2.0, 4.0, 4.5, 7.0])
    np.testing.assert_array_equal(result.knots, [0.0, 1.0, 3.0, 3.5, 6.0])
    assert set(result.knots) <= set(result.tau)
    assert dict(result.report)['knot_times'] == '0.0 1.0 3.0 3.5 6.0'


def test_without_times_the_knots_follow_the_geodesic_angles():
    result = _through('geodesic', samples=41, duration=3.0)
    rotations = Rotation.from_quat(QUATS)
    angles = (rotations[:-1].inv() * rotations[1:]).magnitude()
    np.testing.assert_allclose(np.diff(result.knots), 3.0 * angles / angles.sum(), rtol=1e-12)
    # The piecewise geodesic at one angular speed: |omega| is that speed at every sample.
    speed = angles.sum() / 3.0
    np.testing.assert_allclose(np.linalg.norm(result.angular_velocity, axis=1), speed,
                               rtol=1e-9)


def test_the_report_names_every_segment_and_waypoint():
    report = dict(_through('ZYZ', samples=41).report)
    assert report['waypoints'] == '5'
    assert set(report['sets'].split()) <= {'1', '2'} and len(report['sets'].split()) == 5
    totals = [float(report[f'segment.{k}.total']) for k in range(4)]
    assert float(report['total']) == pytest.approx(sum(totals), rel=1e-12)
    for k in range(4):
        assert report[f'segment.{k}.transition'] in {'1A1B', '1A2B', '2A1B', '2A2B'}
        assert len(report[f'segment.{k}.combination']) == 3
    assert report['locked_waypoints'] == 'none'
    assert float(report['geodesic_angle']) <= float(report['path_length'])


def test_a_locked_waypoint_is_reported_and_the_rotation_runs_through_it():
    identity = [0.0, 0.0, 0.0, 1.0]  # ZYZ's middle angle 0: only a + c is fixed
    result = plan(PlanRequest(QUATS[0], QUATS[-1], 'ZYZ', waypoints=[QUATS[1], identity],
                              samples=61))
    report = dict(result.report)
    assert report['locked_waypoints'] == '2' and report['sets'].split()[2] == 'locked'
    jump = float(report['waypoint.2.angle_jump'])
    assert 0.0 <= jump <= np.pi
    at = int(np.flatnonzero(result.tau == result.knots[2])[0])
    assert _same_rotation(result.quaternions[at], np.array(identity))
    # The angles may jump there, the rotation does not: neighbours stay close.
    steps = np.abs(np.sum(result.quaternions[1:] * result.quaternions[:-1], axis=1))
    assert np.min(steps) > 0.95


def test_linear_reports_the_jumps_and_rest_to_rest_has_none():
    linear = dict(_through('ZYZ', samples=41).report)
    quintic = dict(_through('ZYZ', samples=41, timing='quintic').report)
    spline = dict(_through('spline', samples=41).report)
    assert float(linear['largest_angular_velocity_jump']) > 0.1
    assert float(quintic['largest_angular_velocity_jump']) == 0.0
    assert float(spline['largest_angular_velocity_jump']) == 0.0


def test_the_geodesic_is_the_least_and_the_spline_lies_near_it():
    totals = {p: float(dict(_through(p, samples=81).report)['total']) for p in ALL}
    lengths = {p: float(dict(_through(p, samples=81).report)['path_length']) for p in ALL}
    assert totals['geodesic'] == 0.0
    assert all(lengths['geodesic'] <= lengths[p] + 1e-9 for p in ALL)
    assert 0 < totals['spline'] < totals['rotation_vector']


def test_waypoint_positions_are_joined_piecewise_linearly():
    positions = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0]]
    result = plan(PlanRequest(QUATS[0], QUATS[-1], 'ZYZ', waypoints=QUATS[1:-1], samples=41,
                              start_position=(0.0, 0.0, 0.0), goal_position=(0.0, 0.0, 2.0),
                              waypoint_positions=positions))
    at = [int(np.flatnonzero(result.tau == knot)[0]) for knot in result.knots]
    np.testing.assert_allclose(result.positions[at], [[0, 0, 0], *positions, [0, 0, 2]],
                               atol=1e-12)
    # Without them, the waypoints' positions lie on the line from start to goal, by time.
    plain = plan(PlanRequest(QUATS[0], QUATS[-1], 'ZYZ', waypoints=QUATS[1:-1], samples=41,
                             goal_position=(0.0, 0.0, 2.0)))
    np.testing.assert_allclose(plain.positions[:, 2], 2.0 * plain.tau / plain.duration,
                               atol=1e-12)


def test_a_repeated_and_an_antipodal_waypoint_are_a_dwell():
    waypoints = [QUATS[1], QUATS[1], -QUATS[1], QUATS[2]]
    result = plan(PlanRequest(QUATS[0], QUATS[-1], 'ZYZ', waypoints=waypoints, samples=61))
    assert result.level == 'OK', result.message
    assert np.all(np.diff(result.knots) > 0)
    assert np.all(np.isfinite(result.angular_velocity))


def test_a_non_unit_waypoint_is_normalized_with_a_warning():
    result = plan(PlanRequest(QUATS[0], QUATS[-1], 'ZYZ', waypoints=[2 * QUATS[1]], samples=21))
    assert result.level == 'WARN' and 'waypoints[0] quaternion' in result.message


@pytest.mark.parametrize('options, named', [
    ({'waypoints': [[0.0, 0.0, 0.0, 0.0]]}, 'waypoints[0] quaternion'),
    ({'waypoints': [[np.nan, 0.0, 0.0, 1.0]]}, 'waypoints[0] quaternion'),
    ({'waypoints': [[0.0, 0.0, 1.0]]}, 'waypoints[0] quaternion'),
    ({'waypoints': [QUATS[1]], 'times': [0.0, 1.0]}, 'times'),
    ({'waypoints': [QUATS[1]], 'times': [0.0, 2.0, 1.0]}, 'times'),
    ({'waypoints': [QUATS[1]], 'times': [0.0, 1.0, 1e9]}, 'times'),
    ({'waypoints': [QUATS[1], QUATS[2]], 'samples': 3}, 'samples'),
    ({'waypoints': [QUATS[1]], 'waypoint_positions': [[0.0, 0.0]]}, 'waypoint_positions'),
    ({'parameterization': 'spline', 'timing': 'quintic'}, 'timing'),
    ({'waypoints': [QUATS[1]], 'transition': '1A2B'}, 'transition'),
])
def test_bad_waypoint_requests_are_refused_naming_the_field(options, named):
    request = {'start': QUATS[0], 'goal': QUATS[-1], 'parameterization': 'ZYZ', **options}
    result = plan(PlanRequest(**request))
    assert result.level == 'ERROR' and named in result.message, result.message
    assert result.quaternions.shape == (0, 4)
