"""
The time-optimal motion along a path, to rest from rest or a moving start, under rate limits.

A path R(s), s in [0, 1], has rates omega_s(s) and alpha_s(s) (:mod:`.rates`).  Moved along in
time as s(tau), omega = omega_s s' and alpha = alpha_s s'^2 + omega_s s'', so with x = s'^2
and u = s'' (dx/ds = 2u) the limits are, at every s,

- ``|omega_s| sqrt(x) <= max_angular_velocity`` (a cap on x),
- ``|alpha_s x + omega_s u| <= max_angular_acceleration`` (Euclidean norm: for each x an
  interval of u, empty above the curve x = A |omega_s| / |alpha_s x omega_s|),
- and, from the joint limits of an Euler line, ``s' <= max_speed`` and ``|s''| <=
  max_speed_rate``.

The fastest s(tau) is found as toppra finds it, by reachability on x = s'^2: on a grid of s
(GRID intervals; SPLINE_GRID per segment of the spline, its knots among the nodes), u is
constant on each interval (x linear in s, exact kinematics) and the limits hold at both of
its nodes; a backward pass gives the largest x from which the end can still be reached at
rest, a forward pass the largest reachable x below it.  Each step has a closed form (the
largest x on a line through a ball), so a pass is a loop of scalar arithmetic.  Holding the
limits at both ends with one u, the law errs on the slow side, by about 0.02 to 0.3 / GRID
relative in the duration (first order), and between nodes it may exceed a limit by the
curvature of the rates over one interval (second order, below 1e-7 relative on the thesis
pair); :func:`so3_interp.trajectory.timing.time_law` checks every node and sample and slows
the law by the factor that removes any excess.

A moving start (``reachability(..., start=x_0)``, the spline from a start_angular_velocity:
:func:`so3_interp.trajectory.through.time_spline`) is the same two passes with the forward one
from x_0 instead of rest, the law's first speed s' = sqrt(x_0).  The start's speed is given,
so the velocity limit does not cap x at s = 0 (the caller checks it); where x_0 is above the
backward pass's largest x at s = 0 the path cannot stop within its length from that speed (or
turns too sharply there for it), an :class:`Unreachable` ValueError naming
start_angular_velocity.  A start of 0 is the rest-to-rest law, exactly.

A path whose omega_s is constant and alpha_s zero (the geodesic) gets the closed form instead:
bang-coast-bang, T = theta / w + w / a (or 2 sqrt(theta / a) for a short turn), and with a
jerk limit the time-optimal seven-phase profile.  A jerk limit on a curved path takes the
fastest of the jerk-free optimal law (also with s' capped where alpha_s turns fast)
filtered over a window of A / J or 2 A / J (which on the geodesic is the seven-phase law
itself) and of seven-phase laws of s and of the path's arc length, each scaled uniformly
until every limit holds on a dense grid: jerk-limited everywhere, optimal only on
constant-rate paths.
"""

from dataclasses import dataclass
import math
from typing import Callable, Optional, Tuple

import numpy as np

#: Intervals of s of the optimal law's grid, for a line between two orientations.  The law
#: errs on the slow side by 0.02 / GRID (the best ZYZ line of the thesis pair, 6e-5 at 400)
#: to 0.3 / GRID (nlerp); each interval costs about 1.5 us of the two scalar sweeps.
GRID = 400
#: Intervals per segment of the spline through waypoints: its error, at most 6.4e-4 relative
#: over six sets of six Haar-random orientations at 256, halves with each doubling.
SPLINE_GRID = 256
#: Points of the dense check of a jerk-limited law on a curved path, and the step (in s) of
#: the central difference that gives d alpha_s / ds for its jerk.
CHECK_GRID = 1025
JERK_STEP = 1e-5
#: Intervals of s on which a curved path's arc length is tabulated for a jerk-limited law.
ARC_GRID = 64

Rates = Callable[[np.ndarray], Tuple[np.ndarray, np.ndarray]]


class Unreachable(ValueError):
    """A moving start the path cannot take within the limits (:func:`reachability`)."""


