#!/usr/bin/env python3
"""
The node under load, out of process, against the rclpy floor; the realtime stream; signals.

1. Round trip.  The node runs in its own process (N = 100, stream off), the floor in another:
   an rclpy GetPlan server that answers with 100 precomputed PoseStamped and, after the
   response as the node does, publishes precomputed PoseArray, Float64MultiArray and
   DiagnosticArray messages of the node's sizes, on topics of the same types and QoS.  This
   process calls the two in turn with the same requests and, as a trajectory consumer,
   subscribes to both's ~/path, ~/distance and ~/report and waits for all three after each
   call.  Printed: p50 and p90 round trip (call to response) and the p50 ratio node / floor,
   for geodesic, ZYZ best of 32, and ZYZ from the identity (a locked start).
2. The realtime stream at 100 Hz (N = 100, duration 1 s) seen by a listener process of its
   own: samples received and the inter-arrival jitter |gap - 1/99 s|, alone and while another
   process, the hammer, calls a profile of the same node (``profiles:=[load]``, ZYZ best of
   32, its stream off) with ordinary requests, sent ``--hammer-rate`` a second with at most 4
   unanswered, between regular boundaries or from the identity (a locked start, the lock
   search's 9 ms a call).  The profile is a channel of its own: its plans do not preempt the
   plain channel's stream.  After each hammer load's node row, a floor row ("floor: bare
   rclpy publisher thread, ..."; "(floor)" where the node's rows say met or not): the
   machine's own jitter under the same load, a bare rclpy publisher thread at 100 Hz
   (precomputed QuaternionStamped, the node's QoS) in a process of its own to a listener of
   its own, while the same hammer keeps calling the node.  Printed too: the hammer's answers a
   second while each stream ran (first to last sample), and its lost calls if any.
3. SIGINT and SIGTERM: status, traceback and time to exit of freshly started nodes.

No assertions on times: it prints figures.  DDS stays on loopback (bench/ros_bench.py).

    python3 bench/node_load.py [--calls 300] [--warmup 30] [--streams 3] [--hammer-rate 300]
                               [--signal-tries 20] [--modes geodesic ...]
                               [--floor-publishes-inside] [--profile] [--quick]

``--quick`` is a smoke run (20 calls after 5 warm-up, 1 stream run, 1 signal try each).
"""

import argparse
import itertools
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time
from typing import Any, Dict, List, Sequence, Tuple

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import (Client, last_json, quaternion_request, random_quaternions, ready,
                       rss_kb, serve, start_node, stdin_closed, stop)

from common import percentile  # noqa: I100

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100
from geometry_msgs.msg import PoseArray, QuaternionStamped
from nav_msgs.srv import GetPlan
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from so3_interp.planner import plan, PlanRequest
from so3_interp.ros.channel import LATCHED, STREAM_DEPTH
from so3_interp.ros.messages import (distance_message, fill_poses, fill_trajectory,
                                     report_message)
from so3_interp.ros.node import Interpolator
from std_msgs.msg import Float64MultiArray, Header
from trajectory_msgs.msg import MultiDOFJointTrajectory

SAMPLES = 100
IDENTITY = (0.0, 0.0, 0.0, 1.0)
#: name: (parameterization, start from the identity)
MODES = {'geodesic': ('geodesic', False), 'ZYZ best of 32': ('ZYZ', False),
         'ZYZ from the identity (locked)': ('ZYZ', True)}
TARGETS = {'geodesic': 1.1, 'ZYZ best of 32': 1.3, 'ZYZ from the identity (locked)': 5.0}
#: The realtime stream's loads (section 2): the hammer calls the node's profile PROFILE.
LOADS = ('alone', 'another client calling a profile',
         'another client calling a profile, locked starts')
