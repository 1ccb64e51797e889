"""
A piecewise path through K waypoints in time: each segment timed, the jumps of omega between.

Segment k lasts its share of the knot times, t_(k+1) - t_k, or longer where a limit needs it:
each segment is timed as two orientations are (:func:`so3_interp.trajectory.timing.time_path`,
its own shortest duration under ``max_angular_velocity`` and ``max_angular_acceleration``,
never below its share).  The rest-to-rest profiles (``cubic``, ``quintic``, ``trapezoidal``)
stop at every waypoint, so omega is continuous there (0); ``linear`` keeps the knot times and
its omega jumps at the interior waypoints, by :attr:`Through.jumps`.  An interior knot's sample
is the first of the segment it starts, as on the grid of
:func:`so3_interp.paths.waypoints.sample_grid`.

The spline (:class:`so3_interp.trajectory.spline.RotationSpline`) is timed as a whole
instead (:func:`time_spline`): it keeps its knot times, all stretched by the one factor that
keeps its peak |omega| and |alpha| within the limits, never below the requested duration.
Its omega and alpha are continuous at every waypoint, so its jumps are 0.

With timing ``optimal`` the spline may leave its first waypoint moving, at omega(0) =
``start_angular_velocity`` exactly (fixed frame, rad/s), and still arrive at rest at the last.
Its first knot's rate becomes f omega_0 in the spline's own time (``start_rate``), so that it
leaves along omega_0, and the law starts from x_0 = (|omega_0| / |omega_s(0)|)^2
(:func:`so3_interp.trajectory.optimal.reachability`).  f shapes the first piece: too small
and the spline turns, or turns back, within a short arc, where the start's speed cannot
brake or turn within max_angular_acceleration; large and it first runs far along omega_0.
It starts scale-free (the caller's knot times do not matter): the stretch that puts the
spline's own peaks at the limits, or the time to brake from the start if longer; and grows
by SCALE_STEP to the first f whose law can take the start, while the lead f |omega_0| h_0
(what the start rate alone would carry through the first segment's time) is at most
MAX_LEAD.  Where none can, the request is refused, naming start_angular_velocity: the spline
cannot stop within its length from that speed.  The law is not slowed down by its check, as
that would change the start: any excess is found again under limits lowered by it
(CHECK_ROUNDS times at most, then refused).  The spline's alpha at the start is that of its
shape, not a start_angular_acceleration's, so a jerk limit with a moving start is refused
(the geodesic takes both).  A start of zero is the plan from rest, exactly.
"""

from dataclasses import dataclass, replace
from functools import partial
import math
from typing import Callable, List, Optional, Tuple

import numpy as np

from .online import CHECK_MARGIN, CHECK_ROUNDS, START_SLACK
from .optimal import Limits, optimal_law, reachability, SPLINE_GRID, Unreachable
from .rates import candidate_path, candidate_rates
from .spline import RotationSpline
from .timing import (angle_names, COARSE_GRID, LOCAL_GRID, MAX_DURATION, profile,
                     shortest_duration, speed_bounds, time_law, time_path, Timed)
from ..comparison.candidates import Candidate, Comparison
from ..comparison.piecewise import Piecewise
from ..paths.geodesic import sample_times
from ..rotations.validation import as_float_array, describe, exact

#: A moving start's spline leaves its first knot at f omega_0 in its own time (module
#: docstring): f is tried from its base up, by this factor, while the start rate alone would
#: carry at most MAX_LEAD rad through the first segment's time (f |omega_0| h_0).  Over 40
#: requests through 3 to 6 Haar-random or random-walk orientations, starts of 1/4 to 1 times
#: max_angular_velocity pi/2 along, against, across and at random to the first segment and
#: max_angular_acceleration pi: the first feasible f is the fastest of the 13 from the base
#: to 64 times it, or within 0.3 % of it; it needs a lead of 0.28 to 13.7 rad (the largest
#: across the first segment at the full velocity limit).  Newton on the knot rates converges
#: for 200 of 200 random starts up to a lead of 16 pi, 198 of 200 at 32 pi.
SCALE_STEP = math.sqrt(2.0)
MAX_LEAD = 8.0 * math.pi
#: A moving start's law may exceed a limit by this much relative (rounding) and no more:
#: with any more it is found again under lower limits, not slowed down.
ROUNDING = 1e-12