@dataclass(frozen=True)
class Law:
    """
    A time law s(tau) of pieces of constant jerk: piece i starts at ``t[i]`` in state (s, v, a).

    It starts at s = 0 with s' = v[0] (0 but from a moving start) and ends at rest at s = 1.

    ``t`` has one more entry than the pieces (the last is the duration); v = ds/dtau,
    a = d^2 s / dtau^2, ``jerk`` d^3 s / dtau^3 of each piece (0 where it is piecewise
    quadratic, as the reachability law is).
    """

    t: np.ndarray  # (P + 1,) s
    s: np.ndarray  # (P,)
    v: np.ndarray  # (P,)
    a: np.ndarray  # (P,)
    jerk: np.ndarray  # (P,)
    # omega_s and alpha_s (P + 1, 3) at the pieces' ends, where the law was found on them.
    node_rates: Optional[Tuple[np.ndarray, np.ndarray]] = None

    @property
    def duration(self) -> float:
        """Return the time from s = 0 (at rest, or at v[0]) to rest at s = 1."""
        return float(self.t[-1])

    def scaled(self, factor: float) -> 'Law':
        """Return the same motion slowed uniformly by ``factor`` (tau -> factor tau)."""
        return Law(self.t * factor, self.s, self.v / factor, self.a / factor**2,
                   self.jerk / factor**3, self.node_rates)

    def time_at(self, s: np.ndarray) -> np.ndarray:
        """Return the times (N,) at which the motion reaches the parameters s (N,) in [0, 1]."""
        low, high = np.zeros(s.shape), np.full(s.shape, self.duration)
        for _ in range(64):  # bisection to the last bit: s(tau) only increases
            middle = 0.5 * (low + high)
            below = self(middle)[0] < s
            low, high = np.where(below, middle, low), np.where(below, high, middle)
        return high

    def __call__(self, tau: np.ndarray) -> Tuple[np.ndarray, ...]:
        """Return s, s', s'' and s''' at times tau (N,) in [0, duration]."""
        piece = np.clip(np.searchsorted(self.t, tau, side='right') - 1, 0, self.s.size - 1)
        d = tau - self.t[piece]
        j, a, v = self.jerk[piece], self.a[piece], self.v[piece]
        s = self.s[piece] + d * (v + d * (a / 2 + d * j / 6))
        speed = v + d * (a + d * j / 2)
        # Rounding leaves the ends a few ulps off rest at 0 and 1: they are exactly there.
        end = tau >= self.t[-1]
        return (np.where(end, 1.0, np.clip(s, 0.0, 1.0)), np.where(end, 0.0, speed),
                a + d * j, j)


@dataclass(frozen=True)
class Limits:
    """The limits of a rest-to-rest motion; 0 (or inf for the s bounds) means none."""

    velocity: float = 0.0  # rad/s, |omega|
    acceleration: float = 0.0  # rad/s^2, |alpha|
    jerk: float = 0.0  # rad/s^3, |d alpha / d tau|
    speed: float = math.inf  # ds/dtau, from the joint rate limits of an Euler line
    speed_rate: float = math.inf  # |d^2 s / dtau^2|, from their acceleration limits


def seven_phase(distance: float, velocity: float, acceleration: float,
                jerk: float = math.inf) -> Law:
    """
    Return the time-optimal rest-to-rest law over ``distance`` under the three limits.

    The law is in units of ``distance`` (s runs to 1): bang-coast-bang without a jerk limit,
    else the seven phases of constant jerk (+j, 0, -j, cruise, -j, 0, +j), each phase present
    only where the limits leave room for it.  Any limit may be inf; acceleration may not.
    """
    v, a, j = velocity / distance, acceleration / distance, jerk / distance
    if math.isinf(j):
        peak = min(v, math.sqrt(a))  # a short move peaks at sqrt(a) after 1/2
        rise = peak / a
        cruise = (1.0 - peak * rise) / peak
        return _pieces([(rise, a, 0.0), (cruise, 0.0, 0.0), (rise, -a, 0.0)])
    # The speed reached with a full acceleration ramp (no plateau) is a^2 / j.
    peak = v
    if peak * j < a * a:
        rise_time = 2.0 * math.sqrt(peak / j)
    else:
        rise_time = peak / a + a / j
    if peak * rise_time > 1.0:  # the cruise speed is not reached: find the peak speed
        peak = 0.5 * a * (math.sqrt(a * a / (j * j) + 4.0 / a) - a / j)
        if peak * j >= a * a:
            rise_time = peak / a + a / j
        else:
            ramp = (0.5 / j) ** (1.0 / 3.0)
            peak, rise_time = j * ramp * ramp, 2.0 * ramp
    top = min(a, math.sqrt(peak * j))  # the acceleration reached
    ramp, plateau = top / j, rise_time - 2.0 * top / j
    cruise = max(0.0, (1.0 - peak * rise_time) / peak)
    return _pieces([(ramp, 0.0, j), (plateau, top, 0.0), (ramp, top, -j), (cruise, 0.0, 0.0),
                    (ramp, 0.0, -j), (plateau, -top, 0.0), (ramp, -top, j)])


