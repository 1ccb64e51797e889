"""
The node's ~/waypoints with real rclpy: a Path through many orientations, planned and published.

Reuses the harness of test_node (its fixture ``ros``; ``context`` is conftest's), so it runs
and skips where that module does.  The same Path across processes: test_node_process.py.
"""

import math
import time

import numpy as np
import pytest

from test_node import (LATCHED, quaternion, report_values, request,  # noqa: F401
                       ros, same_rotation, stamp_ns, THESIS_GOAL, THESIS_START, zyz_degrees)

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: I100
from geometry_msgs.msg import PoseArray, PoseStamped, QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Path
from so3_interp.planner import plan, PlanRequest
from std_msgs.msg import Float64MultiArray
from trajectory_msgs.msg import MultiDOFJointTrajectory

NS_PER_S = 1_000_000_000
#: The thesis pair with three orientations between: ZYZ degrees.
THESIS_WAYPOINTS = (THESIS_START, zyz_degrees(-40, 100, 20), zyz_degrees(10, 60, -90),
                    zyz_degrees(120, 30, 45), THESIS_GOAL)
POSITIONS = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.5), (2.0, 1.0, 0.5), (2.0, 2.0, 0.0),
             (3.0, 2.0, -1.0))


def path_message(quaternions=THESIS_WAYPOINTS, positions=POSITIONS, frame='', stamp=(0, 0),
                 pose_stamps=None, pose_frames=None) -> Path:
    """Build a ~/waypoints Path: one pose per quaternion (x, y, z, w), with its position."""
    message = Path()
    message.header.frame_id = frame
    message.header.stamp.sec, message.header.stamp.nanosec = stamp
    for k, (q, p) in enumerate(zip(quaternions, positions)):
        pose = PoseStamped()
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = \
            (float(v) for v in p)
        if pose_stamps is not None:
            pose.header.stamp.sec, pose.header.stamp.nanosec = divmod(pose_stamps[k], NS_PER_S)
        if pose_frames is not None:
            pose.header.frame_id = pose_frames[k]
        message.poses.append(pose)
    return message


def expected_plan(quaternions=THESIS_WAYPOINTS, positions=POSITIONS, **fields):
    """Return what planner.plan answers for the Path of ``quaternions`` and ``positions``."""
    return plan(PlanRequest(start=quaternions[0], goal=quaternions[-1],
                            waypoints=quaternions[1:-1], start_position=positions[0],
                            goal_position=positions[-1], waypoint_positions=positions[1:-1],
                            **fields))


