"""
The node as users run it: a process of its own, clients in this one.

The node starts through the entry point ``ros2 run`` uses, ``so3_interp.ros.node:main``: the
``so3-interp-node`` script beside this interpreter (pip), else ``lib/so3_interp/interpolator``
of the ament prefix (colcon).  Needs rclpy; skipped with the reason elsewhere, which
``.ci/run`` counts as a failure.  DDS is on loopback (conftest.py).
"""

import os
from pathlib import Path
import signal
import subprocess
import sysconfig
import time
from typing import List, Optional, Tuple

import numpy as np
import pytest

os.environ['ROS_PYTHON_CHECK_FIELDS'] = '1'  # before any message module loads
rclpy = pytest.importorskip(
    'rclpy', reason="rclpy is not importable: pip install '.[ros]' or source a ROS 2 Jazzy setup")

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402, I100
from geometry_msgs.msg import PoseArray, QuaternionStamped  # noqa: E402
from nav_msgs.srv import GetPlan  # noqa: E402
from rcl_interfaces.srv import GetParameters  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from so3_interp.planner import plan, PlanRequest  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from test_node import (Harness, LATCHED, namespace_of, quaternion,  # noqa: E402
                       report_values, request, same_rotation, stamp_ns, THESIS_GOAL,
                       THESIS_START, zyz_degrees)
from test_node_waypoints import (check_every_topic, expected_plan, path_message,  # noqa: E402
                                 Topics)
from trajectory_msgs.msg import MultiDOFJointTrajectory  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
#: Node processes per signal in test_signal_ends_the_node_cleanly.
TRIES = 3
#: The longest a signalled node may take to exit (s).
EXIT_WITHIN = 2.0


def node_executable() -> Path:
    """Return the node's executable, as pip or colcon installed it."""
    pip = Path(sysconfig.get_path('scripts')) / 'so3-interp-node'
    if pip.is_file():
        return pip
    try:
        from ament_index_python.packages import get_package_prefix
        return Path(get_package_prefix('so3_interp')) / 'lib' / 'so3_interp' / 'interpolator'
    except (ImportError, LookupError):
        pytest.skip("the node is not installed: pip install '.[ros]', or colcon build and "
                    'source install/setup.bash')


