"""
The so3_interp node with real rclpy: service, topics, parameters, preemption, bad requests.

In-process: each test runs the node in its own rclpy Context under a namespace of its own,
DDS kept on loopback.  Needs rclpy (``pip install '.[ros]'`` or a sourced ROS 2 Jazzy); skipped
with the reason elsewhere, which ``.ci/run`` counts as a failure.  The node as its own process:
test_node_process.py.
"""

import math
import os
import time

import numpy as np
import pytest


# Before rclpy and any message module load (conftest.py has put DDS on loopback already):
# message field types checked.
os.environ['ROS_PYTHON_CHECK_FIELDS'] = '1'
rclpy = pytest.importorskip(
    'rclpy', reason="rclpy is not importable: pip install '.[ros]' or source a ROS 2 Jazzy setup")

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402, I100
from geometry_msgs.msg import PoseArray, QuaternionStamped  # noqa: E402
from nav_msgs.srv import GetPlan  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from rclpy.context import Context  # noqa: E402
from rclpy.exceptions import (InvalidParameterTypeException,  # noqa: E402
                              InvalidParameterValueException)
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from so3_interp.planner import plan, PlanRequest  # noqa: E402
from so3_interp.ros.node import Interpolator  # noqa: E402
from so3_interp.rotations.euler import euler_to_matrix  # noqa: E402
from so3_interp.rotations.quaternions import quaternion_from_matrix  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402

NS_PER_S = 1_000_000_000
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
REPORT_KEYS = {'parameterization', 'combination', 'transition', 'norm', 'samples', 'total',
               'max', 'mean', 'geodesic_angle', 'path_length', 'start_singular',
               'goal_singular', 'antipodal'}


def zyz_degrees(*angles: float) -> np.ndarray:
    """Return the quaternion (x, y, z, w) of intrinsic ZYZ Euler angles in degrees."""
    return quaternion_from_matrix(euler_to_matrix(np.radians(angles), 'ZYZ'))


THESIS_START = zyz_degrees(30, 50, 70)
THESIS_GOAL = zyz_degrees(70, 150, 80)


def request(start=THESIS_START, goal=THESIS_GOAL, frame='', stamp=(0, 0),
            tolerance=0.0, goal_frame='', positions=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))):
    """Build a GetPlan request between two quaternions (x, y, z, w)."""
    message = GetPlan.Request()
    message.tolerance = float(tolerance)
    for pose, q, p, frame_id in ((message.start, start, positions[0], frame),
                                 (message.goal, goal, positions[1], goal_frame)):
        pose.header.frame_id = frame_id
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = \
            (float(v) for v in p)
    message.start.header.stamp.sec, message.start.header.stamp.nanosec = stamp
    return message


def quaternion(o) -> np.ndarray:
    return np.array([o.x, o.y, o.z, o.w])


def same_rotation(a, b) -> bool:
    return abs(abs(float(np.dot(a, b))) - 1.0) < 1e-9


def stamp_ns(header) -> int:
    return header.stamp.sec * NS_PER_S + header.stamp.nanosec


def report_values(array: DiagnosticArray) -> dict:
    return {kv.key: kv.value for kv in array.status[0].values}