def _pieces(phases) -> Law:
    """Integrate phases (duration, acceleration at its start, jerk) from rest at s = 0."""
    t, s, v, a, jerk = [0.0], [], [], [], []
    position = speed = 0.0
    for length, start, rate in phases:
        if length <= 0.0:
            continue
        s.append(position)
        v.append(speed)
        a.append(start)
        jerk.append(rate)
        position += length * (speed + length * (start / 2 + length * rate / 6))
        speed += length * (start + length * rate / 2)
        t.append(t[-1] + length)
    return Law(*(np.array(values) for values in (t, s, v, a, jerk)))


def reachability(nodes: np.ndarray, node_omega: np.ndarray, node_alpha: np.ndarray,
                 limits: Limits, speed_cap: Optional[np.ndarray] = None, start: float = 0.0,
                 path: str = 'the path') -> Law:
    """
    Return the time-optimal law on the grid ``nodes`` of s with these rates at its nodes.

    ``nodes`` (M + 1,) increase from 0 to 1; ``node_omega`` and ``node_alpha`` (M + 1, 3) are
    omega_s and alpha_s there; ``limits.acceleration`` or ``limits.speed_rate`` must bound
    the acceleration.  ``speed_cap`` (M + 1,), if given, caps s' at each node besides.
    ``start`` is x = s'^2 at s = 0, the law's first speed (0: from rest).  It is given: the
    velocity limit and the caps on s' do not bound it there (the caller checks the start's
    own speed), the acceleration limit does.  A start above the largest x at s = 0 from which
    the backward pass can still stop at s = 1 is :class:`Unreachable` (a ValueError) naming
    start_angular_velocity and ``path``.
    """
    m = len(nodes) - 1
    step = 2.0 * np.diff(nodes)  # x moves by 2 u ds: twice each interval
    b2 = np.einsum('ij,ij->i', node_omega, node_omega)
    # The velocity limit and the joint rate limit cap x at every node.
    cap = np.full(m + 1, limits.speed**2)
    if speed_cap is not None:
        cap = np.minimum(cap, speed_cap**2)
    if limits.velocity > 0:
        with np.errstate(divide='ignore'):
            cap = np.minimum(cap, limits.velocity**2 / b2)
    if start > 0:
        # The start's speed is given, within the velocity limit to the caller's rounding:
        # a cap a rounding step below it would refuse it.
        cap[0] = math.inf
    rate = limits.speed_rate * step  # the joint acceleration limit moves x by at most this
    norm = limits.acceleration > 0
    if norm:
        a2 = np.einsum('ij,ij->i', node_alpha, node_alpha)
        ab = np.einsum('ij,ij->i', node_alpha, node_omega)
        cross2 = np.maximum(a2 * b2 - ab * ab, 0.0)
        square = limits.acceleration**2
        # Above this x no u keeps |alpha| within the limit at the node.
        with np.errstate(divide='ignore', invalid='ignore'):
            cap = np.minimum(cap, np.where(cross2 > 0, np.sqrt(square * b2 / cross2), np.inf))
        # The node's own u interval at x is (-ab x +- sqrt(b2 A^2 - cross2 x^2)) / b2.
        # Going forward from x at node i: the least-and-largest u at node i gives the next
        # x <= x + step u_max(x); the limit at node i + 1 with u = (y - x) / step is a line
        # through a ball in y.  Both have the form p x + sqrt(q - w x^2); backward alike.
        own_p, own_q, own_w = ab / b2, square / b2, cross2 / b2**2
        lines = {}
        for name, sign, at, here in (('f', 1.0, slice(1, None), slice(None, -1)),
                                     ('b', -1.0, slice(None, -1), slice(1, None))):
            c2 = a2[at] + sign * 2 * ab[at] / step + b2[at] / step**2
            lines[name] = (1.0 - sign * step * own_p[here], step**2 * own_q[here],
                           step**2 * own_w[here],
                           (ab[at] + sign * b2[at] / step) * sign / (step * c2), square / c2,
                           cross2[at] / (step * c2)**2)
    else:
        free = (np.ones(m), np.full(m, math.inf), np.zeros(m))
        lines = {'f': free * 2, 'b': free * 2}
    cap[-1] = 0.0
    if not start > 0:
        cap[0] = 0.0
    # Backward from rest at s = 1: the largest x from which the end can still be reached.
    top = _sweep(cap[-2::-1].tolist(), [v[::-1].tolist() for v in lines['b']],
                 rate[::-1].tolist())[::-1]
    if start > top[0]:
        given, fastest = (math.sqrt(value * b2[0]) for value in (start, top[0]))
        reason = (f'{path} turns too sharply at its start for that speed' if start > cap[0]
                  else f'{path} cannot stop within its length from that speed (nor slow'
                  ' down in time for its turns)')
        raise Unreachable(f'start_angular_velocity of norm {given:.6g} rad/s: {reason} under'
                          f' these limits (at most {fastest:.6g} rad/s there)')
    x = _sweep(top[1:], [v.tolist() for v in lines['f']], rate.tolist(), start)
    x = np.array(x)
    root = np.sqrt(x)
    with np.errstate(divide='ignore'):
        dt = step / (root[:-1] + root[1:])
    t = np.concatenate([[0.0], np.cumsum(dt)])
    return Law(t, nodes[:-1], root[:-1], (x[1:] - x[:-1]) / step, np.zeros(m),
               (node_omega, node_alpha))


