"""
What the node benchmarks share: DDS on loopback, the node in its own process, a client.

Also the reading of a child's 'ready' line and of the JSON it prints last.

Importing this module sets the environment (before rclpy loads; children inherit it) and puts
the repository first on sys.path (through ``common``), so the node and the planner are this
tree's.
"""

import json
import os
from pathlib import Path
import subprocess
import sys
import threading
import time
from typing import Callable, Optional, Sequence

from common import ROOT
from so3_interp.ros.environment import local_ros_environment

os.environ.update(local_ros_environment(ROOT, os.getpid(), os.environ))

from nav_msgs.srv import GetPlan  # noqa: E402, I100
import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from rclpy.executors import (Executor, ExternalShutdownException,  # noqa: E402
                             SingleThreadedExecutor)
from rclpy.node import Node  # noqa: E402
from so3_interp.ros.node import spin  # noqa: E402

#: Seconds between seeing a service and calling it (see Client.connect).
SETTLE = 1.0
#: The node's main(), the entry point of `ros2 run so3_interp interpolator` and so3-interp-node.
NODE_CODE = 'import sys; from so3_interp.ros.node import main; sys.exit(main())'


def serve(node: Node, executor: Executor) -> int:
    """
    Child: spin ``node`` as the node's main() does until its context is shut down, then end.

    Ctrl-C, SIGTERM (a parent's stop()) or ``rclpy.try_shutdown()`` from a thread end it.
    """
    executor.add_node(node)
    try:
        spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def stdin_closed() -> threading.Event:
    """Return an event set when standard input closes: how a parent ends a child's loop."""
    closed = threading.Event()

    def wait_for_eof() -> None:
        sys.stdin.read()
        closed.set()

    threading.Thread(target=wait_for_eof, daemon=True).start()
    return closed


def start_node(namespace: str, *parameters: str, capture: bool = False) -> subprocess.Popen:
    """Start the node in its own process under ``namespace``, ``-p`` for each parameter."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    arguments = [a for p in parameters for a in ('-p', p)]
    pipe = subprocess.PIPE if capture else None
    return subprocess.Popen([sys.executable, '-c', NODE_CODE, '--ros-args',
                             '-r', f'__ns:={namespace}', *arguments], env=env,
                            stdout=pipe, stderr=pipe, text=True)


def stop(process: subprocess.Popen) -> None:
    """End a child with SIGTERM, or kill it after 20 s."""
    if process.poll() is None:
        process.terminate()
    try:
        process.wait(timeout=20.0)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def ready(process: subprocess.Popen, what: str) -> None:
    """Wait for a child's 'ready' line on its piped stdout."""
    if process.stdout.readline().strip() != 'ready':
        raise SystemExit(f'{what} did not come up (status {process.poll()})')


def last_json(process: subprocess.Popen, what: str, timeout: float):
    """Wait for a child to end (its stdin closed, if piped); return its last line's JSON."""
    out = process.communicate(timeout=timeout)[0].strip().splitlines()
    if process.returncode != 0 or not out:
        raise SystemExit(f'{what} failed (status {process.returncode})')
    return json.loads(out[-1])


def rss_kb(pid: int, field: str = 'VmRSS') -> int:
    """Return a memory figure of process ``pid`` from /proc (kB): VmRSS, or VmHWM (peak)."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith(field + ':'):
            return int(line.split()[1])
    raise ValueError(f'no {field} for process {pid}')


def quaternion_request(start: Sequence[float], goal: Sequence[float], frame: str = '',
                       goal_frame: str = '', tolerance: float = 0.0) -> GetPlan.Request:
    """Build a GetPlan request between two quaternions (x, y, z, w)."""
    request = GetPlan.Request()
    request.tolerance = float(tolerance)
    request.start.header.frame_id, request.goal.header.frame_id = frame, goal_frame
    for pose, q in ((request.start, start), (request.goal, goal)):
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
    return request


def random_quaternions(rng: np.random.Generator, count: int) -> np.ndarray:
    """Draw ``count`` Haar-uniform unit quaternions, shape (count, 4)."""
    q = rng.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


class Client:
    """One client node and its executor, spun by hand (no spin_until_future_complete)."""

    def __init__(self, name: str) -> None:
        self.node = Node(name)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)

    def wait(self, done: Callable[[], bool], timeout: float) -> bool:
        """
        Spin until ``done()`` or ``timeout`` seconds; return ``done()``.

        Not spin_until_future_complete: in Jazzy it adds a done callback to the future on
        every spin, and those pile up as tasks for the later calls.
        """
        deadline = time.perf_counter() + timeout
        while not done() and time.perf_counter() < deadline:
            self.executor.spin_once(timeout_sec=min(0.1, timeout))
        return done()

    def connect(self, client, timeout: float) -> bool:
        """
        Wait for ``client``'s service, then SETTLE seconds more; return whether it came up.

        A service is seen before its response writer has matched this client's reader, and
        rmw_fastrtps then drops the first response ("failed to send response (timeout)").
        """
        if not client.wait_for_service(timeout_sec=timeout):
            return False
        self.wait(lambda: False, SETTLE)
        return True

    def call(self, client, request, timeout: float = 10.0) -> Optional[object]:
        """Call a service; return its response, or None after ``timeout`` seconds."""
        future = client.call_async(request)
        if not self.wait(future.done, timeout):
            client.remove_pending_request(future)
            return None
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
