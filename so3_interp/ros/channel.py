"""
One channel of the node: a service, waypoint and goal inputs and the topics their plans publish.

The plain channel serves ``~/interpolate``, ``~/waypoints`` and ``~/goal`` and publishes under
``~/``; each profile's channel does the same under ``~/<name>/`` with the profile's
parameters.  A channel's callbacks share one mutually exclusive callback group: its requests
are answered one at a time, and its topics are published in the order its requests were
answered.  Channels share nothing else, so on a multi-threaded executor one channel's large
plan does not hold up another's requests, nor the parameter services.

Every served plan becomes the channel's commanded motion (:mod:`so3_interp.ros.commanded`); a
goal takes it over at its takeover time, from the state it has there.
"""

from collections import deque
from dataclasses import dataclass
from functools import partial
import time
from typing import Any, Callable, Deque, Dict, List, Optional, Tuple

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseStamped, QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.event_handler import PublisherEventCallbacks, QoSPublisherMatchedInfo
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray, Header
from trajectory_msgs.msg import MultiDOFJointTrajectory

from .commanded import Commanded, RECENT_PLANS, takeover_rows, takeover_time
from .messages import (distance_message, fill_poses, fill_trajectory, orientation_message,
                       rate_message, report_message, sample_header)
from .schedule import (NS_PER_S, pose_times, refusal, resolve_frame, resolve_goal_frame,
                       resolve_path_frame, Schedule, split_stamps, stamp_text, stamp_times,
                       start_time)
from .stream import Stream
from ..planner import Plan, plan, PlanRequest

#: ~/path, ~/trajectory and ~/report: a late subscriber (RViz, ros2 topic echo) still gets
#: the last one.
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: ~/orientation and ~/angular_velocity keep this many messages, enough for a burst of 1000
#: samples.
STREAM_DEPTH = 1000
#: ~/waypoints: every Path is a request, none is dropped while one is planned.
WAYPOINTS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: ~/goal: reliable, as RViz's 2D Goal Pose publishes; of goals that wait, only the latest
#: is planned.
GOAL_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
#: A channel whose ``samples`` is at most this answers on the executor's own thread: its
#: slowest plan, from a locked start, takes about 50 ms there.  Larger ones go to the pool.
INLINE_SAMPLES = 1000
#: The parameters a plan request takes from the channel's values.
PLAN_PARAMETERS = ('parameterization', 'combination', 'transition', 'samples', 'norm',
                   'timing', 'duration', 'max_angular_velocity', 'max_angular_acceleration',
                   'lock_tolerance', 'max_angular_jerk', 'max_angle_rate',
                   'max_angle_acceleration')


class Cancelled(Exception):
    """The context was shut down (Ctrl-C, SIGTERM) while a request was being served."""


@dataclass
class Answer:
    """A served plan and what its topics need: header, stamps, stream mode, joint name."""

    plan: Plan
    header: Header
    times: np.ndarray  # the stamps, ns
    secs: List[int]
    nanosecs: List[int]
    stream: str
    joint_name: str
    started: bool = False  # its realtime stream runs already: a goal's starts when served


@dataclass
class Report:
    """A ~/report still to be published: the plan, its header, status name and more rows."""

    plan: Plan
    header: Header
    name: str  # what asked: interpolate, waypoints or goal, with the profile's name
    values: Tuple[Tuple[str, str], ...] = ()  # after the plan's rows (the request's echo)