def _sweep(bound, lines, rates, start: float = 0.0):
    """
    Step from x = ``start`` (rest) along the nodes, each to the largest next x allowed.

    ``lines`` holds, per step, the coefficients (p, q, w) of the two limits (one at each
    node) on the next x = p x + sqrt(q - w x^2); ``rates`` bound each step of x (the joint
    acceleration limit), ``bound`` (one per node after the first) caps the next x.  The
    scalar loop is the one sequential part of the law; everything else is numpy.
    """
    sqrt = math.sqrt
    value = start
    out = [start]
    for cap, rate, p1, q1, w1, p2, q2, w2 in zip(bound, rates, *lines):
        square = value * value
        root = q1 - w1 * square
        best = p1 * value + (sqrt(root) if root > 0.0 else 0.0)
        root = q2 - w2 * square
        other = p2 * value + (sqrt(root) if root > 0.0 else 0.0)
        if other < best:
            best = other
        if value + rate < best:
            best = value + rate
        if cap < best:
            best = cap
        value = best if best > 0.0 else 0.0
        out.append(value)
    return out


def constant_rate(omega: np.ndarray, alpha: np.ndarray) -> Optional[float]:
    """Return |omega_s| if omega_s is one constant vector and alpha_s zero, else None."""
    if np.any(alpha != 0.0) or np.any(omega != omega[0]):
        return None
    return float(np.linalg.norm(omega[0]))


def optimal_law(rates: Rates, limits: Limits, nodes: Optional[np.ndarray] = None) -> Law:
    """
    Return the fastest rest-to-rest law s(tau) of the path with ``rates`` under ``limits``.

    Exact (closed form) on constant-rate paths; else the reachability law on the grid
    ``nodes`` of s (GRID uniform intervals by default; a path whose rates have kinks, as
    the spline at its knots, should have them among the nodes), or with a jerk limit the
    seven-phase law scaled until it holds (module docstring).  The result is not yet checked
    against the samples (:func:`so3_interp.trajectory.timing.time_law` does).
    """
    if not (limits.velocity > 0 or limits.acceleration > 0 or limits.jerk > 0):
        # Bounds on s' and s'' alone (an Euler line's joint limits): a 1-D problem in s.
        return seven_phase(1.0, limits.speed, limits.speed_rate)
    nodes = np.linspace(0.0, 1.0, GRID + 1) if nodes is None else nodes
    omega, alpha = rates(nodes)
    speed = constant_rate(omega, alpha)
    if speed == 0.0:  # no motion: a law of zero duration
        return Law(np.zeros(2), np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1))
    if speed is not None:
        return seven_phase(1.0, _bound(limits.velocity / speed, limits.speed),
                           _bound(limits.acceleration / speed, limits.speed_rate),
                           limits.jerk / speed if limits.jerk > 0 else math.inf)
    if limits.jerk > 0:
        return _jerk_scaled(rates, limits, nodes, omega, alpha)
    return reachability(nodes, omega, alpha, limits)