def run_node(namespace: str, *arguments: str) -> subprocess.Popen:
    """Start the node under ``namespace``, with more ROS arguments."""
    return subprocess.Popen(
        [str(node_executable()), '--ros-args', '-r', f'__ns:={namespace}', *arguments],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(process: subprocess.Popen, timeout: float = 30.0) -> Tuple[str, str]:
    """Wait for the node's exit and return its stdout and stderr; kill it if it hangs."""
    try:
        return process.communicate(timeout=timeout)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()


#: How long a new client lets discovery settle before its first call (s), and how long that
#: call waits before it asks again.
SETTLE = 0.25
FIRST_ANSWER = 5.0


class Client(Harness):
    """Harness's client side, talking to a node in another process."""

    def connect(self, timeout: float = 30.0) -> None:
        self._service = self.client.create_client(GetPlan, self.topic('interpolate'))
        assert self._service.wait_for_service(timeout_sec=timeout), 'the node did not come up'
        self.spin_for(SETTLE)
        self._fresh = True

    def call(self, message: GetPlan.Request) -> GetPlan.Response:
        """
        Call the node; the first call after connecting asks a second time if need be.

        wait_for_service sees the node's request reader, but the node's response writer may
        not have matched this new client yet: rmw_fastrtps then waits 100 ms and drops the
        response (rmw_fastrtps#390 and #467), which a loaded machine's discovery can take
        even after SETTLE.  A client asks again; the node must answer that.
        """
        if self._fresh:
            self._fresh = False
            future = self.call_async(message)
            if self.spin_until(future.done, timeout=FIRST_ANSWER):
                return future.result()
        return super().call(message)


@pytest.fixture
def start_node(context, request):
    """Start the node with ROS arguments; return a client connected to it."""
    started: List[Tuple[subprocess.Popen, Client]] = []

    def start(*arguments: str) -> Client:
        namespace = namespace_of('proc', request)
        process = run_node(namespace, *arguments)
        client = Client(context, namespace)
        started.append((process, client))
        client.connect()
        return client

    yield start
    for process, client in started:
        client.close()
        process.send_signal(signal.SIGINT)
        finish(process)


# --- the service and the topics, across processes ----------------------------------------

def test_thesis_request_and_every_topic_reach_another_process(start_node):
    ros = start_node('-p', 'parameterization:=ZYZ', '-p', 'duration:=0.5')
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    distances = ros.subscribe(Float64MultiArray, 'distance')
    response = ros.call(request(frame='odom', stamp=(50, 0)))
    poses = response.plan.poses
    assert len(poses) == 100 and response.plan.header.frame_id == 'odom'
    assert np.allclose(quaternion(poses[0].pose.orientation), THESIS_START, atol=1e-12)
    assert same_rotation(quaternion(poses[-1].pose.orientation), THESIS_GOAL)
    assert ros.spin_until(lambda: len(stream) == 100 and distances, timeout=10.0)
    assert [stamp_ns(m.header) for m in stream] == [stamp_ns(p.header) for p in poses]
    assert len(distances[-1].data) == 100
    # ~/path and ~/report are latched: subscribers that join after the answer still get them.
    paths = ros.subscribe(PoseArray, 'path', LATCHED)
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    assert ros.spin_until(lambda: paths and reports)
    assert [quaternion(p.orientation).tolist() for p in paths[-1].poses] == \
        [quaternion(p.pose.orientation).tolist() for p in poses]
    values = report_values(reports[-1])
    assert (values['combination'], values['transition']) == ('SSS', '1A1B')
    assert round(float(values['total']), 4) == 17.4897  # thesis Table 5.1, our reproduction
    assert sum(distances[-1].data) == pytest.approx(float(values['total']), rel=1e-12)


def test_waypoints_path_from_another_process_is_published_on_every_topic(start_node):
    ros = start_node('-p', 'parameterization:=ZYZ', '-p', 'samples:=50', '-p',
                     'stream:=realtime')
    topics = Topics(ros)
    ros.spin_for(SETTLE)  # the node's writers match this process's readers too
    # Knot times from the poses' stamps, 0.5 s in all; the Path's stamp and frame: t0, frame.
    stamps = [1000 * 10**9 + round(x * 10**9) for x in (0.0, 0.1, 0.15, 0.3, 0.5)]
    topics.publish(path_message(frame='odom', stamp=(60, 7), pose_stamps=stamps))
    expected = expected_plan(parameterization='ZYZ', samples=50,
                             times=[(ns - stamps[0]) / 10**9 for ns in stamps])
    assert expected.level == 'OK' and expected.knots[-1] == pytest.approx(0.5)
    check_every_topic(topics, expected, 60 * 10**9 + 7, 'odom')
    values = report_values(topics.reports[-1])
    assert (values['request_stamp'], values['request_frame']) == ('60.000000007', 'odom')
    assert values['waypoints'] == '5'


def test_params_file_and_overrides(start_node, tmp_path):
    config = (ROOT / 'config' / 'so3_interp.yaml').read_text()
    assert 'frame_id: map' in config and 'samples: 100' in config
    mine = tmp_path / 'params.yaml'
    mine.write_text(config.replace('frame_id: map', 'frame_id: base')
                    .replace('samples: 100', 'samples: 9'))
    ros = start_node('--params-file', str(mine), '-p', 'samples:=7', '-p', 'norm:=inf',
                     '-p', 'parameterization:=XYZ', '-p', 'stream:=burst')
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    reports = ros.subscribe(DiagnosticArray, 'report', LATCHED)
    response = ros.call(request())
    assert response.plan.header.frame_id == 'base'  # from the file
    assert len(response.plan.poses) == 7  # -p beats the file
    assert ros.spin_until(lambda: len(stream) == 7 and reports)
    values = report_values(reports[-1])
    assert (values['parameterization'], values['norm']) == ('XYZ', 'inf')


@pytest.mark.parametrize('override', ['samples:=1', 'samples:=20.0', 'stream:=sometimes'])
def test_invalid_override_ends_the_node_with_one_fatal_line(override):
    process = run_node(f'/proc_bad_{os.getpid()}', '-p', override)
    out, err = finish(process)
    assert process.returncode == 1, out + err
    fatal = [line for line in err.splitlines() if 'FATAL' in line]
    assert len(fatal) == 1 and override.split(':=')[0] in fatal[0], err
    assert 'Traceback' not in out + err and 'serving' not in out + err


def test_two_clients_calling_at_once_get_their_own_answers(start_node, context):
    ros = start_node('-p', 'samples:=30', '-p', 'stream:=off')
    other = Node('so3_interp_other', context=context, namespace=ros.namespace)
    ros.executor.add_node(other)
    try:
        clients = (ros, other.create_client(GetPlan, ros.topic('interpolate')))
        assert clients[1].wait_for_service(timeout_sec=30.0)
        for k in range(5):
            goals = (zyz_degrees(10 * k, 20, 30), zyz_degrees(40, 50 + 10 * k, 60))
            # Both requests are out before either answer is read.
            futures = [c.call_async(request(goal=g, stamp=(k + 1, i)))
                       for i, (c, g) in enumerate(zip(clients, goals))]
            assert ros.spin_until(lambda: all(f.done() for f in futures))
            for i, (future, goal) in enumerate(zip(futures, goals)):
                poses = future.result().plan.poses
                assert len(poses) == 30 and stamp_ns(poses[0].header) == (k + 1) * 10**9 + i
                assert same_rotation(quaternion(poses[-1].pose.orientation), goal)
    finally:
        ros.executor.remove_node(other)
        other.destroy_node()


def test_stream_runs_beside_planned_requests_and_a_served_one_preempts_it(start_node):
    # The stream publishes from a thread of its own (so3_interp.ros.node.Stream).
    ros = start_node('-p', 'parameterization:=ZYZ', '-p', 'samples:=21', '-p',
                     'duration:=1.0', '-p', 'stream:=realtime')
    stream = ros.subscribe(QuaternionStamped, 'orientation')
    first = ros.call(request(stamp=(1000, 0))).plan.poses
    # Planned in full from a locked start, then refused by the tolerance: the stream goes on.
    for goal in (THESIS_GOAL, zyz_degrees(10, 20, 30), zyz_degrees(70, 150, 80)):
        refused = ros.call(request(start=(0.0, 0.0, 0.0, 1.0), goal=goal, tolerance=1e-9))
        assert refused.plan.poses == []
    assert ros.spin_until(lambda: len(stream) == 21, timeout=10.0)
    assert [stamp_ns(m.header) for m in stream] == [stamp_ns(p.header) for p in first]
    ros.call(request(stamp=(2000, 0)))
    assert ros.spin_until(lambda: len(stream) >= 24, timeout=10.0)
    second = ros.call(request(start=THESIS_GOAL, goal=THESIS_START, stamp=(3000, 0))).plan.poses
    assert ros.spin_until(lambda: sum(m.header.stamp.sec >= 3000 for m in stream) == 21,
                          timeout=10.0)
    ros.spin_for(0.3)
    later = [m.header.stamp.sec >= 3000 for m in stream[21:]]
    switched = later.index(True)
    assert 3 <= switched < 21, 'the second stream was not cut short'
    assert all(later[switched:]), 'the second stream went on after the third began'
    assert [stamp_ns(m.header) for m in stream[21 + switched:]] == \
        [stamp_ns(p.header) for p in second]


# --- shutdown ----------------------------------------------------------------------------

def signal_cleanly(process: subprocess.Popen, signum: int, when: str = '') -> None:
    """Send ``signum``; assert the node exits with status 0, no traceback, in EXIT_WITHIN."""
    sent = time.monotonic()
    process.send_signal(signum)
    process.wait(timeout=20.0)
    took = time.monotonic() - sent
    out, err = finish(process)
    assert process.returncode == 0, err
    assert 'Traceback' not in out + err, err
    assert took <= EXIT_WITHIN, f'{signal.Signals(signum).name}{when}: exit took {took:.2f} s'


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM])
def test_signal_ends_the_node_cleanly(context, signum):
    namespace = f'/proc_signal_{os.getpid()}_{int(signum)}'
    processes = [run_node(f'{namespace}_{i}', '--params-file',
                          str(ROOT / 'config' / 'so3_interp.yaml')) for i in range(TRIES)]
    try:
        for i, process in enumerate(processes):
            ros = Client(context, f'{namespace}_{i}')
            try:
                ros.connect()
                assert len(ros.call(request()).plan.poses) == 100
            finally:
                ros.close()
            signal_cleanly(process, signum)
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.communicate()


