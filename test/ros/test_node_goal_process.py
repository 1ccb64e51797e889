"""
A goal that takes over a motion, across processes: the stream goes on with no jump.

The node runs as its own process (``start_node`` of test_node_process.py) with the optimal
timing and its limits; this process sends a goal, and while the node moves towards it a second
one in another direction, and checks the realtime stream it receives sample by sample.  Needs
rclpy; skipped with the reason elsewhere, which ``.ci/run`` counts as a failure.
"""

import math

import numpy as np
import pytest

from test_node import quaternion, report_values, stamp_ns  # noqa: I100
from test_node_goal import (about, goal_message, KEEP, last_stamp, numbers,
                            trajectory_stamps, vector)
from test_node_process import SETTLE, start_node  # noqa: F401

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: I100
from geometry_msgs.msg import PoseStamped, QuaternionStamped, Vector3Stamped
from trajectory_msgs.msg import MultiDOFJointTrajectory

NS_PER_S = 1_000_000_000
MAX_VELOCITY, MAX_ACCELERATION = 1.0, 2.0
#: How long the first goal's motion runs before the second goal is sent (s).
IN_MOTION = 0.4


def angle(a, b) -> float:
    """Return the rotation angle between two unit quaternions (rad), either sign."""
    return 2.0 * math.atan2(min(np.linalg.norm(a - b), np.linalg.norm(a + b)),
                            max(np.linalg.norm(a - b), np.linalg.norm(a + b)))


def accelerations(trajectory: MultiDOFJointTrajectory) -> np.ndarray:
    return np.array([vector(p.accelerations[0].angular) for p in trajectory.points])


@pytest.mark.parametrize('jerk', [0.0, 10.0], ids=['no jerk limit', 'jerk limit'])
def test_a_second_goal_in_motion_goes_on_from_the_motion_with_no_jump(
        start_node, jerk):  # noqa: F811
    ros = start_node('-p', 'timing:=optimal', '-p', f'max_angular_velocity:={MAX_VELOCITY}',
                     '-p', f'max_angular_acceleration:={MAX_ACCELERATION}', '-p',
                     f'max_angular_jerk:={jerk}', '-p', 'samples:=200')
    orientations = ros.subscribe(QuaternionStamped, 'orientation')
    rates = ros.subscribe(Vector3Stamped, 'angular_velocity')
    reports = ros.subscribe(DiagnosticArray, 'report', KEEP)
    trajectories = ros.subscribe(MultiDOFJointTrajectory, 'trajectory', KEEP)
    publisher = ros.client.create_publisher(PoseStamped, ros.topic('goal'), 10)
    names = [ros.topic(name) for name in ('orientation', 'angular_velocity', 'report',
                                          'trajectory')]
    assert ros.spin_until(lambda: publisher.get_subscription_count() > 0 and all(
        ros.client.count_publishers(name) for name in names), timeout=30.0)
    ros.spin_for(SETTLE)  # the node's writers match these readers too
    # Another direction: the second's axis is tilted 37 degrees from the first's.
    first, second = about((0.0, 0.0, 1.0), 1.5), about((0.6, 0.0, 0.8), 1.6)
    publisher.publish(goal_message(first))
    assert ros.spin_until(lambda: orientations, timeout=10.0), 'no stream of the first goal'
    ros.spin_for(IN_MOTION)
    publisher.publish(goal_message(second))
    assert ros.spin_until(lambda: len(reports) == 2 and len(trajectories) == 2, timeout=10.0)
    for report in reports:
        assert report.status[0].level == DiagnosticStatus.OK, report.status[0].message
    end = last_stamp(trajectories[1])
    assert ros.spin_until(lambda: any(stamp_ns(m.header) == end for m in orientations)
                          and any(stamp_ns(m.header) == end for m in rates), timeout=15.0)
    values = report_values(reports[1])
    takeover = stamp_ns(reports[1].header)
    assert np.linalg.norm(numbers(values['takeover_angular_velocity'])) > 0.1, \
        'the second goal did not take over a motion'

    # One stream, in the order of the stamps: the first goal's samples before the takeover,
    # then the second's from it.
    stamps = [stamp_ns(m.header) for m in orientations]
    assert [stamp_ns(m.header) for m in rates] == stamps
    old = [t for t in trajectory_stamps(trajectories[0]) if t < takeover]
    assert stamps == old + trajectory_stamps(trajectories[1])
    assert stamps[len(old)] == takeover
    q = np.array([quaternion(m.quaternion) for m in orientations])
    omega = np.array([vector(m.vector) for m in rates])
    dt = np.diff(stamps) / NS_PER_S
    turned = np.array([angle(a, b) for a, b in zip(q[:-1], q[1:])])
    assert np.all(turned <= MAX_VELOCITY * dt * (1 + 1e-6) + 1e-9), \
        f'a jump of the orientation at sample {int(np.argmax(turned - MAX_VELOCITY * dt))}'
    changed = np.linalg.norm(np.diff(omega, axis=0), axis=1)
    assert np.all(changed <= MAX_ACCELERATION * dt * (1 + 1e-6) + 1e-9), \
        f'a jump of omega at sample {int(np.argmax(changed - MAX_ACCELERATION * dt))}'
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)  # one hemisphere, across the switch
    assert angle(q[-1], np.array(second)) < 1e-9
    assert np.linalg.norm(omega[-1]) <= 1e-12
    if jerk:
        # alpha goes on too: the takeover's is the first motion's there, and the second
        # motion's first; in between the samples' alpha changes at most the jerk limit allows.
        times = np.array(trajectory_stamps(trajectories[0]))
        before = accelerations(trajectories[0])
        there = np.array([np.interp(takeover, times, before[:, k]) for k in range(3)])
        np.testing.assert_allclose(numbers(values['takeover_angular_acceleration']), there,
                                   rtol=0, atol=1e-9)
        after = accelerations(trajectories[1])
        np.testing.assert_allclose(after[0], there, rtol=0, atol=1e-9)
        alpha = np.concatenate([before[:len(old)], after])
        jumps = np.linalg.norm(np.diff(alpha, axis=0), axis=1)
        assert np.all(jumps <= jerk * dt * (1 + 1e-6) + 1e-9), \
            f'a jump of alpha at sample {int(np.argmax(jumps - jerk * dt))}'
