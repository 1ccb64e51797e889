#!/usr/bin/env python3
"""
Soak the node, out of process, bounded: many mixed requests, then one big request each.

1. ``--requests`` calls (N = 100, stream off), each with a random one of the 15
   parameterizations, set through the node's parameter service when it changes: random,
   identity, exactly gimbal-locked and antipodal boundaries, and 5 % bad requests (zero, NaN or
   Inf quaternions, differing frames).  Each answer is checked against the ROS-free planner
   ``so3_interp.planner.plan``.  Printed: answers lost (no answer within ``--timeout``), wrong
   answers, the node's RSS growth from request ``--requests`` / 10 to the last, and whether
   it still serves at the end.
2. For each parameterization in ``--big``: one request of ``--big-samples`` samples from a
   locked start.  Printed: the time to answer, the node's peak RSS during it, and how long a
   small request sent right after it waits.  A request not answered within ``--big-timeout``,
   or a node above ``--max-rss-gb``, ends that node; a fresh one serves the next.

    python3 bench/node_soak.py [--requests 10000] [--timeout 10] [--big-samples 100000]
                               [--big XYZ ...] [--big-timeout 300] [--max-rss-gb 6] [--seed 0]
"""

import argparse
import math
import os
from pathlib import Path
import sys
import time
from typing import List, Optional, Tuple

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import (Client, quaternion_request, random_quaternions, rss_kb, start_node,
                       stop)

from nav_msgs.srv import GetPlan  # noqa: I100
import numpy as np
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.parameter import Parameter
from so3_interp.comparison.candidates import PARAMETERIZATIONS
from so3_interp.planner import plan, PlanRequest
from so3_interp.rotations.euler import euler_to_matrix
from so3_interp.rotations.quaternions import quaternion_from_matrix
from so3_interp.rotations.sequences import ABA_SEQUENCES, SEQUENCES

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
#: Boundary kinds and their shares of the requests.
KINDS = {'random': 0.35, 'identity': 0.2, 'locked': 0.2, 'antipodal': 0.2, 'bad': 0.05}
BAD = ('zero', 'nan', 'inf', 'frames')
SMALL = 100


def locked(parameterization: str, rng: np.random.Generator) -> np.ndarray:
    """Return an exactly gimbal-locked orientation of the sequence (ZYZ's if none)."""
    sequence = parameterization if parameterization in SEQUENCES else 'ZYZ'
    middle = 0.0 if sequence in ABA_SEQUENCES else math.pi / 2
    a, c = rng.uniform(-math.pi, math.pi, size=2)
    return quaternion_from_matrix(euler_to_matrix([a, middle, c], sequence))


