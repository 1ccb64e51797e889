"""
The best piecewise straight line of a parameterization through K >= 2 waypoints.

Segment k, from waypoint k to k + 1, is compared on its own grid t = i / n_k, i = 0 ... n_k
(:func:`so3_interp.comparison.candidates.compare_rotations`; an Euler sequence's segments
together, :mod:`so3_interp.comparison.batched`), and the path's total D is the
sum of its segments' totals, so with K = 2 it is :func:`so3_interp.comparison.candidates.compare`
with N = n_0 + 1 samples.  Interior knots are samples of both segments and count in both
totals; their d is 0 to rounding, as the lines and the geodesics pass through the waypoints.

For an Euler sequence each segment has its 4 x 8 table.  A waypoint's solution set (1 or 2)
is shared by the two segments that meet there and couples them only, so dynamic
programming over the K waypoints' sets, each segment costing the least of the 8 combinations
of its transition, finds the exact optimum from K - 1 tables.  Ties go to the first choice
in table order, segment by segment: the first waypoint's set, then each segment's
transition and combination, each the first with which the whole path still comes within
TIE_TOL of the optimum (with K = 2 the candidate :attr:`Comparison.best` picks).  Between
regular waypoints the set-2 map sends every line to one through the same matrices with the
same ways (but where a difference is exactly 0 or pi), so rows 1A1B and 2A2B of a table
hold the same totals, as do 1A2B and 2A1B: the optimum is then the sum of the segments'
own bests, and what the programme adds is sets that agree at every waypoint, so that the
angles run on.

The angles run on continuously through a regular waypoint: the next segment starts at the
angles where the one before it ended, equal to its table's start angles mod 2 pi, so the
matrices and D are those of the table.  At a gimbal-locked waypoint either set is a member
of one family, so the state does not matter and is reported as ``"locked"``; each of the
two segments uses its own best member (:mod:`so3_interp.comparison.lock_search`), so the
angles may jump there within the family while the rotation is continuous: the jump is
reported, shifted by multiples of 2 pi to its least size.  A waypoint within
``lock_tolerance`` of a lock is moved onto it for both its segments alike
(:mod:`so3_interp.comparison.near_lock`), so the path passes through the moved matrix.
"""

from dataclasses import dataclass, field
from typing import List, Optional, Tuple, Union

import numpy as np

from .batched import compare_segments
from .candidates import Candidate, Comparison, MAX_SAMPLES, PARAMETERIZATIONS, TIE_TOL
from .near_lock import check_lock_tolerance, LOCK_TOLERANCE
from ..paths.geodesic import geodesic_path
from ..paths.lines import COMBINATIONS, GOAL_ROWS, START_ROWS, TRANSITIONS
from ..paths.metrics import NORMS
from ..paths.waypoints import check_counts, check_waypoints, segment_parameters
from ..rotations.euler import euler_to_matrix, TWO_PI
from ..rotations.sequences import SEQUENCES
from ..rotations.validation import choice

#: The transitions that keep a waypoint in one set from the segment before it to the next.
STEADY = ('1A1B', '2A2B')