def vector(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


class Topics:
    """Every topic the node publishes, subscribed; and a publisher to ~/waypoints."""

    def __init__(self, harness) -> None:
        self.ros = harness
        self.paths = harness.subscribe(PoseArray, 'path', LATCHED)
        self.trajectories = harness.subscribe(MultiDOFJointTrajectory, 'trajectory', LATCHED)
        self.reports = harness.subscribe(DiagnosticArray, 'report', LATCHED)
        self.distances = harness.subscribe(Float64MultiArray, 'distance')
        self.orientations = harness.subscribe(QuaternionStamped, 'orientation')
        self.rates = harness.subscribe(Vector3Stamped, 'angular_velocity')
        self.publisher = harness.client.create_publisher(Path, harness.topic('waypoints'), 10)
        # Discovery both ways: the node reads ~/waypoints, and its publishers are seen.
        names = ('path', 'trajectory', 'report', 'distance', 'orientation', 'angular_velocity')
        assert harness.spin_until(lambda: self.publisher.get_subscription_count() > 0 and all(
            harness.client.count_publishers(harness.topic(name)) for name in names)), \
            'the node does not subscribe to ~/waypoints or publish its topics'

    def publish(self, message: Path) -> None:
        self.publisher.publish(message)

    def counts(self) -> tuple:
        return tuple(len(received) for received in (
            self.paths, self.trajectories, self.reports, self.distances, self.orientations,
            self.rates))


def check_every_topic(topics: Topics, expected, t0: int, frame: str) -> None:
    """Wait for one plan on every topic and check it against the planner's ``expected``."""
    n = expected.t.size
    assert topics.ros.spin_until(lambda: topics.paths and topics.trajectories
                                 and topics.reports and topics.distances
                                 and len(topics.orientations) == n and len(topics.rates) == n,
                                 timeout=5.0)
    times = [t0 + int(x) for x in np.round(expected.tau * NS_PER_S)]
    path = topics.paths[-1]
    assert path.header.frame_id == frame and stamp_ns(path.header) == t0
    np.testing.assert_allclose([quaternion(p.orientation) for p in path.poses],
                               expected.quaternions, rtol=0, atol=1e-12)
    np.testing.assert_allclose([vector(p.position) for p in path.poses], expected.positions,
                               rtol=0, atol=1e-12)
    assert [stamp_ns(m.header) for m in topics.orientations] == times
    assert [stamp_ns(m.header) for m in topics.rates] == times
    assert all(m.header.frame_id == frame for m in topics.orientations)
    np.testing.assert_allclose([quaternion(m.quaternion) for m in topics.orientations],
                               expected.quaternions, rtol=0, atol=1e-12)
    np.testing.assert_allclose([vector(m.vector) for m in topics.rates],
                               expected.angular_velocity, rtol=0, atol=1e-12)
    trajectory = topics.trajectories[-1]
    assert trajectory.header.frame_id == frame and stamp_ns(trajectory.header) == t0
    assert [p.time_from_start.sec * NS_PER_S + p.time_from_start.nanosec
            for p in trajectory.points] == [t - t0 for t in times]
    np.testing.assert_allclose([vector(p.velocities[0].angular) for p in trajectory.points],
                               expected.angular_velocity, rtol=0, atol=1e-12)
    np.testing.assert_allclose([vector(p.transforms[0].translation)
                                for p in trajectory.points], expected.positions,
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(topics.distances[-1].data, expected.distances, rtol=0,
                               atol=1e-12)
    report = topics.reports[-1]
    assert report.header.frame_id == frame and stamp_ns(report.header) == t0
    status = report.status[0]
    assert status.name == 'so3_interp: waypoints'
    assert status.level == DiagnosticStatus.OK and status.message == expected.message
    values = report_values(report)
    assert {k: v for k, v in values.items() if not k.startswith('request_')} == \
        dict(expected.report)


# --- a Path through the thesis pair and three orientations between -----------------------

def test_waypoints_are_planned_and_published_on_every_topic(ros):  # noqa: F811
    # A velocity limit stretches the segments one by one: tau is not t * T, the stamps are tau.
    ros.start(parameterization='ZYZ', samples=40, duration=2.0, stream='burst',
              max_angular_velocity=3.0)
    topics = Topics(ros)
    topics.publish(path_message(frame='odom', stamp=(100, 5)))
    expected = expected_plan(parameterization='ZYZ', samples=40, duration=2.0,
                             max_angular_velocity=3.0)
    assert expected.level == 'OK' and expected.knots.size == 5
    assert np.max(np.abs(expected.tau - expected.t * expected.duration)) > 1e-3
    check_every_topic(topics, expected, 100 * NS_PER_S + 5, 'odom')
    values = report_values(topics.reports[-1])
    assert (values['request_stamp'], values['request_frame']) == ('100.000000005', 'odom')
    assert values['waypoints'] == '5' and values['parameterization'] == 'ZYZ'


def test_pose_stamps_are_the_knot_times(ros):  # noqa: F811
    ros.start(samples=30, stream='burst', frame_id='world')
    topics = Topics(ros)
    before = ros.node.get_clock().now().nanoseconds
    stamps = [50 * NS_PER_S + round(x * NS_PER_S) for x in (0.0, 0.5, 1.0, 2.5, 3.0)]
    topics.publish(path_message(pose_stamps=stamps))
    expected = expected_plan(samples=30, times=(0.0, 0.5, 1.0, 2.5, 3.0))
    assert ros.spin_until(lambda: topics.paths)
    t0 = stamp_ns(topics.paths[-1].header)
    assert t0 >= before  # the Path header's stamp is 0: now
    np.testing.assert_array_equal(expected.knots, (0.0, 0.5, 1.0, 2.5, 3.0))
    check_every_topic(topics, expected, t0, 'world')
    assert stamp_ns(topics.orientations[-1].header) - t0 == 3 * NS_PER_S
    values = report_values(topics.reports[-1])
    assert values['knot_times'] == '0.0 0.5 1.0 2.5 3.0'
    assert (values['request_stamp'], values['request_frame']) == ('0.000000000', '')


def test_pose_stamps_not_all_set_leave_the_knots_to_the_duration(ros):  # noqa: F811
    ros.start(parameterization='spline', samples=25, duration=1.5, stream='burst')
    topics = Topics(ros)
    topics.publish(path_message(frame='odom', stamp=(7, 0),
                                pose_stamps=[NS_PER_S, 0, 3 * NS_PER_S, 0, 0],
                                pose_frames=['odom', '', 'odom', '', '']))
    expected = expected_plan(parameterization='spline', samples=25, duration=1.5)
    assert expected.knots[-1] == pytest.approx(1.5, abs=1e-12)
    check_every_topic(topics, expected, 7 * NS_PER_S, 'odom')


def test_realtime_stream_of_waypoints_paces_the_plans_own_times(ros):  # noqa: F811
    ros.start(samples=9, stream='realtime')
    topics = Topics(ros)
    arrivals = []
    ros.client.create_subscription(QuaternionStamped, ros.topic('orientation'),
                                   lambda m: arrivals.append(time.monotonic()), 100)
    # Four segments of 0.05, 0.05, 0.05 and 0.45 s: most of the 0.6 s is in the last one.
    stamps = [round(x * NS_PER_S) + NS_PER_S for x in (0.0, 0.05, 0.1, 0.15, 0.6)]
    topics.publish(path_message(stamp=(20, 0), pose_stamps=stamps))
    expected = expected_plan(samples=9, times=(0.0, 0.05, 0.1, 0.15, 0.6))
    check_every_topic(topics, expected, 20 * NS_PER_S, 'map')
    assert 0.4 < arrivals[-1] - arrivals[0] < 1.2, np.diff(arrivals)
    last = int(np.searchsorted(expected.tau, 0.15 - 1e-9))  # the last segment's first sample
    assert arrivals[-1] - arrivals[last] > 0.3, np.diff(arrivals)


def test_two_poses_plan_as_the_service_does(ros):  # noqa: F811
    ros.start(parameterization='ZYZ', samples=20, stream='off')
    topics = Topics(ros)
    response = ros.call(request(frame='odom', stamp=(30, 0),
                                positions=(POSITIONS[0], POSITIONS[-1])))
    assert ros.spin_until(lambda: topics.paths and topics.reports)
    topics.publish(path_message((THESIS_START, THESIS_GOAL), (POSITIONS[0], POSITIONS[-1]),
                                frame='odom', stamp=(30, 0)))
    assert ros.spin_until(lambda: len(topics.paths) == 2 and len(topics.reports) == 2)
    service, waypoints = topics.paths
    assert waypoints == service
    assert [quaternion(p.orientation).tolist() for p in waypoints.poses] == \
        [quaternion(p.pose.orientation).tolist() for p in response.plan.poses]
    first, second = (report_values(r) for r in topics.reports)
    assert topics.reports[0].status[0].name == 'so3_interp: interpolate'
    assert 'request_stamp' not in first
    assert second.pop('request_stamp') == '30.000000000' and second.pop('request_frame') == 'odom'
    assert second == first


def test_service_with_spline_plans_the_geodesic_at_constant_speed(ros):  # noqa: F811
    ros.start(parameterization='spline', samples=11, stream='off')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    response = ros.call(request(stamp=(3, 0)))
    poses = response.plan.poses
    expected = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, parameterization='spline',
                                samples=11))
    geodesic = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, samples=11))
    got = np.array([quaternion(p.pose.orientation) for p in poses])
    np.testing.assert_allclose(got, expected.quaternions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got, geodesic.quaternions, rtol=0, atol=1e-9)
    assert [stamp_ns(p.header) for p in poses] == \
        [3 * NS_PER_S + round(i / 10 * NS_PER_S) for i in range(11)]
    assert ros.spin_until(lambda: reports)
    assert report_values(reports[-1])['parameterization'] == 'spline'
    assert ros.node.describe_parameter('parameterization').additional_constraints.endswith(
        'quaternion, spline')


