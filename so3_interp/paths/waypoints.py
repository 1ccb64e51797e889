"""
Through K >= 2 waypoints: the knot times, the samples per segment, the grid, the geodesic.

Segment k joins waypoint k to waypoint k + 1 and is sampled on its own grid s = i / n_k,
i = 0 ... n_k, so a path through K waypoints has N = 1 + sum(n_k) samples, every knot among
them once.  On the global grid a knot's sample is the first of the segment it starts (the
last waypoint's is the last segment's s = 1).  Without given times the knots are spaced in
proportion to the geodesic angle of each segment (:func:`knot_times`, with its rule for
repeated waypoints); the N - 1 intervals are shared out in proportion to the segments'
durations (:func:`segment_samples`).  The functions here put no upper limit on N: the
comparison layer and the planner do.
"""

from typing import NamedTuple, Optional, Tuple

import numpy as np

from .geodesic import relative_rotation_vector, sample_times
from ..rotations.axis_angle import rodrigues
from ..rotations.matrices import check_rotation, relative_angle
from ..rotations.quaternions import quaternion_from_rotation
from ..rotations.validation import as_float_array, describe, exact

#: Without given times, a segment lasts as if its geodesic angle were at least this share
#: of the mean segment angle: a repeated waypoint (angle 0) becomes a short dwell instead
#: of a segment passed in no time, which no strictly increasing knot times allow.
MIN_SHARE = 0.05
#: How far (relative) a duration given with the times may differ from their span.
SPAN_TOL = 1e-9
#: The shortest time between two knots (s), a nanosecond as in a ROS stamp: below it the
#: rates of a segment, which grow as 1 / step (and the spline's alpha as 1 / step^2), stop
#: being finite long before the step reaches float's smallest numbers.
MIN_STEP = 1e-9


class Grid(NamedTuple):
    """The N global samples of a path through K waypoints."""

    tau: np.ndarray  # (N,) times, every knot time among them exactly
    segment: np.ndarray  # (N,) the segment k (0 ... K - 2) each sample lies on
    s: np.ndarray  # (N,) the local parameter in [0, 1] on that segment
    knots: np.ndarray  # (K,) the index of each waypoint's sample


def check_waypoints(matrices, name: str = 'matrices') -> np.ndarray:
    """Return K >= 2 waypoints as a float64 (K, 3, 3) array of rotations, else ValueError."""
    matrices = check_rotation(matrices, name)
    if matrices.ndim != 3 or len(matrices) < 2:
        raise ValueError(f'{name} must have shape (K, 3, 3) with K >= 2 waypoints, got shape'
                         f' {matrices.shape}')
    return matrices


def check_times(times, waypoints: int, name: str = 'times') -> np.ndarray:
    """Return ``waypoints`` strictly increasing finite times (K,), shifted so the first is 0."""
    raw = exact(times, name, (waypoints,))
    # Rounding is monotone, so the shifted times are increasing where the raw ones are, and
    # checking them also catches two raw times that the shift makes equal.
    shifted = raw - raw[0]
    if np.any(np.diff(shifted) <= 0):
        raise ValueError(f'{name} must be strictly increasing, got {describe(raw)}')
    check_steps(shifted, name)
    return shifted


def check_steps(times: np.ndarray, name: str = 'times') -> None:
    """Refuse increasing ``times`` (K,) with two knots closer than MIN_STEP."""
    steps = np.diff(times)
    if np.any(steps < MIN_STEP):
        i = int(np.argmin(steps))
        raise ValueError(f'{name} must be at least {MIN_STEP:g} s apart, got {name}[{i}] ='
                         f' {float(times[i])!r} then {name}[{i + 1}] ='
                         f' {float(times[i + 1])!r}')


def check_counts(counts, segments: Optional[int] = None, name: str = 'counts') -> np.ndarray:
    """Return the intervals per segment as int64 (K - 1,), each an integer >= 1."""
    array = np.asarray(counts)
    size = array.size if segments is None else segments
    if (array.dtype.kind not in 'iu' or array.shape != (size,) or size < 1
            or np.any(array < 1)):
        wanted = 'one or more' if segments is None else str(segments)
        raise ValueError(f'{name} must be {wanted} integers >= 1 (intervals per segment),'
                         f' got {describe(counts)}')
    return array.astype(np.int64)


