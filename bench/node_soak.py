#!/usr/bin/env python3
"""
Soak the node, out of process, bounded: many mixed requests across its channels, then big ones.

The node runs with stream off (its profiles follow it) and the profiles of
:data:`PROFILE_SETTINGS`, each with its own service ``~/<name>/interpolate``:
``geodesic_quintic`` (geodesic, timing quintic), ``zyz_best`` (ZYZ, combination best),
``zyx_sss`` (ZYX, combination SSS, transition 1A1B), ``xyz_limited`` (XYZ, timing
trapezoidal, at most 1.5 rad/s, N = 57) and ``follower`` (timing cubic; its parameterization
and the rest follow the node's own), and ``big`` (part 2).  At the start, and again at the
end of part 1, every parameter of every channel is read back (``get_parameters``) and
compared with what the soak expects, following included.

1. ``--requests`` calls (N = 100 unless the profile says otherwise), each to a random channel:
   the plain ``~/interpolate`` or a profile's service.  Before a call to the plain service or
   to ``follower``, the node's parameterization is set to a random one of the 15 through its
   parameter service; calls to the other profiles go out while such a change is in flight
   (half of the time).  One, two or three calls, on different channels, are in flight at once
   (call_async).  Boundaries: random, identity, exactly gimbal-locked and antipodal, and 5 %
   bad requests (zero, NaN or Inf quaternions, differing frames).  Each answer is checked
   against the ROS-free planner ``so3_interp.planner.plan`` with that channel's parameters
   (quaternions within 1e-12, or empty where the planner refuses).  Printed, per channel and
   in all: requests, those refused (the planner's refusals and differing frames), answers
   lost (no answer within ``--timeout``), wrong answers, whether it still serves at the end;
   parameter changes refused or lost; the node's RSS at request ``--requests`` / 10, its
   largest since and at the last (goal: growth <= 5 %).
2. For each parameterization in ``--big``: one request of ``--big-samples`` samples from a
   locked start to profile ``big`` (its parameterization set first), and right behind it a
   small request to another profile (the part-1 profiles in turn), checked against the
   planner.  Printed: the big request's time to answer, its poses, the node's peak RSS during
   it, the small request's wait, whether it was answered before the big one, and the goal
   "well below the big one's answer time" (at most a tenth of it, and answered first).  Times
   are the client's: they include its own taking of a response (about 3 s for 100,000 poses,
   which a small answer arriving meanwhile waits for too).  A request not answered within
   ``--big-timeout``, or a node above ``--max-rss-gb``, ends that node; a fresh one serves
   the next.

    python3 bench/node_soak.py [--requests 10000] [--timeout 10] [--big-samples 100000]
                               [--big XYZ ...] [--big-timeout 300] [--max-rss-gb 6] [--seed 0]
"""

import argparse
from collections import Counter
import math
import os
from pathlib import Path
import sys
import time
from typing import Any, Dict, List, Optional, Tuple

# First: ros_bench sets the environment before rclpy loads.
from ros_bench import (Client, quaternion_request, random_quaternions, rss_kb, SETTLE,
                       start_node, stop)

from nav_msgs.srv import GetPlan  # noqa: I100
import numpy as np
from rcl_interfaces.srv import GetParameters, SetParameters
import rclpy
from rclpy.parameter import Parameter, parameter_value_to_python
from so3_interp.comparison.candidates import MAX_SAMPLES, PARAMETERIZATIONS
from so3_interp.planner import Plan, plan, PlanRequest
from so3_interp.ros.channel import PLAN_PARAMETERS
from so3_interp.ros.params import PARAMETERS
from so3_interp.ros.profiles import qualified
from so3_interp.rotations.euler import euler_to_matrix
from so3_interp.rotations.quaternions import quaternion_from_matrix
from so3_interp.rotations.sequences import ABA_SEQUENCES, SEQUENCES

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
#: Boundary kinds and their shares of the requests.
KINDS = {'random': 0.35, 'identity': 0.2, 'locked': 0.2, 'antipodal': 0.2, 'bad': 0.05}
BAD = ('zero', 'nan', 'inf', 'frames')
SMALL = 100
#: The profiles of part 1 and the parameters each sets; unset ones follow the node's own.
PROFILE_SETTINGS: Dict[str, Dict[str, Any]] = {
    'geodesic_quintic': {'parameterization': 'geodesic', 'timing': 'quintic'},
    'zyz_best': {'parameterization': 'ZYZ', 'combination': 'best'},
    'zyx_sss': {'parameterization': 'ZYX', 'combination': 'SSS', 'transition': '1A1B'},
    'xyz_limited': {'parameterization': 'XYZ', 'timing': 'trapezoidal',
                    'max_angular_velocity': 1.5, 'samples': 57},
    'follower': {'timing': 'cubic'},
}
#: Part 2's profile: its own samples (``--big-samples``) and, per request, parameterization.
BIG = 'big'
#: The channels of part 1: the plain service ('') and the profiles.
CHANNELS = ('',) + tuple(PROFILE_SETTINGS)
#: How many requests go out at once (on different channels), and how often.
IN_FLIGHT = {1: 0.5, 2: 0.3, 3: 0.2}
#: Part 2's goal: the small request waits at most this share of the big one's answer time.
WELL_BELOW = 0.1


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