PROFILE = 'load'
#: The label of the floor row of a load (section 2).
FLOOR_ROW = 'floor: bare rclpy publisher thread, {load}'
#: The stream's period (N = 100 samples in 1 s).
PERIOD = 1.0 / (SAMPLES - 1)
#: Section 2: the listener tells the node's runs apart by a gap of more than this (s); the
#: floor stream's runs, and its start after the listener matched, are FLOOR_PAUSE apart.
NODE_GAP, FLOOR_PAUSE = 0.3, 1.0
#: The hammer's most calls unanswered at a time.
IN_FLIGHT = 4
#: The node's topics of a plan (not the stream) that a floor can publish: type and QoS.
FLOOR_TOPICS = {'path': (PoseArray, LATCHED), 'trajectory': (MultiDOFJointTrajectory, LATCHED),
                'distance': (Float64MultiArray, 10), 'report': (DiagnosticArray, LATCHED)}
#: Section 1's topics, read by its client after every call.
TOPICS = ('path', 'distance', 'report')


def pairs(count: int, locked: bool, seed: int = 7) -> List[GetPlan.Request]:
    """Build ``count`` requests between seeded random orientations, or from the identity."""
    q = random_quaternions(np.random.default_rng(seed), 2 * count).reshape(count, 2, 4)
    return [quaternion_request(IDENTITY if locked else a, b) for a, b in q.tolist()]


def floor_messages(parameterization: str, locked: bool, samples: int,
                   topics: Sequence[str]) -> Tuple[GetPlan.Response, Dict[str, Any]]:
    """
    Return the floor's response and its messages of ``topics``: those of one real plan.

    The plan is that of the mode's first request (:func:`pairs`) with ``samples`` samples; the
    messages are the node's types and sizes (FLOOR_TOPICS).
    """
    request = pairs(1, locked)[0]
    o0, o1 = request.start.pose.orientation, request.goal.pose.orientation
    result = plan(PlanRequest(start=(o0.x, o0.y, o0.z, o0.w), goal=(o1.x, o1.y, o1.z, o1.w),
                              parameterization=parameterization, samples=samples))
    header = Header(frame_id='map')
    response = GetPlan.Response()
    response.plan.header = header
    stamps = list(range(samples))
    response.plan.poses = fill_poses([], result, 'map', [1] * samples, stamps)
    make = {'path': lambda: PoseArray(header=header,
                                      poses=[p.pose for p in response.plan.poses]),
            'trajectory': lambda: fill_trajectory(MultiDOFJointTrajectory(), result, header,
                                                  'orientation'),
            'distance': lambda: distance_message(result.distances),
            'report': lambda: report_message('floor: interpolate', result, header)}
    return response, {topic: make[topic]() for topic in topics}


def floor_channel(node: Node, prefix: str, response: GetPlan.Response,
                  messages: Dict[str, Any], inside: bool, group=None) -> None:
    """
    Serve ``prefix + 'interpolate'`` with ``response``; publish ``messages`` on each call.

    It publishes after the response, as the node does (from a guard condition), or with
    ``inside`` in its service callback, before the response: the plain way, which delays the
    response.  ``group`` is the callback group of the service and the guard condition.
    """
    publishers = [(node.create_publisher(FLOOR_TOPICS[topic][0], prefix + topic,
                                         FLOOR_TOPICS[topic][1], callback_group=group), message)
                  for topic, message in messages.items()]

    def publish() -> None:
        for publisher, message in publishers:
            publisher.publish(message)

    guard = node.create_guard_condition(publish, callback_group=group)

    def answer(_request: GetPlan.Request, _response: GetPlan.Response) -> GetPlan.Response:
        if inside:
            publish()
        else:
            guard.trigger()
        return response

    node.create_service(GetPlan, prefix + 'interpolate', answer, callback_group=group)


def serve_floor(namespace: str, parameterization: str, locked: bool, inside: bool) -> int:
    """Child: section 1's floor server, N = 100, publishing ~/path, ~/distance, ~/report."""
    rclpy.init()
    node = Node('floor', namespace=namespace)
    floor_channel(node, '~/', *floor_messages(parameterization, locked, SAMPLES, TOPICS),
                  inside)
    return serve(node, SingleThreadedExecutor())


