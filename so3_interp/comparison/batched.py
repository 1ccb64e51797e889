"""
The comparisons of the K - 1 segments through K waypoints, computed together.

Each segment's :class:`so3_interp.comparison.candidates.Comparison` is the one
:func:`so3_interp.comparison.candidates.compare_rotations` makes of its two waypoints on its
own grid ``sample_times(n_k + 1)``, to rounding.  Segments with the same count n_k share
the grid and are measured in one vectorized call (an Euler sequence's 32 candidates each),
in groups of at most GROUP_SAMPLES samples: a path through many waypoints has short
segments, on which numpy's cost per call, not the arithmetic, would dominate one comparison
at a time.  For an Euler sequence a waypoint is snapped onto a near lock
(:func:`so3_interp.comparison.near_lock.snap_to_lock`) once for both its segments, and only
where its middle angle is near a lock at all.
"""

from typing import Tuple

import numpy as np

from .candidates import _candidates, Comparison, straight_line
from .near_lock import LOCK_TOLERANCE, snap_to_lock
from ..paths.geodesic import (geodesic_path, is_antipodal, relative_rotation_vector,
                              sample_times)
from ..paths.metrics import distance, path_length
from ..rotations.euler import GimbalLock, SINGULAR_TOL, solve_euler
from ..rotations.sequences import parse_sequence, SEQUENCES

#: The most samples (segments times n_k + 1) measured in one call: the 32 candidates' entries
#: of a group then stay within a few MB, as those of one comparison's block do.
GROUP_SAMPLES = 2048
#: How much nearer a lock than the tolerance (rad) a waypoint's middle angle, solved with
#: the others, must be to be snapped on its own: any rounding of the batched solve is far
#: below it, so no waypoint that snap_to_lock would move is missed.
SNAP_MARGIN = 1e-12


def snap_waypoints(matrices: np.ndarray, sequence: str, extrinsic: bool,
                   tolerance: float) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return :func:`so3_interp.comparison.near_lock.snap_to_lock` of each rotation (K, 3, 3).

    That is the boundaries (K, 3, 3) to use and their distances (K,) (rad) from the given
    ones; only the waypoints near a lock, found in one solve of all, are snapped one by one.
    """
    snapped, offsets = matrices.copy(), np.zeros(len(matrices))
    if tolerance <= SINGULAR_TOL:  # snap_to_lock moves nothing
        return snapped, offsets
    sets, lock = solve_euler(matrices, sequence, extrinsic)
    middle = sets[:, 0, 1]
    if parse_sequence(sequence).proper:
        gap = np.minimum(middle, np.pi - middle)
    else:
        gap = 0.5 * np.pi - np.abs(np.where(middle <= np.pi, middle, middle - 2.0 * np.pi))
    for k in np.flatnonzero(lock.singular | (gap <= tolerance + SNAP_MARGIN)):
        snapped[k], offsets[k] = snap_to_lock(matrices[k], sequence, extrinsic, tolerance)
    return snapped, offsets


def compare_segments(matrices: np.ndarray, parameterization: str, counts: np.ndarray,
                     norm: str, extrinsic: bool = False,
                     lock_tolerance: float = LOCK_TOLERANCE) -> Tuple[Comparison, ...]:
    """
    Compare each segment of checked waypoints (K, 3, 3), with valid options, at once.

    Segment k, from waypoint k to k + 1, is compared at ``sample_times(counts[k] + 1)``
    (``counts`` (K - 1,), each >= 1), as :func:`compare_rotations` compares it.
    """
    offsets = np.zeros(len(matrices))
    if parameterization in SEQUENCES:
        matrices, offsets = snap_waypoints(matrices, parameterization, extrinsic,
                                           lock_tolerance)
    motions = relative_rotation_vector(matrices[:-1], matrices[1:])
    comparisons = [None] * len(counts)
    for n in np.unique(counts):
        t = sample_times(int(n) + 1)
        segments = np.flatnonzero(counts == n)
        size = max(1, GROUP_SAMPLES // t.size)
        for first in range(0, segments.size, size):
            group = segments[first:first + size]
            made = _compare_group(matrices[group], matrices[group + 1], motions[group],
                                  offsets[group], offsets[group + 1], parameterization, t,
                                  norm, extrinsic)
            for k, comparison in zip(group, made):
                comparisons[k] = comparison
    return tuple(comparisons)


def _compare_group(start: np.ndarray, goal: np.ndarray, motion: np.ndarray,
                   start_offsets: np.ndarray, goal_offsets: np.ndarray, parameterization: str,
                   t: np.ndarray, norm: str, extrinsic: bool):
    """Return the comparisons of the pairs (G, 3, 3), rotation vectors (G, 3), at ``t``."""
    antipodal = is_antipodal(motion)
    # The angle one pair at a time, as compare_rotations takes it: the norm of one vector.
    common = [{'parameterization': parameterization, 'norm': norm, 'extrinsic': extrinsic,
               'start': start[j], 'goal': goal[j], 't': t, 'rotation_vector': motion[j],
               'geodesic_angle': float(np.linalg.norm(motion[j])),
               'antipodal': bool(antipodal[j]), 'start_offset': float(start_offsets[j]),
               'goal_offset': float(goal_offsets[j])}
              for j in range(len(start))]
    if parameterization == 'geodesic':
        # d = ||R - R_geo|| of an array against itself is 0 in every norm, exactly, and the
        # sampled geodesic is as long as its angle: its matrices are left until asked.
        return [Comparison(start_sets=None, goal_sets=None, start_lock=None, goal_lock=None,
                           starts=None, steps=None, distances=np.zeros((1, t.size)),
                           lengths=(pair['geodesic_angle'],), **pair) for pair in common]
    if parameterization not in SEQUENCES:
        reference = geodesic_path(start, motion, t)
        lines = straight_line(parameterization, start, goal, t)
        distances, lengths = distance(lines, reference, norm), path_length(lines).tolist()
        return [Comparison(start_sets=None, goal_sets=None, start_lock=None, goal_lock=None,
                           starts=None, steps=None, distances=distances[j, None],
                           lengths=(lengths[j],), sampled_reference=reference[j],
                           sampled_line=lines[j], **common[j])
                for j in range(len(start))]
    sets, locks, a, step, d, lengths = _candidates(start, goal, parameterization, t, norm,
                                                   extrinsic, motion, lengths=True)
    a, step = a.reshape(-1, 32, 3), step.reshape(-1, 32, 3)
    d, lengths = d.reshape(-1, 32, t.size), lengths.reshape(-1, 32).tolist()
    # Each pair's lock as compare_rotations has it: its flag a scalar, the rest 0-d arrays.
    pair_locks = [[GimbalLock(lock.singular[j], *(part[j, ...] for part in lock[1:]))
                   for lock in locks] for j in range(len(start))]
    return [Comparison(start_sets=sets[0][j], goal_sets=sets[1][j], start_lock=pair_locks[j][0],
                       goal_lock=pair_locks[j][1], starts=a[j], steps=step[j], distances=d[j],
                       lengths=tuple(lengths[j]), **common[j])
            for j in range(len(start))]
