#!/usr/bin/env python3
"""
The node's ~/waypoints round trip, out of process, against its service for the same N.

The node runs in its own process (N = 1000, stream off, ZYZ best and the geodesic).  This
process, as a trajectory consumer, subscribes to its ~/report and, interleaved, calls the
service ~/interpolate between two seeded random orientations and publishes a nav_msgs/Path of
K = 10 seeded random orientations to ~/waypoints, each with a stamp of its own.  Printed: the
p50 and p90 of the service's call to response, of its call to report (the report follows the
response), and of the Path's publish to the report that echoes its stamp, and the ratio of
the last two.  It prints figures and asserts nothing but that every answer came.  DDS stays
on loopback (bench/ros_bench.py):
    python3 bench/node_waypoints.py [--calls 50] [--waypoints 10] [--samples 1000]
"""

import argparse
import os
import statistics
import sys
import time
from typing import Dict, List

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import Client, quaternion_request, random_quaternions, start_node, stop

from common import machine, percentile, table  # noqa: I100

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from nav_msgs.srv import GetPlan
import numpy as np
import rclpy
from so3_interp.ros.channel import LATCHED

MODES = ('geodesic', 'ZYZ')


def path_message(quaternions: np.ndarray, stamp: int) -> Path:
    """Build a Path through ``quaternions`` (K, 4) whose header stamp (s) its report echoes."""
    message = Path()
    message.header.frame_id = 'map'
    message.header.stamp.sec = stamp
    for q in quaternions:
        pose = PoseStamped()
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
        message.poses.append(pose)
    return message


def round_trips(parameterization: str, calls: int, waypoints: int,
                samples: int) -> Dict[str, List[float]]:
    """Time the service and the Path on one node; every answer must come within 30 s."""
    namespace = f'/bench_waypoints_{os.getpid()}'
    node = start_node(namespace, f'parameterization:={parameterization}',
                      f'samples:={samples}', 'stream:=off')
    client = Client('bench_waypoints_client')
    reports = []
    try:
        client.node.create_subscription(DiagnosticArray, f'{namespace}/so3_interp/report',
                                        lambda message: reports.append(
                                            (time.perf_counter(), message)), LATCHED)
        service = client.node.create_client(GetPlan, f'{namespace}/so3_interp/interpolate')
        publisher = client.node.create_publisher(Path, f'{namespace}/so3_interp/waypoints', 10)
        if not client.connect(service, 30.0):
            raise SystemExit('the node did not come up')
        if not client.wait(lambda: publisher.get_subscription_count() > 0, 30.0):
            raise SystemExit('the node does not subscribe to ~/waypoints')
        rng = np.random.default_rng(11)
        times = {'response': [], 'service report': [], 'waypoints report': []}
        for i in range(calls + 3):  # 3 warm-up rounds
            pair = random_quaternions(rng, 2)
            seen = len(reports)
            start = time.perf_counter()
            response = client.call(service, quaternion_request(*pair, frame='map'), 30.0)
            answered = time.perf_counter()
            if response is None or len(response.plan.poses) != samples:
                raise SystemExit(f'call {i}: no plan of {samples} poses')
            if not client.wait(lambda: len(reports) > seen, 30.0):
                raise SystemExit(f'call {i}: no report')
            service_report = reports[-1][0]
            stamp = 1000 + i

            def echoed():
                return any(_value(m, 'request_stamp') == f'{stamp}.000000000'
                           for _, m in reports[seen:])

            start_path = time.perf_counter()
            publisher.publish(path_message(random_quaternions(rng, waypoints), stamp))
            if not client.wait(echoed, 30.0):
                raise SystemExit(f'path {i}: no report echoing stamp {stamp}')
            arrived = next(t for t, m in reports[seen:]
                           if _value(m, 'request_stamp') == f'{stamp}.000000000')
            level = next(m for _, m in reports[seen:]
                         if _value(m, 'request_stamp') == f'{stamp}.000000000').status[0].level
            if level != b'\x00' and level != 0:
                raise SystemExit(f'path {i}: refused')
            if i >= 3:
                times['response'].append(answered - start)
                times['service report'].append(service_report - start)
                times['waypoints report'].append(arrived - start_path)
    finally:
        client.close()
        stop(node)
    return times


def _value(message: DiagnosticArray, key: str) -> str:
    for status in message.status:
        for pair in status.values:
            if pair.key == key:
                return pair.value
    return ''


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--calls', type=int, default=50, help='timed rounds per mode')
    parser.add_argument('--waypoints', type=int, default=10, help='K of each Path')
    parser.add_argument('--samples', type=int, default=1000, help='N of both')
    args = parser.parse_args()
    rclpy.init()
    try:
        rows = []
        for mode in MODES:
            times = round_trips(mode, args.calls, args.waypoints, args.samples)
            cells = [f'{statistics.median(times[k]) * 1e3:.2f}'
                     f' ({percentile(times[k], 90) * 1e3:.2f})'
                     for k in ('response', 'service report', 'waypoints report')]
            ratio = statistics.median(times['waypoints report']) / statistics.median(
                times['service report'])
            rows.append([mode, f'{args.samples:,}', *cells, f'{ratio:.2f}'])
    finally:
        rclpy.try_shutdown()
    print(f'## ~/waypoints (K = {args.waypoints}) against ~/interpolate, N = {args.samples},'
          f' {args.calls} rounds each, p50 (p90) ms\n')
    print(machine() + '\n')
    print(table(['parameterization', 'N', 'service: call to response',
                 'service: call to report', f'Path of {args.waypoints}: publish to report',
                 'Path / service (to report)'], rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