def _bound(value: float, cap: float) -> float:
    """Return the smaller of a limit divided out (inf or nan where the limit is 0) and a cap."""
    return cap if not value > 0 or math.isnan(value) else min(value, cap)


@dataclass(frozen=True)
class Warped:
    """
    A law of another parameter r of the path, seen in s: s = S(r), S a C2 cubic spline.

    S passes through ``values`` s_k at ``knots`` r_k with the second derivatives
    ``curvatures`` there (continuous, so that s'' and alpha are: a jump would be an
    unbounded jerk); the law moves r from 0 to 1, and this object answers as a :class:`Law`
    of s does.
    """

    inner: Law
    knots: np.ndarray  # (G + 1,) r_k, 0 ... 1
    values: np.ndarray  # (G + 1,) s_k, 0 ... 1
    curvatures: np.ndarray  # (G + 1,) d^2 s / dr^2 at r_k
    node_rates = None  # found on no grid of s: checked densely

    @property
    def t(self) -> np.ndarray:
        """Return the times of the inner law's corners."""
        return self.inner.t

    @property
    def duration(self) -> float:
        """Return the time from rest at s = 0 to rest at s = 1."""
        return self.inner.duration

    def scaled(self, factor: float) -> 'Warped':
        """Return the same motion slowed uniformly by ``factor``."""
        return Warped(self.inner.scaled(factor), self.knots, self.values, self.curvatures)

    time_at = Law.time_at

    def __call__(self, tau: np.ndarray) -> Tuple[np.ndarray, ...]:
        """Return s and its first three derivatives at times tau, by the chain rule."""
        r, speed, acceleration, third = self.inner(tau)
        k = np.clip(np.searchsorted(self.knots, r, side='right') - 1, 0, self.knots.size - 2)
        h = self.knots[k + 1] - self.knots[k]
        before, after = self.knots[k + 1] - r, r - self.knots[k]
        low, high = self.curvatures[k], self.curvatures[k + 1]
        a = self.values[k] / h - low * h / 6
        b = self.values[k + 1] / h - high * h / 6
        s = (low * before**3 + high * after**3) / (6 * h) + a * before + b * after
        first = (high * after**2 - low * before**2) / (2 * h) + b - a
        second = (low * before + high * after) / h
        third_s = (high - low) / h
        return (np.clip(s, 0.0, 1.0), first * speed,
                second * speed**2 + first * acceleration,
                third_s * speed**3 + 3 * second * speed * acceleration + first * third)


#: Gauss-Legendre nodes and weights on [0, 1], five points: the arc length of each interval
#: to rounding, so that S's values and end slopes agree.
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(5)
_GAUSS = ((1 + _NODES) / 2, _WEIGHTS / 2)


def _arc_length(rates: Rates) -> Optional[Tuple[np.ndarray, ...]]:
    """
    Return r_k, s_k, the curvatures of S and the length L of the path's arc length r = l / L.

    S is the clamped cubic spline through (r_k, s_k) with the slopes ds/dr = L / abs(omega_s)
    at both ends.  None where the path nearly stands still somewhere (abs(omega_s) near 0),
    which no arc length parameterizes smoothly.
    """
    s = np.linspace(0.0, 1.0, ARC_GRID + 1)
    points, weights = _GAUSS
    inner = (s[:-1, None] + points / ARC_GRID).ravel()
    speeds = np.linalg.norm(rates(np.concatenate([[0.0, 1.0], inner]))[0], axis=-1)
    ends, inside = speeds[:2], speeds[2:].reshape(ARC_GRID, -1)
    if np.min(speeds) <= 1e-3 * np.max(speeds):
        return None
    length = np.concatenate([[0.0], np.cumsum(inside @ weights) / ARC_GRID])
    total = float(length[-1])
    r = length / total
    slopes = total / ends
    # The clamped spline's tridiagonal system for its second derivatives.
    h = np.diff(r)
    chord = np.diff(s) / h
    system = np.diag(np.concatenate([[2 * h[0]], 2 * (h[:-1] + h[1:]), [2 * h[-1]]]))
    system += np.diag(h, 1) + np.diag(h, -1)
    right = 6 * np.concatenate([[chord[0] - slopes[0]], np.diff(chord),
                                [slopes[1] - chord[-1]]])
    return r, s, np.linalg.solve(system, right), total


