"""
The node's messages, filled from a plan: poses, ~/trajectory, the stream's samples, ~/report.

Needs the message packages (not rclpy).  Messages the node answers with again and again are
filled in place: refilling costs a fifth of building anew (see doc/benchmarks.md).
"""

import array
import gc
from typing import Any, Callable, Iterator, List, Tuple

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (PoseStamped, Quaternion, QuaternionStamped, Transform, Twist,
                               Vector3, Vector3Stamped)
import numpy as np
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from .schedule import stamps
from ..planner import Plan

LEVELS = {'OK': DiagnosticStatus.OK, 'WARN': DiagnosticStatus.WARN,
          'ERROR': DiagnosticStatus.ERROR}


#: A fill calls ``between()`` before each block of this many messages: at 100,000 samples a
#: fill takes seconds, and the node must be able to stop it (Ctrl-C) within a fraction.  The
#: samples are turned into Python floats a block at a time too: ``tolist()`` of all 100,000
#: holds the GIL for tens of milliseconds, which the stream's thread would wait for.
BLOCK = 10_000


def _nothing() -> None:
    pass


def _blocks(messages: list, size: int, make: Callable[[], Any],
            between: Callable[[], None]) -> Iterator[Tuple[int, int]]:
    """
    Resize ``messages`` to ``size`` block by block; yield each block's (first, stop).

    Cut to ``size`` at once, or extended with new ``make()`` ones a block at a time, after
    ``between()``: building messages costs as much as filling them.  New messages are taken
    out of the cyclic garbage collector's walk (``gc.freeze``): the node keeps them for good,
    as buffers that grow to the largest N asked, and walked by every full collection, 100,000
    poses made each such pause about 0.1 s, during which no other thread runs (measured).
    Frozen, they are still freed by reference counting when a buffer shrinks.
    """
    del messages[size:]
    for first in range(0, size, BLOCK):
        between()
        stop = min(first + BLOCK, size)
        if len(messages) < stop:
            messages.extend(make() for _ in range(stop - len(messages)))
            gc.freeze()
        yield first, stop


def _columns(values: np.ndarray, first: int, stop: int) -> List[List[float]]:
    """
    Return rows ``first`` to ``stop`` of ``values`` (N, k) as k lists of floats, one a column.

    Columns, not rows: a list per row would be 10,000 objects for the collector to track and
    walk, each block; floats are not tracked.
    """
    return values[first:stop].T.tolist()


def fill_poses(poses: List[PoseStamped], result: Plan, frame: str, secs: List[int],
               nanosecs: List[int], between: Callable[[], None] = _nothing
               ) -> List[PoseStamped]:
    """
    Write the samples into ``poses`` (resized to N), in ``frame``, stamped secs/nanosecs.

    Filling messages in place costs a fifth of building new ones (for 100 poses 0.12 ms
    against 0.57 ms), and the node answers every request with N of them.  ``between()`` is
    called before each block of BLOCK poses; what it raises ends the fill.
    """
    for first, stop in _blocks(poses, len(secs), PoseStamped, between):
        for message, x, y, z, w, px, py, pz, sec, nanosec in zip(
                poses[first:stop], *_columns(result.quaternions, first, stop),
                *_columns(result.positions, first, stop), secs[first:stop], nanosecs[first:stop]):
            header = message.header
            header.frame_id = frame
            stamp = header.stamp
            stamp.sec, stamp.nanosec = sec, nanosec
            pose = message.pose
            position = pose.position
            position.x, position.y, position.z = px, py, pz
            orientation = pose.orientation
            orientation.x, orientation.y, orientation.z, orientation.w = x, y, z, w
    return poses


def sample_header(frame: str, sec: int, nanosec: int) -> Header:
    """Make the header of one streamed sample."""
    header = Header(frame_id=frame)
    header.stamp.sec, header.stamp.nanosec = sec, nanosec
    return header


def orientation_message(header: Header, q: List[float]) -> QuaternionStamped:
    """Make the ~/orientation message of one sample: its quaternion (x, y, z, w)."""
    x, y, z, w = q
    return QuaternionStamped(header=header, quaternion=Quaternion(x=x, y=y, z=z, w=w))


def rate_message(header: Header, omega: List[float]) -> Vector3Stamped:
    """Make the ~/angular_velocity message of one sample: omega (rad/s)."""
    x, y, z = omega
    return Vector3Stamped(header=header, vector=Vector3(x=x, y=y, z=z))


def fill_trajectory(message: MultiDOFJointTrajectory, result: Plan, header: Header,
                    joint: str, between: Callable[[], None] = _nothing
                    ) -> MultiDOFJointTrajectory:
    """
    Write the ~/trajectory message in place: one joint, N points with pose, twists, time.

    The transform is the position line and the orientation; the velocities are the position
    line's and the angular velocity, both in the plan's frame; the accelerations are their
    rates.  In place, as :func:`fill_poses`: refilling 100 points costs 0.24 ms, building
    them 1.36 ms.  ``between()`` is called before each block of BLOCK points.
    """
    message.header = header
    message.joint_names = [joint]
    secs, nanosecs = stamps(0, result.tau)
    columns = (result.quaternions, result.positions, result.linear_velocity,
               result.linear_acceleration, result.angular_velocity, result.angular_acceleration)
    points = message.points
    for first, stop in _blocks(points, len(secs), _new_point, between):
        values = [value for column in columns for value in _columns(column, first, stop)]
        for (point, x, y, z, w, px, py, pz, vx, vy, vz, ax, ay, az, wx, wy, wz, bx, by, bz,
             sec, nanosec) in zip(points[first:stop], *values, secs[first:stop],
                                  nanosecs[first:stop]):
            transform = point.transforms[0]
            translation, rotation = transform.translation, transform.rotation
            translation.x, translation.y, translation.z = px, py, pz
            rotation.x, rotation.y, rotation.z, rotation.w = x, y, z, w
            velocity, acceleration = point.velocities[0], point.accelerations[0]
            linear, angular = velocity.linear, velocity.angular
            linear.x, linear.y, linear.z = vx, vy, vz
            angular.x, angular.y, angular.z = wx, wy, wz
            linear, angular = acceleration.linear, acceleration.angular
            linear.x, linear.y, linear.z = ax, ay, az
            angular.x, angular.y, angular.z = bx, by, bz
            elapsed = point.time_from_start
            elapsed.sec, elapsed.nanosec = sec, nanosec
    return message


def _new_point() -> MultiDOFJointTrajectoryPoint:
    return MultiDOFJointTrajectoryPoint(transforms=[Transform()], velocities=[Twist()],
                                        accelerations=[Twist()])


def report_message(name: str, result: Plan, header: Header,
                   values: Tuple[Tuple[str, str], ...] = ()) -> DiagnosticArray:
    """Make the ~/report message: one status, the plan's level, message, report rows, values."""
    status = DiagnosticStatus(
        level=LEVELS[result.level], name=name, message=result.message,
        values=[KeyValue(key=key, value=value) for key, value in result.report + values])
    return DiagnosticArray(header=header, status=[status])


def distance_message(distances: np.ndarray) -> Float64MultiArray:
    """Make the ~/distance message: d(t_i), one dimension of N samples."""
    # From the bytes: a list of 100,000 floats would hold the GIL for milliseconds.
    message = Float64MultiArray(data=array.array('d', np.ascontiguousarray(
        distances, dtype=np.float64).tobytes()))
    size = len(message.data)
    message.layout.dim = [MultiArrayDimension(label='samples', size=size, stride=size)]
    return message
