#!/usr/bin/env python3
"""
Planning through K waypoints: the cost per waypoint from K = 10 to K = 1000.

For Haar-random waypoints (seed 0) and 10 intervals per segment, ``planner.plan`` through K
waypoints is timed for the best piecewise ZYZ path, the piecewise geodesic and the spline,
under ``linear`` timing and under ``quintic`` with a velocity limit (the spline: its own
timing, stretched by the limit).  Printed: milliseconds per plan and per waypoint, and the
ratio of the cost per waypoint to that at the decade before, against the goal <= 1.3 (the
cost grows linearly in K).  Interleaved medians; it prints figures and asserts nothing:
    python3 bench/waypoints.py [--quick]
"""

import argparse
import functools
import sys

# First: common puts this checkout on sys.path.
from common import machine, median_times, table, verdict

import numpy as np  # noqa: I100
from so3_interp import plan, PlanRequest

CASES = (('ZYZ', 'linear'), ('ZYZ', 'quintic'), ('geodesic', 'linear'),
         ('geodesic', 'quintic'), ('spline', 'linear'))
PER_SEGMENT = 10
GOAL = 1.3


def request(waypoints: np.ndarray, parameterization: str, timing: str) -> PlanRequest:
    """Return the plan request through ``waypoints`` (K, 4), 10 intervals per segment."""
    limit = 1.0 if timing != 'linear' or parameterization == 'spline' else 0.0
    return PlanRequest(waypoints[0], waypoints[-1], parameterization,
                       waypoints=waypoints[1:-1], samples=PER_SEGMENT * (len(waypoints) - 1) + 1,
                       duration=float(len(waypoints)), timing=timing,
                       max_angular_velocity=limit)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--quick', action='store_true', help='K = 10 and 100 only, a smoke run')
    args = parser.parse_args(argv)
    sizes = (10, 100) if args.quick else (10, 100, 1000)
    rng = np.random.default_rng(0)
    rows = []
    for parameterization, timing in CASES:
        requests = []
        for k in sizes:
            quats = rng.normal(size=(k, 4))
            requests.append(request(quats / np.linalg.norm(quats, axis=1, keepdims=True),
                                    parameterization, timing))
            result = plan(requests[-1])
            if result.level == 'ERROR':
                print(f'waypoints.py: {parameterization} {timing} K = {k}: {result.message}',
                      file=sys.stderr)
                return 1
        # The sizes interleaved, so that a load on the machine falls on all of them alike.
        seconds = median_times([functools.partial(plan, r) for r in requests],
                               repeats=3 if args.quick else 5,
                               budget=0.05 if args.quick else 0.3)
        label = parameterization + (' (own timing, limit)' if parameterization == 'spline'
                                    else f', {timing}' + (', limit' if timing != 'linear' else ''))
        for i, (k, one) in enumerate(zip(sizes, seconds)):
            per = one / k
            ratio = per / (seconds[i - 1] / sizes[i - 1]) if i else None
            rows.append([label, f'{k:,}', f'{PER_SEGMENT * (k - 1) + 1:,}', f'{one * 1e3:.2f}',
                         f'{per * 1e3:.3f}', '' if ratio is None else f'{ratio:.2f}',
                         '' if ratio is None else verdict(ratio <= GOAL)])
    print('## Planning through K waypoints (planner.plan, 10 intervals per segment)\n')
    print(machine() + '\n')
    print(table(['path', 'K', 'N', 'ms per plan', 'ms per waypoint',
                 'per waypoint / decade before', f'goal <= {GOAL}'], rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