def knot_times(matrices, duration: Optional[float], times=None) -> np.ndarray:
    """
    Return the time (K,) of each waypoint (K, 3, 3), the first 0 and the last the duration.

    With ``times`` (K,), strictly increasing and finite, those times shifted so that the
    first is 0; ``duration`` may then be None, else it must equal their span.  Without,
    the knots are spaced over ``duration`` (seconds, > 0) in proportion to the angle of
    each segment, so the piecewise geodesic turns at one angular speed, with one exception:
    a segment shorter than MIN_SHARE of the mean segment angle is timed as if it were that
    long, so a repeated waypoint (also the same rotation given by antipodal quaternions) is
    a short dwell.  All waypoints identical: equally spaced knots.
    """
    matrices = check_waypoints(matrices)
    if times is not None:
        shifted = check_times(times, len(matrices))
        if duration is not None:
            span = float(exact(duration, 'duration', ()))
            if abs(span - shifted[-1]) > SPAN_TOL * shifted[-1]:
                raise ValueError(f'duration {span!r} differs from the span of times'
                                 f' {shifted[-1]!r}; give one of them, or both equal')
        return shifted
    if duration is None:
        raise ValueError('duration must be given when times are not')
    span = float(exact(duration, 'duration', ()))
    if not span > 0:
        raise ValueError(f'duration must be seconds > 0, got {span!r}')
    angles = relative_angle(matrices[:-1], matrices[1:])
    floor = MIN_SHARE * np.mean(angles)
    weights = np.maximum(angles, floor) if floor > 0 else np.ones_like(angles)
    knots = np.concatenate([[0.0], span * np.cumsum(weights) / np.sum(weights)])
    knots[-1] = span  # the sum of the shares may miss it by a rounding step
    if np.any(np.diff(knots) < MIN_STEP):
        raise ValueError(f'duration {span!r} is too short for {len(matrices)} waypoints: a'
                         f' segment would last less than {MIN_STEP:g} s')
    return knots


def segment_samples(times, samples: int) -> np.ndarray:
    """
    Share the N - 1 intervals of N ``samples`` out over the segments of knot ``times`` (K,).

    Each segment's share of N - 1 is proportional to its duration, rounded by largest
    remainder (ties to the earlier segment); a segment whose share falls below one interval
    gets exactly one, and the others share the rest in proportion again.  Returns the
    intervals n_k (K - 1,), each >= 1, summing to N - 1; N < K is a ValueError.
    """
    times = as_float_array(times, 'times')
    if times.ndim != 1 or times.size < 2:
        raise ValueError(f'times must have shape (K,) with K >= 2, got shape {times.shape}')
    times = check_times(times, times.size)
    if (isinstance(samples, (bool, np.bool_)) or not isinstance(samples, (int, np.integer))
            or samples < times.size):
        raise ValueError(f'samples must be an integer >= {times.size}, the number of'
                         f' waypoints (one interval per segment at least), got {samples!r}')
    durations = np.diff(times)
    counts = np.zeros(durations.size, dtype=np.int64)
    free = np.ones(durations.size, dtype=bool)
    while True:
        seats = int(samples) - 1 - int(np.sum(counts[~free]))
        quotas = seats * durations[free] / np.sum(durations[free])
        short = quotas < 1
        if not short.any():
            break
        # Raising a short segment to one interval leaves less for the rest: share again.
        counts[np.flatnonzero(free)[short]] = 1
        free[np.flatnonzero(free)[short]] = False
    shares = np.floor(quotas).astype(np.int64)
    # A stable sort keeps the earlier segment first among equal remainders.
    extra = np.argsort(-(quotas - shares), kind='stable')[:seats - int(np.sum(shares))]
    shares[extra] += 1
    counts[free] = shares
    return counts


