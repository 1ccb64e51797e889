#!/usr/bin/env python3
"""
The node's channels at once, out of process, against rclpy floors: issue 18's measurements.

Every server runs in a process of its own.  A floor is a plain rclpy server of the node's
shape: rclpy's MultiThreadedExecutor with a thread for each channel, whose callbacks are one
mutually exclusive group, and one for the parameter services, and the node's thread switch
interval (0.5 ms).  It answers with precomputed messages of the node's sizes, taken from a
real plan, and publishes after its response (from a guard condition), as the node does, the
node's topic messages of the call (types, sizes, QoS).

a. A large plan read in full: N = ``--samples`` (100,000), ``--parameterization`` (ZYZ,
   best of 32), stream off for both (the floor does not stream: a burst of 2 N samples on
   topics of depth 1000 can drop samples, so "every message" could not be counted).  This
   process subscribes to the six topics of each (path, trajectory, distance, report,
   orientation, angular_velocity) and calls the two in turn.  Printed: call to response,
   and call to the response and every topic message of the call (path, trajectory,
   distance, report), over ``--calls`` calls after ``--warmup``; goal p50 node / floor
   <= 1.5.
b. A large plan's response alone: the node (same N, its default stream: realtime) with
   nobody subscribed to anything; calls back to back.  Printed: the first call, then p50 and
   max of the others; goal <= 1.5 s.  Also, for what the stream costs, the same with stream
   off; and where one call's time goes, timed in this process: plan(), the node's service
   callback, rclpy's conversion of the response and a Python client's.
c. A small request beside a large one: the node with ``profiles:=[big, small]`` (big: N,
   stream off; small: N = 100, ZYZ, stream off).  While a client process asks profile big
   for its plan in a loop, this process calls profile small and the node's GetParameters
   (``small.samples``, as ``ros2 param get`` does) in turn, ``--rate`` of each a second, for
   ``--seconds``.  Printed: p50, p99, max of both; goal p99 <= 100 ms.  The same against a
   floor of the node's shape (services big and small, the parameter declared).
d. The realtime stream beside a large plan: the node's plain channel (ZYZ, N = 100, 1 s,
   realtime) streams ``--streams`` runs to a listener process of its own, alone (before the
   big loop starts) and while the big loop of (c) runs on the node.  Printed: samples
   received and the jitter |gap - 1/99 s|; goal p99 <= 2 ms under the loop.  The machine's
   floor under the same load: a bare rclpy publisher thread at 100 Hz (precomputed
   messages) in a process of its own, to its own listener (both node_load.py's, as in its
   section 2's floor rows).

``--quick`` is a smoke run (N = 10,000, 2 calls, 5 s, 1 stream run), not for quoting.  No
assertions on times: it prints figures.  DDS stays on loopback (bench/ros_bench.py).

    python3 bench/node_concurrency.py [--samples 100000] [--parameterization ZYZ]
                                      [--calls 3] [--warmup 1] [--seconds 15] [--rate 20]
                                      [--streams 3] [--sections a b c d] [--quick]
"""

import argparse
import itertools
import json
import os
import subprocess
import sys
import time
from typing import Dict, List, Optional

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import (Client, last_json, ready, rss_kb, serve, start_node, stdin_closed,
                       stop)

from common import machine, percentile, verdict  # noqa: I100

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped  # noqa: I100
from nav_msgs.srv import GetPlan
from node_load import (floor_channel, floor_messages, floor_stream_runs, FLOOR_TOPICS, pairs,
                       PERIOD, SAMPLES, start_listener)
import numpy as np
from rcl_interfaces.srv import GetParameters
import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message, serialize_message
from so3_interp.planner import plan, PLAN_PARAMETERIZATIONS, PlanRequest
from so3_interp.ros.channel import STREAM_DEPTH
from so3_interp.ros.node import Interpolator, SWITCH_INTERVAL

#: Section (a)'s topics whose message each call must bring: all but the stream's.
PLAN_TOPICS = ('path', 'trajectory', 'distance', 'report')
STREAM_TOPICS = {'orientation': QuaternionStamped, 'angular_velocity': Vector3Stamped}
#: The parameter section (c) reads, and its value.
PARAMETER, SMALL = 'small.samples', SAMPLES
#: Goals: (a) ratio, (b) seconds, (c) p99 seconds, (d) p99 jitter seconds.
GOALS = {'a': 1.5, 'b': 1.5, 'c': 0.1, 'd': 2e-3}
#: The pause between two stream runs (s); a listener tells runs apart by a gap of PAUSE / 2.
PAUSE = 2.0
CALL_TIMEOUT = 300.0