@dataclass(frozen=True)
class Through:
    """The samples of a piecewise path in time, with their rates (fixed frame) and peaks."""

    tau: np.ndarray  # (N,) s, every waypoint's time among them
    knots: np.ndarray  # (K,) the waypoints' times, s
    s: np.ndarray  # (N,) each sample's parameter on its segment, 0 ... 1
    speed: np.ndarray  # (N,) ds / dtau, 1/s, as the segment's position line moves
    acceleration: np.ndarray  # (N,) d^2 s / dtau^2, 1/s^2
    angles: Optional[np.ndarray]  # (N, 3) for an Euler sequence, continuous through waypoints
    matrices: np.ndarray  # (N, 3, 3)
    angular_velocity: np.ndarray  # (N, 3) rad/s
    angular_acceleration: np.ndarray  # (N, 3) rad/s^2
    jumps: np.ndarray  # (K,) |omega after - omega before| at each waypoint (0 at the ends)
    peak_angular_velocity: float  # rad/s, over every segment's samples and search points
    peak_angular_acceleration: float  # rad/s^2, likewise; a jump's step is not in it
    peak_angular_jerk: float = 0.0  # rad/s^3, where a jerk limit is set (else 0)
    # Each segment's largest ds/dtau and abs(d^2 s / dtau^2) (K - 1, 2), over its samples and
    # search points; None for the spline, whose s is no line's.
    segment_peaks: Optional[np.ndarray] = None

    @property
    def duration(self) -> float:
        """T, the time from the first waypoint to the last."""
        return float(self.knots[-1])


def time_piecewise(piecewise: Piecewise, knots, timing: str, max_angular_velocity: float = 0.0,
                   max_angular_acceleration: float = 0.0, max_angular_jerk: float = 0.0,
                   max_angle_rate: float = 0.0, max_angle_acceleration: float = 0.0) -> Through:
    """
    Time each segment of ``piecewise`` from its knot times (K,) under profile ``timing``.

    ``knots`` are the waypoints' times before any limit (see
    :func:`so3_interp.paths.waypoints.knot_times`); the result's knots are those after it.
    The joint limits of an Euler path bound each segment by its own steps of the angles.
    """
    knots = exact(knots, 'knots', (len(piecewise.counts) + 1,))
    if timing != 'optimal' and not any((max_angular_velocity, max_angular_acceleration,
                                        max_angular_jerk, max_angle_rate,
                                        max_angle_acceleration)):
        # Through many waypoints the segments are short, and timing them one by one would
        # cost numpy's overhead per call many times over their arithmetic.
        return _time_together(piecewise, knots, timing)
    parts, ends = [], [0.0]
    for comparison, line, n, share in zip(piecewise.comparisons, piecewise.segments,
                                          piecewise.counts, np.diff(knots)):
        timed = time_path(partial(candidate_rates, comparison, line), timing,
                          sample_times(int(n) + 1), float(share), max_angular_velocity,
                          max_angular_acceleration, max_angular_jerk,
                          *speed_bounds(line.step, max_angle_rate, max_angle_acceleration),
                          angle_names(max_angle_rate, max_angle_acceleration))
        angles, matrices = candidate_path(comparison, line, timed.s)
        parts.append((timed, angles, matrices, ends[-1]))
        ends.append(ends[-1] + timed.duration)

    def joined(values):
        # Each segment's last sample is the next one's first: keep it only for the last.
        return np.concatenate([v[:-1] for v in values] + [values[-1][-1:]])

    omegas = [timed.angular_velocity for timed, *_ in parts]
    jumps = np.zeros(len(knots))
    jumps[1:-1] = [np.linalg.norm(after[0] - before[-1])
                   for before, after in zip(omegas[:-1], omegas[1:])]
    angles = None if parts[0][1] is None else joined([a for _, a, _, _ in parts])
    return Through(
        tau=joined([timed.tau + start for timed, _, _, start in parts]),
        knots=np.array(ends), s=joined([timed.s for timed, *_ in parts]),
        speed=joined([timed.speed for timed, *_ in parts]),
        acceleration=joined([timed.acceleration for timed, *_ in parts]), angles=angles,
        matrices=joined([m for _, _, m, _ in parts]), angular_velocity=joined(omegas),
        angular_acceleration=joined([timed.angular_acceleration for timed, *_ in parts]),
        jumps=jumps,
        peak_angular_velocity=max(timed.peak_angular_velocity for timed, *_ in parts),
        peak_angular_acceleration=max(timed.peak_angular_acceleration for timed, *_ in parts),
        peak_angular_jerk=max(timed.peak_angular_jerk for timed, *_ in parts),
        segment_peaks=np.array([(timed.peak_speed, timed.peak_speed_rate)
                                for timed, *_ in parts]))