def hammer(namespace: str, seconds: float, locked: bool, rate: float) -> int:
    """
    Child: call profile PROFILE's service with ordinary requests until stdin closes.

    A call is sent every 1 / ``rate`` s, with at most IN_FLIGHT unanswered: ``rate`` calls a
    second, or as many as the profile answers; ``seconds`` is the most it runs.  Prints
    'ready' after the first response, then at the end, as JSON, the time.perf_counter() of
    every answer (a plan of N poses) and of every lost call (another answer, or none 10 s
    after the end), and the seconds from the first call to the end.
    """
    rclpy.init()
    client = Client('hammer')
    service = client.node.create_client(GetPlan, f'{namespace}/so3_interp/{PROFILE}/interpolate')
    closed = stdin_closed()
    answered: List[float] = []
    lost: List[float] = []
    pending: List[Any] = []
    elapsed = 0.0
    try:
        if not client.connect(service, 30.0):
            return 1
        requests = itertools.cycle(pairs(200, locked, seed=11))
        start = due = time.perf_counter()
        end = start + seconds
        while True:
            for future in [f for f in pending if f.done()]:
                pending.remove(future)
                response = future.result()
                ok = response is not None and len(response.plan.poses) == SAMPLES
                (answered if ok else lost).append(time.perf_counter())
                if len(answered) + len(lost) == 1:
                    print('ready', flush=True)
            now = time.perf_counter()
            if end > now and closed.is_set():
                end = now
            if now >= end and not pending:
                break
            if now > end + 10.0:  # unanswered for 10 s after the end
                lost += [now] * len(pending)
                for future in pending:
                    service.remove_pending_request(future)
                break
            if now < end and now >= due and len(pending) < IN_FLIGHT:
                pending.append(service.call_async(next(requests)))
                due = max(due + 1.0 / rate, now - 1.0 / rate)  # no burst after a stall
            else:
                wait = due - now if now < end and len(pending) < IN_FLIGHT else 0.01
                client.executor.spin_once(timeout_sec=max(min(wait, 0.01), 0.0))
        elapsed = time.perf_counter() - start
    finally:
        client.close()
        rclpy.try_shutdown()
    print(json.dumps({'answered': answered, 'lost': lost, 'seconds': elapsed}), flush=True)
    return 0


def round_trips(mode: str, calls: int, warmup: int, inside: bool) -> Dict[str, List[float]]:
    """Time both servers of one mode; check every answer and every topic message arrived."""
    parameterization, locked = MODES[mode]
    namespace = f'/bench_load_{os.getpid()}'
    children = [start_node(namespace, f'parameterization:={parameterization}',
                           f'samples:={SAMPLES}', 'stream:=off'),
                subprocess.Popen([sys.executable, __file__, '--floor', namespace,
                                  '--parameterization', parameterization]
                                 + (['--locked'] if locked else [])
                                 + (['--floor-publishes-inside'] if inside else []))]
    client = Client('bench_client')
    try:
        servers = {'node': 'so3_interp', 'floor': 'floor'}
        services, received = {}, {}
        for name, server in servers.items():
            services[name] = client.node.create_client(
                GetPlan, f'{namespace}/{server}/interpolate')
            received[name] = dict.fromkeys(TOPICS, 0)
            for topic in TOPICS:
                msg_type, qos = FLOOR_TOPICS[topic]

                def count(_message, name=name, topic=topic):
                    received[name][topic] += 1
                client.node.create_subscription(
                    msg_type, f'{namespace}/{server}/{topic}', count, qos)
            if not client.connect(services[name], 30.0):
                raise SystemExit(f'{name} did not come up')
        times = {name: [] for name in servers}
        for i, request in enumerate(pairs(warmup + calls, locked)):
            for name, service in services.items():
                expected = {topic: n + 1 for topic, n in received[name].items()}
                start = time.perf_counter()
                response = client.call(service, request)
                elapsed = time.perf_counter() - start
                if response is None or len(response.plan.poses) != SAMPLES:
                    raise SystemExit(f'{name}: no plan of {SAMPLES} poses')
                # The latched topics may skip a message (depth 1); their counts only grow.
                if not client.wait(lambda: all(received[name][t] >= expected[t]
                                               for t in expected), 10.0):
                    raise SystemExit(f'{name}: topics missing after call {i}: {received}')
                if i >= warmup:
                    times[name].append(elapsed)
        times['node_rss_kb'] = [float(rss_kb(children[0].pid))]
    finally:
        client.close()
        for child in children:
            stop(child)
    return times


