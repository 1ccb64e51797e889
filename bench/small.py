#!/usr/bin/env python3
"""
Small plans at the floor (issue 25): plan() against scipy's bare slerp, as ratios in one run.

The reference is what the cheapest orientation interpolation costs from Python: a scipy
``Slerp`` of two rotations sampled at N = 100, then ``as_quat()``.  Each plan and the
reference are timed interleaved; a figure is the least of ``--repeats`` runs (60), each about
5 ms of calls.  Printed, with each target met or not:

1. plan() of two orientations at N = 100: geodesic and quaternion (target <= 0.75x the
   reference), ZYZ best of 32 (<= 2.5x);
2. the spline through 5 orientations at N = 100 (<= 2.5x);
3. ZYZ best through 1000 waypoints (N = 10,000), per waypoint (<= 1.0x);
4. ``compare`` of the thesis example at N = 100 against the same work built from scipy
   (bench/run.py's ``scipy_compare``; target: at least 10x faster).

The node's round trip (bench/node_load.py), the optimal timing (bench/timing.py) and the
moving start (bench/online.py) have their own scripts and targets.

    python3 bench/small.py [--repeats 60] [--quick]

``--quick`` is a smoke run (5 repeats, 100 waypoints).  No assertions on times.
"""

import argparse
import sys

import numpy as np

from common import least_times, machine, REGULAR, table, verdict  # noqa: I100
from run import scipy_compare, thesis_boundaries
from scipy.spatial.transform import Rotation, Slerp  # noqa: I100, I201
from so3_interp import compare, plan, PlanRequest

SAMPLES = 100
BUDGET = 0.005  # seconds of calls per repeat


def reference():
    """Return the reference call: scipy's Slerp of two rotations at N = 100, as quaternions."""
    ends = Rotation.from_quat(np.array(REGULAR))
    t = np.linspace(0.0, 1.0, SAMPLES)

    def slerp():
        return Slerp([0.0, 1.0], ends)(t).as_quat()
    return slerp


def through(count: int, parameterization: str, samples: int) -> PlanRequest:
    """Return a request through ``count`` random orientations, ``samples`` in all."""
    rng = np.random.default_rng(25)
    quats = rng.normal(size=(count, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    return PlanRequest(tuple(quats[0]), tuple(quats[-1]), parameterization,
                       waypoints=[tuple(q) for q in quats[1:-1]], samples=samples)


def served(request: PlanRequest):
    """Return a call planning ``request``, after checking once that it is served."""
    result = plan(request)
    if not result.ok:
        raise SystemExit(f'bench/small.py: the request was refused: {result.message}')
    return lambda: plan(request)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeats', type=int, default=60)
    parser.add_argument('--quick', action='store_true', help='a smoke run')
    args = parser.parse_args(argv)
    repeats = 5 if args.quick else args.repeats
    waypoints = 100 if args.quick else 1000
    start, goal = REGULAR
    cases = [
        ('geodesic, N = 100', served(PlanRequest(start, goal, 'geodesic')), 1, 0.75),
        ('quaternion, N = 100', served(PlanRequest(start, goal, 'quaternion')), 1, 0.75),
        ('ZYZ best of 32, N = 100', served(PlanRequest(start, goal, 'ZYZ')), 1, 2.5),
        ('spline through 5 orientations, N = 100', served(through(5, 'spline', SAMPLES)), 1,
         2.5),
        (f'ZYZ best through {waypoints} waypoints, N = {10 * waypoints}, per waypoint',
         served(through(waypoints, 'ZYZ', 10 * waypoints)), waypoints, 1.0),
    ]
    slerp = reference()
    rows = []
    for name, call, per, target in cases:
        # Each case interleaved with its own reference runs: the ratio of one moment.
        mine, ref = least_times([call, slerp], repeats, BUDGET)
        ratio = mine / per / ref
        rows.append([name, f'{mine / per * 1e6:.0f}', f'{ref * 1e6:.0f}', f'{ratio:.2f}',
                     f'<= {target}', verdict(ratio <= target)])
    start, goal = thesis_boundaries()
    ours, built = least_times([lambda: compare(start, goal, 'ZYZ', samples=SAMPLES),
                               lambda: scipy_compare(start, goal, SAMPLES)], repeats, BUDGET)
    speedup = built / ours
    rows.append(['compare, thesis example, N = 100 (reference: the scipy-built equivalent)',
                 f'{ours * 1e6:.0f}', f'{built * 1e6:.0f}', f'{speedup:.1f}x faster', '>= 10x',
                 verdict(speedup >= 10)])
    print('## Small plans against the scipy reference (issue 25)\n')
    print(machine() + '\n')
    print(table(['plan', 'us per call (per waypoint)', 'reference us', 'ratio', 'target', ''],
                rows))
    print(f'\nReference: Slerp of two rotations at N = {SAMPLES}, then as_quat(); least of'
          f' {repeats} interleaved runs of about {BUDGET * 1e3:.0f} ms each.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