# --- profiles, across processes ----------------------------------------------------------

#: ~/report with room for every answer of a test (LATCHED keeps one).
REPORTS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: The most samples a request may ask for: planned and filled, a few seconds' work.
LARGE = 100_000


def profile_client(ros: Client, profile: str, node: Optional[Node] = None):
    """Return a client of ``~/<profile>/interpolate`` on ``node`` (the harness's), connected."""
    client = (node or ros.client).create_client(GetPlan, ros.topic(f'{profile}/interpolate'))
    assert client.wait_for_service(timeout_sec=30.0), f'no ~/{profile}/interpolate'
    return client


def first_answer(ros: Client, client, message):
    """Call a new ``client`` of the node, again if the answer was lost (see Client.call)."""
    ros.spin_for(SETTLE)
    future = client.call_async(message)
    if not ros.spin_until(future.done, timeout=FIRST_ANSWER):
        future = client.call_async(message)
        assert ros.spin_until(future.done, timeout=30.0), 'the node did not answer'
    return future.result()


def orientations(response: GetPlan.Response) -> np.ndarray:
    return np.array([quaternion(p.pose.orientation) for p in response.plan.poses])


def reported(reports: list, stamp: int) -> list:
    """Return the reports of the answer stamped ``stamp`` (ns)."""
    return [report for report in reports if stamp_ns(report.header) == stamp]


