#!/usr/bin/env python3
"""
The lock search's answers on random locked pairs against the tests' brute force.

Each pair draws a sequence (all 12), intrinsic or extrinsic, and locked ends at random lock
values (``--free 2``: both ends; ``--free 1``: the start or the goal, the other end
regular).  For each of the 8 combinations the excess of the candidate's total over the best
member the brute force of ``test/comparison/test_lock_search.py`` finds is printed, relative to
max(1, best), with counts of the cells above 1e-6 and 1e-4.  It prints figures and asserts
nothing; the brute force takes seconds per pair, and it needs the test extras (scipy):

    python3 bench/lock_accuracy.py [--free 2] [--pairs 12] [--samples 100] [--norm 1]
"""

import argparse
import sys

# First: common puts this checkout on sys.path.
from common import ROOT

sys.path.insert(0, str(ROOT / 'test' / 'comparison'))  # the brute force and its helpers

import numpy as np  # noqa: E402, I100
import test_lock_search as oracle  # noqa: E402

SEQUENCES = oracle.SEQUENCES


def random_pair(rng: np.random.Generator, free: int, samples: int, norm: str):
    """Return a Pair with ``free`` locked ends drawn from ``rng``, and its label."""
    sequence = SEQUENCES[rng.integers(len(SEQUENCES))]
    extrinsic = bool(rng.integers(2))
    values = oracle.lock_values(sequence)
    if free == 2:
        locked = (True, True)
    else:
        start_locked = bool(rng.integers(2))
        locked = (start_locked, not start_locked)
    ends, label = [], []
    for end in locked:
        if end:
            middle = values[rng.integers(2)]
            ends.append(oracle.locked_angles(middle, rng))
            label.append(f'locked {np.degrees(middle):+.0f}')
        else:
            ends.append(oracle.regular_angles(sequence, rng))
            label.append('regular')
    start, goal = (oracle.scipy_matrix(angles, sequence, extrinsic) for angles in ends)
    pair = oracle.Pair(start, goal, sequence, extrinsic, samples, norm)
    kind = 'extrinsic' if extrinsic else 'intrinsic'
    return pair, f'{sequence} {kind}, start {label[0]}, goal {label[1]}'


def excess(pair) -> np.ndarray:
    """Return the 8 combinations' relative excess over the brute force's best member."""
    best, _ = oracle.Search(pair).best()
    comparison = oracle.compare(pair.start, pair.goal, pair.sequence, samples=pair.t.size,
                                extrinsic=pair.extrinsic, norm=pair.norm)
    totals = np.array([candidate.total for candidate in comparison.candidates[:8]])
    return (totals - best) / np.maximum(1.0, best)


def main(argv=None) -> int:
    """Run the check and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--free', type=int, choices=(1, 2), default=2)
    parser.add_argument('--pairs', type=int, default=12)
    parser.add_argument('--samples', type=int, default=100)
    parser.add_argument('--norm', choices=('1', 'inf', 'fro', '2', 'angle'), default='1')
    parser.add_argument('--seed', type=int, default=9)
    args = parser.parse_args(argv)
    if args.pairs < 1 or args.samples < 2:
        parser.error(f'--pairs must be >= 1 and --samples >= 2; got {args.pairs}, '
                     f'{args.samples}')
    rng = np.random.default_rng(args.seed)
    print(f'{args.free} free angle(s), N = {args.samples}, norm {args.norm}')
    print('| pair | worst excess | cells above 1e-6 |')
    print('|---|---|---|')
    cells = []
    for _ in range(args.pairs):
        pair, label = random_pair(rng, args.free, args.samples, args.norm)
        values = excess(pair)
        cells.append(values)
        print(f'| {label} | {values.max():.2g} | {int(np.sum(values > 1e-6))} of 8 |',
              flush=True)
    cells = np.concatenate(cells)
    print(f'\n{cells.size} cells: worst {cells.max():.2g}; above 1e-6: '
          f'{int(np.sum(cells > 1e-6))}; above 1e-4: {int(np.sum(cells > 1e-4))}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