def ms(seconds: float, digits: int = 1) -> str:
    return f'{seconds * 1e3:.{digits}f}'


# Children ----------------------------------------------------------------------------------


def serve_floor(namespace: str, shape: str, samples: int, parameterization: str) -> int:
    """
    Child: the floor of section ``shape``: rclpy's MultiThreadedExecutor, a group a channel.

    Shape a: ~/interpolate of N = ``samples``, publishing path, trajectory, distance and
    report after its response, with the stream's publishers (never published: stream off).
    Shape c: ~/big/interpolate (N = ``samples``) and ~/small/interpolate (N = 100), each
    publishing its report, and the parameter PARAMETER.
    """
    rclpy.init()
    sys.setswitchinterval(SWITCH_INTERVAL)
    node = Node('floor', namespace=namespace)
    if shape == 'a':
        channels = {'~/': (samples, PLAN_TOPICS)}
    else:
        channels = {'~/big/': (samples, ('report',)), '~/small/': (SMALL, ('report',))}
        node.declare_parameter(PARAMETER, SMALL)
    for prefix, (size, topics) in channels.items():
        group = MutuallyExclusiveCallbackGroup()
        floor_channel(node, prefix, *floor_messages(parameterization, False, size, topics),
                      False, group)
        for topic, msg_type in STREAM_TOPICS.items():
            node.create_publisher(msg_type, prefix + topic, STREAM_DEPTH, callback_group=group)
    return serve(node, MultiThreadedExecutor(num_threads=len(channels) + 1))


def big_loop(service_name: str, samples: int) -> int:
    """
    Child: call ``service_name`` back to back until standard input closes.

    Prints 'ready' after the first answer, then at the end, as JSON, the seconds of every
    call and the seconds from the first call to the end of the last.
    """
    rclpy.init()
    client = Client('big_loop')
    service = client.node.create_client(GetPlan, service_name)
    done = stdin_closed()
    times: List[float] = []
    began = time.perf_counter()
    try:
        if not client.connect(service, 60.0):
            return 1
        began = time.perf_counter()
        for request in itertools.cycle(pairs(20, False, seed=5)):
            if done.is_set():
                break
            start = time.perf_counter()
            response = client.call(service, request, CALL_TIMEOUT)
            if response is None or len(response.plan.poses) != samples:
                print(f'big loop: no plan of {samples} poses', file=sys.stderr)
                return 1
            times.append(time.perf_counter() - start)
            if len(times) == 1:
                print('ready', flush=True)
    finally:
        client.close()
        rclpy.try_shutdown()
    print(json.dumps({'times': times, 'seconds': time.perf_counter() - began}), flush=True)
    return 0


def child(*arguments: str, stdin: bool = False) -> subprocess.Popen:
    """Start this script as a child with ``arguments``; its stdout piped."""
    return subprocess.Popen([sys.executable, __file__, *arguments], text=True,
                            stdout=subprocess.PIPE,
                            stdin=subprocess.PIPE if stdin else subprocess.DEVNULL)


def stop_all(children: List[subprocess.Popen]) -> None:
    """Stop every child; close the stdin of those with one first (the big loop ends so)."""
    for process in children:
        if process.stdin is not None and not process.stdin.closed:
            try:
                process.stdin.close()
            except OSError:
                pass
    for process in reversed(children):
        stop(process)


# Sections ----------------------------------------------------------------------------------


