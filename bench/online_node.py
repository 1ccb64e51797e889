#!/usr/bin/env python3
"""
The node's online goals, out of process: planning time, goal to first new sample, jitter.

The node runs in its own process (timing optimal, geodesic, 1 rad/s and 2 rad/s^2, N = 100,
stream realtime).  This process publishes ``--rate`` goals a second (100) on ~/goal for
``--seconds`` (10): a slowly moving target, turning at 0.5 rad/s about an axis that wanders
at random (seeded), so that nearly every goal takes over a motion.  It stamps each goal with
the time it publishes it; the node's ~/report of a goal echoes that stamp
(``request_stamp``) and names its ``takeover_time``, the stamp of the goal's first sample on
~/orientation, which this process subscribes to.  Printed, after the first ``--warmup`` goals:

- ``planning_time`` of the goal reports, p50 and p99; goal p99 <= 1 ms;
- goal published to its first new sample received (the sample stamped ``takeover_time``),
  p50 and p99; goal p99 <= 5 ms;
- the stream's jitter, receipt time minus stamp of every sample meanwhile, p99 minus p50;
  goal <= 2 ms;
- for reference, ``plan()`` alone on the same requests (each report's takeover state to its
  goal), timed in this process after the run: what of ``planning_time`` is the planner's; and
  ``waiting_time``, from a goal's receipt to the start of its planning (an older one's);
- goals sent, reports received, goals refused, goals the node dropped (a later one came
  before they were planned: ``goals_dropped`` of the last report).

No assertions on times: it prints figures.  DDS stays on loopback (bench/ros_bench.py).

    python3 bench/online_node.py [--seconds 10] [--rate 100] [--warmup 20] [--quick]

``--quick`` is a smoke run (2 s of goals), not for quoting.
"""

import argparse
import math
import os
import sys
import time
from typing import Dict, List, Tuple

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import Client, start_node, stop

from common import machine, percentile, verdict  # noqa: I100

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100
from geometry_msgs.msg import PoseStamped, QuaternionStamped
import numpy as np
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from so3_interp.planner import plan, PlanRequest
from so3_interp.ros.channel import STREAM_DEPTH
from so3_interp.ros.commanded import TAKEOVER_LEAD

NS_PER_S = 1_000_000_000
#: The node's parameters: a channel that can take over a motion.
PARAMETERS = ('timing:=optimal', 'parameterization:=geodesic', 'max_angular_velocity:=1.0',
              'max_angular_acceleration:=2.0', 'samples:=100', 'stream:=realtime')
#: The same, as the node's plan requests have them.
REQUEST = {'timing': 'optimal', 'parameterization': 'geodesic', 'max_angular_velocity': 1.0,
           'max_angular_acceleration': 2.0, 'samples': 100}