def listen(topic: str, runs: int, seconds: float, pause: float) -> int:
    """
    Child: record when the samples of ``topic`` arrive; print them, one list per run, as JSON.

    Prints 'ready' once a publisher matched, then waits for ``runs`` * N samples or
    ``seconds``; runs are told apart by a gap of more than ``pause`` seconds.  The times are
    time.perf_counter()'s.
    """
    rclpy.init()
    client = Client('bench_listener')
    arrivals: List[float] = []
    try:
        subscription = client.node.create_subscription(
            QuaternionStamped, topic, lambda _m: arrivals.append(time.perf_counter()),
            STREAM_DEPTH)
        if not client.wait(lambda: subscription.get_publisher_count() > 0, 30.0):
            return 1
        print('ready', flush=True)
        client.wait(lambda: len(arrivals) >= runs * SAMPLES, seconds)
        client.wait(lambda: False, pause)  # more than N samples a run would show
    finally:
        client.close()
        rclpy.try_shutdown()
    breaks = np.flatnonzero(np.diff(arrivals) > pause) + 1  # runs are a pause apart
    print(json.dumps([run.tolist() for run in np.split(np.array(arrivals), breaks)]))
    return 0


def floor_stream(namespace: str, runs: int, pause: float) -> int:
    """
    Child: a bare rclpy publisher thread, ``runs`` runs of N = 100 samples at 1/99 s.

    Precomputed QuaternionStamped on ~/orientation (the node's QoS), from ``pause`` seconds
    after the first subscriber on, ``pause`` apart; the executor spins, idle, in the main
    thread.
    """
    rclpy.init()
    node = Node('floor_stream', namespace=namespace)
    publisher = node.create_publisher(QuaternionStamped, '~/orientation', STREAM_DEPTH)
    messages = [QuaternionStamped(header=Header(frame_id='map')) for _ in range(SAMPLES)]

    def run() -> None:
        try:
            deadline = time.monotonic() + 30.0
            while not publisher.get_subscription_count() and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(pause)
            for _ in range(runs):
                start = time.perf_counter()
                for index, message in enumerate(messages):
                    delay = start + index * PERIOD - time.perf_counter()
                    if delay > 0:
                        time.sleep(delay)
                    publisher.publish(message)
                time.sleep(pause)
        finally:
            rclpy.try_shutdown()  # ends serve()

    threading.Thread(target=run, daemon=True).start()
    return serve(node, SingleThreadedExecutor())


def start_listener(topic: str, runs: int, seconds: float, pause: float) -> subprocess.Popen:
    """Start :func:`listen` in a process of its own (this script); its stdout piped."""
    return subprocess.Popen([sys.executable, __file__, '--listen', topic, '--runs', str(runs),
                             '--seconds', str(seconds), '--pause', str(pause)],
                            stdout=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True)


def floor_stream_runs(namespace: str, runs: int, pause: float) -> List[List[float]]:
    """
    Run :func:`floor_stream` to a listener of its own, each a process; return the arrivals.

    Both are processes of this script, ``namespace`` theirs; the runs are ``pause`` apart.
    Every child is stopped at the end.
    """
    listener = start_listener(f'{namespace}/floor_stream/orientation', runs,
                              (pause + 1.5) * runs + 30.0, pause / 2)
    children = [listener]
    try:
        children.append(subprocess.Popen(
            [sys.executable, __file__, '--floor-stream', namespace, '--runs', str(runs),
             '--pause', str(pause)], stdin=subprocess.DEVNULL))
        ready(listener, 'the floor listener')
        return last_json(listener, 'the floor listener', (pause + 1.5) * runs + 90.0)
    finally:
        for child in reversed(children):
            stop(child)


