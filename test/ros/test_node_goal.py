"""
The node's ~/goal with real rclpy: goals planned from the commanded state, latest first.

Reuses the harness of test_node (its fixture ``ros``; ``context`` is conftest's), so it runs
and skips where that module does.  A goal that takes over a motion across processes, checked
sample by sample for continuity: test_node_goal_process.py.
"""

import math
import time

import numpy as np
import pytest

from test_node import (quaternion, report_values, request, ros,  # noqa: F401
                       same_rotation, stamp_ns, THESIS_GOAL, THESIS_START)

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: I100
from geometry_msgs.msg import PoseArray, PoseStamped, QuaternionStamped, Vector3Stamped
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from so3_interp.planner import plan, PlanRequest
from so3_interp.ros import channel
from so3_interp.ros.commanded import TAKEOVER_LEAD
from trajectory_msgs.msg import MultiDOFJointTrajectory

NS_PER_S = 1_000_000_000
#: Transient local with room for every message of a test (the node's writers keep one).
KEEP = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                  durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: A channel that can take over a motion: time-optimal on the geodesic.
ONLINE = {'timing': 'optimal', 'max_angular_velocity': 1.0, 'max_angular_acceleration': 2.0}
IDENTITY = (0.0, 0.0, 0.0, 1.0)


def about(axis, angle: float) -> tuple:
    """Return the quaternion (x, y, z, w) of ``angle`` rad about the unit ``axis``."""
    s = math.sin(angle / 2.0)
    return tuple(float(a) * s for a in axis) + (math.cos(angle / 2.0),)


def goal_message(q, frame: str = '', stamp=(0, 0), position=(0.0, 0.0, 0.0)) -> PoseStamped:
    """Build a ~/goal: a stamped pose with orientation ``q`` (x, y, z, w)."""
    message = PoseStamped()
    message.header.frame_id = frame
    message.header.stamp.sec, message.header.stamp.nanosec = stamp
    o = message.pose.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in q)
    p = message.pose.position
    p.x, p.y, p.z = (float(v) for v in position)
    return message


def numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split()])