# --- bad Paths ---------------------------------------------------------------------------

ZERO = (0.0, 0.0, 0.0, 0.0)
NAN = (0.0, math.nan, 0.0, 1.0)


@pytest.mark.parametrize('bad, reason', [
    (path_message(THESIS_WAYPOINTS[:1]), 'at least 2 poses, got 1'),
    (path_message(()), 'at least 2 poses, got 0'),
    (path_message(THESIS_WAYPOINTS[:2] + (ZERO,) + THESIS_WAYPOINTS[3:]), 'zero'),
    (path_message(THESIS_WAYPOINTS[:3] + (NAN,) + THESIS_WAYPOINTS[4:]), 'finite'),
    (path_message(frame='odom', pose_frames=['', 'odom', 'map', '', '']), 'differ'),
    (path_message(pose_stamps=[NS_PER_S * k for k in (1, 2, 2, 3, 4)]), 'strictly increasing'),
    (path_message(pose_stamps=[NS_PER_S * k for k in (5, 4, 3, 2, 1)]), 'strictly increasing'),
    (path_message(positions=POSITIONS[:1] + ((math.nan, 0.0, 0.0),) + POSITIONS[2:]),
     'finite'),
    (path_message(THESIS_WAYPOINTS * 2, POSITIONS * 2), 'samples must be an integer >= 10'),
], ids=['one pose', 'no pose', 'zero quaternion', 'nan quaternion', 'frames differ',
        'stamps repeat', 'stamps decrease', 'nan position', 'more poses than samples'])