def hammer_rate(figures: Dict[str, Any], runs: List[List[float]]) -> str:
    """Return the hammer's answers a second while ``runs`` ran, first to last arrival."""
    arrivals = [t for run in runs for t in run]
    if len(arrivals) < 2:
        return '-'
    first, last = min(arrivals), max(arrivals)
    calls = sum(first <= t <= last for t in figures['answered'])
    lost = sum(first <= t <= last for t in figures['lost'])
    return f'{calls / (last - first):.0f}' + (f' ({lost} calls lost)' if lost else '')


def stream_runs(runs: int, load: str, rate: float) -> Dict[str, Tuple[List[List[float]], str]]:
    """
    Arrival times of the realtime stream (N = 100, 1 s), alone or beside a hammer; its floor.

    ``load`` is one of LOADS: no hammer, or one calling the node's profile PROFILE with
    regular or locked requests, at most ``rate`` a second.  Returns, for 'node' and, beside a
    hammer, 'floor' (:func:`floor_stream_runs`, measured after the node's runs while the same
    hammer keeps calling the node), the runs' arrival times and the hammer's answers a second
    while they ran ('-' alone).  Every child is stopped at the end.

    The listener is a process of its own, not the caller: in the caller, the response (100
    PoseStamped to deserialize) would delay the first samples.
    """
    namespace = f'/bench_stream_{os.getpid()}_{LOADS.index(load)}'
    children = [start_node(namespace, 'parameterization:=ZYZ', f'samples:={SAMPLES}',
                           'duration:=1.0', 'stream:=realtime', f'profiles:=[{PROFILE}]',
                           f'{PROFILE}.parameterization:=ZYZ', f'{PROFILE}.stream:=off')]
    client = Client('bench_stream')
    result: Dict[str, Tuple[List[List[float]], str]] = {}
    try:
        listener = start_listener(f'{namespace}/so3_interp/orientation', runs,
                                  1.5 * runs + 10.0, NODE_GAP)
        children.append(listener)
        service = client.node.create_client(GetPlan, f'{namespace}/so3_interp/interpolate')
        if not client.connect(service, 30.0):
            raise SystemExit('the node did not come up')
        ready(listener, 'the listener')
        hammering = None
        if load != 'alone':
            hammering = subprocess.Popen(
                [sys.executable, __file__, '--hammer', namespace, '--seconds',
                 str((1.5 + FLOOR_PAUSE + 1.0) * runs + 180.0), '--hammer-rate', str(rate)]
                + (['--locked'] if load == LOADS[2] else []), stdin=subprocess.PIPE,
                stdout=subprocess.PIPE, text=True)
            children.append(hammering)
            ready(hammering, 'the hammer')
            time.sleep(1.0)  # the hammer's first calls
        for request in pairs(runs, False, seed=3):
            if client.call(service, request) is None:
                raise SystemExit('the stream request got no answer')
            client.wait(lambda: False, 1.5)  # the stream, and a pause
        node_runs = last_json(listener, 'the listener', 60.0)
        if hammering is None:
            result['node'] = (node_runs, '-')
        else:
            floor_runs = floor_stream_runs(f'{namespace}_floor', runs, FLOOR_PAUSE)
            figures = last_json(hammering, 'the hammer', 60.0)  # closes its stdin: it ends
            result['node'] = (node_runs, hammer_rate(figures, node_runs))
            result['floor'] = (floor_runs, hammer_rate(figures, floor_runs))
    finally:
        client.close()
        for child in reversed(children):
            stop(child)
    return result