def test_two_clients_calling_two_profiles_at_once_get_their_own_answers(start_node, context):
    ros = start_node('-p', 'profiles:=[geo, zyz]', '-p', 'zyz.parameterization:=ZYZ', '-p',
                     'samples:=30', '-p', 'stream:=off')
    other = Node('so3_interp_other', context=context, namespace=ros.namespace)
    ros.executor.add_node(other)
    try:
        clients = {'geo': profile_client(ros, 'geo'), 'zyz': profile_client(ros, 'zyz', other)}
        reports = {p: ros.subscribe(DiagnosticArray, f'{p}/report', REPORTS) for p in clients}
        plain = ros.subscribe(DiagnosticArray, 'report', REPORTS)
        for client in clients.values():
            assert len(first_answer(ros, client, request()).plan.poses) == 30
        parameterizations = {'geo': 'geodesic', 'zyz': 'ZYZ'}
        for k in range(3):
            goal = zyz_degrees(70 + 10 * k, 150, 80 - 20 * k)
            expected = {p: plan(PlanRequest(start=THESIS_START, goal=goal, samples=30,
                                            parameterization=parameterizations[p]))
                        for p in clients}
            assert not np.allclose(expected['geo'].quaternions, expected['zyz'].quaternions)
            # Both requests are out before either answer is read.
            futures = {p: client.call_async(request(goal=goal, stamp=(k + 1, i)))
                       for i, (p, client) in enumerate(clients.items())}
            assert ros.spin_until(lambda: all(f.done() for f in futures.values()))
            for i, (profile, future) in enumerate(futures.items()):
                stamp = (k + 1) * 10**9 + i
                response = future.result()
                assert stamp_ns(response.plan.header) == stamp
                np.testing.assert_allclose(orientations(response), expected[profile].quaternions,
                                           rtol=0, atol=1e-12)
                assert ros.spin_until(lambda: reported(reports[profile], stamp)), profile
                report, = reported(reports[profile], stamp)
                assert report.status[0].name == f'so3_interp: {profile}/interpolate'
                assert report_values(report) == dict(expected[profile].report)
        assert plain == [], 'a profile answer was reported on ~/report'
    finally:
        ros.executor.remove_node(other)
        other.destroy_node()