def half_turn(q: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Return q composed with a rotation by pi about ``axis``: an antipodal goal."""
    u = axis / np.linalg.norm(axis)  # the half turn's quaternion is (u, 0)
    return np.append(q[3] * u + np.cross(q[:3], u), -np.dot(q[:3], u))


def boundaries(kind: str, parameterization: str,
               rng: np.random.Generator) -> Tuple[np.ndarray, np.ndarray, str]:
    """Return start, goal and the goal frame ('' or differing) of one request."""
    start, goal = random_quaternions(rng, 2)
    if kind == 'identity':
        start = IDENTITY
    elif kind == 'locked':
        start = locked(parameterization, rng)
        if rng.random() < 0.5:
            goal = locked(parameterization, rng)
    elif kind == 'antipodal':
        goal = half_turn(start, rng.normal(size=3))
    elif kind == 'bad':
        bad = BAD[rng.integers(len(BAD))]
        if bad == 'frames':
            return start, goal, 'elsewhere'
        if bad == 'zero':
            start = np.zeros(4)
        else:
            start = start.copy()
            start[rng.integers(4)] = math.nan if bad == 'nan' else math.inf
    return start, goal, ''


class Soak:
    """The node process and a client with its GetPlan and SetParameters services."""

    def __init__(self, timeout: float) -> None:
        self.timeout = timeout
        self.namespace = f'/bench_soak_{os.getpid()}'
        self.client = Client('bench_soak')
        prefix = f'{self.namespace}/so3_interp'
        self.plan = self.client.node.create_client(GetPlan, f'{prefix}/interpolate')
        self.parameters = self.client.node.create_client(SetParameters,
                                                         f'{prefix}/set_parameters')
        self.process = None
        self.restart()

    def restart(self) -> None:
        if self.process is not None:
            stop(self.process)
        self.process = start_node(self.namespace, 'stream:=off', f'samples:={SMALL}')
        self.current = {'parameterization': 'geodesic', 'samples': SMALL}
        if not (self.plan.wait_for_service(timeout_sec=30.0)
                and self.parameters.wait_for_service(timeout_sec=30.0)):
            raise SystemExit('the node did not come up')

    def configure(self, **values) -> bool:
        """Set the node's parameters that differ from ``values``; False if refused or lost."""
        changed = [Parameter(k, value=v).to_parameter_msg() for k, v in values.items()
                   if self.current.get(k) != v]
        if not changed:
            return True
        response = self.client.call(self.parameters, SetParameters.Request(parameters=changed),
                                    self.timeout)
        if response is None or not all(r.successful for r in response.results):
            return False
        self.current.update(values)
        return True

    def send(self, request: GetPlan.Request):
        return self.plan.call_async(request)

    def close(self) -> None:
        self.client.close()
        stop(self.process)


def wrong(response: GetPlan.Response, expected, frames_differ: bool) -> bool:
    """Tell whether the node's answer differs from the planner's."""
    poses = response.plan.poses
    if frames_differ or not expected.ok:
        return len(poses) != 0
    got = np.array([(p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z,
                     p.pose.orientation.w) for p in poses])
    return got.shape != expected.quaternions.shape or \
        not np.allclose(got, expected.quaternions, rtol=0.0, atol=1e-12)


def mixed(soak: Soak, count: int, seed: int) -> None:
    """Part 1: ``count`` mixed requests, checked; print the figures."""
    rng = np.random.default_rng(seed)
    kinds, shares = list(KINDS), list(KINDS.values())
    lost = wrongs = refused_settings = 0
    rss: List[int] = []
    mark = max(1, count // 10)
    started = time.perf_counter()
    for i in range(1, count + 1):
        parameterization = PARAMETERIZATIONS[rng.integers(len(PARAMETERIZATIONS))]
        if not soak.configure(parameterization=parameterization):
            refused_settings += 1
            continue
        kind = kinds[rng.choice(len(kinds), p=shares)]
        start, goal, goal_frame = boundaries(kind, parameterization, rng)
        request = quaternion_request(start, goal, goal_frame=goal_frame,
                                     frame='map' if goal_frame else '')
        future = soak.send(request)
        # The node plans meanwhile: the check costs no time on a free core.
        expected = plan(PlanRequest(start=start.tolist(), goal=goal.tolist(),
                                    parameterization=parameterization, samples=SMALL))
        if not soak.client.wait(future.done, soak.timeout):
            soak.plan.remove_pending_request(future)
            lost += 1
            if soak.process.poll() is not None:
                print(f'the node died at request {i} (status {soak.process.returncode})')
                break
            continue
        wrongs += wrong(future.result(), expected, bool(goal_frame))
        if i in (mark, count):
            rss.append(rss_kb(soak.process.pid))
    took = time.perf_counter() - started
    serving = soak.client.call(soak.plan, quaternion_request(IDENTITY, random_quaternions(
        rng, 1)[0]), soak.timeout) is not None
    growth = f'{100.0 * (rss[1] - rss[0]) / rss[0]:+.2f} %' if len(rss) == 2 else 'n/a'
    print(f'\n1. {count} mixed requests in {took:.1f} s ({1e3 * took / count:.2f} ms each, '
          f'including the checks)\n')
    print('| figure | value | goal |')
    print('|---|---|---|')
    print(f'| answers lost or timed out (> {soak.timeout} s) | {lost} | 0 |')
    print(f'| wrong answers (against planner.plan) | {wrongs} | 0 |')
    print(f'| parameter changes refused or lost | {refused_settings} | 0 |')
    print(f'| node RSS at request {mark} / {count} | '
          f'{" / ".join(f"{kb / 1024:.1f} MB" for kb in rss)} | |')
    print(f'| RSS growth | {growth} | <= 5 % |')
    print(f'| still serving at the end | {"yes" if serving else "**no**"} | yes |', flush=True)


def reset_peak(pid: int) -> bool:
    """Reset the kernel's peak RSS of ``pid`` (VmHWM); False where that is not allowed."""
    try:
        Path(f'/proc/{pid}/clear_refs').write_text('5')
        return True
    except OSError:
        return False


def big(soak: Soak, parameterizations: List[str], samples: int, timeout: float,
        max_rss_kb: int, seed: int) -> None:
    """Part 2: one big request per parameterization, and a small one right behind it."""
    rng = np.random.default_rng(seed)
    print(f'\n2. One request of {samples} samples from a locked start, per parameterization; '
          f'then one of {SMALL} right behind it\n')
    print('| parameterization | answer s | poses | node peak RSS MB | small request waits s |'
          ' note |')
    print('|---|---|---|---|---|---|')
    for parameterization in parameterizations:
        note = '' if reset_peak(soak.process.pid) else 'peak since the node started'
        if not soak.configure(parameterization=parameterization, samples=samples):
            print(f'| {parameterization} | | | | | setting the parameters failed |')
            continue
        start = locked(parameterization, rng)
        goal = quaternion_from_matrix(euler_to_matrix([0.5, 0.0, 0.0], 'ZYZ'))  # a pure yaw
        sent = time.perf_counter()
        future = soak.send(quaternion_request(start, goal))
        soak.client.wait(lambda: False, 0.05)  # the big request is in the node first
        # Served before the small request: the parameter service comes first in the node.
        small_future = soak.parameters.call_async(SetParameters.Request(
            parameters=[Parameter('samples', value=SMALL).to_parameter_msg()]))
        small_sent = time.perf_counter()
        small = soak.send(quaternion_request(IDENTITY, goal))
        answered: Optional[float] = None
        small_wait: Optional[float] = None
        peak = 0
        while time.perf_counter() - sent < timeout:
            soak.client.executor.spin_once(timeout_sec=0.05)
            if answered is None and future.done():
                answered = time.perf_counter() - sent
            if small_wait is None and small.done():
                small_wait = time.perf_counter() - small_sent
            if soak.process.poll() is not None:
                note = f'the node died (status {soak.process.returncode})'
                break
            peak = max(peak, rss_kb(soak.process.pid, 'VmHWM'))
            if peak > max_rss_kb:
                note = f'ended: RSS above {max_rss_kb / 2**20:.1f} GB'
                break
            if answered is not None and small_wait is not None and small_future.done():
                break
        else:
            note = f'ended: no answer within {timeout} s'
        poses = len(future.result().plan.poses) if future.done() else ''
        print(f'| {parameterization} | {"" if answered is None else f"{answered:.2f}"} | '
              f'{poses} | {peak / 1024:.0f} | '
              f'{"" if small_wait is None else f"{small_wait:.2f}"} | {note} |', flush=True)
        if small.done() and len(small.result().plan.poses) != SMALL:
            print(f'(the small request got {len(small.result().plan.poses)} poses)')
        if not (future.done() and small.done() and small_future.done()):
            for pending, client in ((future, soak.plan), (small, soak.plan),
                                    (small_future, soak.parameters)):
                if not pending.done():
                    client.remove_pending_request(pending)
            soak.restart()
        else:
            soak.current['samples'] = SMALL


def main() -> int:
    """Parse the arguments and run both parts."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--requests', type=int, default=10_000)
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds a small request or parameter change may take')
    parser.add_argument('--big-samples', type=int, default=100_000)
    parser.add_argument('--big', nargs='*', choices=PARAMETERIZATIONS,
                        default=list(PARAMETERIZATIONS),
                        help='parameterizations of the big requests (none: skip part 2)')
    parser.add_argument('--big-timeout', type=float, default=300.0)
    parser.add_argument('--max-rss-gb', type=float, default=6.0,
                        help='end a node whose RSS grows beyond this')
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args()
    rclpy.init()
    soak = None
    try:
        print(f'load average {os.getloadavg()[0]:.2f}; rmw '
              f'{os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp (default)")}; '
              f'ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}')
        soak = Soak(args.timeout)
        if args.requests:
            mixed(soak, args.requests, args.seed)
        if args.big:
            big(soak, args.big, args.big_samples, args.big_timeout,
                int(args.max_rss_gb * 2**20), args.seed)
    finally:
        if soak is not None:
            soak.close()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