def section_a(args) -> Dict[str, Dict[str, List[float]]]:
    """Time both servers' full round trips; check every answer and message of each call."""
    namespace = f'/bench_conc_a_{os.getpid()}'
    n = args.samples
    children = [start_node(namespace, f'parameterization:={args.parameterization}',
                           f'samples:={n}', 'stream:=off'),
                child('--floor', namespace, '--shape', 'a', '--samples', str(n),
                      '--parameterization', args.parameterization)]
    client = Client('bench_a')
    servers = {'node': 'so3_interp', 'floor': 'floor'}
    services, subscriptions = {}, []
    # server -> topic -> [count, arrival of the latest, its size]
    seen: Dict[str, Dict[str, list]] = {}
    times: Dict[str, Dict[str, List[float]]] = {}
    try:
        for name, server in servers.items():
            services[name] = client.node.create_client(
                GetPlan, f'{namespace}/{server}/interpolate')
            seen[name] = {topic: [0, 0.0, 0] for topic in list(PLAN_TOPICS) + list(STREAM_TOPICS)}
            types = {topic: FLOOR_TOPICS[topic] for topic in PLAN_TOPICS}
            types.update({topic: (t, STREAM_DEPTH) for topic, t in STREAM_TOPICS.items()})
            for topic, (msg_type, qos) in types.items():
                def record(message, entry=seen[name][topic]) -> None:
                    entry[0] += 1
                    entry[1] = time.perf_counter()
                    entry[2] = len(getattr(message, 'poses', None) or
                                   getattr(message, 'points', None) or
                                   getattr(message, 'data', None) or ())
                subscriptions.append(client.node.create_subscription(
                    msg_type, f'{namespace}/{server}/{topic}', record, qos))
            if not client.connect(services[name], 60.0):
                raise SystemExit(f'{name} did not come up')
            times[name] = {'response': [], 'all': []}
        if not client.wait(lambda: all(s.get_publisher_count() for s in subscriptions), 30.0):
            raise SystemExit('a topic of the node or the floor did not match')
        for i, request in enumerate(pairs(args.warmup + args.calls, False, seed=13)):
            for name, service in services.items():
                entries = seen[name]
                expected = {topic: entries[topic][0] + 1 for topic in PLAN_TOPICS}
                start = time.perf_counter()
                response = client.call(service, request, CALL_TIMEOUT)
                answered = time.perf_counter()
                if response is None or len(response.plan.poses) != n:
                    raise SystemExit(f'(a) {name}: no plan of {n} poses')
                if not client.wait(lambda: all(entries[t][0] >= c for t, c in expected.items()),
                                   CALL_TIMEOUT):
                    raise SystemExit(f'(a) {name}: topics missing after call {i}: {entries}')
                sizes = {t: entries[t][2] for t in ('path', 'trajectory', 'distance')}
                if any(size != n for size in sizes.values()) or \
                        any(entries[t][0] for t in STREAM_TOPICS):
                    raise SystemExit(f'(a) {name}: wrong messages after call {i}: {entries}')
                if i >= args.warmup:
                    times[name]['response'].append(answered - start)
                    times[name]['all'].append(
                        max([answered] + [entries[t][1] for t in PLAN_TOPICS]) - start)
        times['node']['rss_mb'] = [rss_kb(children[0].pid, 'VmHWM') / 1024]
    finally:
        client.close()
        stop_all(children)
    return times


def print_a(args, times) -> None:
    node, floor = times['node'], times['floor']
    print(f'\n## a. N = {args.samples:,}, {args.parameterization}, every topic subscribed, '
          f'{args.calls} calls each after {args.warmup} warm-up, s\n')
    print('Stream off for both: the floor does not stream (a burst of 2 N samples on topics '
          f'of depth {STREAM_DEPTH} can drop samples at the reader, so every message could '
          'not be counted); ~/orientation and ~/angular_velocity subscribed all the same.\n')
    print("The floor: rclpy's MultiThreadedExecutor, precomputed messages.\n")
    print('| server | call to response p50 (max) | call to response and path, trajectory, '
          'distance, report p50 (max) |')
    print('|---|---|---|')
    for name, figures in (('floor', floor), ('node', node)):
        print(f'| {name} | {np.median(figures["response"]):.2f} '
              f'({max(figures["response"]):.2f}) | {np.median(figures["all"]):.2f} '
              f'({max(figures["all"]):.2f}) |')
    ratio = np.median(node['all']) / np.median(floor['all'])
    print(f'\nnode / floor, p50 of call to response and every topic: {ratio:.2f}; goal <= '
          f'{GOALS["a"]}: {verdict(ratio <= GOALS["a"])}.  Response alone: '
          f'{np.median(node["response"]) / np.median(floor["response"]):.2f}.  Node peak RSS '
          f'{node["rss_mb"][0]:.0f} MB.', flush=True)