def _time_together(piecewise: Piecewise, knots: np.ndarray, timing: str) -> Through:
    """
    Do :func:`time_piecewise` without limits, as :func:`time_path` times each segment.

    Every segment then lasts its share of the knot times exactly, and segments with the same
    count n_k share their samples and profile: each such group's rates and samples are one
    vectorized call.
    """
    counts, durations = piecewise.counts, np.diff(knots)
    # The segments' starts, summed one after another as time_piecewise sums them.
    ends = np.concatenate([[0.0], np.cumsum(durations)])
    first = np.concatenate([[0], np.cumsum(counts)])  # each segment's first sample
    size = int(first[-1]) + 1
    tau, s, speed, acceleration = (np.empty(size) for _ in range(4))
    omegas, alphas = np.empty((size, 3)), np.empty((size, 3))
    matrices = np.empty((size, 3, 3))
    angles = None if piecewise.sets is None else np.empty((size, 3))
    edges = np.empty((len(counts), 2, 3))  # each segment's first and last omega
    peaks = np.empty((len(counts), 4))  # each segment's largest |omega|, |alpha|, s', |s''|
    for n in np.unique(counts):
        group = np.flatnonzero(counts == n)
        t = sample_times(int(n) + 1)
        comparison, line = _stacked(piecewise, group)
        unit, unit_speed, unit_acceleration = profile(timing, t)
        omega, alpha = _chain(candidate_rates(comparison, line, unit), unit_speed,
                              unit_acceleration)
        share = durations[group][:, None]
        omega, alpha = omega / share[..., None], alpha / share[..., None]**2
        peaks[group] = np.stack([np.max(np.linalg.norm(omega, axis=-1), axis=-1),
                                 np.max(np.linalg.norm(alpha, axis=-1), axis=-1),
                                 np.max(np.abs(unit_speed)) / share[:, 0],
                                 np.max(np.abs(unit_acceleration)) / share[:, 0]**2], axis=-1)
        edges[group] = omega[:, [0, -1]]
        group_angles, group_matrices = candidate_path(comparison, line, unit)
        # Each segment's last sample is the next one's first: kept only for the last.
        for out, values in ((tau, t * share + ends[group][:, None]),
                            (s, np.broadcast_to(unit, (group.size, t.size))),
                            (speed, unit_speed / share),
                            (acceleration, unit_acceleration / share**2), (omegas, omega),
                            (alphas, alpha), (matrices, group_matrices), (angles, group_angles)):
            if out is not None:
                out[first[group][:, None] + np.arange(int(n))] = values[:, :-1]
                if group[-1] == len(counts) - 1:
                    out[-1] = values[-1, -1]
    jumps = np.zeros(len(knots))
    jumps[1:-1] = np.linalg.norm(edges[1:, 0] - edges[:-1, 1], axis=-1)
    return Through(tau=tau, knots=ends, s=s, speed=speed, acceleration=acceleration,
                   angles=angles, matrices=matrices, angular_velocity=omegas,
                   angular_acceleration=alphas, jumps=jumps,
                   peak_angular_velocity=float(np.max(peaks[:, 0])),
                   peak_angular_acceleration=float(np.max(peaks[:, 1])), peak_angular_jerk=0.0,
                   segment_peaks=peaks[:, 2:])


def _stacked(piecewise: Piecewise, group: np.ndarray) -> Tuple[Comparison, Candidate]:
    """
    Return one comparison and one line holding the segments ``group``'s, stacked.

    :func:`candidate_rates` and :func:`candidate_path` broadcast over the leading dimensions
    of the boundaries and the angles, so these two stand for the whole group.
    """
    comparison = replace(piecewise.comparisons[group[0]], sampled_reference=None,
                         sampled_line=None, **{name: np.stack(
                             [getattr(piecewise.comparisons[k], name) for k in group])
                             for name in ('start', 'goal', 'rotation_vector')})
    lines = [piecewise.segments[k] for k in group]
    angles = (None if lines[0].start is None else
              np.stack([getattr(one, name) for one in lines]) for name in ('start', 'step'))
    return comparison, Candidate(None, None, *angles, None, 0.0)


