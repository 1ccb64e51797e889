"""
The so3_interp ROS 2 node: parameters, the ~/interpolate service, ~/waypoints, topics, stream.

Only an adapter: the planner (:mod:`so3_interp.planner`) does validation, the choice, the
samples, their timing and rates; :mod:`so3_interp.ros.params` and
:mod:`so3_interp.ros.schedule` hold the parameter rules, frames, stamps, knot times and the
stream schedule.  The service callback answers first; the topics are published right after,
from a guard condition, so they never delay the response.  A Path on ~/waypoints is planned
and published through the same guard condition, as a service call without the response.
The realtime stream publishes from a thread of its own (:class:`Stream`), so a request being
planned does not hold it up.
"""

import array
from collections import deque
from dataclasses import dataclass
import threading
from typing import Any, Callable, Deque, List, Optional, Tuple

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (PoseArray, PoseStamped, QuaternionStamped, Transform, Twist,
                               Vector3, Vector3Stamped)
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
import numpy as np
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
import rclpy
from rclpy.clock import Clock
from rclpy.context import Context
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from .params import canonical, constraints, PARAMETERS, ParameterSpec, validate
from .schedule import (NS_PER_S, pose_times, refusal, resolve_frame, resolve_path_frame,
                       Schedule, stamp_text, stamps, start_time)
from ..planner import Plan, plan, PlanRequest

LEVELS = {'OK': DiagnosticStatus.OK, 'WARN': DiagnosticStatus.WARN,
          'ERROR': DiagnosticStatus.ERROR}
#: ~/path, ~/trajectory and ~/report: a late subscriber (RViz, ros2 topic echo) still gets
#: the last one.
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: ~/orientation and ~/angular_velocity keep this many messages, enough for a burst of 1000
#: samples.
STREAM_DEPTH = 1000
#: ~/waypoints: every Path is a request, none is dropped while one is planned.
WAYPOINTS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: The longest wait of the executor in :func:`spin` (s).
SPIN_TIMEOUT = 0.25


@dataclass
class Answer:
    """A served plan whose path, distances and stream are still to be published."""

    plan: Plan
    header: Header
    stream: str
    joint_name: str


@dataclass
class Report:
    """A ~/report still to be published: the plan, its header, status name and more rows."""

    plan: Plan
    header: Header
    name: str  # what asked: interpolate or waypoints
    values: Tuple[Tuple[str, str], ...] = ()  # after the plan's rows (the request's echo)


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """Describe one parameter for ROS: description, allowed values or range."""
    result = ParameterDescriptor(description=spec.description,
                                 additional_constraints=constraints(spec),
                                 dynamic_typing=spec.dynamic_typing)
    if isinstance(spec.default, int):
        result.integer_range = [IntegerRange(from_value=spec.low, to_value=spec.high, step=1)]
    elif isinstance(spec.default, float):
        result.floating_point_range = [
            FloatingPointRange(from_value=spec.low, to_value=spec.high, step=0.0)]
    return result


def _resize(messages: list, size: int, make: Callable[[], Any]) -> list:
    """Cut ``messages`` to ``size`` in place, or extend it with new ``make()`` ones."""
    del messages[size:]
    messages.extend(make() for _ in range(size - len(messages)))
    return messages


def fill_poses(poses: List[PoseStamped], result: Plan, frame: str, secs: List[int],
               nanosecs: List[int]) -> List[PoseStamped]:
    """
    Write the samples into ``poses`` (resized to N), in ``frame``, stamped secs/nanosecs.

    Filling messages in place costs a fifth of building new ones (for 100 poses 0.12 ms
    against 0.57 ms), and the node answers every request with N of them.
    """
    _resize(poses, len(secs), PoseStamped)
    for message, (x, y, z, w), (px, py, pz), sec, nanosec in zip(
            poses, result.quaternions.tolist(), result.positions.tolist(), secs, nanosecs):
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


def quaternion_message(pose: PoseStamped) -> QuaternionStamped:
    """Make the ~/orientation message of one sample."""
    message = QuaternionStamped()
    message.header = pose.header
    message.quaternion = pose.pose.orientation
    return message


def _set_vector(vector: Vector3, values: List[float]) -> None:
    vector.x, vector.y, vector.z = values


def fill_rates(messages: List[Vector3Stamped], poses: List[PoseStamped],
               omega: np.ndarray) -> List[Vector3Stamped]:
    """Write the ~/angular_velocity messages in place: omega (rad/s) with each pose's stamp."""
    _resize(messages, len(poses), Vector3Stamped)
    for message, pose, values in zip(messages, poses, omega.tolist()):
        message.header = pose.header
        _set_vector(message.vector, values)
    return messages