def profile(calls: int) -> None:
    """Time the node's service callback and its topic publishing in this process, per mode."""
    print(f'\nIn-process profile of the node, N = {SAMPLES}, {calls} calls, median ms\n')
    print('| mode | service callback | plan() alone | publishing after the response |')
    print('|---|---|---|---|')
    for mode, (parameterization, locked) in MODES.items():
        node = Interpolator(namespace=f'/bench_profile_{os.getpid()}', parameter_overrides=[
            Parameter('parameterization', value=parameterization),
            Parameter('samples', value=SAMPLES), Parameter('stream', value='off')])
        channel = node._channels[0]  # noqa: SLF001 - the plain channel, profiled
        times: Dict[str, List[float]] = {'callback': [], 'plan': [], 'publish': []}
        try:
            for request in pairs(calls, locked):
                o0, o1 = request.start.pose.orientation, request.goal.pose.orientation
                start = time.perf_counter()
                plan(PlanRequest(start=(o0.x, o0.y, o0.z, o0.w), goal=(o1.x, o1.y, o1.z, o1.w),
                                 parameterization=parameterization, samples=SAMPLES))
                middle = time.perf_counter()
                channel._interpolate(request, GetPlan.Response())  # noqa: SLF001 - profiled
                called = time.perf_counter()
                channel._publish_topics()  # noqa: SLF001 - what the guard condition runs
                times['plan'].append(middle - start)
                times['callback'].append(called - middle)
                times['publish'].append(time.perf_counter() - called)
        finally:
            node.destroy_node()
        medians = {k: statistics.median(v) * 1e3 for k, v in times.items()}
        print(f'| {mode} | {medians["callback"]:.3f} | {medians["plan"]:.3f} | '
              f'{medians["publish"]:.3f} |', flush=True)


def signal_exits(tries: int) -> None:
    """Start, call and signal fresh nodes; print the exit figures per signal."""
    for signum in (signal.SIGINT, signal.SIGTERM):
        took, bad = [], []
        for i in range(tries):
            namespace = f'/bench_signal_{os.getpid()}_{int(signum)}_{i}'
            process = start_node(namespace, capture=True)
            client = Client('bench_signal')
            try:
                service = client.node.create_client(
                    GetPlan, f'{namespace}/so3_interp/interpolate')
                up = client.connect(service, 30.0) and client.call(
                    service, pairs(1, False)[0]) is not None
            finally:
                client.close()
            sent = time.monotonic()
            process.send_signal(signum)
            try:
                out, err = process.communicate(timeout=20.0)
            except subprocess.TimeoutExpired:
                process.kill()
                out, err = process.communicate()
            took.append(time.monotonic() - sent)
            if not up or process.returncode != 0 or 'Traceback' in out + err:
                bad.append(f'try {i}: served {up}, status {process.returncode}')
        print(f'| {signum.name} | {tries} | {tries - len(bad)} | {statistics.median(took):.2f}'
              f' | {max(took):.2f} | {"; ".join(bad) or "-"} |')


