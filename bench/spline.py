#!/usr/bin/env python3
"""
The C2 rotation spline against scipy's RotationSpline: construction, sampling, agreement.

For K = 10, 100 and 1000 Haar-random waypoints (seeded) at unequally spaced knot times, it
times building the spline and sampling it at 100 points per segment, ours
(``so3_interp.trajectory.spline.RotationSpline``: matrices, omega and alpha in one call)
against scipy's (``RotationSpline(times, rotations)``, then ``(t).as_matrix()``, ``(t, 1)``
and ``(t, 2)``; its Rotation built beforehand, its rates left in its own body frame), as
interleaved medians.  Then the agreement: the largest differences of rotations and of the
fixed-frame rates (relative to the largest rate) from scipy's as it ships (at most 10
fixed-point iterations to 1e-9) and from scipy iterated to convergence, and each spline's
largest jump of alpha across an interior knot (relative).  It prints figures and asserts
nothing; ``--quick`` is a smoke run of a few seconds (K = 10 and 100, short timings):

    python3 bench/spline.py [--quick]
"""

import argparse
import sys

# First: common puts this checkout on sys.path.
from common import machine, median_times, table, verdict

import numpy as np  # noqa: I100
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipySpline
from so3_interp.trajectory.spline import RotationSpline

SAMPLES_PER_SEGMENT = 100


class ConvergedScipySpline(ScipySpline):
    """scipy's spline with its fixed point iterated until it stops moving."""

    MAX_ITER = 1000
    TOL = 1e-15


def waypoints(count: int):
    """Return seeded knot times (spacing 0.5 ... 1.5 s) and Haar-random rotations."""
    rng = np.random.default_rng(count)
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, count - 1))])
    return times, Rotation.random(count, random_state=count).as_matrix()


def scipy_samples(spline, t: np.ndarray):
    """Return scipy's matrices and its rates turned into the fixed frame, omega = R w_body."""
    matrices = spline(t).as_matrix()
    return (matrices, np.einsum('kij,kj->ki', matrices, spline(t, 1)),
            np.einsum('kij,kj->ki', matrices, spline(t, 2)))


def knot_jump(sample, times: np.ndarray) -> float:
    """Return the largest |alpha(t_k+) - alpha(t_k-)| over interior knots, relative."""
    inner = times[1:-1]
    before = sample(np.nextafter(inner, -np.inf))[2]
    after = sample(inner)[2]
    scale = max(float(np.max(np.abs(after))), 1e-300)
    return float(np.max(np.abs(after - before))) / scale


def measure(count: int, quick: bool):
    """Return the timing rows and the agreement row for K = ``count`` waypoints."""
    times, matrices = waypoints(count)
    rotations = Rotation.from_matrix(matrices)
    t = np.linspace(times[0], times[-1], SAMPLES_PER_SEGMENT * (count - 1) + 1)
    ours = RotationSpline(times, matrices)
    theirs = ScipySpline(times, rotations)
    repeats, budget = (3, 0.02) if quick else (9, 0.2)
    build = median_times([lambda: RotationSpline(times, matrices),
                          lambda: ScipySpline(times, rotations)], repeats, budget)
    sample = median_times([lambda: ours(t), lambda: (theirs(t).as_matrix(), theirs(t, 1),
                                                     theirs(t, 2))], repeats, budget)
    rows = []
    for step, (mine, scipy) in (('construction', build), ('sampling', sample)):
        ratio = scipy / mine
        rows.append([f'{count:,}', f'{t.size:,}', step, f'{mine * 1e3:.3f}',
                     f'{scipy * 1e3:.3f}', f'{ratio:.2f}', verdict(ratio >= 1)])
    mine = ours(t)
    agreement = [f'{count:,}']
    for reference in (theirs, ConvergedScipySpline(times, rotations)):
        other = scipy_samples(reference, t)
        agreement.append(f'{np.max(np.abs(mine[0] - other[0])):.1e}')
        agreement += [f'{np.max(np.abs(a - b)) / np.max(np.abs(b)):.1e}'
                      for a, b in zip(mine[1:], other[1:])]
    agreement += [f'{knot_jump(ours, times):.1e}',
                  f'{knot_jump(lambda s: scipy_samples(theirs, s), times):.1e}']
    return rows, agreement


def main(argv=None) -> int:
    """Time both splines and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--quick', action='store_true', help='K = 10 and 100, short timings')
    args = parser.parse_args(argv)
    timing, agreement = [], []
    for count in ((10, 100) if args.quick else (10, 100, 1000)):
        rows, row = measure(count, args.quick)
        timing += rows
        agreement.append(row)
    print('## The C2 rotation spline against scipy.spatial.transform.RotationSpline'
          + (' (--quick: not for quoting)' if args.quick else ''))
    print()
    print(machine())
    print()
    print(table(['K', 'samples', 'step', 'ours ms', 'scipy ms', 'ratio scipy / ours',
                 'goal >= 1 (at least as fast as scipy)'], timing))
    print()
    print('Agreement on the same samples: max |R - R_scipy|, and max |omega - omega_scipy| and'
          " max |alpha - alpha_scipy| relative to the largest of scipy's (fixed frame);"
          ' scipy as shipped, then iterated to convergence (MAX_ITER 1000, TOL 1e-15). Last,'
          ' the largest jump of alpha across an interior knot, relative to the largest alpha'
          ' there.')
    print()
    print(table(['K', 'R', 'omega', 'alpha', 'R (converged)', 'omega (converged)',
                 'alpha (converged)', 'alpha jump, ours', 'alpha jump, scipy'], agreement))
    return 0


if __name__ == '__main__':
    sys.exit(main())