def fill_trajectory(message: MultiDOFJointTrajectory, result: Plan, header: Header,
                    joint: str) -> MultiDOFJointTrajectory:
    """
    Write the ~/trajectory message in place: one joint, N points with pose, twists, time.

    The transform is the position line and the orientation; the velocities are the position
    line's and the angular velocity, both in the plan's frame; the accelerations are their
    rates.  In place, as :func:`fill_poses`: refilling 100 points costs 0.24 ms, building
    them 1.36 ms.
    """
    message.header = header
    message.joint_names = [joint]
    points = _resize(message.points, len(result.t), lambda: MultiDOFJointTrajectoryPoint(
        transforms=[Transform()], velocities=[Twist()], accelerations=[Twist()]))
    secs, nanosecs = stamps(0, result.tau)
    for point, (x, y, z, w), position, velocity, acceleration, omega, alpha, sec, nanosec in zip(
            points, result.quaternions.tolist(), result.positions.tolist(),
            result.linear_velocity.tolist(), result.linear_acceleration.tolist(),
            result.angular_velocity.tolist(), result.angular_acceleration.tolist(),
            secs, nanosecs):
        transform = point.transforms[0]
        _set_vector(transform.translation, position)
        rotation = transform.rotation
        rotation.x, rotation.y, rotation.z, rotation.w = x, y, z, w
        for twist, linear, angular in ((point.velocities[0], velocity, omega),
                                       (point.accelerations[0], acceleration, alpha)):
            _set_vector(twist.linear, linear)
            _set_vector(twist.angular, angular)
        elapsed = point.time_from_start
        elapsed.sec, elapsed.nanosec = sec, nanosec
    return message


def report_message(name: str, result: Plan, header: Header,
                   values: Tuple[Tuple[str, str], ...] = ()) -> DiagnosticArray:
    """Make the ~/report message: one status, the plan's level, message, report rows, values."""
    status = DiagnosticStatus(
        level=LEVELS[result.level], name=name, message=result.message,
        values=[KeyValue(key=key, value=value) for key, value in result.report + values])
    return DiagnosticArray(header=header, status=[status])


def distance_message(distances: np.ndarray) -> Float64MultiArray:
    """Make the ~/distance message: d(t_i), one dimension of N samples."""
    message = Float64MultiArray(data=array.array('d', distances.tolist()))
    size = len(message.data)
    message.layout.dim = [MultiArrayDimension(label='samples', size=size, stride=size)]
    return message