def vector(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


class Goals:
    """A channel's topics, subscribed, and a publisher to its ~/goal."""

    def __init__(self, harness, profile: str = '') -> None:
        prefix = f'{profile}/' if profile else ''
        self.ros = harness
        self.reports = harness.subscribe(DiagnosticArray, prefix + 'report', KEEP)
        self.paths = harness.subscribe(PoseArray, prefix + 'path', KEEP)
        self.trajectories = harness.subscribe(MultiDOFJointTrajectory, prefix + 'trajectory',
                                              KEEP)
        self.orientations = harness.subscribe(QuaternionStamped, prefix + 'orientation')
        self.rates = harness.subscribe(Vector3Stamped, prefix + 'angular_velocity')
        self.publisher = harness.client.create_publisher(PoseStamped,
                                                         harness.topic(prefix + 'goal'), 10)
        names = [harness.topic(prefix + name) for name in
                 ('report', 'path', 'trajectory', 'orientation', 'angular_velocity')]
        assert harness.spin_until(lambda: self.publisher.get_subscription_count() > 0 and all(
            harness.client.count_publishers(name) and harness.node.count_subscribers(name)
            for name in names)), 'the node does not subscribe to ~/goal or publish its topics'

    def publish(self, message: PoseStamped) -> None:
        self.publisher.publish(message)

    def report(self, count: int) -> DiagnosticArray:
        """Wait for the ``count``-th report; return it."""
        assert self.ros.spin_until(lambda: len(self.reports) >= count), 'no report'
        return self.reports[count - 1]

    def stream_until(self, stamp: int) -> None:
        """Wait until the stream has sent the sample stamped ``stamp`` (ns) on both topics."""
        assert self.ros.spin_until(lambda: any(stamp_ns(m.header) == stamp
                                               for m in self.orientations)
                                   and any(stamp_ns(m.header) == stamp for m in self.rates),
                                   timeout=15.0), 'the stream did not reach its end'


def last_stamp(trajectory: MultiDOFJointTrajectory) -> int:
    point = trajectory.points[-1]
    return stamp_ns(trajectory.header) + point.time_from_start.sec * NS_PER_S \
        + point.time_from_start.nanosec


def trajectory_stamps(trajectory: MultiDOFJointTrajectory) -> list:
    t0 = stamp_ns(trajectory.header)
    return [t0 + p.time_from_start.sec * NS_PER_S + p.time_from_start.nanosec
            for p in trajectory.points]


def check_served(report: DiagnosticArray, name: str = 'so3_interp: goal') -> dict:
    status = report.status[0]
    assert status.name == name
    assert status.level == DiagnosticStatus.OK, status.message
    return report_values(report)


# --- goals from rest ---------------------------------------------------------------------

def test_a_goal_from_rest_is_planned_and_reported_with_its_echo(ros):  # noqa: F811
    ros.start(samples=20, stream='burst', frame_id='odom', **ONLINE)
    goals = Goals(ros)
    goal = about((0.0, 0.0, 1.0), 1.2)
    before = ros.node.get_clock().now().nanoseconds
    goals.publish(goal_message(goal, frame='odom', stamp=(5, 6), position=(1.0, 2.0, 3.0)))
    report = goals.report(1)
    values = check_served(report)
    takeover = stamp_ns(report.header)
    assert report.header.frame_id == 'odom'
    assert before + TAKEOVER_LEAD * NS_PER_S <= takeover
    expected = plan(PlanRequest(start=IDENTITY, goal=goal, samples=20,
                                goal_position=(1.0, 2.0, 3.0), **ONLINE))
    assert {k: values[k] for k, _ in expected.report} == dict(expected.report)
    assert (values['request_stamp'], values['request_frame']) == ('5.000000006', 'odom')
    assert values['takeover_time'] == f'{takeover // NS_PER_S}.{takeover % NS_PER_S:09d}'
    assert numbers(values['takeover_orientation']).tolist() == list(IDENTITY)
    assert numbers(values['takeover_angular_velocity']).tolist() == [0.0] * 3
    assert numbers(values['takeover_angular_acceleration']).tolist() == [0.0] * 3
    assert 0.0 < float(values['planning_time']) < 1.0
    assert 0.0 <= float(values['waiting_time']) < 1.0
    assert values['goals_dropped'] == '0'
    # Published as a service call's plan is: from the takeover on, arriving at the goal.
    assert ros.spin_until(lambda: goals.paths and goals.trajectories
                          and len(goals.orientations) == 20 and len(goals.rates) == 20)
    trajectory = goals.trajectories[-1]
    assert stamp_ns(trajectory.header) == takeover and trajectory.header.frame_id == 'odom'
    np.testing.assert_allclose([quaternion(p.transforms[0].rotation) for p in trajectory.points],
                               expected.quaternions, rtol=0, atol=1e-12)
    assert [stamp_ns(m.header) for m in goals.orientations] == trajectory_stamps(trajectory)
    assert same_rotation(quaternion(goals.paths[-1].poses[-1].orientation), goal)
    assert vector(goals.paths[-1].poses[-1].position).tolist() == [1.0, 2.0, 3.0]
    assert vector(goals.rates[-1].vector).tolist() == [0.0] * 3


def test_a_profiles_goal_is_planned_with_its_parameters_on_its_topics(ros):  # noqa: F811
    ros.start(samples=10, stream='off', profiles=['fast'],
              **{'fast.samples': 15, 'fast.timing': 'optimal',
                 'fast.max_angular_velocity': 2.0, 'fast.max_angular_acceleration': 4.0})
    plain = ros.subscribe(DiagnosticArray, 'report', KEEP)
    goals = Goals(ros, 'fast')
    goal = about((1.0, 0.0, 0.0), 0.8)
    goals.publish(goal_message(goal))
    values = check_served(goals.report(1), 'so3_interp: fast/goal')
    assert values['samples'] == '15' and values['timing'] == 'optimal'
    assert float(values['peak_angular_velocity']) <= 2.0 * (1 + 1e-9)
    assert values['request_frame'] == '' and goals.reports[0].header.frame_id == 'map'
    assert ros.spin_until(lambda: goals.paths)
    assert len(goals.paths[-1].poses) == 15
    assert same_rotation(quaternion(goals.paths[-1].poses[-1].orientation), goal)
    ros.spin_for(0.2)
    assert plain == [], "a profile's goal was reported on ~/report"


def test_the_initial_orientation_is_where_the_first_goal_starts(ros):  # noqa: F811
    # An integer array, as -p initial_orientation:=[0, 0, 2, 0] gives: normalized when used.
    node = ros.start(samples=10, stream='off', duration=0.05, initial_orientation=[0, 0, 2, 0])
    assert node.get_parameter('initial_orientation').value == [0.0, 0.0, 2.0, 0.0]
    refused = node.set_parameters([Parameter('initial_orientation',
                                             value=[0.0, 0.0, 0.0, 0.0])])[0]
    assert not refused.successful and 'initial_orientation must be a quaternion' in \
        refused.reason
    goals = Goals(ros)
    goals.publish(goal_message(IDENTITY))
    values = check_served(goals.report(1))
    assert numbers(values['takeover_orientation']).tolist() == [0.0, 0.0, 1.0, 0.0]
    assert ros.spin_until(lambda: goals.paths)
    poses = goals.paths[-1].poses
    assert quaternion(poses[0].orientation).tolist() == [0.0, 0.0, 1.0, 0.0]
    assert same_rotation(quaternion(poses[-1].orientation), IDENTITY)
    # Once there is a plan, the parameter no longer matters: the next goal starts where the
    # last plan ended (at rest: 0.05 s with timing linear, over).
    ros.spin_for(0.1)
    assert node.set_parameters([Parameter('initial_orientation',
                                          value=[1.0, 0.0, 0.0, 0.0])])[0].successful
    goals.publish(goal_message(THESIS_GOAL))
    values = check_served(goals.report(2))
    assert same_rotation(numbers(values['takeover_orientation']), IDENTITY)


def test_a_service_call_after_a_goal_preempts_it_and_the_next_goal_starts_from_it(
        ros):  # noqa: F811
    ros.start(samples=11, stream='realtime', **ONLINE)
    goals = Goals(ros)
    goals.publish(goal_message(about((0.0, 0.0, 1.0), 1.5)))
    check_served(goals.report(1))
    assert ros.spin_until(lambda: len(goals.orientations) >= 3, timeout=5.0)
    response = ros.call(request())  # at rest at its own start, stamped now
    poses = response.plan.poses
    assert len(poses) == 11
    assert goals.report(2).status[0].name == 'so3_interp: interpolate'
    service = [stamp_ns(p.header) for p in poses]
    goals.stream_until(service[-1])
    stamps = [stamp_ns(m.header) for m in goals.orientations]
    first = stamps.index(service[0])
    assert 3 <= first < 11, 'the goal was not in motion, or not cut short'
    assert stamps[first:] == service, 'the goal stream went on after the service plan began'
    np.testing.assert_allclose(quaternion(goals.orientations[first].quaternion), THESIS_START,
                               rtol=0, atol=1e-12)
    # The service plan is the commanded motion now: at rest at its goal, as it has ended.
    ros.spin_for(0.05)
    goals.publish(goal_message(IDENTITY))
    values = check_served(goals.report(3))
    assert same_rotation(numbers(values['takeover_orientation']), THESIS_GOAL)
    assert numbers(values['takeover_angular_velocity']).tolist() == [0.0] * 3


# --- taking over a motion ----------------------------------------------------------------

def test_a_goal_in_motion_takes_over_at_the_takeover_time(ros):  # noqa: F811
    ros.start(samples=40, stream='realtime', **ONLINE)
    goals = Goals(ros)
    goals.publish(goal_message(about((0.0, 0.0, 1.0), 1.5)))
    check_served(goals.report(1))
    assert ros.spin_until(lambda: len(goals.orientations) >= 10, timeout=5.0)
    second = about((1.0, 0.0, 0.0), 0.7)
    goals.publish(goal_message(second))
    values = check_served(goals.report(2))
    takeover = stamp_ns(goals.reports[1].header)
    assert np.linalg.norm(numbers(values['takeover_angular_velocity'])) > 0.1
    assert ros.spin_until(lambda: len(goals.trajectories) == 2)
    first, new = goals.trajectories
    goals.stream_until(last_stamp(new))
    stamps = [stamp_ns(m.header) for m in goals.orientations]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    old = [t for t in stamps if t < takeover]
    assert old == [t for t in trajectory_stamps(first) if t < takeover]
    assert stamps[len(old):] == trajectory_stamps(new)
    assert stamps[len(old)] == takeover
    # The new plan starts at the takeover state; the stream's last sample is at the goal.
    np.testing.assert_allclose(quaternion(new.points[0].transforms[0].rotation),
                               numbers(values['takeover_orientation']), rtol=0, atol=1e-15)
    assert same_rotation(quaternion(goals.orientations[-1].quaternion), second)


@pytest.mark.parametrize('served', [True, False], ids=['served', 'refused'])
def test_a_slow_plan_lets_no_old_sample_past_the_takeover(ros, monkeypatch,  # noqa: F811
                                                          served):
    ros.start(samples=40, stream='realtime', **ONLINE)
    goals = Goals(ros)
    goals.publish(goal_message(about((0.0, 0.0, 1.0), 1.5)))
    check_served(goals.report(1))
    assert ros.spin_until(lambda: len(goals.orientations) >= 5 and goals.trajectories,
                          timeout=5.0)
    first = goals.trajectories[0]

    def slow(request):
        time.sleep(0.25)  # many samples of the first motion fall due meanwhile
        return plan(request)

    monkeypatch.setattr(channel, 'plan', slow)
    goals.publish(goal_message(about((1.0, 0.0, 0.0), 0.7) if served else (0.0,) * 4))
    report = goals.report(2)
    takeover = stamp_ns(report.header)
    assert float(report_values(report)['planning_time']) >= 0.25
    if served:
        check_served(report)
        assert ros.spin_until(lambda: len(goals.trajectories) == 2)
        goals.stream_until(last_stamp(goals.trajectories[1]))
        expected = [t for t in trajectory_stamps(first) if t < takeover] \
            + trajectory_stamps(goals.trajectories[1])
    else:
        assert report.status[0].level == DiagnosticStatus.ERROR
        # Held while it was planned, then let go on: none of its samples is lost.
        goals.stream_until(last_stamp(first))
        expected = trajectory_stamps(first)
    ros.spin_for(0.1)
    assert [stamp_ns(m.header) for m in goals.orientations] == expected
    assert [stamp_ns(m.header) for m in goals.rates] == expected


def test_goals_faster_than_planned_only_the_latest_is_planned(ros):  # noqa: F811
    ros.start(samples=20, stream='off', **ONLINE)
    goals = Goals(ros)
    targets = [about((0.0, 0.0, 1.0), 0.2 * (k + 1)) for k in range(5)]
    for k, target in enumerate(targets):
        goals.publish(goal_message(target, stamp=(k + 1, 0)))
    time.sleep(0.3)  # all five wait in the node's reader before it spins
    values = check_served(goals.report(1))
    assert values['request_stamp'] == '5.000000000'
    assert values['goals_dropped'] == '4'
    assert ros.spin_until(lambda: goals.paths)
    assert same_rotation(quaternion(goals.paths[-1].poses[-1].orientation), targets[-1])
    ros.spin_for(0.3)
    assert len(goals.reports) == 1, [report_values(r)['request_stamp'] for r in goals.reports]
    goals.publish(goal_message(targets[0], stamp=(6, 0)))
    values = check_served(goals.report(2))
    assert values['request_stamp'] == '6.000000000' and values['goals_dropped'] == '4'


# --- refusals ----------------------------------------------------------------------------

@pytest.mark.parametrize('bad, reason', [
    (goal_message((0.0, 0.0, 0.0, 0.0)), 'zero length'),
    (goal_message((0.0, math.nan, 0.0, 1.0)), 'finite'),
    (goal_message((0.0, math.inf, 0.0, 1.0)), 'finite'),
    (goal_message(IDENTITY, frame='odom'),
     "goal frame 'odom' and the current motion's frame 'map' differ"),
], ids=['zero', 'nan', 'inf', 'frame'])
def test_a_bad_goal_is_refused_and_the_motion_goes_on_as_it_was(ros, bad, reason):  # noqa: F811
    ros.start(samples=20, stream='realtime', **ONLINE)
    goals = Goals(ros)
    goals.publish(goal_message(about((0.0, 1.0, 0.0), 1.2), frame='map'))
    check_served(goals.report(1))
    assert ros.spin_until(lambda: len(goals.orientations) >= 4 and goals.trajectories,
                          timeout=5.0)
    bad.header.stamp.sec = 9
    goals.publish(bad)
    report = goals.report(2)
    status = report.status[0]
    assert status.level == DiagnosticStatus.ERROR and status.name == 'so3_interp: goal'
    assert reason in status.message, status.message
    values = report_values(report)
    assert values['error'] == status.message and values['request_stamp'] == '9.000000000'
    # The stream of the first goal goes on to its end, sample for sample; nothing else came.
    first = goals.trajectories[0]
    goals.stream_until(last_stamp(first))
    ros.spin_for(0.1)
    assert [stamp_ns(m.header) for m in goals.orientations] == trajectory_stamps(first)
    assert len(goals.paths) == len(goals.trajectories) == 1
    # The commanded motion is the first goal's still, and the next good goal is served.
    goals.publish(goal_message(IDENTITY))
    values = check_served(goals.report(3))
    assert same_rotation(numbers(values['takeover_orientation']), about((0.0, 1.0, 0.0), 1.2))


def test_a_moving_state_on_a_channel_that_starts_at_rest_is_refused(ros):  # noqa: F811
    node = ros.start(samples=20, stream='realtime', **ONLINE)
    goals = Goals(ros)
    goals.publish(goal_message(about((0.0, 0.0, 1.0), 1.2)))
    check_served(goals.report(1))
    assert ros.spin_until(lambda: len(goals.orientations) >= 4 and goals.trajectories,
                          timeout=5.0)
    assert all(r.successful for r in node.set_parameters([
        Parameter('timing', value='linear'), Parameter('max_angular_acceleration', value=0.0)]))
    goals.publish(goal_message(IDENTITY))
    status = goals.report(2).status[0]
    assert status.level == DiagnosticStatus.ERROR
    assert 'needs timing optimal: timing linear starts at rest' in status.message
    first = goals.trajectories[0]
    goals.stream_until(last_stamp(first))
    assert [stamp_ns(m.header) for m in goals.orientations] == trajectory_stamps(first)
    # At rest at its end, any timing plans a goal.
    goals.publish(goal_message(IDENTITY))
    values = check_served(goals.report(3))
    assert values['timing'] == 'linear'
    assert same_rotation(numbers(values['takeover_orientation']), about((0.0, 0.0, 1.0), 1.2))