@dataclass(frozen=True)
class Piecewise:
    """The chosen line of each segment of a path through K waypoints, and their tables."""

    parameterization: str
    norm: str
    extrinsic: bool
    counts: np.ndarray  # (K - 1,) intervals n_k of each segment
    # Each segment's chosen candidate; for an Euler sequence its start angles run on from
    # the segment before (see the module docstring), no longer wrapped into [0, 2 pi).
    segments: Tuple[Candidate, ...]
    # Per waypoint its solution set, 1 or 2, or "locked"; None outside Euler sequences.
    sets: Optional[Tuple[Union[int, str], ...]]
    # (K, 3): the angles leaving each waypoint minus those arriving, nonzero only at a
    # locked interior waypoint; None outside Euler sequences.
    jumps: Optional[np.ndarray]
    comparisons: Tuple[Comparison, ...] = field(repr=False)  # each segment's whole table

    @property
    def total(self) -> float:
        """D, the sum of the segments' totals on their own grids."""
        return float(sum(segment.total for segment in self.segments))

    @property
    def samples(self) -> int:
        """N = 1 + sum(n_k), the samples of the whole path."""
        return int(np.sum(self.counts)) + 1

    @property
    def waypoints(self) -> np.ndarray:
        """Return the rotations (K, 3, 3) the path passes through (near-lock ones moved)."""
        return np.stack([c.start for c in self.comparisons] + [self.comparisons[-1].goal])

    @property
    def offsets(self) -> np.ndarray:
        """Return the angle (K,) (rad) by which each waypoint was moved onto a near lock."""
        return np.array([c.start_offset for c in self.comparisons]
                        + [self.comparisons[-1].goal_offset])

    @property
    def locked(self) -> Tuple[int, ...]:
        """Return the interior waypoints at gimbal lock, where the angles may jump."""
        if self.sets is None:
            return ()
        return tuple(k for k in range(1, len(self.sets) - 1) if self.sets[k] == 'locked')

    def sample(self) -> Tuple[Optional[np.ndarray], np.ndarray]:
        """
        Return the angles (N, 3) or None and the matrices (N, 3, 3) on the global grid.

        The grid is that of :func:`so3_interp.paths.waypoints.segment_parameters`: an
        interior knot's sample is the first of the segment it starts.  The angles are
        continuous through regular waypoints and not wrapped into [0, 2 pi)
        (:func:`so3_interp.rotations.euler.normalize_angles` wraps them).
        """
        segment, s = segment_parameters(self.counts)
        if self.sets is not None:
            starts = np.stack([line.start for line in self.segments])
            steps = np.stack([line.step for line in self.segments])
            angles = starts[segment] + s[:, None] * steps[segment]
            return angles, euler_to_matrix(angles, self.parameterization, self.extrinsic)
        if self.parameterization == 'geodesic':  # not sampled by the comparisons
            return None, _geodesics(self.comparisons, self.counts)
        parts = [c.path(line)[1] for c, line in zip(self.comparisons, self.segments)]
        return None, np.concatenate([part[:-1] for part in parts] + [parts[-1][-1:]])

    def distances(self) -> np.ndarray:
        """Return d (N,) of each sample of :meth:`sample` from its segment's geodesic."""
        return np.concatenate([line.distances[:-1] for line in self.segments]
                              + [self.segments[-1].distances[-1:]])


def best_piecewise(matrices, parameterization: str, counts, norm: str = '1',
                   extrinsic: bool = False, lock_tolerance: float = LOCK_TOLERANCE,
                   combination: str = 'best', transition: str = 'best') -> Piecewise:
    """
    Choose the best piecewise line of ``parameterization`` through waypoints (K, 3, 3).

    ``counts`` (K - 1,) are the intervals n_k of each segment (see
    :func:`so3_interp.paths.waypoints.segment_samples`), 1 + sum(n_k) <= MAX_SAMPLES.  A
    ``combination`` or ``transition`` other than ``"best"`` is the choice of every segment
    (Euler sequences); with K > 2 only the transitions that stay in one set, 1A1B and
    2A2B, can be, as the others would switch sets at every interior waypoint.  Outside
    Euler sequences both are checked and, as in :meth:`Comparison.select`, not used.
    """
    matrices = check_waypoints(matrices)
    choice(parameterization, 'parameterization', PARAMETERIZATIONS)
    counts = check_counts(counts, len(matrices) - 1)
    if np.sum(counts) + 1 > MAX_SAMPLES:
        raise ValueError(f'counts must sum to at most {MAX_SAMPLES - 1}, for N = 1 +'
                         f' sum(counts) <= {MAX_SAMPLES} samples; got {int(np.sum(counts))}')
    choice(norm, 'norm', NORMS)
    lock_tolerance = check_lock_tolerance(lock_tolerance)
    choice(combination, 'combination', COMBINATIONS + ('best',))
    choice(transition, 'transition', TRANSITIONS + ('best',))
    if (parameterization in SEQUENCES and len(matrices) > 2
            and transition not in STEADY + ('best',)):
        raise ValueError(f'transition {transition} switches solution sets within each segment,'
                         f' so the angles would jump at every interior waypoint; with'
                         f' {len(matrices)} waypoints use 1A1B, 2A2B or best')
    comparisons = compare_segments(matrices, parameterization, counts, norm, extrinsic,
                                   lock_tolerance)
    common = {'parameterization': parameterization, 'norm': norm, 'extrinsic': extrinsic,
              'counts': counts, 'comparisons': comparisons}
    if parameterization not in SEQUENCES:
        return Piecewise(segments=tuple(c.candidates[0] for c in comparisons), sets=None,
                         jumps=None, **common)
    totals = np.stack([c.distances.sum(axis=-1) for c in comparisons]).reshape(-1, 4, 8)
    allowed = np.ones((len(TRANSITIONS), len(COMBINATIONS)), dtype=bool)
    if transition != 'best':
        allowed &= (np.array(TRANSITIONS) == transition)[:, None]
    if combination != 'best':
        allowed &= np.array(COMBINATIONS) == combination
    picks = _choose(np.where(allowed, totals, np.inf))
    locked = [bool(c.start_lock.singular) for c in comparisons] \
        + [bool(comparisons[-1].goal_lock.singular)]
    sets = [int(START_ROWS[picks[0][0]])] + [int(GOAL_ROWS[row]) for row, _ in picks]
    segments, jumps = _continue(comparisons, picks, locked)
    return Piecewise(segments=segments, jumps=jumps, **common,
                     sets=tuple('locked' if lock else s + 1 for s, lock in zip(sets, locked)))