def test_a_large_plan_holds_up_neither_another_profile_nor_the_parameter_services(
        start_node, context):
    ros = start_node('-p', 'profiles:=[big, small]', '-p', 'stream:=off', '-p',
                     f'big.samples:={LARGE}', '-p', 'small.samples:=10', '-p',
                     'small.parameterization:=ZYZ')
    big_reports = ros.subscribe(DiagnosticArray, 'big/report', REPORTS)
    small = profile_client(ros, 'small')
    parameters = ros.client.create_client(GetParameters, ros.topic('get_parameters'))
    assert parameters.wait_for_service(timeout_sec=30.0)
    assert len(first_answer(ros, small, request()).plan.poses) == 10
    names = ['big.samples', 'small.samples', 'small.parameterization']
    first_answer(ros, parameters, GetParameters.Request(names=names))
    # The large plan's client is never spun, so its answer is not read here (reading 100,000
    # poses takes this process seconds); ~/big/report, sent after it, tells it was answered.
    sender = Node('so3_interp_large', context=context, namespace=ros.namespace)
    try:
        big = profile_client(ros, 'big', sender)
        ros.spin_for(SETTLE)
        big.call_async(request(stamp=(1, 0)))
        ros.spin_for(0.3)  # the node has the request, and works at it for seconds
        quick = small.call_async(request(stamp=(2, 0)))
        asked = parameters.call_async(GetParameters.Request(names=names))
        assert ros.spin_until(lambda: (quick.done() and asked.done()) or big_reports,
                              timeout=60.0)
        assert quick.done(), 'the small request waited for the large plan of another profile'
        assert asked.done(), 'the parameter service waited for the large plan'
        assert not big_reports, 'the large plan was done before the small request was sent'
        expected = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, samples=10,
                                    parameterization='ZYZ'))
        np.testing.assert_allclose(orientations(quick.result()), expected.quaternions, rtol=0,
                                   atol=1e-12)
        values = asked.result().values
        assert [values[0].integer_value, values[1].integer_value, values[2].string_value] == \
            [LARGE, 10, 'ZYZ']
        # And the large plan is answered in full all the same.
        assert ros.spin_until(lambda: big_reports, timeout=60.0), 'no answer to the large plan'
        report = big_reports[-1]
        assert stamp_ns(report.header) == 10**9
        assert report.status[0].name == 'so3_interp: big/interpolate'
        assert report_values(report)['samples'] == str(LARGE)
    finally:
        sender.destroy_node()


@pytest.mark.parametrize('busy', ['large request', 'large trajectory', 'realtime stream'])
@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM])
def test_signal_during_a_large_request_or_a_stream_ends_the_node_cleanly(
        context, signum, busy):
    namespace = f'/proc_busy_{os.getpid()}_{int(signum)}_{busy.replace(" ", "_")}'
    process = run_node(namespace, '-p', 'profiles:=[big, live]', '-p', 'stream:=off', '-p',
                       f'big.samples:={LARGE}', '-p', 'live.samples:=1000', '-p',
                       'live.duration:=20.0', '-p', 'live.stream:=realtime')
    ros = Client(context, namespace)
    sender = Node('so3_interp_large', context=context, namespace=namespace)
    try:
        ros.connect()
        profile = 'live' if busy == 'realtime stream' else 'big'
        reports = ros.subscribe(DiagnosticArray, f'{profile}/report', REPORTS)
        stream = ros.subscribe(QuaternionStamped, 'live/orientation')
        client = profile_client(ros, profile)
        if busy == 'large request':
            ros.spin_for(SETTLE)
            future = client.call_async(request())
            ros.spin_for(0.3)  # planned (0.1 s); filling 100,000 poses takes a second or two
            assert not future.done() and not reports
        elif busy == 'large trajectory':
            # The report goes out right after the response, before ~/trajectory, whose
            # 100,000 points take seconds to fill: the signal comes while they are filled.
            # The request's client is never spun (reading the answer would take seconds here).
            trajectories = ros.subscribe(MultiDOFJointTrajectory, 'big/trajectory', LATCHED)
            ros.spin_for(SETTLE)
            profile_client(ros, profile, sender).call_async(request())
            assert ros.spin_until(lambda: reports, timeout=60.0), 'the large plan was not sent'
        else:
            assert len(first_answer(ros, client, request()).plan.poses) == 1000
            assert ros.spin_until(lambda: len(stream) >= 5, timeout=10.0)
        signal_cleanly(process, signum, f' during a {busy}')
        ros.spin_for(0.2)
        if busy == 'large request':
            # Abandoned: no answer, or an empty one sent as the node went down; no report.
            assert not future.done() or future.result().plan.poses == [], 'answered in full'
            assert not reports, 'the abandoned request was reported'
        elif busy == 'large trajectory':
            assert not trajectories, 'the trajectory was published in full, not cut short'
        else:
            assert 5 <= len(stream) < 1000, 'the stream did not run or did not stop'
    finally:
        sender.destroy_node()
        ros.close()
        if process.poll() is None:
            process.kill()
            process.communicate()