class Interpolator(Node):
    """The node ``so3_interp``; keyword arguments go to :class:`rclpy.node.Node`."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('so3_interp', **kwargs)
        self._values = {}
        # The current plan's samples: the response, ~/path and the stream read them, and the
        # next served plan refills them, after it has stopped the stream.
        self._poses: List[PoseStamped] = []
        self._trajectory_message = MultiDOFJointTrajectory()
        self._rates: List[Vector3Stamped] = []  # omega of each pose, for the stream
        self._fresh: Optional[Answer] = None
        self._reports: Deque[Report] = deque()
        self._stream: Optional[Stream] = None
        # Added before declaring, so overrides from -p or a params file are checked too.
        self.add_pre_set_parameters_callback(self._canonical_parameters)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._store_parameters)
        for spec in PARAMETERS:
            value = self.declare_parameter(spec.name, spec.default, descriptor(spec)).value
            if canonical(spec.name, value) is not value:  # e.g. -p stream:=off, a bool
                self.set_parameters([Parameter(spec.name, value=value)])
        self._orientation = self.create_publisher(QuaternionStamped, '~/orientation',
                                                  STREAM_DEPTH)
        self._angular_velocity = self.create_publisher(Vector3Stamped, '~/angular_velocity',
                                                       STREAM_DEPTH)
        self._path = self.create_publisher(PoseArray, '~/path', LATCHED)
        self._trajectory = self.create_publisher(MultiDOFJointTrajectory, '~/trajectory',
                                                 LATCHED)
        self._distance = self.create_publisher(Float64MultiArray, '~/distance', 10)
        self._report = self.create_publisher(DiagnosticArray, '~/report', LATCHED)
        # Triggered by the service callback (the executor runs it after sending the response)
        # and by the ~/waypoints callback.
        self._publish_guard = self.create_guard_condition(self._publish_topics)
        self._service = self.create_service(GetPlan, '~/interpolate', self._interpolate)
        self._waypoints = self.create_subscription(Path, '~/waypoints', self._on_waypoints,
                                                   WAYPOINTS_QOS)
        self.get_logger().info(f'serving {self._service.service_name}')

    def _canonical_parameters(self, parameters: List[Parameter]) -> List[Parameter]:
        result = []
        for parameter in parameters:
            value = canonical(parameter.name, parameter.value)
            result.append(parameter if value is parameter.value
                          else Parameter(parameter.name, value=value))
        return result

    def _check_parameters(self, parameters: List[Parameter]) -> SetParametersResult:
        for parameter in parameters:
            reason = validate(parameter.name, parameter.value)
            if reason is not None:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _store_parameters(self, parameters: List[Parameter]) -> None:
        for parameter in parameters:
            self._values[parameter.name] = canonical(parameter.name, parameter.value)

    def _interpolate(self, request: GetPlan.Request,
                     response: GetPlan.Response) -> GetPlan.Response:
        try:
            self._answer(request, response)
        except Exception as error:  # a raising service callback would stop the node
            self.get_logger().error(f'interpolate failed: {error!r}')
            response.plan.poses = []
        return response

    def _answer(self, request: GetPlan.Request, response: GetPlan.Response) -> None:
        values = self._values
        start, goal = request.start, request.goal
        header = response.plan.header
        header.frame_id, reason = resolve_frame(start.header.frame_id, goal.header.frame_id,
                                                values['frame_id'])
        t0 = self._start(header, start.header.stamp)
        if reason is None:
            q0, q1 = start.pose.orientation, goal.pose.orientation
            p0, p1 = start.pose.position, goal.pose.position
            result = plan(self._request(
                start=(q0.x, q0.y, q0.z, q0.w), goal=(q1.x, q1.y, q1.z, q1.w),
                tolerance=request.tolerance, start_position=(p0.x, p0.y, p0.z),
                goal_position=(p1.x, p1.y, p1.z)))
        else:
            result = refusal(reason)
        response.plan.poses = self._serve(result, header, t0, Report(result, header,
                                                                     'interpolate'))

    def _on_waypoints(self, path: Path) -> None:
        try:
            self._plan_waypoints(path)
        except Exception as error:  # as the service: a raising callback would stop the node
            self.get_logger().error(f'waypoints failed: {error!r}')

    def _plan_waypoints(self, path: Path) -> None:
        """Plan through a Path's poses and publish what a service call publishes."""
        header = Header()
        header.frame_id, reason = resolve_path_frame(
            path.header.frame_id, [pose.header.frame_id for pose in path.poses],
            self._values['frame_id'])
        t0 = self._start(header, path.header.stamp)
        times: Tuple[float, ...] = ()
        if reason is None and len(path.poses) < 2:
            reason = f'a Path of waypoints needs at least 2 poses, got {len(path.poses)}'
        if reason is None:
            times, reason = pose_times([pose.header.stamp.sec * NS_PER_S
                                        + pose.header.stamp.nanosec for pose in path.poses])
        if reason is None:
            quaternions = [(o.x, o.y, o.z, o.w) for o in
                           (pose.pose.orientation for pose in path.poses)]
            positions = [(p.x, p.y, p.z) for p in (pose.pose.position for pose in path.poses)]
            result = plan(self._request(
                start=quaternions[0], goal=quaternions[-1], waypoints=quaternions[1:-1],
                times=times, start_position=positions[0], goal_position=positions[-1],
                waypoint_positions=positions[1:-1]))
        else:
            result = refusal(reason)
        stamp = path.header.stamp
        echo = (('request_stamp', stamp_text(stamp.sec, stamp.nanosec)),
                ('request_frame', path.header.frame_id))
        self._serve(result, header, t0, Report(result, header, 'waypoints', echo))

    def _start(self, header: Header, stamp) -> int:
        """Stamp ``header`` with t0, the request's ``stamp`` unless 0, else now; return t0."""
        t0 = start_time(stamp.sec, stamp.nanosec, self.get_clock().now().nanoseconds)
        header.stamp.sec, header.stamp.nanosec = divmod(t0, NS_PER_S)
        return t0

    def _request(self, **fields: Any) -> PlanRequest:
        """Make the PlanRequest of ``fields`` with the node's parameters."""
        values = self._values
        return PlanRequest(
            parameterization=values['parameterization'], combination=values['combination'],
            transition=values['transition'], samples=values['samples'], norm=values['norm'],
            timing=values['timing'], duration=values['duration'],
            max_angular_velocity=values['max_angular_velocity'],
            max_angular_acceleration=values['max_angular_acceleration'],
            lock_tolerance=values['lock_tolerance'], **fields)

    def _serve(self, result: Plan, header: Header, t0: int,
               report: Report) -> List[PoseStamped]:
        """
        Take a planned (or refused) request: fill the samples, log, queue the topics.

        Returns the samples (empty when refused); the topics follow from the guard condition.
        """
        poses: List[PoseStamped] = []
        if result.ok:
            # A new plan preempts the running stream (a refused request leaves it running);
            # its samples are refilled once the stream's thread has ended.
            self._stop_stream()
            # t0 + tau_i: the plan's own times, also where segments are timed one by one.
            secs, nanosecs = stamps(t0, result.tau)
            poses = fill_poses(self._poses, result, header.frame_id, secs, nanosecs)
            values = self._values
            self._fresh = Answer(result, header, values['stream'], values['joint_name'])
        if result.level == 'ERROR':
            self.get_logger().error(f'{report.name} refused: {result.message}')
        elif result.level == 'WARN':
            self.get_logger().warning(f'{report.name}: {result.message}')
        self._reports.append(report)
        self._publish_guard.trigger()
        return poses

    def _publish_topics(self) -> None:
        while self._reports:
            report = self._reports.popleft()
            self._report.publish(report_message(f'{self.get_name()}: {report.name}',
                                                report.plan, report.header, report.values))
        if self._fresh is None:
            return
        answer, self._fresh = self._fresh, None
        self._path.publish(PoseArray(header=answer.header,
                                     poses=[message.pose for message in self._poses]))
        self._distance.publish(distance_message(answer.plan.distances))
        self._trajectory.publish(fill_trajectory(self._trajectory_message, answer.plan,
                                                 answer.header, answer.joint_name))
        if answer.stream == 'off':
            return
        fill_rates(self._rates, self._poses, answer.plan.angular_velocity)
        if answer.stream == 'burst':
            for index in range(len(self._poses)):
                self._publish_sample(index)
        else:
            self._stream = Stream(Schedule(answer.plan.tau),
                                  self.get_clock(), self._publish_sample, self.context)

    def _publish_sample(self, index: int) -> None:
        self._orientation.publish(quaternion_message(self._poses[index]))
        self._angular_velocity.publish(self._rates[index])

    def _stop_stream(self) -> None:
        if self._stream is not None:
            self._stream.stop()
            self._stream = None

    def destroy_node(self) -> None:
        """Stop the stream, then destroy the node."""
        self._stop_stream()
        super().destroy_node()