def segment_parameters(counts) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return the segment (N,) and local parameter s (N,) of each global sample.

    ``counts`` (K - 1,) are the intervals n_k; segment k's s are those of
    :func:`so3_interp.paths.geodesic.sample_times` (n_k + 1), the grid on which it is
    compared, without its s = 1, which is the next segment's s = 0 (except on the last).
    """
    counts = check_counts(counts)
    segment = np.append(np.repeat(np.arange(counts.size), counts), counts.size - 1)
    first = np.concatenate([[0], np.cumsum(counts)])
    index = np.arange(first[-1] + 1) - first[segment]
    # One sample_times per distinct count, gathered: the bits of each segment's own grid.
    distinct, which = np.unique(counts, return_inverse=True)
    grids = [sample_times(n + 1) for n in distinct]
    offsets = np.concatenate([[0], np.cumsum([grid.size for grid in grids])])[:-1]
    s = np.concatenate(grids)[offsets[which][segment] + index]
    return segment, s


def sample_grid(times, counts) -> Grid:
    """
    Return the global grid of knot ``times`` (K,) and intervals ``counts`` (K - 1,).

    The times are shifted so that the first is 0, as :func:`knot_times` returns them.
    Segment k's samples are uniform in time between its knots, and every knot time is
    among the tau exactly.
    """
    times = as_float_array(times, 'times')
    if times.ndim != 1 or times.size < 2:
        raise ValueError(f'times must have shape (K,) with K >= 2, got shape {times.shape}')
    times = check_times(times, times.size)
    counts = check_counts(counts, times.size - 1)
    segment, s = segment_parameters(counts)
    start = times[segment]
    tau = start + s * (times[segment + 1] - start)
    tau[-1] = times[-1]  # s = 1 may land a rounding step off the last knot
    knots = np.concatenate([[0], np.cumsum(counts)])
    return Grid(tau, segment, s, knots)


def piecewise_geodesic(matrices, counts) -> np.ndarray:
    """
    Sample the geodesic of each segment through waypoints (K, 3, 3): (N, 3, 3).

    Segment k is :func:`so3_interp.paths.geodesic.geodesic` from waypoint k to k + 1 on its
    n_k + 1 samples (``counts``, (K - 1,)).  A knot's sample is its waypoint itself, where
    the segment it starts has s = 0; the last one, at s = 1, is it to rounding.
    """
    matrices = check_waypoints(matrices)
    segment, s = segment_parameters(check_counts(counts, len(matrices) - 1))
    return geodesic_on_grid(matrices, relative_rotation_vector(matrices[:-1], matrices[1:]),
                            segment, s)


def geodesic_on_grid(matrices: np.ndarray, motion: np.ndarray, segment: np.ndarray,
                     s: np.ndarray) -> np.ndarray:
    """
    Do :func:`piecewise_geodesic` for checked waypoints, their motions and a grid; no checks.

    ``motion`` (K - 1, 3) are the segments' ``relative_rotation_vector``, ``segment`` and
    ``s`` (N,) the grid's (:func:`segment_parameters`), which a planner has computed already.
    """
    steps = np.stack(rodrigues(motion[segment] * s[:, None]), axis=-1).reshape(-1, 3, 3)
    return matrices[segment] @ steps


def piecewise_geodesic_quaternions(matrices, counts) -> np.ndarray:
    """
    Sample :func:`piecewise_geodesic` as unit quaternions (N, 4) (x, y, z, w).

    The first is the first waypoint's with w >= 0; each segment goes on from the sign at
    which the one before it ended (slerp), so consecutive quaternions have a dot product
    >= 0 and the stream has no sign jumps.
    """
    matrices = check_waypoints(matrices)
    segment, s = segment_parameters(check_counts(counts, len(matrices) - 1))
    motion = relative_rotation_vector(matrices[:-1], matrices[1:])
    starts = quaternion_from_rotation(matrices[:-1])
    ends = _times(starts, _half_turns(motion, np.ones(len(motion))))
    # A segment's end and the next waypoint's quaternion are one rotation, so their dot is
    # +-1: its sign says whether the next segment must start from the negated quaternion.
    flips = np.sign(np.sum(ends[:-1] * quaternion_from_rotation(matrices[1:-1]), axis=-1))
    starts *= np.concatenate([[1.0], np.cumprod(flips)])[:, None]
    return _times(starts[segment], _half_turns(motion[segment], s))


def _half_turns(motion: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Return exp(s r / 2) (..., 4), the quaternions of the rotation vectors s r (..., 3)."""
    half = 0.5 * s * np.linalg.norm(motion, axis=-1)
    out = np.empty(motion.shape[:-1] + (4,))
    # sin(s theta / 2) r / theta, through sinc so that it stays exact as theta -> 0.
    out[..., :3] = (0.5 * s * np.sinc(half / np.pi))[..., None] * motion
    out[..., 3] = np.cos(half)
    return out


def _times(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Return the Hamilton products p q of quaternions (..., 4) (x, y, z, w)."""
    px, py, pz, pw = np.moveaxis(p, -1, 0)
    qx, qy, qz, qw = np.moveaxis(q, -1, 0)
    return np.stack([pw * qx + px * qw + py * qz - pz * qy,
                     pw * qy - px * qz + py * qw + pz * qx,
                     pw * qz + px * qy - py * qx + pz * qw,
                     pw * qw - px * qx - py * qy - pz * qz], axis=-1)
