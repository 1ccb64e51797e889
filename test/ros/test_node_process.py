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
from typing import List, Tuple

import numpy as np
import pytest

os.environ['ROS_PYTHON_CHECK_FIELDS'] = '1'  # before any message module loads
rclpy = pytest.importorskip(
    'rclpy', reason="rclpy is not importable: pip install '.[ros]' or source a ROS 2 Jazzy setup")

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402, I100
from geometry_msgs.msg import PoseArray, QuaternionStamped  # noqa: E402
from nav_msgs.srv import GetPlan  # noqa: E402
from rclpy.node import Node  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from test_node import (Harness, LATCHED, quaternion, report_values, request,  # noqa: E402
                       same_rotation, stamp_ns, THESIS_GOAL, THESIS_START, zyz_degrees)
from test_node_waypoints import (check_every_topic, expected_plan, path_message,  # noqa: E402
                                 Topics)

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


def namespace_of(test) -> str:
    name = f'/proc_{os.getpid()}_{test.node.name}'
    return ''.join(c if c.isalnum() or c in '/_' else '_' for c in name)


@pytest.fixture
def start_node(context, request):
    """Start the node with ROS arguments; return a client connected to it."""
    started: List[Tuple[subprocess.Popen, Client]] = []

    def start(*arguments: str) -> Client:
        namespace = namespace_of(request)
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
            sent = time.monotonic()
            process.send_signal(signum)
            process.wait(timeout=20.0)
            took = time.monotonic() - sent
            out, err = finish(process)
            assert process.returncode == 0, err
            assert 'Traceback' not in out + err
            assert took <= EXIT_WITHIN, f'{signum.name}: exit took {took:.2f} s'
    finally:
        for process in processes:
            if process.poll() is None:
                process.kill()
                process.communicate()