@dataclass(frozen=True)
class Filtered:
    """
    A law's motion averaged over a sliding window of ``width`` seconds: a box filter on s.

    s(tau) is the mean of the inner law's s over [tau - width, tau], so s' is the inner law's
    change of s over the window divided by its width, s'' the same of s', and s''' of s'':
    the inner law's steps of s'' become ramps of s'' with a bounded s'''.  On a
    bang-coast-bang law this is exactly the seven-phase law with jerk a / width.
    """

    inner: Law
    width: float
    node_rates = None  # found on no grid of s: checked densely

    @property
    def t(self) -> np.ndarray:
        """Return the times where s''' steps: the inner law's corners and the same delayed."""
        return np.unique(np.concatenate([self.inner.t, self.inner.t + self.width]))

    @property
    def duration(self) -> float:
        """Return the time from rest at s = 0 to rest at s = 1."""
        return self.inner.duration + self.width

    def scaled(self, factor: float) -> 'Filtered':
        """Return the same motion slowed uniformly by ``factor``."""
        return Filtered(self.inner.scaled(factor), self.width * factor)

    time_at = Law.time_at

    def _inner(self, tau: np.ndarray):
        """Return the inner law's integral of s, s, s' and s'' at tau, at rest beyond it."""
        law = self.inner
        d = np.clip(tau, 0.0, law.duration)
        piece = np.clip(np.searchsorted(law.t, d, side='right') - 1, 0, law.s.size - 1)
        lengths = np.diff(law.t)
        areas = lengths * (law.s + lengths * (law.v / 2 + lengths * (
            law.a / 6 + lengths * law.jerk / 24)))
        start = np.concatenate([[0.0], np.cumsum(areas)])[piece]
        h = d - law.t[piece]
        s, v, a, j = law.s[piece], law.v[piece], law.a[piece], law.jerk[piece]
        area = start + h * (s + h * (v / 2 + h * (a / 6 + h * j / 24)))
        position, speed, acceleration, _ = law(d)
        inside = (tau >= 0.0) & (tau <= law.duration)
        beyond = np.maximum(tau - law.duration, 0.0)
        # Before the law the motion rests at s = 0; after it, at s = 1, whose area grows.
        return (np.where(tau < 0.0, 0.0, area + beyond), np.where(tau < 0.0, 0.0, position),
                np.where(inside, speed, 0.0), np.where(inside, acceleration, 0.0))

    def __call__(self, tau: np.ndarray) -> Tuple[np.ndarray, ...]:
        """Return s and its first three derivatives at times tau, differences over the window."""
        now, then = self._inner(tau), self._inner(tau - self.width)
        s, speed, acceleration, third = ((a - b) / self.width for a, b in zip(now, then))
        end = tau >= self.duration
        return (np.where(end, 1.0, np.clip(s, 0.0, 1.0)), np.where(end, 0.0, speed),
                acceleration, third)