def test_bad_path_gets_an_error_report_only_then_a_good_one_is_served(
        ros, capfd, bad, reason):  # noqa: F811
    ros.start(parameterization='ZYZ', samples=8, stream='burst')
    topics = Topics(ros)
    bad.header.stamp.sec, bad.header.frame_id = 11, bad.header.frame_id or 'base'
    topics.publish(bad)
    assert ros.spin_until(lambda: topics.reports)
    ros.spin_for(0.1)
    assert topics.counts() == (0, 0, 1, 0, 0, 0), 'a bad Path published more than its report'
    status = topics.reports[-1].status[0]
    assert status.level == DiagnosticStatus.ERROR and status.name == 'so3_interp: waypoints'
    assert reason in status.message, status.message
    values = report_values(topics.reports[-1])
    assert values == {'error': status.message, 'request_stamp': '11.000000000',
                      'request_frame': bad.header.frame_id}
    errors = [line for line in capfd.readouterr().err.splitlines() if 'ERROR' in line]
    assert len(errors) == 1 and f'waypoints refused: {status.message}' in errors[0], errors
    topics.publish(path_message(stamp=(12, 0)))
    check_every_topic(topics, expected_plan(parameterization='ZYZ', samples=8),
                      12 * NS_PER_S, 'map')
    assert len(topics.reports) == 2


def test_bad_path_leaves_a_running_stream_alone(ros):  # noqa: F811
    ros.start(samples=6, stream='realtime', duration=0.5)
    topics = Topics(ros)
    topics.publish(path_message(stamp=(40, 0)))
    assert ros.spin_until(lambda: len(topics.orientations) >= 2, timeout=5.0)
    topics.publish(path_message(THESIS_WAYPOINTS[:1]))
    assert ros.spin_until(lambda: len(topics.orientations) == 6 and len(topics.reports) == 2,
                          timeout=5.0)
    assert topics.reports[-1].status[0].level == DiagnosticStatus.ERROR
    assert all(m.header.stamp.sec >= 40 for m in topics.orientations)
    assert same_rotation(quaternion(topics.orientations[-1].quaternion), THESIS_GOAL)