def _geodesics(comparisons: Tuple[Comparison, ...], counts: np.ndarray) -> np.ndarray:
    """
    Sample each segment's geodesic on the global grid of ``counts``: (N, 3, 3).

    Segments with the same count are sampled in one call: through many waypoints they are
    short, and one call each would cost numpy's overhead many times over their samples.
    """
    first = np.concatenate([[0], np.cumsum(counts)])  # each segment's first sample
    out = np.empty((int(first[-1]) + 1, 3, 3))
    for n in np.unique(counts):
        group = np.flatnonzero(counts == n)
        paths = geodesic_path(np.stack([comparisons[k].start for k in group]),
                              np.stack([comparisons[k].rotation_vector for k in group]),
                              comparisons[group[0]].t)
        # Each segment's last sample is the next one's first: kept only for the last.
        out[first[group][:, None] + np.arange(int(n))] = paths[:, :-1]
        if group[-1] == len(counts) - 1:
            out[-1] = paths[-1, -1]
    return out


def _choose(costs: np.ndarray) -> List[Tuple[int, int]]:
    """
    Return the (transition, combination) indices of each segment of the best path.

    ``costs`` (K - 1, 4, 8) are the segments' totals, inf where a choice is not allowed.
    Backwards, the least cost of the rest of the path from waypoint k in each set; then
    forwards, each segment takes its first choice in table order (from the set the path
    is in) that the rest can still complete within TIE_TOL of the optimum.
    """
    # In Python floats, the same sums as numpy's: a few numbers per waypoint, where numpy's
    # cost per call would be most of the plan's through a thousand waypoints.
    rows = np.min(costs, axis=-1).tolist()  # [k][transition]
    rest = [[0.0, 0.0]]  # from the last waypoint back, per set at k
    for row in reversed(rows):
        after = rest[-1]
        rest.append([min(row[2 * here] + after[0], row[2 * here + 1] + after[1])
                     for here in (0, 1)])
    rest.reverse()
    best = min(rest[0])
    budget = best + TIE_TOL * max(1.0, best)
    picks, spent, here = [], 0.0, None
    for k, table in enumerate(costs.tolist()):
        pick = (0, 0)  # what the first of no match would be
        for row, values in enumerate(table):
            if here is not None and START_ROWS[row] != here:
                continue
            after = rest[k + 1][GOAL_ROWS[row]]
            column = next((c for c, v in enumerate(values) if spent + v + after <= budget),
                          None)
            if column is not None:
                pick = (row, column)
                break
        picks.append(pick)
        spent += table[pick[0]][pick[1]]
        here = GOAL_ROWS[pick[0]]
    return picks


def _continue(comparisons: Tuple[Comparison, ...], picks: List[Tuple[int, int]],
              locked: List[bool]) -> Tuple[Tuple[Candidate, ...], np.ndarray]:
    """Return the chosen candidates, each starting where the one before ended, and jumps."""
    segments, jumps, end = [], np.zeros((len(locked), 3)), None
    for k, (c, (row, column)) in enumerate(zip(comparisons, picks)):
        index = row * len(COMBINATIONS) + column
        start, step = c.starts[index], c.steps[index]
        if end is not None and locked[k]:
            # Another member of the lock's family: the same rotation, the nearest angles.
            start = start + TWO_PI * np.round((end - start) / TWO_PI)
            jumps[k] = start - end
        elif end is not None:
            start = end  # the same set's angles, equal mod 2 pi to the table's start
        end = start + step
        segments.append(Candidate(TRANSITIONS[row], COMBINATIONS[column], start, step,
                                  c.distances[index], c.lengths[index]))
    return tuple(segments), jumps