def _jerk_scaled(rates: Rates, limits: Limits, nodes: np.ndarray, node_omega: np.ndarray,
                 node_alpha: np.ndarray) -> Law:
    """
    Return the fastest of a few jerk-limited laws, each scaled until every limit holds.

    Two seven-phase laws: of s, the path's largest abs(omega_s) standing in for the
    geodesic's theta, and of the arc length, the path's length doing so (abs(omega) then
    follows the law exactly).  And the jerk-free optimal law, as it is and with s' capped
    where alpha_s turns fast, filtered over a window of A / J or 2 A / J (a start from rest,
    a reversal of alpha: :class:`Filtered`), which follow the path's own limits where the
    seven phases cannot.
    """
    unlimited = Limits(limits.velocity, limits.acceleration, 0.0, limits.speed,
                       limits.speed_rate)
    # Where the path's alpha_s turns fast, the jerk d alpha_s / ds s'^3 alone would use the
    # budget at the optimal law's speed: a second law keeps that term to half the limit.
    turn = np.linalg.norm(alpha_rate(rates, nodes), axis=-1)
    with np.errstate(divide='ignore'):
        cap = np.cbrt(0.5 * limits.jerk / turn)
    frees = [reachability(nodes, node_omega, node_alpha, unlimited, speed) for speed in
             (None, cap)]
    reach = limits.acceleration if limits.acceleration > 0 else math.inf
    laws = [Filtered(free, k * reach / limits.jerk) for k in (1.0, 2.0) for free in frees
            if reach < math.inf]
    candidates = [law.scaled(stretch(*motion(rates, law, np.linspace(
        0.0, law.duration, CHECK_GRID), jerk=True)[1:], limits)) for law in laws]
    arc = _arc_length(rates)
    for speed, warp in ((float(np.max(np.linalg.norm(node_omega, axis=-1))), None),
                        (None if arc is None else arc[3], arc)):
        if speed is None:
            continue
        law = seven_phase(1.0, _bound(limits.velocity / speed, limits.speed),
                          _bound(limits.acceleration / speed, limits.speed_rate),
                          limits.jerk / speed)
        if warp is not None:
            law = Warped(law, *warp[:3])
        tau = np.linspace(0.0, law.duration, CHECK_GRID)
        candidates.append(law.scaled(stretch(*motion(rates, law, tau, jerk=True)[1:], limits)))
    return min(candidates, key=lambda law: law.duration)


def motion(rates: Rates, law: Law, tau: np.ndarray, jerk: bool = False):
    """
    Return s, s', s'', omega, alpha (fixed frame) and, if ``jerk``, d alpha / d tau at tau.

    The jerk needs d alpha_s / ds, which the analytic rates do not give: a central difference
    of them, JERK_STEP wide (error about 1e-10 relative).
    """
    s, speed, acceleration, third = law(tau)
    omega_s, alpha_s = rates(s)
    omega = omega_s * speed[:, None]
    alpha = alpha_s * (speed * speed)[:, None] + omega_s * acceleration[:, None]
    if not jerk:
        return s, speed, acceleration, omega, alpha, None
    return (s, speed, acceleration, omega, alpha,
            angular_jerk(rates, s, speed, acceleration, third, omega_s, alpha_s))


def alpha_rate(rates: Rates, s: np.ndarray) -> np.ndarray:
    """Return d alpha_s / ds (N, 3) at s (N,): a central difference JERK_STEP wide."""
    low, high = np.maximum(s - JERK_STEP, 0.0), np.minimum(s + JERK_STEP, 1.0)
    return (rates(high)[1] - rates(low)[1]) / (high - low)[:, None]


def angular_jerk(rates: Rates, s: np.ndarray, speed: np.ndarray, acceleration: np.ndarray,
                 third: np.ndarray, omega_s: np.ndarray, alpha_s: np.ndarray) -> np.ndarray:
    """
    Return d alpha / d tau (N, 3) of a motion along the path, by the chain rule.

    From the motion's first three derivatives of s and the path's rates at s:
    (d alpha_s / ds) s'^3 + 3 alpha_s s' s'' + omega_s times the third derivative.
    """
    return (alpha_rate(rates, s) * (speed**3)[:, None]
            + 3 * alpha_s * (speed * acceleration)[:, None] + omega_s * third[:, None])


def stretch(speed: np.ndarray, acceleration: np.ndarray, omega: np.ndarray, alpha: np.ndarray,
            jerk: Optional[np.ndarray], limits: Limits) -> float:
    """
    Return the uniform factor c that puts a motion just within ``limits`` (see :func:`motion`).

    Slowing by c divides omega by c, alpha by c^2 and the jerk by c^3, s' by c and s'' by
    c^2: c is the largest of the ratios' roots (below 1 where every limit has room).
    """
    factors = [0.0]
    for limit, values, power in ((limits.velocity, omega, 1), (limits.acceleration, alpha, 2),
                                 (limits.jerk, jerk, 3)):
        if limit > 0 and values is not None:
            factors.append((float(np.max(np.linalg.norm(values, axis=-1))) / limit)
                           ** (1.0 / power))
    for limit, values, power in ((limits.speed, speed, 1),
                                 (limits.speed_rate, acceleration, 2)):
        if limit < math.inf:
            factors.append((float(np.max(np.abs(values))) / limit) ** (1.0 / power))
    return max(factors)