class Harness:
    """The node, a client node in the same Context and an executor spinning both."""

    def __init__(self, context: Context, namespace: str) -> None:
        self.context = context
        self.namespace = namespace
        self.executor = SingleThreadedExecutor(context=context)
        self.client = Node('so3_interp_test', context=context, namespace=namespace)
        self.executor.add_node(self.client)
        self.node = None
        self._service = None

    def start(self, **parameters) -> Interpolator:
        self.node = Interpolator(
            context=self.context, namespace=self.namespace,
            parameter_overrides=[Parameter(k, value=v) for k, v in parameters.items()])
        self.executor.add_node(self.node)
        self._service = self.client.create_client(GetPlan, self.topic('interpolate'))
        assert self._service.wait_for_service(timeout_sec=10.0)
        return self.node

    def topic(self, name: str) -> str:
        return f'{self.namespace}/so3_interp/{name}'

    def subscribe(self, msg_type, name: str, qos=QoSProfile(depth=1000)) -> list:
        received = []
        self.client.create_subscription(msg_type, self.topic(name), received.append, qos)
        return received

    def spin_until(self, condition, timeout: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=0.01)
        return True

    def spin_for(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def call_async(self, message: GetPlan.Request):
        return self._service.call_async(message)

    def call(self, message: GetPlan.Request) -> GetPlan.Response:
        future = self.call_async(message)
        assert self.spin_until(future.done), 'no response from ~/interpolate'
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        for node in (self.node, self.client):
            if node is not None:
                node.destroy_node()


def namespace_of(prefix: str, test) -> str:
    """Return a namespace of this process and ``test``'s own, its name made a valid one."""
    name = f'/{prefix}_{os.getpid()}_{test.node.name}'
    return ''.join(c if c.isalnum() or c in '/_' else '_' for c in name)


@pytest.fixture
def ros(context, request):
    harness = Harness(context, namespace_of('test', request))
    yield harness
    harness.close()


# --- the service -------------------------------------------------------------------------

def test_thesis_example_plan(ros):
    ros.start(parameterization='ZYZ', samples=50, duration=2.0, stream='off')
    response = ros.call(request(frame='odom', stamp=(100, 0)))
    poses = response.plan.poses
    assert len(poses) == 50
    assert response.plan.header.frame_id == 'odom'
    assert stamp_ns(response.plan.header) == 100 * NS_PER_S
    expected = [100 * NS_PER_S + round(i / 49 * 2 * NS_PER_S) for i in range(50)]
    assert [stamp_ns(p.header) for p in poses] == expected
    assert all(p.header.frame_id == 'odom' for p in poses)
    assert np.allclose(quaternion(poses[0].pose.orientation), THESIS_START, atol=1e-12)
    assert same_rotation(quaternion(poses[-1].pose.orientation), THESIS_GOAL)
    q = np.array([quaternion(p.pose.orientation) for p in poses])
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)  # one hemisphere
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0)


def test_default_frame_positions_and_now_stamp(ros):
    ros.start(samples=5, frame_id='world', stream='off')
    before = ros.node.get_clock().now().nanoseconds
    response = ros.call(request(positions=((0.0, 0.0, 0.0), (4.0, -8.0, 2.0))))
    assert response.plan.header.frame_id == 'world'
    assert stamp_ns(response.plan.header) >= before
    xs = [(p.pose.position.x, p.pose.position.y, p.pose.position.z)
          for p in response.plan.poses]
    assert np.allclose(xs, [(i, -2.0 * i, 0.5 * i) for i in range(5)])


def test_parameters_set_at_run_time_apply_to_the_next_request(ros):
    node = ros.start(stream='off')
    assert len(ros.call(request()).plan.poses) == 100
    assert all(r.successful for r in node.set_parameters(
        [Parameter('samples', value=7), Parameter('parameterization', value='XYZ')]))
    assert len(ros.call(request()).plan.poses) == 7


def test_reused_messages_carry_each_new_plan(ros):
    # The node refills its PoseStamped in place; growing and shrinking N must not leak samples.
    node = ros.start(stream='off', samples=30)
    for samples, goal in ((30, THESIS_GOAL), (5, THESIS_START), (12, THESIS_GOAL)):
        node.set_parameters([Parameter('samples', value=samples)])
        response = ros.call(request(start=THESIS_START, goal=goal))
        expected = plan(PlanRequest(start=THESIS_START, goal=goal, samples=samples))
        got = np.array([quaternion(p.pose.orientation) for p in response.plan.poses])
        assert got.shape == (samples, 4)
        assert np.allclose(got, expected.quaternions, atol=1e-12)


# --- the topics --------------------------------------------------------------------------