def section_b(args, stream: str) -> List[float]:
    """Call the node back to back with nobody subscribed; return each call's seconds."""
    namespace = f'/bench_conc_b_{os.getpid()}_{stream}'
    node = start_node(namespace, f'parameterization:={args.parameterization}',
                      f'samples:={args.samples}', f'stream:={stream}')
    client = Client('bench_b')
    times = []
    try:
        service = client.node.create_client(GetPlan, f'{namespace}/so3_interp/interpolate')
        if not client.connect(service, 60.0):
            raise SystemExit('(b) the node did not come up')
        for request in pairs(args.warmup + args.calls, False, seed=17):
            start = time.perf_counter()
            response = client.call(service, request, CALL_TIMEOUT)
            if response is None or len(response.plan.poses) != args.samples:
                raise SystemExit(f'(b) no plan of {args.samples} poses')
            times.append(time.perf_counter() - start)
    finally:
        client.close()
        stop(node)
    return times


def breakdown(args) -> Dict[str, float]:
    """
    Time, in this process, where a large response's time goes: node, rclpy and client.

    The node's service callback (plan and samples, the second call: refilled in place) and
    plan() alone, then rclpy's conversion of the response as send_response makes it
    (serialize_message) and a Python client's conversion of what it takes
    (deserialize_message).
    """
    node = Interpolator(namespace=f'/bench_conc_breakdown_{os.getpid()}', parameter_overrides=[
        Parameter('parameterization', value=args.parameterization),
        Parameter('samples', value=args.samples), Parameter('stream', value='off')])
    channel = node._channels[0]  # noqa: SLF001 - the plain channel, timed
    figures = {}
    try:
        first, second = pairs(2, False, seed=23)
        channel._interpolate(first, GetPlan.Response())  # noqa: SLF001 - the samples' first fill
        o0, o1 = second.start.pose.orientation, second.goal.pose.orientation
        start = time.perf_counter()
        plan(PlanRequest(start=(o0.x, o0.y, o0.z, o0.w), goal=(o1.x, o1.y, o1.z, o1.w),
                         parameterization=args.parameterization, samples=args.samples))
        figures['plan() alone'] = time.perf_counter() - start
        start = time.perf_counter()
        response = channel._interpolate(second, GetPlan.Response())  # noqa: SLF001 - timed
        figures["the node's service callback (plan and samples)"] = time.perf_counter() - start
        start = time.perf_counter()
        data = serialize_message(response)
        figures["rclpy's conversion of the response (serialize_message)"] = \
            time.perf_counter() - start
        start = time.perf_counter()
        deserialize_message(data, GetPlan.Response)
        figures["a Python client's conversion (deserialize_message)"] = \
            time.perf_counter() - start
    finally:
        node.destroy_node()
    return figures


def print_b(args, rows: Dict[str, List[float]], floor: Optional[List[float]],
            parts: Dict[str, float]) -> None:
    print(f'\n## b. N = {args.samples:,}, {args.parameterization}, nobody subscribed, the '
          f'response alone (call to response), back to back, s\n')
    print('| node stream | first call | p50 of the next | max of the next | goal | |')
    print('|---|---|---|---|---|---|')
    for stream, times in rows.items():
        rest = times[args.warmup:]
        met = max(rest) <= GOALS['b']
        goal = f'p50 and max <= {GOALS["b"]} s' if stream == 'realtime' else 'reference'
        print(f'| {stream} | {times[0]:.2f} | {np.median(rest):.2f} | {max(rest):.2f} | '
              f'{goal} | {verdict(met) if stream == "realtime" else ""} |')
    if floor:
        print(f'\nFor reference, the floor of (a) answered in {np.median(floor):.2f} s (p50).')
    print(f'\nWhere the time goes, in this process, one call (N = {args.samples:,}), s:\n')
    print('| part | s |')
    print('|---|---|')
    for part, seconds in parts.items():
        print(f'| {part} | {seconds:.2f} |')
    sys.stdout.flush()


def small_calls(namespace: str, server: str, seconds: float, rate: float) -> Dict[str, list]:
    """Call profile small and GetParameters in turn, ``rate`` each a second; their seconds."""
    client = Client('bench_small')
    result: Dict[str, list] = {'plan': [], 'parameter': [], 'lost': []}
    try:
        plans = client.node.create_client(GetPlan, f'{namespace}/{server}/small/interpolate')
        parameters = client.node.create_client(GetParameters,
                                               f'{namespace}/{server}/get_parameters')
        for service in (plans, parameters):
            if not client.connect(service, 60.0):
                raise SystemExit(f'(c) {service.srv_name} did not come up')
        end = time.monotonic() + seconds
        for request in itertools.cycle(pairs(50, False, seed=19)):
            begun = time.monotonic()
            if begun > end:
                break
            start = time.perf_counter()
            response = client.call(plans, request, 30.0)
            if response is not None and len(response.plan.poses) == SMALL:
                result['plan'].append(time.perf_counter() - start)
            else:
                result['lost'].append('plan')
            start = time.perf_counter()
            response = client.call(parameters, GetParameters.Request(names=[PARAMETER]), 30.0)
            if response is not None and [v.integer_value for v in response.values] == [SMALL]:
                result['parameter'].append(time.perf_counter() - start)
            else:
                result['lost'].append('parameter')
            delay = begun + 1.0 / rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
    finally:
        client.close()
    return result


