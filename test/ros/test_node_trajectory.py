"""
The node's timing with real rclpy: ~/trajectory, ~/angular_velocity, the timing parameters.

Reuses the harness of test_node (its fixture ``ros``; ``context`` is conftest's), so it runs
and skips where that module does.
"""

import time

import numpy as np
import pytest

from test_node import (LATCHED, quaternion, report_values, request,  # noqa: F401
                       ros, stamp_ns, THESIS_GOAL, THESIS_START)

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: I100
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.parameter import Parameter
from so3_interp.planner import plan, PlanRequest
from trajectory_msgs.msg import MultiDOFJointTrajectory


def vector(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def test_trajectory_carries_the_timed_plan(ros):  # noqa: F811
    ros.start(parameterization='ZYZ', samples=20, duration=2.0, timing='quintic',
              stream='off', joint_name='wrist')
    trajectories = ros.subscribe(MultiDOFJointTrajectory, 'trajectory', LATCHED)
    positions = ((1.0, 2.0, 3.0), (3.0, 2.0, -1.0))
    response = ros.call(request(frame='odom', stamp=(50, 0), positions=positions))
    assert ros.spin_until(lambda: trajectories)
    message = trajectories[-1]
    assert message.header.frame_id == 'odom' and stamp_ns(message.header) == 50 * 10**9
    assert message.joint_names == ['wrist'] and len(message.points) == 20
    expected = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, parameterization='ZYZ',
                                samples=20, timing='quintic', duration=2.0,
                                start_position=positions[0], goal_position=positions[1]))
    poses = response.plan.poses
    for i, point in enumerate(message.points):
        elapsed = point.time_from_start.sec * 10**9 + point.time_from_start.nanosec
        assert elapsed == stamp_ns(poses[i].header) - 50 * 10**9
        assert elapsed == round(expected.tau[i] * 10**9)
        (transform,), (velocity,), (acceleration,) = (point.transforms, point.velocities,
                                                      point.accelerations)
        assert np.array_equal(quaternion(transform.rotation),
                              quaternion(poses[i].pose.orientation))
        assert np.array_equal(vector(transform.translation), expected.positions[i])
        assert np.array_equal(vector(velocity.angular), expected.angular_velocity[i])
        assert np.array_equal(vector(velocity.linear), expected.linear_velocity[i])
        assert np.array_equal(vector(acceleration.angular), expected.angular_acceleration[i])
        assert np.array_equal(vector(acceleration.linear), expected.linear_acceleration[i])
    # Quintic: the trajectory starts and ends at rest.
    for point in (message.points[0], message.points[-1]):
        assert np.all(vector(point.velocities[0].angular) == 0)
        assert np.all(vector(point.velocities[0].linear) == 0)


def test_burst_streams_angular_velocity_beside_orientation(ros):  # noqa: F811
    ros.start(samples=15, stream='burst', timing='cubic', duration=3.0)
    orientations = ros.subscribe(QuaternionStamped, 'orientation')
    rates = ros.subscribe(Vector3Stamped, 'angular_velocity')
    response = ros.call(request(frame='odom', stamp=(7, 0)))
    assert ros.spin_until(lambda: len(orientations) == len(rates) == 15, timeout=3.0)
    stamps = [stamp_ns(p.header) for p in response.plan.poses]
    assert [stamp_ns(m.header) for m in rates] == [stamp_ns(m.header) for m in orientations]
    assert [stamp_ns(m.header) for m in rates] == stamps
    assert all(m.header.frame_id == 'odom' for m in rates)
    expected = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, samples=15,
                                timing='cubic', duration=3.0))
    np.testing.assert_array_equal([vector(m.vector) for m in rates], expected.angular_velocity)


def test_velocity_limit_stretches_stamps_stream_and_report(ros):  # noqa: F811
    angle = float(dict(plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL)).report)
                  ['geodesic_angle'])
    # The geodesic at constant speed: T = angle / limit, here 0.5 s, longer than 0.1 s.
    ros.start(samples=6, stream='realtime', duration=0.1, max_angular_velocity=angle / 0.5)
    rates = ros.subscribe(Vector3Stamped, 'angular_velocity')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    arrivals = []
    ros.client.create_subscription(Vector3Stamped, ros.topic('angular_velocity'),
                                   lambda m: arrivals.append(time.monotonic()), 100)
    response = ros.call(request(stamp=(10, 0)))
    stamps = [stamp_ns(p.header) for p in response.plan.poses]
    assert stamps[-1] - stamps[0] == pytest.approx(0.5e9, abs=2)
    assert ros.spin_until(lambda: len(rates) == 6 and reports, timeout=5.0)
    assert 0.3 < arrivals[-1] - arrivals[0] < 1.0  # paced over T, not over duration
    values = report_values(reports[-1])
    assert float(values['duration']) == pytest.approx(0.5, rel=1e-12)
    assert float(values['peak_angular_velocity']) == pytest.approx(angle / 0.5, rel=1e-12)
    assert float(values['peak_angular_acceleration']) < 1e-9
    assert values['timing'] == 'linear'
    speeds = np.linalg.norm([vector(m.vector) for m in rates], axis=-1)
    np.testing.assert_allclose(speeds, angle / 0.5, rtol=1e-12)


@pytest.mark.parametrize('name, value', [
    ('timing', 'smooth'), ('max_angular_velocity', -1.0), ('max_angular_acceleration', -0.5),
    ('max_angular_velocity', float('nan')), ('joint_name', ''), ('joint_name', 'a b'),
])
def test_invalid_timing_parameters_are_rejected_with_a_reason(ros, name, value):  # noqa: F811
    node = ros.start()
    old = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful and name in result.reason
    assert node.get_parameter(name).value == old


def test_timing_parameters_have_descriptors(ros):  # noqa: F811
    node = ros.start()
    timing = node.describe_parameter('timing')
    assert 'quintic' in timing.additional_constraints and timing.description
    limit = node.describe_parameter('max_angular_velocity').floating_point_range[0]
    assert limit.from_value == 0.0 and limit.to_value > 0
    assert node.describe_parameter('joint_name').description


def test_acceleration_limit_with_linear_timing_is_refused_per_request(ros):  # noqa: F811
    ros.start(stream='off', max_angular_acceleration=1.0)
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    assert len(ros.call(request()).plan.poses) == 0
    assert ros.spin_until(lambda: reports)
    status = reports[-1].status[0]
    assert status.level == DiagnosticStatus.ERROR and 'linear' in status.message


def test_refilled_trajectory_follows_each_plan_as_n_changes(ros):  # noqa: F811
    node = ros.start(stream='off', samples=12, timing='cubic')
    trajectories = ros.subscribe(MultiDOFJointTrajectory, 'trajectory')
    for count, (samples, goal) in enumerate(((12, THESIS_GOAL), (4, THESIS_START),
                                             (7, THESIS_GOAL)), start=1):
        node.set_parameters([Parameter('samples', value=samples)])
        ros.call(request(start=THESIS_START, goal=goal))
        assert ros.spin_until(lambda: len(trajectories) == count)
        points = trajectories[-1].points
        expected = plan(PlanRequest(start=THESIS_START, goal=goal, samples=samples,
                                    timing='cubic'))
        assert len(points) == samples
        np.testing.assert_array_equal([quaternion(p.transforms[0].rotation) for p in points],
                                      expected.quaternions)
        np.testing.assert_array_equal([vector(p.velocities[0].angular) for p in points],
                                      expected.angular_velocity)