def test_report_distance_and_late_path_subscriber(ros):
    ros.start(parameterization='ZYZ', samples=30, stream='off')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    distances = ros.subscribe(Float64MultiArray, 'distance')
    ros.call(request(frame='odom'))
    assert ros.spin_until(lambda: reports and distances)
    report = reports[-1]
    assert report.status[0].level == DiagnosticStatus.OK
    values = report_values(report)
    assert REPORT_KEYS <= set(values)
    assert (values['parameterization'], values['combination'], values['transition']) == \
        ('ZYZ', 'SSS', '1A1B')
    assert values['samples'] == '30' and values['antipodal'] == 'false'
    table = [k for k in values if k.startswith('table.')]
    assert len(table) == 32
    data = distances[-1].data
    assert len(data) == 30 and distances[-1].layout.dim[0].size == 30
    assert math.isclose(sum(data), float(values['total']), rel_tol=1e-9)
    assert math.isclose(max(data), float(values['max']), rel_tol=1e-12)
    # ~/path is transient local: a subscriber that joins later still gets it.
    paths = ros.subscribe(PoseArray, 'path', LATCHED)
    assert ros.spin_until(lambda: paths)
    assert len(paths[-1].poses) == 30 and paths[-1].header.frame_id == 'odom'
    assert same_rotation(quaternion(paths[-1].poses[-1].orientation), THESIS_GOAL)


def test_burst_stream_sends_every_sample_at_once(ros):
    ros.start(samples=40, stream='burst', duration=5.0)
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    response = ros.call(request(frame='odom', stamp=(7, 0)))
    assert ros.spin_until(lambda: len(stream) == 40, timeout=3.0)
    assert [stamp_ns(m.header) for m in stream] == \
        [stamp_ns(p.header) for p in response.plan.poses]
    q = np.array([quaternion(m.quaternion) for m in stream])
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)
    assert np.allclose(q[0], THESIS_START) and same_rotation(q[-1], THESIS_GOAL)
    assert all(m.header.frame_id == 'odom' for m in stream)


def test_realtime_stream_paces_samples_and_does_not_block_the_service(ros):
    ros.start(samples=6, stream='realtime', duration=0.5)
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    arrivals = []
    ros.client.create_subscription(QuaternionStamped, ros.topic('orientation'),
                                   lambda m: arrivals.append(time.monotonic()), 100)
    sent = time.monotonic()
    future = ros.call_async(request())
    assert ros.spin_until(future.done)
    answered = time.monotonic() - sent
    assert ros.spin_until(lambda: len(stream) == 6, timeout=5.0)
    assert answered < 0.25, 'the service waited for the stream'
    spread = arrivals[-1] - arrivals[0]
    assert 0.3 < spread < 1.0, spread  # 5 periods of 0.1 s, not a burst
    assert np.median(np.diff(arrivals)) > 0.06, np.diff(arrivals)
    q = np.array([quaternion(m.quaternion) for m in stream])
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) > 0)
    ros.spin_for(0.3)
    assert len(stream) == 6  # the stream ends after N samples


def test_new_request_preempts_a_running_stream(ros):
    ros.start(samples=11, stream='realtime', duration=1.0)
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    ros.call(request(stamp=(1000, 0)))
    assert ros.spin_until(lambda: len(stream) >= 3, timeout=5.0)
    ros.call(request(start=THESIS_GOAL, goal=THESIS_START, stamp=(2000, 0)))
    assert ros.spin_until(lambda: sum(m.header.stamp.sec >= 2000 for m in stream) == 11,
                          timeout=5.0)
    ros.spin_for(0.3)
    first = [m.header.stamp.sec < 2000 for m in stream]
    switched = first.index(False)
    assert 3 <= switched < 11, 'the first stream was not cut short'
    assert not any(first[switched:]), 'the first stream went on after the second began'
    assert len(stream) == switched + 11
    assert np.allclose(quaternion(stream[switched].quaternion), THESIS_GOAL)


# --- parameters --------------------------------------------------------------------------

@pytest.mark.parametrize('name, value', [
    ('parameterization', 'zyz'), ('combination', 'SSSS'), ('transition', '3A1B'),
    ('samples', 1), ('samples', 100_001), ('duration', 0.0), ('duration', -2.0),
    ('norm', 'max'), ('stream', 'sometimes'), ('frame_id', ''), ('frame_id', '/map'),
    ('duration', 1e-300), ('max_angular_velocity', 1e-300), ('max_angular_acceleration', 5e-324),
    ('lock_tolerance', 1.0),
])
def test_invalid_parameter_values_are_rejected_and_the_old_value_stays(ros, name, value):
    node = ros.start()
    old = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful
    assert result.reason
    assert node.get_parameter(name).value == old