def stream_runs(namespace: str, runs: int) -> List[List[float]]:
    """Have the node's plain channel stream ``runs`` times; return its listener's arrivals."""
    listener = start_listener(f'{namespace}/so3_interp/orientation', runs,
                              (PAUSE + 1.5) * runs + 30.0, PAUSE / 2)
    client = Client('bench_stream')
    try:
        service = client.node.create_client(GetPlan, f'{namespace}/so3_interp/interpolate')
        if not client.connect(service, 60.0):
            raise SystemExit('(d) the node did not come up')
        ready(listener, '(d) the listener')
        for request in pairs(runs, False, seed=3):
            if client.call(service, request, 60.0) is None:
                raise SystemExit('(d) the stream request got no answer')
            client.wait(lambda: False, 1.0 + PAUSE)  # the stream, and a pause
        return last_json(listener, '(d) the listener', 120.0)
    finally:
        client.close()
        stop(listener)


def concurrency(args, server: str) -> Dict[str, object]:
    """
    Sections c and d on the node (``server`` 'so3_interp') or c on its floor ('floor').

    Starts the server and the big loop on its profile big; measures the small calls, then
    (the node only, with ``args.streams``) the node's stream and the floor stream.
    """
    namespace = f'/bench_conc_c_{os.getpid()}_{server}'
    if server == 'so3_interp':
        process = start_node(namespace, 'parameterization:=ZYZ', f'samples:={SAMPLES}',
                             'duration:=1.0', 'stream:=realtime', 'profiles:=[big, small]',
                             f'big.parameterization:={args.parameterization}',
                             f'big.samples:={args.samples}', 'big.stream:=off',
                             'small.parameterization:=ZYZ', f'small.samples:={SMALL}',
                             'small.stream:=off')
    else:
        process = child('--floor', namespace, '--shape', 'c', '--samples', str(args.samples),
                        '--parameterization', args.parameterization)
    children = [process]
    figures: Dict[str, object] = {}
    streams = server == 'so3_interp' and args.streams and 'd' in args.sections
    try:
        if streams:
            figures['stream alone'] = stream_runs(namespace, args.streams)
        loop = child('--big-loop', f'{namespace}/{server}/big/interpolate',
                     '--samples', str(args.samples), stdin=True)
        children.append(loop)
        ready(loop, '(c) the big loop')
        if 'c' in args.sections:
            figures['small'] = small_calls(namespace, server, args.seconds, args.rate)
        if streams:
            figures['stream'] = stream_runs(namespace, args.streams)
            figures['floor stream'] = floor_stream_runs(namespace, args.streams, PAUSE)
        figures['big'] = last_json(loop, '(c) the big loop', CALL_TIMEOUT)  # closes its stdin
    finally:
        stop_all(children)
    return figures


def print_c(args, results: Dict[str, Dict[str, object]]) -> None:
    print(f'\n## c. Profile small (N = {SMALL}, ZYZ) and GetParameters ({PARAMETER}) while '
          f'another process asks profile big for N = {args.samples:,} ({args.parameterization})'
          f' in a loop; {args.rate:g} calls of each a second for {args.seconds:g} s, ms\n')
    print('| server | call | calls | p50 | p99 | max | goal p99 <= 100 ms | big loop: calls/s, '
          'p50 s a call |')
    print('|---|---|---|---|---|---|---|---|')
    for server, figures in results.items():
        small, big = figures['small'], figures['big']
        for call in ('plan', 'parameter'):
            times = small[call]
            lost = small['lost'].count(call)
            p99 = percentile(times, 99) if times else float('inf')
            goal = verdict(p99 <= GOALS['c'] and not lost) if server == 'node' else '(floor)'
            print(f'| {server} | {"small plan" if call == "plan" else "get_parameters"} | '
                  f'{len(times)}{f" ({lost} lost)" if lost else ""} | '
                  f'{ms(np.median(times)) if times else "-"} | {ms(p99)} | '
                  f'{ms(max(times)) if times else "-"} | {goal} | '
                  f'{len(big["times"]) / big["seconds"]:.2f}, {np.median(big["times"]):.2f} |')
    sys.stdout.flush()