class Stream:
    """
    A realtime stream: a thread of its own publishes each sample at its time.

    ``publish`` publishes sample i; the samples it reads must stay as they are until
    :meth:`stop` has returned.  The executor's one thread would hold a sample back for as
    long as a service callback runs (the lock search's 9 ms at N = 100, seconds for
    100,000 samples); here only the GIL is shared.
    """

    def __init__(self, schedule: Schedule, clock: Clock, publish: Callable[[int], None],
                 context: Context) -> None:
        self._schedule, self._clock, self._publish = schedule, clock, publish
        self._context = context
        self._stopped = threading.Event()
        self._started = clock.now().nanoseconds
        self._thread = threading.Thread(target=self._run, name='so3_interp stream',
                                        daemon=True)
        self._thread.start()

    def _elapsed(self) -> float:
        return (self._clock.now().nanoseconds - self._started) / NS_PER_S

    def _run(self) -> None:
        schedule = self._schedule
        while True:
            for index in schedule.due(self._elapsed()):
                if self._stopped.is_set():
                    return
                try:
                    self._publish(index)
                except Exception:
                    if self._context.ok():
                        raise
                    return  # Ctrl-C or SIGTERM shut the context down under the stream
            if schedule.done or self._stopped.wait(schedule.until_next(self._elapsed())):
                return

    def stop(self) -> None:
        """Stop publishing; return when the thread has ended."""
        self._stopped.set()
        self._thread.join()


def spin(executor: Executor) -> None:
    """
    Spin ``executor`` until its context is shut down (Ctrl-C, SIGTERM).

    Unlike ``rclpy.spin``, never waits for longer than SPIN_TIMEOUT: rclpy's signal handler
    wakes the executor before it shuts the context down, so a wait begun in between would
    never end (a SIGTERM then hangs the node); the timeout bounds that to SPIN_TIMEOUT.
    """
    try:
        while executor.context.ok():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except RuntimeError:
        # Also racing the shutdown: rclpy cannot make a wait set with a context shut down.
        if executor.context.ok():
            raise


def main(args: Optional[List[str]] = None) -> int:
    """Run the node until Ctrl-C or SIGTERM; 1 if a parameter override is invalid."""
    rclpy.init(args=args)
    node = None
    try:
        node = Interpolator()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (InvalidParameterTypeException, InvalidParameterValueException) as error:
        get_logger('so3_interp').fatal(str(error))
        return 1
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