#: The goals (s): planning time p99, goal to first new sample p99, stream jitter p99 - p50.
GOALS = {'planning': 1e-3, 'latency': 5e-3, 'jitter': 2e-3}
#: The target turns this fast (rad/s) about its axis, which wanders this much (rad/s^0.5).
TARGET_RATE, WANDER = 0.5, 1.0
#: Every report of the run, however fast they come (the node's writer keeps one).
REPORTS = QoSProfile(depth=10_000, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Return the quaternion (x, y, z, w) of ``angle`` rad about the unit ``axis``."""
    return np.append(axis * math.sin(angle / 2.0), math.cos(angle / 2.0))


def multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return the quaternion product a b, (x, y, z, w)."""
    (x1, y1, z1, w1), (x2, y2, z2, w2) = a, b
    return np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def targets(count: int, period: float, seed: int = 5) -> np.ndarray:
    """Return ``count`` goals ``period`` s apart: the target turning about a wandering axis."""
    rng = np.random.default_rng(seed)
    axis = np.array([0.0, 0.0, 1.0])
    q = np.array([0.0, 0.0, 0.0, 1.0])
    result = []
    for _ in range(count):
        axis = axis + WANDER * math.sqrt(period) * rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        q = multiply(about(axis, TARGET_RATE * period), q)
        q /= np.linalg.norm(q)
        result.append(q)
    return np.array(result)


def stamp_ns(header) -> int:
    return header.stamp.sec * NS_PER_S + header.stamp.nanosec


def stamp_of(text: str) -> int:
    """Return the ns of a report's stamp text, ``sec.nanosec``."""
    sec, nanosec = text.split('.')
    return int(sec) * NS_PER_S + int(nanosec)


def numbers(text: str) -> Tuple[float, ...]:
    return tuple(float(v) for v in text.split())


def plan_alone(values: dict, goal: List[float]) -> float:
    """Return the seconds plan() takes here for the request of a goal report's ``values``."""
    request = PlanRequest(start=numbers(values['takeover_orientation']), goal=tuple(goal),
                          start_angular_velocity=numbers(values['takeover_angular_velocity']),
                          start_angular_acceleration=numbers(
                              values['takeover_angular_acceleration']), **REQUEST)
    start = time.perf_counter()
    plan(request)
    return time.perf_counter() - start


def run(seconds: float, rate: float) -> Tuple[Dict[int, List[float]], List[Tuple[int, int]],
                                              List[dict]]:
    """
    Stream goals to a fresh node; return what came back.

    Returns each goal by its stamp (ns, when it was published), the (stamp, receipt ns) of
    every sample on ~/orientation, and the values of every goal report.
    """
    namespace = f'/bench_online_{os.getpid()}'
    node = start_node(namespace, *PARAMETERS)
    client = Client('bench_online')
    samples: List[Tuple[int, int]] = []
    reports: List[dict] = []
    sent: Dict[int, List[float]] = {}
    clock = client.node.get_clock()
    try:
        client.node.create_subscription(
            QuaternionStamped, f'{namespace}/so3_interp/orientation',
            lambda m: samples.append((stamp_ns(m.header), clock.now().nanoseconds)),
            STREAM_DEPTH)
        client.node.create_subscription(
            DiagnosticArray, f'{namespace}/so3_interp/report',
            lambda m: reports.append({kv.key: kv.value for kv in m.status[0].values}
                                     | {'level': m.status[0].level}), REPORTS)
        publisher = client.node.create_publisher(PoseStamped, f'{namespace}/so3_interp/goal',
                                                 10)
        if not client.wait(lambda: publisher.get_subscription_count() > 0
                           and client.node.count_publishers(
                               f'{namespace}/so3_interp/orientation') > 0, 30.0):
            raise SystemExit('the node did not come up')
        client.wait(lambda: False, 1.0)  # its writers match this process's readers too
        goals = iter(targets(int(seconds * rate), 1.0 / rate).tolist())

        def publish() -> None:
            q = next(goals, None)
            if q is None:
                return
            message = PoseStamped()
            message.header.frame_id = 'map'
            now = clock.now().nanoseconds
            message.header.stamp.sec, message.header.stamp.nanosec = divmod(now, NS_PER_S)
            o = message.pose.orientation
            o.x, o.y, o.z, o.w = q
            publisher.publish(message)
            sent[now] = q

        client.node.create_timer(1.0 / rate, publish)
        client.wait(lambda: False, seconds + 3.0)  # the last goals' motions
    finally:
        client.close()
        stop(node)
    return sent, samples, reports


def main() -> int:
    """Parse the arguments; run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seconds', type=float, default=10.0, help='how long goals are sent')
    parser.add_argument('--rate', type=float, default=100.0, help='goals a second')
    parser.add_argument('--warmup', type=int, default=20, help='first goals not counted')
    parser.add_argument('--quick', action='store_true', help='smoke: 2 s of goals')
    args = parser.parse_args()
    if args.quick:
        args.seconds, args.warmup = 2.0, 10
    rclpy.init()
    try:
        if args.quick:
            print('--quick: smoke sizes, not for quoting')
        print(f'load average {os.getloadavg()[0]:.2f}; rmw '
              f'{os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp (default)")}; '
              f'ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}\n{machine()}', flush=True)
        sent, samples, reports = run(args.seconds, args.rate)
    finally:
        rclpy.try_shutdown()
    order = {stamp: index for index, stamp in enumerate(sorted(sent))}
    received = {}
    for stamp, receipt in samples:
        received.setdefault(stamp, receipt)  # a stamp is published once
    planning, latency, alone, waiting = [], [], [], []
    refused = 0
    for values in reports:
        published = stamp_of(values['request_stamp'])
        if order.get(published, -1) < args.warmup:
            continue
        if 'error' in values:
            refused += 1
            continue
        planning.append(float(values['planning_time']))
        waiting.append(float(values['waiting_time']))
        alone.append(plan_alone(values, sent[published]))
        first = received.get(stamp_of(values['takeover_time']))
        if first is not None:
            latency.append((first - published) / NS_PER_S)
    late = [(receipt - stamp) / NS_PER_S for stamp, receipt in samples]
    dropped = reports[-1]['goals_dropped'] if reports else '-'
    print(f'\nOnline goals: {len(sent)} goals at {args.rate:g} Hz for {args.seconds:g} s, '
          f'the first {args.warmup} not counted; TAKEOVER_LEAD {TAKEOVER_LEAD * 1e3:g} ms; '
          f'{len(reports)} goal reports, {refused} refused, {dropped} goals dropped by the '
          f'node; {len(latency)} first samples matched; {len(samples)} samples received\n')
    print('| figure | p50 ms | p99 ms | goal | |')
    print('|---|---|---|---|---|')
    rows = (('planning_time (report)', planning, 'planning', 'p99 <= 1 ms'),
            ('plan() alone on the same requests, here', alone, '', '(reference)'),
            ('waiting_time (report)', waiting, '', '(reference)'),
            ('goal published to its first sample received', latency, 'latency', 'p99 <= 5 ms'))
    for label, values, key, goal in rows:
        mark = verdict(bool(values) and percentile(values, 99) <= GOALS[key]) if key else ''
        if not values:
            print(f'| {label} | - | - | {goal} | {mark} |')
            continue
        p50, p99 = percentile(values, 50), percentile(values, 99)
        print(f'| {label} | {p50 * 1e3:.3f} | {p99 * 1e3:.3f} | {goal} | {mark} |')
    if late:
        p50, p99 = percentile(late, 50), percentile(late, 99)
        print(f'| stream: receipt minus stamp | {p50 * 1e3:.3f} | {p99 * 1e3:.3f} | '
              f'p99 - p50 = {(p99 - p50) * 1e3:.3f} ms <= 2 ms | '
              f'{verdict(p99 - p50 <= GOALS["jitter"])} |')
    else:
        print(f'| stream: receipt minus stamp | - | - | p99 - p50 <= 2 ms | {verdict(False)} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