@pytest.mark.parametrize('name, value', [('samples', 100.0), ('duration', 2), ('frame_id', 1)])
def test_parameter_type_mismatch_is_rejected(ros, name, value):
    node = ros.start()
    old = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful and 'type' in result.reason
    assert node.get_parameter(name).value == old


@pytest.mark.parametrize('name, value, meant', [
    ('stream', False, 'off'), ('norm', 2, '2'), ('norm', math.inf, 'inf'),
])
def test_values_yaml_types_as_bool_or_number_are_taken_as_meant(context, name, value, meant):
    # ros2 param set /so3_interp stream off sends a bool; -p norm:=inf gives a double.
    harness = Harness(context, f'/test_canonical_{os.getpid()}')
    try:
        node = harness.start(stream='burst', norm='angle')
        assert node.set_parameters([Parameter(name, value=value)])[0].successful
        assert node.get_parameter(name).value == meant
        started = Interpolator(context=context, namespace=f'/test_canonical_start_{os.getpid()}',
                               parameter_overrides=[Parameter(name, value=value)])
        assert started.get_parameter(name).value == meant
        started.destroy_node()
        assert not node.set_parameters([Parameter(name, value=True)])[0].successful
        assert node.get_parameter(name).value == meant
    finally:
        harness.close()


def test_rejection_through_the_parameter_service_gives_the_reason(ros):
    node = ros.start()
    client = ros.client.create_client(SetParameters, ros.topic('set_parameters'))
    assert client.wait_for_service(timeout_sec=10.0)
    future = client.call_async(SetParameters.Request(
        parameters=[Parameter('parameterization', value='ABC').to_parameter_msg()]))
    assert ros.spin_until(future.done)
    result = future.result().results[0]
    assert not result.successful and 'parameterization must be one of' in result.reason
    assert node.get_parameter('parameterization').value == 'geodesic'


def test_descriptors_describe_each_parameter(ros):
    node = ros.start()
    samples = node.describe_parameter('samples')
    assert samples.description and samples.integer_range[0].from_value == 2
    assert samples.integer_range[0].to_value == 100_000
    assert 'ZYZ' in node.describe_parameter('parameterization').additional_constraints


def test_invalid_overrides_fail_at_startup(context):
    for overrides, error in (([Parameter('samples', value=0)], InvalidParameterValueException),
                             ([Parameter('stream', value='x')], InvalidParameterValueException),
                             ([Parameter('samples', value=5.0)], InvalidParameterTypeException)):
        with pytest.raises(error):
            Interpolator(context=context, namespace='/test_overrides',
                         parameter_overrides=overrides)


# --- bad requests ------------------------------------------------------------------------

@pytest.mark.parametrize('bad, reason', [
    (request(start=(0.0, 0.0, 0.0, 0.0)), 'zero'),
    (request(goal=(0.0, math.nan, 0.0, 1.0)), 'finite'),
    (request(goal=(0.0, math.inf, 0.0, 1.0)), 'finite'),
    (request(tolerance=1e-3), 'tolerance'),
    (request(frame='odom', goal_frame='map'), 'differ'),
    (request(positions=((math.nan, 0.0, 0.0), (0.0, 0.0, 0.0))), 'finite'),
    (request(positions=((1e300, 0.0, 0.0), (-1e300, 0.0, 0.0))), 'metres within'),
    (request(goal=(1e308, -1e308, math.inf, 0.0)), 'finite'),
])
def test_bad_request_gets_empty_plan_and_error_report_then_a_good_one_is_served(
        ros, bad, reason):
    ros.start(parameterization='ZYZ', samples=20, stream='off')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    response = ros.call(bad)
    assert len(response.plan.poses) == 0
    assert ros.spin_until(lambda: reports)
    status = reports[-1].status[0]
    assert status.level == DiagnosticStatus.ERROR
    assert reason in status.message and report_values(reports[-1])['error'] == status.message
    response = ros.call(request())
    assert len(response.plan.poses) == 20
    assert ros.spin_until(lambda: len(reports) == 2)
    assert reports[-1].status[0].level == DiagnosticStatus.OK