def print_d(args, figures: Dict[str, object]) -> None:
    print(f'\n## d. Realtime stream, N = {SAMPLES}, duration 1 s, {args.streams} runs, while '
          f'the big loop of (c) runs on the node; jitter |gap - {ms(PERIOD, 2)} ms|, ms\n')
    print('| stream | samples received | jitter p50 | p99 | max | goal p99 <= 2 ms |')
    print('|---|---|---|---|---|---|')
    for name, key in (('node, plain channel, before the big loop (alone)', 'stream alone'),
                      ('node, plain channel', 'stream'),
                      ('floor: bare rclpy publisher thread', 'floor stream')):
        runs = figures[key]
        jitter = [abs(gap - PERIOD) for run in runs for gap in np.diff(run).tolist()]
        got = ', '.join(str(len(run)) for run in runs)
        p99 = percentile(jitter, 99) if jitter else float('inf')
        met = p99 <= GOALS['d'] and len(runs) == args.streams and \
            all(len(run) == SAMPLES for run in runs)
        print(f'| {name} | {got} of {SAMPLES} each | '
              f'{ms(percentile(jitter, 50), 2) if jitter else "-"} | {ms(p99, 2)} | '
              f'{ms(max(jitter), 2) if jitter else "-"} | '
              f'{verdict(met) if key == "stream" else "(reference)"} |')
    sys.stdout.flush()


def main() -> int:
    """Parse the arguments; run the sections, or one of the child processes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--samples', type=int, default=100_000, help='N of the large plans')
    parser.add_argument('--parameterization', default='ZYZ', choices=PLAN_PARAMETERIZATIONS,
                        help='of the large plans')
    parser.add_argument('--calls', type=int, default=3, help='(a), (b): timed calls')
    parser.add_argument('--warmup', type=int, default=1, help='(a), (b): untimed first calls')
    parser.add_argument('--seconds', type=float, default=15.0,
                        help='(c): seconds of small calls, on the node and on its floor')
    parser.add_argument('--rate', type=float, default=20.0,
                        help='(c): small plans and parameter calls a second, each')
    parser.add_argument('--streams', type=int, default=3, help='(d): stream runs')
    parser.add_argument('--sections', nargs='+', choices='abcd', default=list('abcd'))
    parser.add_argument('--quick', action='store_true',
                        help='smoke sizes: N = 10,000, 2 calls, 5 s, 1 stream run')
    parser.add_argument('--floor', metavar='NAMESPACE', help=argparse.SUPPRESS)
    parser.add_argument('--shape', choices='ac', help=argparse.SUPPRESS)
    parser.add_argument('--big-loop', metavar='SERVICE', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.floor:
        return serve_floor(args.floor, args.shape, args.samples, args.parameterization)
    if args.big_loop:
        return big_loop(args.big_loop, args.samples)
    if args.quick:
        args.samples, args.calls, args.seconds, args.streams = 10_000, 2, 5.0, 1
    began = time.monotonic()
    rclpy.init()
    try:
        quick = ' (--quick: smoke sizes, not for quoting)' if args.quick else ''
        print(f'# node_concurrency{quick}\n\nload average {os.getloadavg()[0]:.2f}; rmw '
              f'{os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp (default)")}; '
              f'ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}\n{machine()}', flush=True)
        floor_response = None
        if 'a' in args.sections:
            times = section_a(args)
            print_a(args, times)
            floor_response = times['floor']['response']
        if 'b' in args.sections:
            rows = {stream: section_b(args, stream) for stream in ('realtime', 'off')}
            print_b(args, rows, floor_response, breakdown(args))
        if 'c' in args.sections or 'd' in args.sections:
            results = {'node': concurrency(args, 'so3_interp')}
            if 'c' in args.sections:
                results['floor'] = concurrency(args, 'floor')
                print_c(args, results)
            if 'stream' in results['node']:
                print_d(args, results['node'])
        print(f'\nload average {os.getloadavg()[0]:.2f} at the end; '
              f'{time.monotonic() - began:.0f} s in all')
    finally:
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