def name(channel: str) -> str:
    """Name a channel in the tables: its profile, or the plain service."""
    return channel or '(plain)'


def expected_plan(values: Dict[str, Any], start: np.ndarray, goal: np.ndarray) -> Plan:
    """Return what the planner answers with a channel's parameter ``values``."""
    return plan(PlanRequest(start=start.tolist(), goal=goal.tolist(),
                            **{key: values[key] for key in PLAN_PARAMETERS}))


class Soak:
    """The node process and a client with every channel's GetPlan and the parameter services."""

    def __init__(self, timeout: float, big_samples: int) -> None:
        self.timeout = timeout
        self.big_samples = big_samples
        self.namespace = f'/bench_soak_{os.getpid()}'
        self.client = Client('bench_soak')
        prefix = f'{self.namespace}/so3_interp'
        node = self.client.node
        self.plans = {channel: node.create_client(
            GetPlan, f'{prefix}/{channel}/interpolate' if channel else f'{prefix}/interpolate')
            for channel in CHANNELS + (BIG,)}
        self.parameters = node.create_client(SetParameters, f'{prefix}/set_parameters')
        self.get_parameters = node.create_client(GetParameters, f'{prefix}/get_parameters')
        self.process = None
        self.restart()

    def arguments(self) -> List[str]:
        """Return the node's ``-p`` parameters: stream off, N = 100, the profiles."""
        profiles = list(PROFILE_SETTINGS) + [BIG]
        result = ['stream:=off', f'samples:={SMALL}', f'profiles:=[{", ".join(profiles)}]',
                  f'{BIG}.samples:={self.big_samples}']
        for profile, settings in PROFILE_SETTINGS.items():
            result += [f'{qualified(profile, key)}:={value}' for key, value in settings.items()]
        return result

    def restart(self) -> None:
        """Start a fresh node (ending the one running) and wait for its services."""
        if self.process is not None:
            stop(self.process)
        self.process = start_node(self.namespace, *self.arguments())
        # The node's own parameters (None: unknown) and the profiles' own; see values().
        self.current: Dict[str, Any] = dict({spec.name: spec.default for spec in PARAMETERS},
                                            stream='off', samples=SMALL)
        self.explicit = {profile: dict(settings) for profile, settings in
                         PROFILE_SETTINGS.items()}
        self.explicit[BIG] = {'samples': self.big_samples}
        clients = list(self.plans.values()) + [self.parameters, self.get_parameters]
        deadline = time.perf_counter() + 30.0
        if not all(c.wait_for_service(timeout_sec=max(0.1, deadline - time.perf_counter()))
                   for c in clients):
            stop(self.process)
            raise SystemExit('the node did not come up')
        self.client.wait(lambda: False, SETTLE)  # see ros_bench.Client.connect

    def values(self, channel: str) -> Dict[str, Any]:
        """Return the parameters the soak expects of ``channel`` ('' the node's own)."""
        if not channel:
            return dict(self.current)
        return {**self.current, **self.explicit[channel]}

    def follows(self, channel: str) -> bool:
        """Tell whether ``channel``'s parameterization is the node's own."""
        return not channel or 'parameterization' not in self.explicit[channel]

    def _changes(self, channel: str, values: Dict[str, Any]) -> List[Any]:
        own = self.current if not channel else self.explicit[channel]
        return [Parameter(qualified(channel, k), value=v).to_parameter_msg()
                for k, v in values.items() if own.get(k) != v]

    def configure_async(self, channel: str, **values) -> Optional[Any]:
        """Send the changes of ``channel``'s parameters to ``values``; None if none."""
        changed = self._changes(channel, values)
        if not changed:
            return None
        return self.parameters.call_async(SetParameters.Request(parameters=changed))

    def settle(self, channel: str, future: Optional[Any], **values) -> bool:
        """Take the answer to configure_async (done or not); False if refused or lost."""
        own = self.current if not channel else self.explicit[channel]
        if future is None:
            return True
        if future.done() and all(r.successful for r in future.result().results):
            own.update(values)
            return True
        if not future.done():
            self.parameters.remove_pending_request(future)
        own.update(dict.fromkeys(values))  # unknown: sent again next time
        return False

    def configure(self, channel: str, **values) -> bool:
        """Set ``channel``'s parameters that differ from ``values``; False if refused or lost."""
        future = self.configure_async(channel, **values)
        if future is not None:
            self.client.wait(future.done, self.timeout)
        return self.settle(channel, future, **values)

    def read_back(self, channels) -> List[str]:
        """Read every parameter of ``channels`` from the node; return those not as expected."""
        names = [(c, spec.name) for c in channels for spec in PARAMETERS]
        response = self.client.call(self.get_parameters, GetParameters.Request(
            names=[qualified(c, key) for c, key in names]), self.timeout)
        if response is None:
            return ['get_parameters lost']
        return [f'{qualified(c, key)} = {parameter_value_to_python(v)!r}, expected '
                f'{self.values(c)[key]!r}' for (c, key), v in zip(names, response.values)
                if parameter_value_to_python(v) != self.values(c)[key]]

    def send(self, channel: str, request: GetPlan.Request):
        return self.plans[channel].call_async(request)

    def close(self) -> None:
        self.client.close()
        stop(self.process)