@pytest.mark.parametrize('overrides, named', [
    (['profiles:=[1a]'], ['profiles', "'1a'"]),
    (['profiles:=[geo, geo]'], ['profiles', "'geo'"]),
    (['profiles:=[qos_overrides]'], ['profiles', "'qos_overrides'"]),
    (['profiles:=[1, 2]'], ['profiles']),
    (['profiles:=[geo]', 'geo.samples:=1'], ['geo.samples']),
], ids=['leading digit', 'twice', 'reserved', 'integers', 'profile samples'])
def test_invalid_profiles_end_the_node_with_one_fatal_line(overrides, named):
    arguments = [word for override in overrides for word in ('-p', override)]
    process = run_node(f'/proc_bad_profiles_{os.getpid()}', *arguments)
    out, err = finish(process)
    assert process.returncode == 1, out + err
    fatal = [line for line in err.splitlines() if 'FATAL' in line]
    assert len(fatal) == 1 and all(word in fatal[0] for word in named), err
    assert 'Traceback' not in out + err and 'serving' not in out + err


def test_params_file_with_profiles(start_node, tmp_path):
    mine = tmp_path / 'profiles.yaml'
    mine.write_text('/**/so3_interp:\n'
                    '  ros__parameters:\n'
                    '    samples: 20\n'
                    '    stream: burst\n'
                    '    profiles: [geo, zyz]\n'
                    '    zyz:\n'
                    '      parameterization: ZYZ\n'
                    '      samples: 12\n'
                    '      stream: off  # unquoted: YAML false, taken as meant\n'
                    '      frame_id: odom\n')
    ros = start_node('--params-file', str(mine), '-p', 'zyz.samples:=13')
    streams = {p: ros.subscribe(QuaternionStamped, f'{p}/orientation') for p in ('geo', 'zyz')}
    reports = ros.subscribe(DiagnosticArray, 'zyz/report', REPORTS)
    clients = {p: profile_client(ros, p) for p in ('geo', 'zyz')}
    geo = first_answer(ros, clients['geo'], request(stamp=(5, 0)))
    zyz = first_answer(ros, clients['zyz'], request(stamp=(6, 0)))
    # geo: the node's values from the file; zyz: its own, and -p beats the file.
    np.testing.assert_allclose(orientations(geo), plan(PlanRequest(
        start=THESIS_START, goal=THESIS_GOAL, samples=20)).quaternions, rtol=0, atol=1e-12)
    expected = plan(PlanRequest(start=THESIS_START, goal=THESIS_GOAL, samples=13,
                                parameterization='ZYZ'))
    np.testing.assert_allclose(orientations(zyz), expected.quaternions, rtol=0, atol=1e-12)
    assert (geo.plan.header.frame_id, zyz.plan.header.frame_id) == ('map', 'odom')
    assert ros.spin_until(lambda: len(streams['geo']) == 20 and reported(reports, 6 * 10**9))
    ros.spin_for(0.2)
    assert len(streams['geo']) == 20 and streams['zyz'] == []  # zyz's stream is off
    report = reported(reports, 6 * 10**9)[-1]  # asked twice if the first answer was lost
    assert report.status[0].name == 'so3_interp: zyz/interpolate'
    assert report_values(report) == dict(expected.report)
    parameters = ros.client.create_client(GetParameters, ros.topic('get_parameters'))
    assert parameters.wait_for_service(timeout_sec=30.0)
    values = first_answer(ros, parameters, GetParameters.Request(
        names=['profiles', 'zyz.stream', 'geo.stream', 'geo.samples'])).values
    got = (list(values[0].string_array_value), values[1].string_value, values[2].string_value,
           values[3].integer_value)
    assert got == (['geo', 'zyz'], 'off', 'burst', 20)