class Channel:
    """
    The service, waypoint and goal inputs and topics of the plain node ('') or of one profile.

    ``values()`` returns a snapshot of the channel's parameters, taken once per request.
    """

    def __init__(self, node: Node, profile: str, values: Callable[[], Dict[str, Any]]) -> None:
        self._node, self._values = node, values
        prefix = f'~/{profile}/' if profile else '~/'
        self._label = f'{profile}/' if profile else ''
        self.group = MutuallyExclusiveCallbackGroup()
        # The latest plan's response samples; the guard condition reads them after the
        # response has gone, and the next request of this channel refills them.
        self._poses: List[PoseStamped] = []
        self._trajectory_message = MultiDOFJointTrajectory()
        self._fresh: Optional[Answer] = None  # served, topics still to publish
        self._latest: Optional[Answer] = None
        # Latched topics that nobody subscribed to when the latest plan was served: filled and
        # published when a subscriber appears.
        self._unsent: set = set()
        # Whether the topic's history holds a plan's samples, which a newer plan must replace.
        self._full = {'path': False, 'trajectory': False}
        self._reports: Deque[Report] = deque()
        self._stream: Optional[Stream] = None
        self._stream_times = np.zeros(0, dtype=np.int64)  # the stamps the stream publishes
        self._commanded = Commanded()
        # The latest goal not yet planned, and when it came (time.perf_counter()).
        self._goal: Optional[PoseStamped] = None
        self._goal_received = 0.0
        self._goals_taken = 0  # goals received so far
        self._goals_seen = 0  # of those, how many the goal guard condition had seen
        self._goal_waits = 0  # how often in a row it let more goals be taken first
        self._goals_dropped = 0  # goals replaced by a later one before they were planned
        self._planning: Deque[float] = deque(maxlen=RECENT_PLANS)  # the last goals' (s)

        def publisher(msg_type, name: str, qos) -> Any:
            events = PublisherEventCallbacks(matched=lambda info: self._matched(name, info))
            return node.create_publisher(msg_type, prefix + name, qos, callback_group=self.group,
                                         event_callbacks=events)

        self._orientation = node.create_publisher(
            QuaternionStamped, prefix + 'orientation', STREAM_DEPTH, callback_group=self.group)
        self._angular_velocity = node.create_publisher(
            Vector3Stamped, prefix + 'angular_velocity', STREAM_DEPTH, callback_group=self.group)
        self._path = publisher(PoseArray, 'path', LATCHED)
        self._trajectory = publisher(MultiDOFJointTrajectory, 'trajectory', LATCHED)
        self._distance = node.create_publisher(Float64MultiArray, prefix + 'distance', 10,
                                               callback_group=self.group)
        self._report = node.create_publisher(DiagnosticArray, prefix + 'report', LATCHED,
                                             callback_group=self.group)
        # Triggered by the service callback (run after the response has been sent), by the
        # ~/waypoints callback and by the goal guard condition below.
        self._publish_guard = node.create_guard_condition(self._publish_topics,
                                                          callback_group=self.group)
        self.service = node.create_service(GetPlan, prefix + 'interpolate', self._interpolate,
                                           callback_group=self.group)
        self._waypoints = node.create_subscription(Path, prefix + 'waypoints', self._on_waypoints,
                                                   WAYPOINTS_QOS, callback_group=self.group)
        # Triggered by the ~/goal callback, which only records the goal: this plans the latest.
        self._goal_guard = node.create_guard_condition(self._plan_latest_goal,
                                                       callback_group=self.group)
        self._goals = node.create_subscription(PoseStamped, prefix + 'goal', self._on_goal,
                                               GOAL_QOS, callback_group=self.group)

    def slow(self, entity: Any) -> bool:
        """Whether ``entity``'s callback may take long: a large plan, or a Path to plan."""
        return entity is self._waypoints or self._values()['samples'] > INLINE_SAMPLES

    def _check(self) -> None:
        """Raise :class:`Cancelled` once the context is shut down: the rest is not needed."""
        if not self._node.context.ok():
            raise Cancelled()

    def _interpolate(self, request: GetPlan.Request,
                     response: GetPlan.Response) -> GetPlan.Response:
        try:
            self._answer(request, response)
        except Cancelled:
            response.plan.poses = []
        except Exception as error:  # a raising service callback would stop the node
            self._failed('interpolate', error)
            response.plan.poses = []
        return response

    def _failed(self, what: str, error: Exception) -> None:
        """Log a callback's unexpected error, unless a shutdown cut it short (not an error)."""
        if self._node.context.ok():
            self._node.get_logger().error(f'{self._label}{what} failed: {error!r}')

    def _answer(self, request: GetPlan.Request, response: GetPlan.Response) -> None:
        values = self._values()
        start, goal = request.start, request.goal
        header = response.plan.header
        header.frame_id, reason = resolve_frame(start.header.frame_id, goal.header.frame_id,
                                                values['frame_id'])
        t0 = self._start(header, start.header.stamp)
        if reason is None:
            q0, q1 = start.pose.orientation, goal.pose.orientation
            p0, p1 = start.pose.position, goal.pose.position
            result = plan(self._request(
                values, start=(q0.x, q0.y, q0.z, q0.w), goal=(q1.x, q1.y, q1.z, q1.w),
                tolerance=request.tolerance, start_position=(p0.x, p0.y, p0.z),
                goal_position=(p1.x, p1.y, p1.z)))
        else:
            result = refusal(reason)
        response.plan.poses = self._serve(result, header, t0, values,
                                          Report(result, header, self._label + 'interpolate'))

    def _on_waypoints(self, path: Path) -> None:
        try:
            self._plan_waypoints(path)
        except Cancelled:
            pass
        except Exception as error:  # as the service: a raising callback would stop the node
            self._failed('waypoints', error)

    def _plan_waypoints(self, path: Path) -> None:
        """Plan through a Path's poses and publish what a service call publishes."""
        values = self._values()
        header = Header()
        header.frame_id, reason = resolve_path_frame(
            path.header.frame_id, [pose.header.frame_id for pose in path.poses],
            values['frame_id'])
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
                values, start=quaternions[0], goal=quaternions[-1],
                waypoints=quaternions[1:-1], times=times, start_position=positions[0],
                goal_position=positions[-1], waypoint_positions=positions[1:-1]))
        else:
            result = refusal(reason)
        stamp = path.header.stamp
        echo = (('request_stamp', stamp_text(stamp.sec, stamp.nanosec)),
                ('request_frame', path.header.frame_id))
        self._serve(result, header, t0, values,
                    Report(result, header, self._label + 'waypoints', echo))

    def _start(self, header: Header, stamp) -> int:
        """Stamp ``header`` with t0, the request's ``stamp`` unless 0, else now; return t0."""
        t0 = start_time(stamp.sec, stamp.nanosec, self._node.get_clock().now().nanoseconds)
        header.stamp.sec, header.stamp.nanosec = divmod(t0, NS_PER_S)
        return t0

    @staticmethod
    def _request(values: Dict[str, Any], **fields: Any) -> PlanRequest:
        """Make the PlanRequest of ``fields`` with the channel's parameter ``values``."""
        return PlanRequest(**{name: values[name] for name in PLAN_PARAMETERS}, **fields)

    def _serve(self, result: Plan, header: Header, t0: int, values: Dict[str, Any],
               report: Report) -> List[PoseStamped]:
        """
        Take a planned (or refused) request: fill the samples, log, queue the topics.

        Returns the samples (empty when refused); the topics follow from the guard condition.
        """
        self._check()
        poses: List[PoseStamped] = []
        if result.ok:
            # A new plan preempts the running stream (a refused request leaves it running).
            self._stop_stream()
            poses = self._fill(self._accept(result, header, t0, values))
        self._queue(report)
        return poses

    def _accept(self, result: Plan, header: Header, t0: int, values: Dict[str, Any],
                goal: bool = False) -> Answer:
        """
        Make a served plan the channel's motion from t0; return its answer, still to fill.

        A ``goal``'s plan takes over from the running stream, held at t0, which ends there; the
        goal's own realtime stream starts here, due from t0 on, not after the other topics.
        """
        # t0 + tau_i: the plan's own times, also where segments are timed one by one.
        times = stamp_times(t0, result.tau)
        secs, nanosecs = split_stamps(times)
        answer = Answer(result, header, times, secs, nanosecs, values['stream'],
                        values['joint_name'])
        self._commanded.follow(result, times, header.frame_id)
        if goal:
            after = self._stream
            if after is not None:
                after.end()
            if answer.stream == 'realtime':
                self._stream = Stream(Schedule(result.tau), self._node.get_clock(),
                                      partial(self._publish_samples, answer),
                                      self._node.context, start=t0, after=after)
                self._stream_times = times
                answer.started = True
        return answer

    def _fill(self, answer: Answer) -> List[PoseStamped]:
        """Fill an accepted plan's samples; queue its topics for the guard condition."""
        poses = fill_poses(self._poses, answer.plan, answer.header.frame_id, answer.secs,
                           answer.nanosecs, self._check)
        # The samples held for a late ~/path subscriber are gone: this plan's follow.
        self._unsent.clear()
        self._fresh = answer
        return poses

    def _queue(self, report: Report) -> None:
        """Log a plan's level and queue its report (and its topics) for the guard condition."""
        logger = self._node.get_logger()
        if report.plan.level == 'ERROR':
            logger.error(f'{report.name} refused: {report.plan.message}')
        elif report.plan.level == 'WARN':
            logger.warning(f'{report.name}: {report.plan.message}')
        self._reports.append(report)
        self._publish_guard.trigger()

    def _on_goal(self, goal: PoseStamped) -> None:
        # Only recorded: planned by the goal guard condition, which takes the latest then.
        try:
            if self._goal is not None:
                self._goals_dropped += 1
            self._goal, self._goal_received = goal, time.perf_counter()
            self._goals_taken += 1
            self._goal_guard.trigger()
        except Exception as error:  # as the service: a raising callback would stop the node
            self._failed('goal', error)

    def _plan_latest_goal(self) -> None:
        try:
            # The executor takes one message of a subscription per wait, so goals that came
            # while one was planned are taken one wait after another, and this guard runs
            # between them.  While goals are still being taken it lets the executor take the
            # next first (a wait more, at most a queue's depth in a row), so that the latest
            # is planned, not each in turn.
            if self._goals_taken != self._goals_seen and self._goal_waits < GOAL_QOS.depth:
                self._goals_seen = self._goals_taken
                self._goal_waits += 1
                self._goal_guard.trigger()
                return
            self._goals_seen, self._goal_waits = self._goals_taken, 0
            goal, self._goal = self._goal, None
            if goal is not None:
                self._plan_goal(goal, self._goal_received)
        except Cancelled:
            pass
        except Exception as error:
            self._failed('goal', error)

    def _plan_goal(self, goal: PoseStamped, received: float) -> None:
        """Plan ``goal`` from the commanded state at the takeover; publish as a service call."""
        began = time.perf_counter()
        values = self._values()
        takeover = takeover_time(self._node.get_clock().now().nanoseconds, self._planning)
        # Held before planning, so that however long the plan takes, the old stream sends no
        # sample stamped at or after the takeover; a refused goal lets it go on as it was.
        held = self._stream
        if held is not None:
            held.hold(int(np.searchsorted(self._stream_times, takeover, side='left')))
        try:
            state = self._commanded.state(takeover, values['initial_orientation'])
            header = Header()
            header.stamp.sec, header.stamp.nanosec = divmod(takeover, NS_PER_S)
            header.frame_id, reason = resolve_goal_frame(
                goal.header.frame_id, self._commanded.frame or values['frame_id'])
            if reason is None:
                q, p = goal.pose.orientation, goal.pose.position
                result = plan(self._request(
                    values, start=tuple(state.orientation.tolist()), goal=(q.x, q.y, q.z, q.w),
                    start_angular_velocity=tuple(state.angular_velocity.tolist()),
                    start_angular_acceleration=tuple(state.angular_acceleration.tolist()),
                    start_position=tuple(state.position.tolist()),
                    goal_position=(p.x, p.y, p.z)))
            else:
                result = refusal(reason)
            self._check()
            answer = self._accept(result, header, takeover, values, goal=True) \
                if result.ok else None
            # What the takeover lead must cover: the stream has the plan from here on.
            planning = time.perf_counter() - began
            self._planning.append(planning)
            if answer is not None:
                self._fill(answer)
        finally:
            if held is not None:
                held.resume()  # nothing once the goal's plan has ended it
        stamp = goal.header.stamp
        echo = ((('request_stamp', stamp_text(stamp.sec, stamp.nanosec)),
                 ('request_frame', goal.header.frame_id))
                + takeover_rows(takeover, state)
                + (('planning_time', repr(planning)), ('waiting_time', repr(began - received)),
                   ('goals_dropped', str(self._goals_dropped))))
        self._queue(Report(result, header, self._label + 'goal', echo))

    def _publish_topics(self) -> None:
        try:
            self._publish_fresh()
        except Cancelled:
            pass
        except Exception as error:  # as the service: a raising callback would stop the node
            self._failed('publishing', error)

    def _publish_fresh(self) -> None:
        while self._reports:
            report = self._reports.popleft()
            self._report.publish(report_message(f'{self._node.get_name()}: {report.name}',
                                                report.plan, report.header, report.values))
        if self._fresh is None:
            return
        answer = self._latest = self._fresh
        self._fresh = None
        self._unsent = {'path', 'trajectory'}
        for name in ('path', 'trajectory'):
            self._check()
            self._send_latched(name, late=False)
        self._check()
        if self._distance.get_subscription_count():
            self._distance.publish(distance_message(answer.plan.distances))
        if answer.stream == 'burst':
            self._publish_samples(answer, range(len(answer.secs)))
        elif answer.stream == 'realtime' and not answer.started:
            self._stream = Stream(Schedule(answer.plan.tau), self._node.get_clock(),
                                  partial(self._publish_samples, answer), self._node.context)
            self._stream_times = answer.times

    def _send_latched(self, name: str, late: bool) -> None:
        """
        Publish the latest plan on latched topic ``name`` if anyone subscribes, else hold it.

        Held, the topic gets the header alone (no samples) where its history holds an older
        plan, so that a late subscriber is never handed that one; it gets the latest when it
        appears.
        """
        answer = self._latest
        publisher = self._path if name == 'path' else self._trajectory
        if answer is None or name not in self._unsent:
            return
        if publisher.get_subscription_count() == 0:
            if not late and self._full[name]:  # else the history holds no plan's samples
                publisher.publish(PoseArray(header=answer.header) if name == 'path' else
                                  MultiDOFJointTrajectory(header=answer.header,
                                                          joint_names=[answer.joint_name]))
                self._full[name] = False
            return
        self._unsent.discard(name)
        self._full[name] = True
        if name == 'path':
            # The response's samples: a request that refills them clears _unsent first.
            self._path.publish(PoseArray(header=answer.header,
                                         poses=[message.pose for message in self._poses]))
        else:
            self._trajectory.publish(fill_trajectory(self._trajectory_message, answer.plan,
                                                     answer.header, answer.joint_name,
                                                     self._check))

    def _matched(self, name: str, info: QoSPublisherMatchedInfo) -> None:
        """Hand a new subscriber of ``name`` the latest plan, if it was held for lack of one."""
        if info.current_count_change > 0:
            try:
                self._send_latched(name, late=True)
            except Cancelled:
                pass
            except Exception as error:
                self._failed(f'publishing {name}', error)

    def _publish_samples(self, answer: Answer, indices: range) -> None:
        """Build and publish the stream's samples ``indices``, on each topic someone reads."""
        orientation = self._orientation.get_subscription_count() > 0
        rates = self._angular_velocity.get_subscription_count() > 0
        if not indices or not (orientation or rates):
            return
        frame, plan = answer.header.frame_id, answer.plan
        for index, q, omega in zip(indices, plan.quaternions[indices.start:indices.stop].tolist(),
                                   plan.angular_velocity[indices.start:indices.stop].tolist()):
            header = sample_header(frame, answer.secs[index], answer.nanosecs[index])
            if orientation:
                self._orientation.publish(orientation_message(header, q))
            if rates:
                self._angular_velocity.publish(rate_message(header, omega))

    def _stop_stream(self) -> None:
        if self._stream is not None:
            self._stream.stop()
            self._stream = None

    def destroy(self) -> None:
        """Stop the stream; the node destroys the entities."""
        self._stop_stream()