def wrong(response: GetPlan.Response, expected: Plan, frames_differ: bool) -> bool:
    """Tell whether the node's answer differs from the planner's."""
    poses = response.plan.poses
    if frames_differ or not expected.ok:
        return len(poses) != 0
    got = np.array([(p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z,
                     p.pose.orientation.w) for p in poses])
    return got.shape != expected.quaternions.shape or \
        not np.allclose(got, expected.quaternions, rtol=0.0, atol=1e-12)


def print_read_back(soak: Soak, when: str) -> None:
    """Print whether every channel's parameters read back as the soak expects."""
    channels = CHANNELS + (BIG,)
    mismatches = soak.read_back(channels)
    total = len(channels) * len(PARAMETERS)
    if mismatches:
        print(f'parameters read back {when}: **{len(mismatches)} of {total} not as expected**: '
              + '; '.join(mismatches[:10]), flush=True)
    else:
        print(f'parameters read back {when}: all {total} as expected (following included)',
              flush=True)


def describe(channel: str) -> str:
    """Describe a channel's parameters for the tables."""
    if not channel:
        return 'random parameterization of 15, through set_parameters'
    settings = ', '.join(f'{k} {v}' for k, v in PROFILE_SETTINGS[channel].items())
    return settings + ("; parameterization follows the node's"
                       if 'parameterization' not in PROFILE_SETTINGS[channel] else '')