def _chain(rates: Tuple[np.ndarray, np.ndarray], speed: np.ndarray,
           acceleration: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Return omega and alpha in time at T = 1 from those in s, with s' and s'' (M,)."""
    omega, alpha = rates
    return (omega * speed[:, None],
            alpha * (speed * speed)[:, None] + omega * acceleration[:, None])


def time_spline(spline: RotationSpline, tau, max_angular_velocity: float = 0.0,
                max_angular_acceleration: float = 0.0, max_angular_jerk: float = 0.0,
                timing: str = 'linear',
                start_angular_velocity: Optional[np.ndarray] = None) -> Through:
    """
    Sample ``spline`` at ``tau`` (N,) within its knot times, stretched to honour the limits.

    The peaks are searched as :func:`so3_interp.trajectory.timing.time_path` searches them:
    on the samples and COARSE_GRID points of every segment, then on LOCAL_GRID points across
    the two cells beside the largest |omega| and the largest |alpha|.  Stretching every time
    by c >= 1 divides omega by c and alpha by c^2, so c follows in closed form.  With
    ``timing='optimal'`` the spline is moved along as fast as the limits allow instead, from
    rest to rest without stopping between, each sample at the same fraction of its segment's
    time as in ``tau``; ``start_angular_velocity`` (3,), rad/s in the fixed frame, not zero,
    starts it moving at that omega instead (module docstring), with the spline rebuilt from
    ``spline``'s knots and waypoints to leave along it.  A moving start refused (too fast to
    stop within the spline, or with a jerk limit) is a ValueError naming it.
    """
    start = None
    if start_angular_velocity is not None:
        start = exact(start_angular_velocity, 'start_angular_velocity', (3,))
        if not np.any(start):  # a start at rest is today's plan, exactly
            start = None
    if start is not None and timing != 'optimal':
        raise ValueError(f'start_angular_velocity {describe(start)} needs timing optimal on'
                         f' the spline: timing {timing} starts at rest')
    if timing == 'optimal':
        return _optimal_spline(spline, np.asarray(tau, dtype=np.float64),
                               Limits(max_angular_velocity, max_angular_acceleration,
                                      max_angular_jerk), start)
    if max_angular_jerk > 0:
        raise ValueError(f'max_angular_jerk {max_angular_jerk!r} needs timing optimal on the'
                         ' spline: its linear timing starts and stops at full speed')
    tau = np.asarray(tau, dtype=np.float64)
    # The spline's pieces and times into them come along with its samples, found once.
    piece, local, matrices, (omega, alpha) = spline.evaluate(
        spline.check_times(as_float_array(tau, 't')))
    piece, local = piece.reshape(tau.shape), local.reshape(tau.shape)
    matrices, omega, alpha = (matrices.reshape(tau.shape + (3, 3)),
                              omega.reshape(tau.shape + (3,)), alpha.reshape(tau.shape + (3,)))
    peaks = [np.linalg.norm(omega, axis=-1).max(), np.linalg.norm(alpha, axis=-1).max()]
    if max_angular_velocity > 0 or max_angular_acceleration > 0:
        peaks = _search(spline, peaks)
    # The stretch is a duration in units of the knots' own span: at least 1, never shorter.
    factor = shortest_duration(float(peaks[0]), float(peaks[1]), 1.0, max_angular_velocity,
                               max_angular_acceleration,
                               float(spline.times[-1] - spline.times[0]))
    # The segment's position line moves uniformly in time between its knots.
    steps = spline.steps[piece]
    return Through(tau=(tau - spline.times[0]) * factor,
                   knots=(spline.times - spline.times[0]) * factor,
                   s=local / steps, speed=1.0 / (factor * steps),
                   acceleration=np.zeros(tau.size), angles=None, matrices=matrices,
                   angular_velocity=omega / factor, angular_acceleration=alpha / factor**2,
                   jumps=np.zeros(spline.times.size),
                   peak_angular_velocity=float(peaks[0]) / factor,
                   peak_angular_acceleration=float(peaks[1]) / factor**2)


def _optimal_spline(spline: RotationSpline, tau: np.ndarray, limits: Limits,
                    start: Optional[np.ndarray] = None) -> Through:
    """Move along the whole spline as fast as ``limits`` allow (:func:`time_spline`)."""
    if not limits.acceleration > 0:
        raise ValueError('timing optimal needs max_angular_acceleration > 0: without an'
                         ' acceleration limit the fastest motion is no motion in time')
    times = spline.times
    span = float(times[-1] - times[0])
    piece = np.clip(np.searchsorted(times, tau, side='right') - 1, 0, times.size - 2)
    fraction = (tau - times[piece]) / np.diff(times)[piece]
    fraction[tau >= times[-1]] = 1.0
    knots_s = (times - times[0]) / span
    knots_s[-1] = 1.0
    # SPLINE_GRID intervals per segment, the knots among the nodes: alpha has a kink there.
    nodes = np.concatenate([np.linspace(a, b, SPLINE_GRID + 1)[:-1]
                            for a, b in zip(knots_s[:-1], knots_s[1:])] + [[1.0]])
    arrivals = []

    def place(law):
        # Each sample at its fraction of its segment's time: the knots among the samples.
        if law.node_rates is not None:  # the knots are nodes: their times are the law's
            at = law.t[::SPLINE_GRID].copy()
        else:
            at = law.time_at(knots_s)
        at[0], at[-1] = 0.0, law.duration
        arrivals.append(at)
        return at[piece] + fraction * (at[piece + 1] - at[piece])

    if start is None:
        rates = partial(_spline_rates, spline)
        law = optimal_law(rates, limits, nodes)
        # A spline that does not move rests for its knots' span; any other is not slowed.
        timed = time_law(rates, law, np.zeros(0), span if law.duration == 0.0 else 0.0,
                         limits, place=place)
    else:
        spline, timed = _moving_start(spline, start, limits, nodes, place)
    factor = timed.duration / float(arrivals[-1][-1])
    # The knots' samples lie exactly on their waypoints, whatever the bisection left.
    s = np.where(fraction == 0.0, knots_s[piece], np.where(fraction == 1.0, knots_s[piece + 1],
                                                           timed.s))
    local = times[0] + s * span
    steps = np.diff(times)[piece]
    return Through(tau=timed.tau, knots=arrivals[-1] * factor,
                   s=(local - times[piece]) / steps, speed=timed.speed * span / steps,
                   acceleration=timed.acceleration * span / steps, angles=None,
                   matrices=spline.evaluate(local, rates=False)[2],
                   angular_velocity=timed.angular_velocity,
                   angular_acceleration=timed.angular_acceleration,
                   jumps=np.zeros(times.size), peak_angular_velocity=timed.peak_angular_velocity,
                   peak_angular_acceleration=timed.peak_angular_acceleration,
                   peak_angular_jerk=timed.peak_angular_jerk)


def _spline_rates(spline: RotationSpline, s: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Return omega_s and alpha_s at s in [0, 1], which runs the spline's own time."""
    times = spline.times
    span = float(times[-1] - times[0])
    # Within the knots to rounding (t_0 + span may land an ulp beyond t_K-1): no checks.
    t = times[0] + np.clip(s, 0.0, 1.0) * span
    omega, alpha = spline.evaluate(t.reshape(-1), matrices=False)[3]
    return omega.reshape(t.shape + (3,)) * span, alpha.reshape(t.shape + (3,)) * span**2


def _moving_start(spline: RotationSpline, start: np.ndarray, limits: Limits,
                  nodes: np.ndarray, place: Callable) -> Tuple[RotationSpline, Timed]:
    """
    Return the spline that leaves its first knot along ``start``, and its law timed from it.

    The first spline, from the base f up (module docstring), whose law can take the start
    within the limits; a ValueError naming start_angular_velocity if none can.
    """
    speed = float(np.linalg.norm(start))
    words = describe(start)
    if limits.jerk > 0:
        raise ValueError(f'max_angular_jerk with a moving start is planned on the geodesic only:'
                         f' the spline leaving along start_angular_velocity {words} has an alpha'
                         ' of its own shape at its first waypoint, which no jerk-limited law'
                         " reaches from the start's in no time")
    if limits.velocity > 0 and speed > limits.velocity * (1.0 + START_SLACK):
        raise ValueError(f'start_angular_velocity {words} has norm {speed:.6g}, more than'
                         f' max_angular_velocity {limits.velocity!r}')
    times = spline.times
    velocity, acceleration = _search(spline, [0.0, 0.0])
    # f = 1 would be the caller's knot times, which only shape the spline through the start
    # rate: the base is scale-free instead, the stretch that puts the spline's own peaks at
    # the limits (as linear timing stretches it, shrinking too), and never shorter than the
    # time to brake from the start over the whole spline.
    base = max(velocity / limits.velocity if limits.velocity > 0 else 0.0,
               math.sqrt(acceleration / limits.acceleration),
               speed / (limits.acceleration * float(times[-1] - times[0])))
    lead = speed * float(times[1] - times[0])
    scale, refusal = base, None
    while refusal is None or scale * lead <= MAX_LEAD:
        try:
            moving = spline.with_start_rate(scale * start)
        except ValueError:
            if refusal is None:
                raise
            break  # far beyond the leads any request needed: the search is over
        try:
            return moving, _moving_law(partial(_spline_rates, moving), nodes, limits, start,
                                       place)
        except Unreachable as error:
            refusal = error
        scale *= SCALE_STEP
    raise ValueError(f'{refusal}, however far the spline first leaves along it (a lead of up'
                     f' to {MAX_LEAD:.3g} rad)') from refusal


def _moving_law(rates: Callable, nodes: np.ndarray, limits: Limits, start: np.ndarray,
                place: Callable) -> Timed:
    """
    Return the law from omega(0) = ``start`` along the spline of ``rates``, checked.

    Found by reachability from x_0 = (|start| / |omega_s(0)|)^2, and found again with the
    limits lowered by any excess the check finds (CHECK_ROUNDS times at most), never slowed
    down, as that would change the start.  :class:`Unreachable` where the start cannot be
    taken, or the limits still do not hold.
    """
    omega, alpha = rates(nodes)
    speed = float(np.linalg.norm(start))
    x0 = float(start @ start) / float(omega[0] @ omega[0])
    # The start's own speed passes the check: the caller allows it START_SLACK above the limit.
    check = Limits(max(limits.velocity, speed) * (1.0 + ROUNDING) if limits.velocity > 0
                   else 0.0, limits.acceleration * (1.0 + ROUNDING))
    scale = np.ones(2)
    for _ in range(CHECK_ROUNDS):
        law = reachability(nodes, omega, alpha,
                           Limits(*(scale * (limits.velocity, limits.acceleration))),
                           start=x0, path='the spline')
        if not math.isfinite(law.duration):  # x = 0 at two nodes in a row, omega_s = 0 there
            raise Unreachable(f'start_angular_velocity of norm {speed:.6g} rad/s: the spline'
                              ' stands still on its way (it turns back on itself)')
        if law.duration > MAX_DURATION:  # time_law would name the check's limits instead
            named = ' and '.join(f'{name} {value!r}' for name, value in (
                ('max_angular_velocity', limits.velocity),
                ('max_angular_acceleration', limits.acceleration)) if value > 0)
            raise ValueError(f'{named} need a duration of {law.duration:.6g} s for this path'
                             f' from start_angular_velocity, more than {MAX_DURATION:g} s:'
                             ' raise them')
        timed = time_law(rates, law, np.zeros(0), 0.0, check, place=place)
        factor = timed.duration / law.duration
        if factor == 1.0:  # within the limits: time_law has not slowed it
            return timed
        # The excess of each limit, from the peaks time_law found before slowing down.
        excess = np.array([timed.peak_angular_velocity * factor / check.velocity
                           if check.velocity > 0 else 0.0,
                           timed.peak_angular_acceleration * factor**2 / check.acceleration])
        scale = scale / np.maximum(excess, 1.0) ** (1.0 + CHECK_MARGIN)
    raise Unreachable(f'start_angular_velocity of norm {speed:.6g} rad/s: the timed spline'
                      f' still exceeds the limits by {factor - 1.0:.3g} (relative) after'
                      f' {CHECK_ROUNDS} rounds of lower limits')


def _search(spline: RotationSpline, peaks: List[float]) -> List[float]:
    """
    Return ``peaks`` (|omega|, |alpha|) raised to the spline's peaks on its search points.

    COARSE_GRID points per segment, then LOCAL_GRID points across the two cells beside the
    largest |omega| and the largest |alpha| (:func:`time_spline`).
    """
    knots = spline.times
    cell = spline.steps[:, None] / (COARSE_GRID - 1)
    coarse = (knots[:-1, None] + cell * np.arange(COARSE_GRID)).ravel()
    # The rates alone, of points within the knots: no checks, no matrices.
    coarse_rates = spline.evaluate(np.minimum(coarse, knots[-1]), matrices=False)[3]
    for k, rates in enumerate(coarse_rates):
        norms = np.linalg.norm(rates, axis=-1)
        at = int(np.argmax(norms))
        width = cell[min(at // COARSE_GRID, len(cell) - 1), 0]
        local = np.clip(coarse[at] + np.linspace(-width, width, LOCAL_GRID), knots[0],
                        knots[-1])
        refined = spline.evaluate(local, matrices=False)[3][k]
        peaks[k] = max(peaks[k], norms.max(), np.linalg.norm(refined, axis=-1).max())
    return peaks