def test_a_limit_that_cannot_be_met_gets_an_error_report_and_the_node_keeps_serving(ros):
    # Each parameter is in its range, the request is not: the plan would last over a day.
    node = ros.start(samples=20, stream='off', timing='cubic', max_angular_velocity=1e-6)
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    assert len(ros.call(request()).plan.poses) == 0
    assert ros.spin_until(lambda: reports)
    status = reports[-1].status[0]
    assert status.level == DiagnosticStatus.ERROR
    assert status.message.startswith('max_angular_velocity 1e-06 needs a duration of')
    assert node.set_parameters([Parameter('max_angular_velocity', value=1.0)])[0].successful
    assert len(ros.call(request()).plan.poses) == 20
    assert ros.spin_until(lambda: len(reports) == 2)
    assert reports[-1].status[0].level == DiagnosticStatus.OK


def test_the_optimal_timing_and_its_limits_are_parameters(ros):
    # 90 deg/s, 180 deg/s^2, 720 deg/s^3 along the geodesic: the seven-phase 1.9197 s.
    node = ros.start(samples=30, stream='off', timing='optimal',
                     max_angular_velocity=math.radians(90.0),
                     max_angular_acceleration=math.radians(180.0),
                     max_angular_jerk=math.radians(720.0))
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    poses = ros.call(request()).plan.poses
    assert len(poses) == 30
    assert ros.spin_until(lambda: reports)
    values = report_values(reports[-1])
    assert values['timing'] == 'optimal'
    assert float(values['duration']) == pytest.approx(1.9197, abs=1e-4)
    assert float(values['peak_angular_jerk']) <= math.radians(720.0) * (1 + 1e-12)
    assert (stamp_ns(poses[-1].header) - stamp_ns(poses[0].header)) / NS_PER_S == \
        pytest.approx(float(values['duration']), abs=1e-9)
    # Joint limits are for the angles of an Euler path: refused on the geodesic, with why.
    assert node.set_parameters([Parameter('max_angle_rate', value=1.0)])[0].successful
    assert len(ros.call(request()).plan.poses) == 0
    assert ros.spin_until(lambda: len(reports) == 2)
    assert 'is for the angles of an Euler sequence' in reports[-1].status[0].message
    assert node.set_parameters([Parameter('parameterization', value='ZYZ')])[0].successful
    assert len(ros.call(request()).plan.poses) == 30
    assert ros.spin_until(lambda: len(reports) == 3)
    values = report_values(reports[-1])
    assert max(float(v) for v in values['peak_angle_rates'].split()) <= 1.0 * (1 + 1e-12)


def test_a_huge_quaternion_is_normalized_without_overflow(ros):
    ros.start(samples=10, stream='off')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    response = ros.call(request(start=(1e300, 1e300, 0.0, 0.0)))
    assert len(response.plan.poses) == 10
    half = math.sqrt(0.5)
    assert np.allclose(quaternion(response.plan.poses[0].pose.orientation), (half, half, 0, 0))
    assert ros.spin_until(lambda: reports)
    assert reports[-1].status[0].level == DiagnosticStatus.WARN
    assert 'had norm 1.41421e+300' in reports[-1].status[0].message


def test_non_unit_quaternion_is_normalized_with_a_warning(ros):
    ros.start(samples=10, stream='off')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    response = ros.call(request(start=2.0 * THESIS_START))
    assert len(response.plan.poses) == 10
    assert np.allclose(quaternion(response.plan.poses[0].pose.orientation), THESIS_START)
    assert ros.spin_until(lambda: reports)
    assert reports[-1].status[0].level == DiagnosticStatus.WARN
    assert 'normalized' in reports[-1].status[0].message


def test_bad_request_leaves_a_running_stream_alone(ros):
    ros.start(samples=6, stream='realtime', duration=0.5)
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    ros.call(request())
    assert ros.spin_until(lambda: len(stream) >= 2, timeout=5.0)
    assert len(ros.call(request(start=(0.0, 0.0, 0.0, 0.0))).plan.poses) == 0
    assert ros.spin_until(lambda: len(stream) == 6, timeout=5.0)