def mixed(soak: Soak, count: int, seed: int) -> None:
    """Part 1: ``count`` mixed requests across the channels, checked; print the figures."""
    rng = np.random.default_rng(seed)
    kinds, shares = list(KINDS), list(KINDS.values())
    sizes, size_shares = list(IN_FLIGHT), list(IN_FLIGHT.values())
    stats = {channel: Counter() for channel in CHANNELS}
    at_once: Counter = Counter()
    refused_settings = skipped = overlapped = 0
    mark = max(1, count // 10)
    rss_mark: Optional[Tuple[int, int]] = None
    rss_peak = 0
    last_sample = 0
    done = 0  # requests sent, or skipped for a refused parameter change
    died = False
    started = time.perf_counter()
    while done < count and not died:
        size = min(count - done, sizes[rng.choice(len(sizes), p=size_shares)])
        chosen = [CHANNELS[i] for i in rng.choice(len(CHANNELS), size=size, replace=False)]
        change = None
        parameterization = PARAMETERIZATIONS[rng.integers(len(PARAMETERIZATIONS))]
        if any(soak.follows(c) for c in chosen):
            if not soak.configure('', parameterization=parameterization):
                refused_settings += 1
                skipped += sum(soak.follows(c) for c in chosen)
                done += sum(soak.follows(c) for c in chosen)
                chosen = [c for c in chosen if not soak.follows(c)]
        elif rng.random() < 0.5:
            # None of these follows the node's parameterization: changing it must not matter.
            change = soak.configure_async('', parameterization=parameterization)
            overlapped += change is not None
        calls = []
        for channel in chosen:
            values = soak.values(channel)
            kind = kinds[rng.choice(len(kinds), p=shares)]
            start, goal, goal_frame = boundaries(kind, values['parameterization'], rng)
            request = quaternion_request(start, goal, goal_frame=goal_frame,
                                         frame='map' if goal_frame else '')
            calls.append((channel, soak.send(channel, request), values, start, goal,
                          goal_frame))
        at_once[len(calls)] += 1
        # The node plans meanwhile: the checks cost no time on a free core.
        expected = [expected_plan(values, start, goal)
                    for _, _, values, start, goal, _ in calls]
        futures = [call[1] for call in calls] + ([change] if change is not None else [])
        soak.client.wait(lambda: all(f.done() for f in futures), soak.timeout)
        if change is not None and not soak.settle('', change, parameterization=parameterization):
            refused_settings += 1
        for (channel, future, _, _, _, goal_frame), plan_ in zip(calls, expected):
            done += 1
            counts = stats[channel]
            counts['requests'] += 1
            counts['refused'] += not plan_.ok or bool(goal_frame)
            if not future.done():
                soak.plans[channel].remove_pending_request(future)
                counts['lost'] += 1
                continue
            counts['wrong'] += wrong(future.result(), plan_, bool(goal_frame))
        if soak.process.poll() is not None:
            print(f'the node died at request {done} (status {soak.process.returncode})')
            died = True
            break
        if rss_mark is None and done >= mark:
            rss_mark = (done, rss_kb(soak.process.pid))
            rss_peak = rss_mark[1]
        elif rss_mark is not None and done - last_sample >= 100:
            last_sample = done
            rss_peak = max(rss_peak, rss_kb(soak.process.pid))
    took = time.perf_counter() - started
    rss_last = None if died else rss_kb(soak.process.pid)
    if rss_last is not None:
        rss_peak = max(rss_peak, rss_last)
    serving = []
    for channel in CHANNELS:
        values = soak.values(channel)
        goal = random_quaternions(rng, 1)[0]
        response = None if died else soak.client.call(
            soak.plans[channel], quaternion_request(IDENTITY, goal), soak.timeout)
        serving.append(response is not None
                       and not wrong(response, expected_plan(values, IDENTITY, goal), False))
    total = sum(stats.values(), Counter())
    print(f'\n1. {done - skipped} mixed requests across {len(CHANNELS)} channels in '
          f'{took:.1f} s ({1e3 * took / max(1, done):.2f} ms each, including the checks); '
          f'in flight at once: ' + ', '.join(f'{k} in {at_once[k]} rounds' for k in sizes)
          + '\n')
    print('| channel | parameters | requests | refused (empty expected) | lost | wrong |'
          ' serves at the end |')
    print('|---|---|---|---|---|---|---|')
    for channel, serves in zip(CHANNELS, serving):
        counts = stats[channel]
        print(f'| {name(channel)} | {describe(channel)} | {counts["requests"]} | '
              f'{counts["refused"]} | {counts["lost"]} | {counts["wrong"]} | '
              f'{"yes" if serves else "**no**"} |')
    print(f'| all | | {total["requests"]} | {total["refused"]} | {total["lost"]} | '
          f'{total["wrong"]} | |\n')
    growth = (100.0 * (rss_last - rss_mark[1]) / rss_mark[1]
              if rss_mark is not None and rss_last is not None else None)

    def verdict(ok: bool) -> str:
        return 'met' if ok else '**not met**'

    print('| figure | value | goal | |')
    print('|---|---|---|---|')
    print(f'| answers lost or timed out (> {soak.timeout} s) | {total["lost"]} | 0 | '
          f'{verdict(total["lost"] == 0 and not died)} |')
    print(f'| wrong answers (against planner.plan) | {total["wrong"]} | 0 | '
          f'{verdict(total["wrong"] == 0)} |')
    print(f'| parameter changes refused or lost (requests skipped: {skipped}) | '
          f'{refused_settings} | 0 | {verdict(refused_settings == 0)} |')
    print(f"| parameter changes sent while other channels' requests were in flight | "
          f'{overlapped} | | |')
    mb = '{:.1f} MB'.format
    if rss_mark is not None and rss_last is not None:
        print(f'| node RSS at request {rss_mark[0]} / largest since / at the last ({done}) | '
              f'{mb(rss_mark[1] / 1024)} / {mb(rss_peak / 1024)} / {mb(rss_last / 1024)} | | |')
    print(f'| RSS growth from request {mark} | '
          f'{"n/a" if growth is None else f"{growth:+.2f} %"} | <= 5 % | '
          f'{verdict(growth is not None and growth <= 5.0)} |')
    print(f'| every channel still serving at the end | {sum(serving)} of {len(CHANNELS)} | all |'
          f' {verdict(all(serving))} |', flush=True)
    if not died:
        print()
        print_read_back(soak, 'at the end of part 1')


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
    smalls = list(PROFILE_SETTINGS)
    print(f'\n2. One request of {samples} samples from a locked start to profile {BIG}, per '
          f'parameterization; then one of N = 100 (57 on xyz_limited) right behind it to '
          f'another profile.  Goal: the small one answered first, its wait at most '
          f"{WELL_BELOW:g} of the big one's answer time\n")
    print('| parameterization | answer s | poses | node peak RSS MB | small request to |'
          ' small waits s | answered first | small right | goal | note |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for index, parameterization in enumerate(parameterizations):
        target = smalls[index % len(smalls)]
        note = '' if reset_peak(soak.process.pid) else 'peak since the node started'
        if not soak.configure(BIG, parameterization=parameterization):
            print(f'| {parameterization} | | | | {target} | | | | | setting the parameters '
                  'failed |')
            continue
        start = locked(parameterization, rng)
        goal = quaternion_from_matrix(euler_to_matrix([0.5, 0.0, 0.0], 'ZYZ'))  # a pure yaw
        sent = time.perf_counter()
        future = soak.send(BIG, quaternion_request(start, goal))
        soak.client.wait(future.done, 0.05)  # the big request is in the node first
        answered: Optional[float] = None
        if future.done():
            answered = time.perf_counter() - sent
            note = 'the big one was answered before the small one was sent'
        small_values = soak.values(target)
        small_sent = time.perf_counter()
        small = soak.send(target, quaternion_request(IDENTITY, goal))
        expected = expected_plan(small_values, IDENTITY, goal)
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
            if answered is not None and small_wait is not None:
                break
        else:
            note = f'ended: no answer within {timeout} s'
        elapsed = time.perf_counter() - sent
        poses = len(future.result().plan.poses) if future.done() else ''
        first = small_wait is not None and (
            answered is None or small_sent - sent + small_wait < answered)
        right = small.done() and not wrong(small.result(), expected, False)
        met = first and small_wait <= WELL_BELOW * (elapsed if answered is None else answered)
        print(f'| {parameterization} | {"" if answered is None else f"{answered:.2f}"} | '
              f'{poses} | {peak / 1024:.0f} | {target} | '
              f'{"" if small_wait is None else f"{small_wait:.3f}"} | '
              f'{"yes" if first else "**no**"} | {"yes" if right else "**no**"} | '
              f'{"met" if met else "**not met**"} | {note} |', flush=True)
        if not (future.done() and small.done()):
            for pending, channel in ((future, BIG), (small, target)):
                if not pending.done():
                    soak.plans[channel].remove_pending_request(pending)
            soak.restart()


def main() -> int:
    """Parse the arguments and run both parts."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--requests', type=int, default=10_000)
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds a small request or parameter change may take')
    parser.add_argument('--big-samples', type=int, default=MAX_SAMPLES,
                        help=f'samples of the big requests, 2 to {MAX_SAMPLES}')
    parser.add_argument('--big', nargs='*', choices=PARAMETERIZATIONS,
                        default=list(PARAMETERIZATIONS),
                        help='parameterizations of the big requests (none: skip part 2)')
    parser.add_argument('--big-timeout', type=float, default=300.0)
    parser.add_argument('--max-rss-gb', type=float, default=6.0,
                        help='end a node whose RSS grows beyond this')
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args()
    if not 2 <= args.big_samples <= MAX_SAMPLES:
        parser.error(f'--big-samples must be in [2, {MAX_SAMPLES}]')
    rclpy.init()
    soak = None
    try:
        print(f'load average {os.getloadavg()[0]:.2f}; rmw '
              f'{os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp (default)")}; '
              f'ROS_DOMAIN_ID {os.environ["ROS_DOMAIN_ID"]}')
        soak = Soak(args.timeout, args.big_samples)
        print_read_back(soak, 'at the start')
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
