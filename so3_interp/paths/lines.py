"""
Straight lines in a parameterization (thesis 3.4.3) and the 32 Euler-angle candidates.

Each of the three angles goes the short (S) or the long (L) way round between the boundary
angles, 8 combinations, for each of the 4 transitions between the solution sets of the
start (A) and the goal (B): 32 candidates.  A difference of exactly pi is equally short both
ways: the short way is then taken as +pi (increasing angle) and the long way as -pi; equal
angles have the short step 0 and the long step +2 pi (one full turn).
"""

import itertools

import numpy as np

from .geodesic import geodesic_entries
from .metrics import entries_distance, entries_path_length
from ..rotations.axis_angle import exp, log_rotation
from ..rotations.euler import euler_to_entries, euler_to_matrix, normalize_angles, TWO_PI
from ..rotations.quaternions import matrix_from_quaternion, quaternion_from_rotation

COMBINATIONS = tuple(''.join(c) for c in itertools.product('SL', repeat=3))
TRANSITIONS = ('1A1B', '1A2B', '2A1B', '2A2B')
#: Which solution set (0 or 1) each transition starts from and ends at.
TRANSITION_SETS = ((0, 0), (0, 1), (1, 0), (1, 1))
#: True where a combination takes the long way, shape (8, 3), columns alpha, beta, phi.
LONG_WAY = np.array([[way == 'L' for way in name] for name in COMBINATIONS])
START_ROWS = np.array([s for s, _ in TRANSITION_SETS])
GOAL_ROWS = np.array([g for _, g in TRANSITION_SETS])
#: Samples per block when measuring lines: N / 32, so that a block's matrices and
#: temporaries stay below the N distances per line the caller keeps, but at least 256, so
#: numpy's cost per call is spread over enough samples, and at most 1024, which keeps a
#: block of the 32 candidates' entries (2.4 MB) near the caches.
BLOCK_SAMPLES = (32, 256, 1024)


def short_and_long(start: np.ndarray, goal: np.ndarray):
    """Return per angle the short increment, in (-pi, pi], and the long one (2 pi - |short|)."""
    short = np.pi - np.mod(np.pi - (goal - start), TWO_PI)
    return short, np.where(short > 0, short - TWO_PI, short + TWO_PI)


def candidate_lines(start_sets: np.ndarray, goal_sets: np.ndarray) -> tuple:
    """
    Return starts and steps (..., 4, 8, 3) of the 32 candidates, then their 8 lines per angle.

    From solution sets (..., 2, 3) of one shape: each transition's start and goal angles,
    each angle's short and long step between them (:func:`short_and_long`, the combination
    choosing per angle, LONG_WAY), found once per transition.  A candidate's angle depends
    only on its transition and its own way, so the lines are starts (3, ..., 4, 1) and steps
    (3, ..., 4, 2), angle first, with the shapes in which angle m's lines broadcast to
    (..., 4, 2, 2, 2), the ways of alpha, beta, phi last (the COMBINATIONS order), for
    :func:`measure_euler_lines`.
    """
    first = start_sets[..., START_ROWS, :]
    short, long = short_and_long(first, goal_sets[..., GOAL_ROWS, :])
    lead = first.shape[:-2]
    starts = np.empty(lead + (4, 8, 3))
    starts[...] = first[..., None, :]
    angle_first = (first.ndim - 1,) + tuple(range(first.ndim - 1))
    line_step = np.empty((3,) + lead + (4, 2))
    line_step[..., 0] = short.transpose(angle_first)
    line_step[..., 1] = long.transpose(angle_first)
    shapes = [lead + way for way in ((4, 2, 1, 1), (4, 1, 2, 1), (4, 1, 1, 2))]
    return (starts, np.where(LONG_WAY, long[..., None, :], short[..., None, :]),
            first.transpose(angle_first)[..., None], line_step, shapes)


def euler_line(start: np.ndarray, step: np.ndarray, t: np.ndarray, sequence: str,
               extrinsic: bool = False):
    """Angles (..., N, 3), normalized, and matrices (..., N, 3, 3) of start + t * step."""
    angles = normalize_angles(start[..., None, :] + t[:, None] * step[..., None, :])
    return angles, euler_to_matrix(angles, sequence, extrinsic)


def measure_euler_lines(start: np.ndarray, step: np.ndarray, t: np.ndarray, sequence: str,
                        extrinsic: bool, geodesic, norm: str, lengths: bool = False,
                        shapes=None, reference=None):
    """
    Return distances (..., N) of Euler lines from the geodesic and, if asked, their lengths.

    ``start`` and ``step`` (3, ...) hold the lines' angles first; angle m's lines take
    ``shapes[m]`` if given, and the lines' shape P + Q is what these broadcast to.
    ``geodesic`` is the start matrices (P, 3, 3) and rotation vectors (P, 3) of the
    geodesics.  The distances equal those of :func:`euler_line` and
    :func:`so3_interp.paths.metrics.distance`, the lengths
    :func:`so3_interp.paths.metrics.path_length` to rounding; samples go in blocks, so memory
    grows with the outputs only.  ``reference``, if given, is the geodesics' samples
    entry-first (9, P, N), as :func:`so3_interp.paths.geodesic.geodesic_entries` gives them.
    """
    shapes = shapes or [np.broadcast_shapes(start.shape, step.shape)[1:]] * 3
    origin, rotation_vector = geodesic
    spare = (1,) * (max(map(len, shapes)) - rotation_vector.ndim + 1)
    samples = t.size
    d = length = None
    per, least, most = BLOCK_SAMPLES
    size = min(max(samples // per, least), most)
    for first in range(0, samples, size):
        stop = min(first + size, samples)
        # Lengths need the angle from the previous block's last sample: overlap by one.
        low = first - 1 if lengths and first else first
        lines = normalize_angles(start[..., None] + t[low:stop] * step[..., None])
        angles = [line.reshape(s + (stop - low,)) for line, s in zip(lines, shapes)]
        entries = euler_to_entries(angles, sequence, extrinsic)
        if reference is None:
            block = geodesic_entries(origin, rotation_vector, t[first:stop])
        else:
            block = reference[..., first:stop]
        block = block.reshape(block.shape[:-1] + spare + block.shape[-1:])
        distances = entries_distance(entries[..., first - low:], block, norm)
        part = entries_path_length(entries) if lengths else None
        if stop == samples and not first:  # one block, the usual case: nothing to gather
            return distances, part
        if d is None:
            d = np.empty(distances.shape[:-1] + (samples,))
            length = np.zeros(distances.shape[:-1]) if lengths else None
        d[..., first:stop] = distances
        if lengths:
            length += part
    return d, length


def rotation_vector_line(start: np.ndarray, goal: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Matrices (..., N, 3, 3) along the straight line log R_a -> log R_b."""
    ra, rb = log_rotation(start), log_rotation(goal)
    return exp(ra[..., None, :] + t[:, None] * (rb - ra)[..., None, :])


def quaternion_line(start: np.ndarray, goal: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Matrices (..., N, 3, 3) of normalized linear interpolation in the shortest hemisphere."""
    qa, qb = quaternion_from_rotation(start), quaternion_from_rotation(goal)
    qb = np.where(np.sum(qa * qb, axis=-1, keepdims=True) < 0, -qb, qb)
    q = qa[..., None, :] + t[:, None] * (qb - qa)[..., None, :]
    return matrix_from_quaternion(q)