def main() -> int:
    """Parse the arguments; run the benchmark, or one of its child processes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--calls', type=int, default=300, help='timed calls per server')
    parser.add_argument('--warmup', type=int, default=30)
    parser.add_argument('--streams', type=int, default=3, help='stream runs, alone and loaded')
    parser.add_argument('--hammer-rate', type=float, default=300.0,
                        help='section 2: calls the hammer sends a second')
    parser.add_argument('--signal-tries', type=int, default=20, help='nodes per signal')
    parser.add_argument('--modes', nargs='+', choices=list(MODES), default=list(MODES))
    parser.add_argument('--floor-publishes-inside', action='store_true',
                        help='the floor publishes in its callback, before the response')
    parser.add_argument('--profile', action='store_true',
                        help="also time the node's callback in this process")
    parser.add_argument('--quick', action='store_true',
                        help='smoke sizes: 20 calls after 5, 1 stream run, 1 signal try')
    parser.add_argument('--floor', metavar='NAMESPACE', help=argparse.SUPPRESS)
    parser.add_argument('--hammer', metavar='NAMESPACE', help=argparse.SUPPRESS)
    parser.add_argument('--listen', metavar='TOPIC', help=argparse.SUPPRESS)
    parser.add_argument('--floor-stream', metavar='NAMESPACE', help=argparse.SUPPRESS)
    parser.add_argument('--runs', type=int, help=argparse.SUPPRESS)
    parser.add_argument('--pause', type=float, help=argparse.SUPPRESS)
    parser.add_argument('--parameterization', help=argparse.SUPPRESS)
    parser.add_argument('--locked', action='store_true', help=argparse.SUPPRESS)
    parser.add_argument('--seconds', type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.floor:
        return serve_floor(args.floor, args.parameterization, args.locked,
                           args.floor_publishes_inside)
    if args.hammer:
        return hammer(args.hammer, args.seconds, args.locked, args.hammer_rate)
    if args.listen:
        return listen(args.listen, args.runs, args.seconds, args.pause)
    if args.floor_stream:
        return floor_stream(args.floor_stream, args.runs, args.pause)
    if args.quick:
        args.calls, args.warmup, args.streams, args.signal_tries = 20, 5, 1, 1
    rclpy.init()
    try:
        if args.quick:
            print('--quick: smoke sizes, not for quoting')
        print(f'load average {os.getloadavg()[0]:.2f}; rmw '
              f'{os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp (default)")}; '
              f'ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}')
        when = 'in its callback' if args.floor_publishes_inside else 'after the response'
        print(f'\n1. Round trip, N = {SAMPLES}, {args.calls} calls each, p50 (p90) ms; the floor '
              f'publishes {when}\n')
        print('| mode | floor | node | node / floor p50 | target | | node RSS MB |')
        print('|---|---|---|---|---|---|---|')
        for mode in args.modes:
            times = round_trips(mode, args.calls, args.warmup, args.floor_publishes_inside)
            floor, node = times['floor'], times['node']
            ratio = statistics.median(node) / statistics.median(floor)
            print(f'| {mode} | {statistics.median(floor) * 1e3:.3f} '
                  f'({percentile(floor, 90) * 1e3:.3f}) | {statistics.median(node) * 1e3:.3f} '
                  f'({percentile(node, 90) * 1e3:.3f}) | {ratio:.2f} | <= {TARGETS[mode]} | '
                  f'{"met" if ratio <= TARGETS[mode] else "**not met**"} | '
                  f'{times["node_rss_kb"][0] / 1024:.0f} |', flush=True)
        if args.profile:
            profile(args.calls)
        if args.streams:
            print(f'\n2. Realtime stream, N = {SAMPLES}, duration 1 s, {args.streams} runs; '
                  f'jitter |gap - {PERIOD * 1e3:.2f} ms|, target p99 <= 2 ms; the hammer calls '
                  f'profile {PROFILE} (ZYZ best of 32, N = {SAMPLES}), sending '
                  f'{args.hammer_rate:g} calls/s, at most {IN_FLIGHT} unanswered.  Each floor '
                  'row: a bare rclpy publisher thread in a process of its own, to a listener of '
                  'its own, while the same hammer calls the node: the machine under that '
                  'load\n')
            print('| load | hammer calls/s while it streamed | samples received | jitter p50 ms '
                  '| p99 ms | max ms | |')
            print('|---|---|---|---|---|---|---|')
            for load in LOADS:
                for stream, (runs, rate) in stream_runs(args.streams, load,
                                                        args.hammer_rate).items():
                    jitter = [abs(gap - PERIOD) for run in runs for gap in np.diff(run).tolist()]
                    got = ', '.join(str(len(run)) for run in runs)
                    p99 = percentile(jitter, 99) if jitter else float('inf')
                    met = p99 <= 2e-3 and len(runs) == args.streams and \
                        all(len(run) == SAMPLES for run in runs)
                    if stream == 'floor':
                        mark = '(floor)'
                    else:
                        mark = 'met' if met else '**not met**'
                    jitters = [f'{percentile(jitter, 50) * 1e3:.3f}', f'{p99 * 1e3:.3f}',
                               f'{max(jitter) * 1e3:.3f}'] if jitter else ['-', 'inf', '-']
                    print(f'| {FLOOR_ROW.format(load=load) if stream == "floor" else load} | '
                          f'{rate} | {got} of {SAMPLES} each | {" | ".join(jitters)} | {mark} |',
                          flush=True)
        if args.signal_tries:
            print('\n3. Signals: fresh nodes, one call each, then the signal\n')
            print('| signal | tries | status 0, no traceback | exit s p50 | max | failures |')
            print('|---|---|---|---|---|---|')
            signal_exits(args.signal_tries)
    finally:
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
