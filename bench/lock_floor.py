#!/usr/bin/env python3
"""
The floor under the lock search's cost: its parts, each timed alone, against the regular plan.

For one sequence and N (item 5's pairs of ``bench/run.py``, norm ``1``) it prints, as ratios
to the regular plan: the locked plans, their search (``lock_search.best_lines``) and what
remains of them without it; one evaluation of D, and of D and D', of 1 and of 8 lines on
min(N, 129) samples (the search's first level); and the scan that starts the search.  The
targets, 2x (one end locked) and 3x (both) the regular plan, leave the search that much less
what the locked plan costs besides it.  It prints figures and asserts nothing:

    python3 bench/lock_floor.py [--sequence ZYZ] [--samples 100]
"""

import argparse
import functools
import sys

# First: common puts this checkout on sys.path.
from common import locked_requests, median_times, table

import numpy as np  # noqa: I100
from so3_interp import plan
from so3_interp.comparison import lock_search
from so3_interp.paths.geodesic import relative_rotation_vector, sample_times
from so3_interp.rotations.euler import GimbalLock, solve_euler
from so3_interp.rotations.quaternions import matrix_from_quaternion
from so3_interp.rotations.sequences import SEQUENCES

NORM = '1'


def search_parts(request, sequence: str, samples: int) -> dict:
    """Return the calls (no arguments) of one locked request's search and of its parts."""
    start, goal = (matrix_from_quaternion(q) for q in (request.start, request.goal))
    solutions, lock = solve_euler(np.stack([start, goal]), sequence, False)
    sets = [solutions[0], solutions[1]]
    locks = [GimbalLock(*(part[e] for part in lock)) for e in (0, 1)]
    t = sample_times(samples)
    geodesic = (start, relative_rotation_vector(start, goal))
    problem = lock_search._Problem(sets, locks)
    free = problem.free

    def measure(count: int):
        return lock_search._Measure(problem, sequence, False, lock_search._level(t, count),
                                    geodesic, NORM)

    starts, steps = lock_search.best_lines(sets, locks, sequence, False, t, geodesic, NORM)
    level = measure(lock_search.LEVELS[0][0])
    scan = measure(lock_search.SCAN_SAMPLES[free - 1])
    calls = {'search': functools.partial(lock_search.best_lines, sets, locks, sequence, False,
                                         t, geodesic, NORM),
             'scan': functools.partial(lock_search._scan, problem, scan)}
    for count in (1, 8):
        lines = (starts[:count].T, steps[:count].T)
        calls[f'D of {count}'] = functools.partial(level.totals, *lines)
        calls[f"D and D' of {count}"] = functools.partial(level.slopes, *lines)
    return calls


def main(argv=None) -> int:
    """Time the parts and print their table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--sequence', choices=SEQUENCES, default='ZYZ')
    parser.add_argument('--samples', type=int, default=100)
    args = parser.parse_args(argv)
    if not 2 <= args.samples <= 100_000:
        print(f'lock_floor.py: --samples must be 2 ... 100000, got {args.samples}',
              file=sys.stderr)
        return 2
    requests = locked_requests(args.sequence, args.samples)
    rows = []
    for name, request, target in zip(('one end locked', 'both locked'), requests[1:],
                                     (2.0, 3.0)):
        # One interleaved run: a plan less its search is a difference of two timings.
        parts = {'regular': functools.partial(plan, requests[0]),
                 'plan': functools.partial(plan, request),
                 **search_parts(request, args.sequence, args.samples)}
        times = dict(zip(parts, median_times(list(parts.values()), repeats=9, budget=0.05)))
        regular, seconds = times.pop('regular'), times.pop('plan')
        besides = seconds - times['search']
        cells = [('plan', seconds), ('search', times['search']),
                 ('plan without its search', besides),
                 ('room for the search at the target', target * regular - besides)]
        cells += [(part, value) for part, value in times.items() if part != 'search']
        rows.append([name, 'regular plan', f'{regular * 1e3:.3f}', '1.00'])
        rows += [[name, part, f'{value * 1e3:.3f}', f'{value / regular:.2f}']
                 for part, value in cells]
    level = min(args.samples, lock_search.LEVELS[0][0])
    print(f'{args.sequence}, N = {args.samples:,}, norm {NORM}; D on {level} samples\n')
    print(table(['boundary', 'part', 'ms', 'ratio to the regular plan'], rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
