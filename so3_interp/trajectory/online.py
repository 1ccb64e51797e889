"""
Plans from a moving start: leave the start's omega and alpha, arrive at rest at the goal.

The motion is drawn in the rotation-vector chart at the start, R(tau) = exp([a(tau)]x) R_0,
where a(0) = 0, so the start's state carries over exactly: omega = J_l(a) a' is a'(0) there
and alpha is a''(0) (the chart's quadratic term, a' x a' / 2 at a = 0, vanishes).  The goal is
a_g = log(R_g R_0^T), of angle theta; the chart's frame has e_1 along a_g (the geodesic), e_2
along the part of omega_0 across it (else of alpha_0) and e_3 = e_1 x e_2.  Each of the
three coordinates of a in that frame moves on its own, as one axis of an online trajectory
generator does: the time-optimal motion from its start state to rest at its target (theta,
0, 0), the second-order law of a velocity and an acceleration limit in closed form
(accelerate, cruise, brake, overshooting and coming back where it cannot stop in time), and
with a jerk limit the same law filtered over a window of A / J (or 2 A / J where the law's
acceleration reverses within one window), which is the seven-phase law where both limits are
reached.  The limits are shared between the axes as the edges of a box within the ball of
each limit, the main axis taking what the two across it leave, found by bisection for the
earliest arrival.  So a start that moves along the geodesic moves on the geodesic, with the
whole limits; any other start leaves along its motion, turns it towards the goal within the
first phase and joins the geodesic's plane, a curve the report names.

Outside a = 0 the chart bends the rates: |omega| <= |a'| always (J_l's singular values are
at most 1), alpha and the jerk get terms in a' x (a x a'), small where the turn across e_1
happens near the start.  The motion is checked on a dense grid with the true rates (exact
omega, alpha and jerk by central differences of it) and planned again with the limits
scaled down by any excess, at most CHECK_ROUNDS times.
"""

from dataclasses import dataclass
import math
from typing import List, Optional, Tuple

import numpy as np

from ..rotations.validation import describe


#: The parameterizations whose path can leave the start along any omega.
MOVING_PARAMETERIZATIONS = ('geodesic', 'spline')
#: A start rate read off a plan at its limit may exceed it by rounding, this much relative.
START_SLACK = 1e-9
#: Points of the check of a motion's true rates, besides its samples and its axes' corners.
CHECK_POINTS = 65
#: Plans with limits scaled down by the excess the check found, at most this many.
CHECK_ROUNDS = 8
#: How far under the jerk limit a start's acceleration is ramped out (the chart bends it).
PREFIX_MARGIN = 0.02
#: What the check lets pass (rounding), and the margin its slow-down adds.
CHECK_SLACK = 1e-9
CHECK_MARGIN = 0.5
#: How far below the secant's estimate of the main axis's velocity cap the next try goes.
CHECK_STEP = 1e-4
#: The most of the box the start accelerations' shares may fill together.
FLOOR_ROOM = 0.75
#: Secant steps of the share on the third-order arrivals.
REFINE_STEPS = 2
#: Bisection steps on the share of the limits the axes across the geodesic get.
SHARE_STEPS = 8
#: Below this fraction of a limit an axis's start state counts as still (rounding).
STILL = 1e-12
#: Regula falsi steps on the first peak of a jerk-limited axis, and their tolerance on the
#: distance (relative to it plus 1).
PEAK_STEPS = 60
PEAK_TOLERANCE = 1e-13
#: The same tolerance where only the arrival time is wanted (to choose the axes' shares).
ARRIVAL_TOLERANCE = 1e-7
#: Steps (times the duration) of the central differences of omega for alpha and the jerk.
DIFFERENCE_STEP = 1e-6
JERK_DIFFERENCE = 1e-4


def check_moving_start(parameterization: str, timing: str, omega: np.ndarray,
                       alpha: np.ndarray, acceleration: float) -> None:
    """
    Refuse (ValueError) a moving start that the request cannot take.

    It needs timing optimal, a parameterization whose path can leave along any omega, and
    an ``acceleration`` limit (0: none).
    """
    name = ('start_angular_velocity' if np.any(omega) else 'start_angular_acceleration')
    value = omega if np.any(omega) else alpha
    words = ' '.join(repr(float(v)) for v in value)
    if timing != 'optimal':
        raise ValueError(f'{name} [{words}] needs timing optimal: timing {timing} starts at'
                         ' rest')
    if parameterization not in MOVING_PARAMETERIZATIONS:
        raise ValueError(f'{name} [{words}] needs parameterization geodesic or spline:'
                         f' a line of {parameterization} leaves the start along its own'
                         ' direction, not along any omega')
    if not acceleration > 0:
        raise ValueError(f'{name} [{words}] needs max_angular_acceleration > 0: without an'
                         ' acceleration limit the motion would stop at once')


def _bang(distance: float, speed: float, velocity: float,
          acceleration: float) -> List[Tuple[float, float]]:
    """
    Return the pieces (duration, acceleration) of the fastest motion to rest at ``distance``.

    From ``speed`` at 0, within ``velocity`` (inf: none; a start above it brakes into it) and
    ``acceleration``: towards the side where the motion ends (beyond the distance it needs to
    stop, it overshoots and comes back), up to a peak speed, a cruise at the limit if it is
    reached, then braking.
    """
    stop = speed * abs(speed) / (2.0 * acceleration)
    sign = 1.0 if distance >= stop else -1.0
    d, v = sign * distance, sign * speed
    peak = velocity if v > velocity else min(velocity, math.sqrt(max(
        acceleration * d + 0.5 * v * v, 0.0)))
    first = acceleration if peak >= v else -acceleration
    covered = (peak * peak - v * v) / (2.0 * first) + peak * peak / (2.0 * acceleration)
    cruise = max(d - covered, 0.0) / peak if peak > 0.0 else 0.0
    return [(abs(peak - v) / acceleration, sign * first), (cruise, 0.0),
            (peak / acceleration, -sign * acceleration)]


@dataclass(frozen=True)
class Axis:
    """One coordinate's motion: pieces of constant jerk, piece i from ``t[i]`` in (p, v, a)."""

    t: np.ndarray  # (P + 1,) s, the last the arrival
    p: np.ndarray  # (P,)
    v: np.ndarray  # (P,)
    a: np.ndarray  # (P,)
    j: np.ndarray  # (P,)

    @property
    def duration(self) -> float:
        """Return the arrival time."""
        return float(self.t[-1])

    def __call__(self, tau: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return position, velocity and acceleration at ``tau``, at rest after the arrival."""
        end = self.t[-1]
        d = np.minimum(tau, end)
        piece = np.searchsorted(self.t[1:-1], d, side='right')
        h = d - self.t[piece]
        p, v, a, j = self.p[piece], self.v[piece], self.a[piece], self.j[piece]
        position = p + h * (v + h * (a / 2 + h * j / 6))
        moving = tau < end
        return (position, np.where(moving, v + h * (a + h * j / 2), 0.0),
                np.where(moving, a + h * j, 0.0))


def _transfer(speed: float, acceleration: float, target: float, limit: float,
              jerk: float) -> List[Tuple[float, float]]:
    """
    Return the pieces (duration, jerk) of the fastest change to (``target``, 0).

    From (``speed``, ``acceleration``), within ``limit`` on the acceleration and ``jerk``.
    Up if the target lies above where the speed ends when the acceleration is ramped to 0 at
    once, else down: the acceleration ramps to a peak (a plateau at the limit if the change
    needs it) and back to 0.
    """
    coast = speed + acceleration * abs(acceleration) / (2.0 * jerk)
    sign = 1.0 if target >= coast else -1.0
    v, a, goal = sign * speed, sign * acceleration, sign * target
    square = jerk * (goal - v) + 0.5 * a * a
    peak = math.sqrt(max(square, 0.0))
    plateau = 0.0
    if peak > limit:
        peak = limit
        plateau = (goal - v - (2.0 * limit * limit - a * a) / (2.0 * jerk)) / limit
    return [((peak - a) / jerk, sign * jerk), (max(plateau, 0.0), 0.0),
            (peak / jerk, -sign * jerk)]


def _advance(state: Tuple[float, float, float], pieces) -> Tuple[float, float, float]:
    """Return (p, v, a) after ``pieces`` (duration, jerk) from ``state``."""
    p, v, a = state
    for h, j in pieces:
        p += h * (v + h * (a / 2 + h * j / 6))
        v += h * (a + h * j / 2)
        a += h * j
    return p, v, a


def _third_order(distance: float, speed: float, start_acceleration: float, velocity: float,
                 acceleration: float, jerk: float,
                 tolerance: float = PEAK_TOLERANCE) -> List[Tuple[float, float]]:
    """
    Return the pieces (duration, jerk) of the fastest motion to rest at ``distance``.

    The fastest motion (bang-bang in jerk) is one of: a cruise at +-``velocity`` between
    the fastest changes to it and from it to rest, where the limit is reached; else two
    pulses of acceleration, the first of peak a_1 (a plateau at the limit if it gets there),
    the second, opposite in sign or not, of the peak that stops the motion (where the
    velocity's change is -v_0).  The distance grows with a_1 (and the first plateau), so
    a_1 is where it equals ``distance`` (regula falsi); each sign of the first pulse is
    tried, and the fastest of what holds is taken.
    """
    state = (0.0, speed, start_acceleration)
    if abs(start_acceleration) > acceleration * (1.0 + 1e-12):
        # More than this axis's share of the limit at the start: ramped into it first.
        pre = [((abs(start_acceleration) - acceleration) / jerk,
                -math.copysign(jerk, start_acceleration))]
        p, v, a = _advance(state, pre)
        return pre + _third_order(distance - p, v, math.copysign(acceleration, a), velocity,
                                  acceleration, jerk, tolerance)
    found, over = [], []
    if not math.isinf(velocity):
        for peak in (velocity, -velocity):
            first = _transfer(speed, start_acceleration, peak, acceleration, jerk)
            last = _transfer(peak, 0.0, 0.0, acceleration, jerk)
            reach = _advance(_advance(state, first), last)[0]
            cruise = (distance - reach) / peak
            if cruise >= 0.0:  # the limit is reached: nothing is faster
                return first + [(cruise, 0.0)] + last
    for sign in (1.0, -1.0):
        pieces = _two_pulses(sign * distance, sign * speed, sign * start_acceleration,
                             velocity, acceleration, jerk, tolerance)
        if pieces is not None:
            (found if pieces[1] else over).append([(h, sign * j) for h, j in pieces[0]])
    # A start whose acceleration carries it past the velocity limit (it cannot be ramped
    # down in time) overshoots it whatever the motion: then the fastest of the rest.
    return min(found or over, key=lambda pieces: sum(h for h, _ in pieces))


def _pulses(u: float, speed: float, start: float, limit: float,
            jerk: float) -> Optional[List[Tuple[float, float]]]:
    """
    Return the two pulses of first peak ``u``, the second stopping the motion, or None.

    Beyond the limit, ``u`` is the first plateau's extra length (times the jerk); None
    where no second pulse stops the motion.
    """
    peak, plateau = (u, 0.0) if u <= limit else (limit, (u - limit) / jerk)
    square = peak * peak - 0.5 * start * start + jerk * (speed + peak * plateau)
    scale = 1e-12 * (peak * peak + 0.5 * start * start + jerk * abs(speed + peak * plateau))
    if square < -scale:
        return None
    low, hold = -math.sqrt(max(square, 0.0)), 0.0
    if low > peak + math.sqrt(scale):
        return None
    low = min(low, peak)
    if low < -limit:
        low = -limit
        hold = ((2 * peak * peak - start * start - 2 * limit * limit) / (2 * jerk)
                + peak * plateau + speed) / limit
        if hold < 0.0:
            return None
    return [((peak - start) / jerk, jerk), (plateau, 0.0), ((peak - low) / jerk, -jerk),
            (hold, 0.0), (-low / jerk, jerk)]


def _two_pulses(distance: float, speed: float, start: float, velocity: float,
                limit: float, jerk: float, tolerance: float):
    """
    Return the two pulses that reach ``distance``, and whether they keep within ``velocity``.

    The first pulse peaks at least at ``start`` (it ramps up first); None where no such
    pulses reach the distance.
    """
    state = (0.0, speed, start)

    def miss(u: float) -> float:
        pieces = _pulses(u, speed, start, limit, jerk)
        return -math.inf if pieces is None else _advance(state, pieces)[0] - distance

    # The least first peak from which a second pulse still stops the motion: its square
    # is peak^2 - a_0^2 / 2 + J v_0 (+ J peak plateau) >= 0, and the second pulse lies
    # below the first.
    need = 0.5 * start * start - jerk * speed
    if need <= 0.0:
        low = start
    elif need <= limit * limit:
        low = max(start, math.sqrt(need))
    else:
        low = max(start, limit + (need - limit * limit) / limit)
    f_low = miss(low)
    if f_low > 0.0:
        return None
    high, step = low + limit, limit
    f_high = miss(high)
    while f_high < 0.0:
        step *= 2.0
        low, f_low, high = high, f_high, high + step
        f_high = miss(high)
    side = 0
    u = low
    for _ in range(PEAK_STEPS):
        u = (low * f_high - high * f_low) / (f_high - f_low)
        value = miss(u)
        if abs(value) <= tolerance * (abs(distance) + 1.0) or high - low <= 1e-15 * abs(u):
            break
        if value > 0.0:
            high, f_high = u, value
            if side == 1:
                f_low /= 2
            side = 1
        else:
            low, f_low = u, value
            if side == -1:
                f_high /= 2
            side = -1
    pieces = _pulses(u, speed, start, limit, jerk)
    # A peak speed above the limit belongs to the cruise.
    peak, plateau = (u, 0.0) if u <= limit else (limit, (u - limit) / jerk)
    top = speed + (peak * peak - start * start) / (2 * jerk) + peak * plateau
    if peak > 0.0:
        top += peak * peak / (2 * jerk)
    return pieces, top <= velocity * (1 + 1e-12)


def _plan_axis(distance: float, speed: float, start_acceleration: float, velocity: float,
               acceleration: float, jerk: float) -> Axis:
    """
    Return one coordinate's fastest motion from (0, speed, start_acceleration) to rest.

    Without a jerk limit (``jerk`` inf) the second-order law, its acceleration a step at
    the start; with one, the third-order law.
    """
    if math.isinf(jerk):
        pieces = _bang(distance, speed, velocity, acceleration)
        return _axis((0.0, speed, 0.0), [(h, 0.0) for h, _ in pieces],
                     [a for _, a in pieces], distance)
    return _axis((0.0, speed, start_acceleration), _third_order(
        distance, speed, start_acceleration, velocity, acceleration, jerk), None, distance)


def _axis(state: Tuple[float, float, float], pieces, levels: Optional[List[float]],
          target: float) -> Axis:
    """Integrate ``pieces`` (duration, jerk) from ``state``, each at ``levels`` if given."""
    p, v, a = state
    t, ps, vs, accs, js = [0.0], [], [], [], []
    for k, (h, j) in enumerate(pieces):
        if levels is not None:
            a = levels[k]
        if h <= 0.0:
            continue
        ps.append(p)
        vs.append(v)
        accs.append(a)
        js.append(j)
        p, v, a = _advance((p, v, a), ((h, j),))
        t.append(t[-1] + h)
    if not ps:  # still, at its target
        return Axis(np.array([0.0, 0.0]), np.array([target]), *np.zeros((3, 1)))
    return Axis(np.array(t), np.array(ps), np.array(vs), np.array(accs), np.array(js))


def _product(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Return the quaternion products left * right (N, 4) of left (N, 4) and right (4,)."""
    x, y, z, w = right
    # Right multiplication by one quaternion is one 4 x 4 matrix: one product for all N.
    return left @ np.array([[w, -z, y, -x], [z, w, -x, -y], [-y, x, w, -z], [x, y, z, w]])


def _rotation_vector(start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Return a_g (3,) with exp([a_g]x) R_start = R_goal, the shorter way (|a_g| <= pi)."""
    x, y, z, w = start.tolist()
    gx, gy, gz, gw = goal.tolist()
    # The quaternion of R_goal R_start^T: goal times the conjugate of start.
    rx = -gw * x + gx * w - gy * z + gz * y
    ry = -gw * y + gy * w - gz * x + gx * z
    rz = -gw * z + gz * w - gx * y + gy * x
    rw = gw * w + gx * x + gy * y + gz * z
    if rw < 0.0:
        rx, ry, rz, rw = -rx, -ry, -rz, -rw
    sine = math.sqrt(rx * rx + ry * ry + rz * rz)
    if sine == 0.0:
        return np.zeros(3)
    return (2.0 * math.atan2(sine, rw) / sine) * np.array([rx, ry, rz])


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return u x v (N, 3): numpy's cross costs more in its axis handling than in arithmetic."""
    return np.stack([u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1], u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2],
                     u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]], axis=-1)


def _chart_rates(a: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Return omega = J_l(a) a' (N, 3): the fixed-frame rate of exp([a]x) R_0."""
    square = np.einsum('ij,ij->i', a, a)
    angle = np.sqrt(square)
    small = angle < 1e-3
    safe = np.where(small, 1.0, angle)
    # (1 - cos) / theta^2 and (theta - sin) / theta^3, as series where they cancel.
    b = np.where(small, 0.5 - square / 24 + square**2 / 720, (1 - np.cos(safe)) / safe**2)
    c = np.where(small, 1 / 6 - square / 120 + square**2 / 5040,
                 (safe - np.sin(safe)) / safe**3)
    cross = _cross(a, rate)
    return rate + b[:, None] * cross + c[:, None] * _cross(a, cross)


@dataclass(frozen=True)
class Moving:
    """
    A motion from a moving start: R(tau) = exp([a(tau)]x) R_0, a = frame @ (x_1, x_2, x_3).

    ``axes`` are the three coordinates' motions in the chart's ``frame`` (columns e_1, e_2,
    e_3); the motion has arrived when the last of them has.
    """

    start: np.ndarray  # (4,) R_0's quaternion (x, y, z, w)
    frame: np.ndarray  # (3, 3)
    axes: Tuple[Axis, Axis, Axis]
    angle: float  # theta, the geodesic's angle from start to goal
    geodesic: bool  # whether the axes across e_1 stay at rest: the path is the geodesic

    @property
    def duration(self) -> float:
        """Return the arrival time (s)."""
        return max(axis.duration for axis in self.axes)

    def corners(self) -> np.ndarray:
        """Return every time where an axis's jerk steps."""
        return np.unique(np.concatenate([axis.t for axis in self.axes]))

    def states(self, tau: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return each axis's position, velocity and acceleration (N, 3) at ``tau`` (N,)."""
        states = [axis(tau) for axis in self.axes]
        return tuple(np.stack([state[k] for state in states], axis=-1) for k in range(3))

    def rates(self, tau: np.ndarray, jerk: bool = False):
        """
        Return the axes' states, omega, alpha and (if ``jerk``) d alpha / d tau at ``tau``.

        The states as :meth:`states` gives them, the rates (N, 3) in the fixed frame:
        omega exactly; alpha and the jerk by central differences of it, steps of
        DIFFERENCE_STEP (and JERK_DIFFERENCE) times the duration: the chart's pieces are
        polynomials, so their error is of rounding.
        """
        step = DIFFERENCE_STEP * max(self.duration, 1e-3)
        wide = JERK_DIFFERENCE * max(self.duration, 1e-3)
        shifts = (0.0, step, -step, wide, -wide) if jerk else (0.0, step, -step)
        # One evaluation of all the shifted times: the arithmetic is cheap, the calls not.
        states = self.states(np.concatenate([tau + shift for shift in shifts]))
        values = _chart_rates(states[0] @ self.frame.T, states[1] @ self.frame.T)
        values = values.reshape(len(shifts), tau.size, 3)
        omega = values[0]
        alpha = (values[1] - values[2]) / (2 * step)
        third = (values[3] - 2 * omega + values[4]) / wide**2 if jerk else None
        return tuple(state[:tau.size] for state in states), omega, alpha, third


def _orientations(start: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Return exp([a]x) R_0 as quaternions (N, 4), continuous in a (no sign jumps)."""
    angle = np.sqrt(np.einsum('ij,ij->i', a, a))
    # sin(theta / 2) / theta, its series where theta is near 0.
    safe = np.where(angle < 1e-4, 1.0, angle)
    ratio = np.where(angle < 1e-4, 0.5 - angle * angle / 48, np.sin(0.5 * safe) / safe)
    steps = np.empty((a.shape[0], 4))
    steps[:, :3] = ratio[:, None] * a
    steps[:, 3] = np.cos(0.5 * angle)
    return _product(steps, start)


def _frame(goal: np.ndarray, omega: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """
    Return the chart's frame (3, 3), its columns e_1, e_2, e_3.

    e_1 along ``goal`` (a_g), e_2 along what of omega_0 (else alpha_0) lies across it, e_3
    completing it.
    """
    columns = []
    for vector in (goal, omega, alpha, np.eye(3)[0], np.eye(3)[1], np.eye(3)[2]):
        rest = vector - sum((vector @ e) * e for e in columns)
        size = float(np.linalg.norm(rest))
        if size > STILL * max(float(np.linalg.norm(vector)), 1e-300):
            columns.append(rest / size)
        if len(columns) == 2:
            break
    columns.append(np.cross(columns[0], columns[1]))
    return np.stack(columns, axis=-1)


def _bound(limit: float) -> float:
    """Return a limit as the axes take it: 0 (none) is inf."""
    return limit if limit > 0 else math.inf


def _arrival(distance: float, speed: float, start: float, velocity: float, acceleration: float,
             jerk: float) -> float:
    """
    Return about when one axis arrives.

    The second-order law's time, from where the speed
    goes when the start acceleration is ramped out at the jerk limit, plus that ramp.  The
    axes' shares are chosen on it: the third-order law is found once, for the shares chosen.
    """
    if velocity <= 0.0 or acceleration <= 0.0:
        return 0.0 if distance == 0.0 and speed == 0.0 and start == 0.0 else math.inf
    ramp = abs(start) / jerk
    speed += start * ramp / 2
    distance -= speed * ramp
    return ramp + sum(h for h, _ in _bang(distance, speed, velocity, acceleration))


def _shares(targets: np.ndarray, speeds: np.ndarray, starts: np.ndarray,
            limits: np.ndarray) -> np.ndarray:
    """
    Return each axis's fraction of the limits (3,), their squares summing to 1.

    The two axes across the geodesic get fractions s w_2, s w_3 (w in proportion to the
    time each needs with the whole limits), and at least the fraction of the acceleration
    limit their start takes; the main axis what is left.  s is where the main axis's
    arrival meets theirs: bisection on the times of :func:`_arrival`, then with a jerk
    limit a few secant steps on the true ones.
    """
    velocity, acceleration, jerk = limits
    # An axis may start faster than its share of the velocity limit (it brakes into it, as
    # Ruckig's axes do); its share of the acceleration limit is at least its start's, as far
    # as FLOOR_ROOM leaves the others room (beyond, it ramps its acceleration into its share).
    floors = np.abs(starts) / acceleration
    size = math.sqrt(float(floors @ floors))
    if size > FLOOR_ROOM:  # the start fills the box: an axis ramps its acceleration down first
        floors *= FLOOR_ROOM / size
    targets, speeds, starts, floors = (values.tolist() for values in
                                       (targets, speeds, starts, floors))
    need = [_arrival(targets[k], speeds[k], starts[k], velocity, acceleration, jerk)
            for k in (1, 2)]
    if not max(need) > 0.0:
        return np.array([1.0, 0.0, 0.0])
    weights = [value / max(need) for value in need]
    room = 1.0 - floors[0]**2  # what the main axis's start leaves to the others

    def split(share: float) -> List[float]:
        extra = [max(share * w - f, 0.0) for w, f in zip(weights, floors[1:])]
        across = [f + e for f, e in zip(floors[1:], extra)]
        if across[0]**2 + across[1]**2 > room:  # shrink the extra until it fits
            a = extra[0]**2 + extra[1]**2
            b = floors[1] * extra[0] + floors[2] * extra[1]
            c = floors[1]**2 + floors[2]**2 - room
            fit = (-b + math.sqrt(max(b * b - a * c, 0.0))) / a
            across = [f + fit * e for f, e in zip(floors[1:], extra)]
        return [math.sqrt(max(1.0 - across[0]**2 - across[1]**2, 0.0))] + across

    def times(share: float, arrival) -> List[float]:
        fractions = split(share)
        return [arrival(targets[k], speeds[k], starts[k], fractions[k] * velocity,
                        fractions[k] * acceleration, fractions[k] * jerk)
                if fractions[k] > 0.0 else arrival(targets[k], speeds[k], starts[k], 0.0, 0.0,
                                                   0.0)
                for k in range(3)]

    def late(share: float) -> float:
        found = times(share, _arrival)
        return found[0] - max(found[1:])

    low, high = 0.0, 1.0
    if late(low) >= 0.0:
        return np.array(split(low))
    for _ in range(SHARE_STEPS):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if late(middle) < 0.0 else (low, middle)
    # Where the main axis is the sooner at every share, it keeps the least tried.
    share = low if high == 1.0 else high
    if math.isinf(jerk):
        return np.array(split(share))
    # The jerk lengthens a short axis's motion more than a long one's: a few steps of the
    # secant on the third-order arrivals from there, keeping the earliest found.
    return np.array(split(_crossing(lambda u: times(u, _exact_arrival), share)))


def _exact_arrival(distance: float, speed: float, start: float, velocity: float,
                   acceleration: float, jerk: float) -> float:
    """Return one axis's arrival under the third-order law (inf where it cannot move)."""
    if velocity <= 0.0 or acceleration <= 0.0:
        return 0.0 if distance == 0.0 and speed == 0.0 and start == 0.0 else math.inf
    return sum(h for h, _ in _third_order(distance, speed, start, velocity, acceleration,
                                          jerk, ARRIVAL_TOLERANCE))


def _crossing(times, share: float) -> float:
    """
    Return the share near ``share`` where the main axis's arrival meets the others'.

    ``times(share)`` gives the three arrivals; the share with the earliest last arrival
    seen is returned (regula falsi on main minus the others, REFINE_STEPS steps).
    """
    found = {}

    def late(u: float) -> float:
        arrivals = times(u)
        found[u] = max(arrivals)
        return arrivals[0] - max(arrivals[1:])

    late(share)
    low, high = 0.5 * share, min(1.0, 1.5 * share + 0.05)
    f_low, f_high = late(low), late(high)
    if f_low < 0.0 < f_high:
        for _ in range(REFINE_STEPS):
            if math.isinf(f_high):  # an axis with no share cannot move: halve instead
                middle = 0.5 * (low + high)
            else:
                middle = (low * f_high - high * f_low) / (f_high - f_low)
            value = late(middle)
            if value < 0.0:
                low, f_low = middle, value
            else:
                high, f_high = middle, value
    return min(found, key=found.get)


def moving_start(start: np.ndarray, goal: np.ndarray, omega: np.ndarray, alpha: np.ndarray,
                 velocity: float, acceleration: float, jerk: float,
                 t: np.ndarray) -> Tuple[Moving, 'Sampled']:
    """
    Return the motion from a moving ``start`` to rest at ``goal``, and its samples.

    ``start`` and ``goal`` are unit quaternions, ``omega`` and ``alpha`` (3,) the start's
    rates; the limits are 0 for none, except ``acceleration``; the samples are at
    tau_i = t_i T (``t`` (N,) in [0, 1], T the arrival).

    Without a jerk limit alpha_0 is not held (alpha may step at the start, as at every
    corner of a jerk-free law); with one, the motion starts with it.  The limits hold on
    the true rates at every sample and on a dense grid (module docstring).
    """
    target = _rotation_vector(start, goal)
    frame = _frame(target, omega, alpha)
    angle = float(np.linalg.norm(target))
    targets = np.array([angle, 0.0, 0.0])
    speeds, accelerations = frame.T @ omega, frame.T @ alpha
    # Components of rounding (the frame's e_3 across omega_0) are none.
    speeds[np.abs(speeds) <= STILL * max(float(np.linalg.norm(omega)), 1e-300)] = 0.0
    if math.isinf(_bound(jerk)):
        accelerations = np.zeros(3)
    tiny = STILL * max(float(np.linalg.norm(alpha)), 1e-300)
    accelerations[np.abs(accelerations) <= tiny] = 0.0
    geodesic = not (np.any(speeds[1:]) or np.any(accelerations[1:]))
    limits = np.array([_bound(velocity), acceleration, _bound(jerk)])
    found = _fit(start, frame, angle, targets, speeds, accelerations, limits, t, geodesic, ())
    if found is None and np.any(accelerations):
        # Where the shares cannot hold the start's acceleration, Ruckig's way: ramp it out
        # first, along its own direction at (just under) the jerk limit, then plan from that
        # state.  omega then moves to omega_0 + alpha_0 T / 2 (T the ramp's time), beyond its
        # limit where alpha_0 pushes it there: an overshoot no motion avoids.
        size = float(np.linalg.norm(accelerations))
        ramp = size / (limits[2] * (1.0 - PREFIX_MARGIN))
        prefix = tuple([(ramp, -a / ramp)] for a in accelerations.tolist())
        allowed = max(limits[0], float(np.linalg.norm(speeds + accelerations * ramp / 2)))
        found = _fit(start, frame, angle, targets, speeds, accelerations, limits, t, geodesic,
                     prefix, allowed)
    if found is None:
        raise ValueError(f'the motion from start_angular_velocity {describe(omega)} was not'
                         f' brought within the limits in {CHECK_ROUNDS} tries: please report'
                         ' it')
    return found


def _fit(start: np.ndarray, frame: np.ndarray, angle: float, targets: np.ndarray,
         speeds: np.ndarray, accelerations: np.ndarray, limits: np.ndarray, t: np.ndarray,
         geodesic: bool, prefix, allowed: Optional[float] = None):
    """
    Return the motion and its samples within the limits, or None after CHECK_ROUNDS tries.

    Each axis starts with ``prefix[k]`` (pieces of jerk, none if empty) and then moves to
    rest at its target; |omega| may reach ``allowed`` (the limit if None).
    """
    begin = [_advance((0.0, speeds[k], accelerations[k]), prefix[k]) if prefix
             else (0.0, speeds[k], accelerations[k]) for k in range(3)]
    rest = [targets[k] - begin[k][0] for k in range(3)]
    after = np.array([state[1] for state in begin])
    kept = np.array([state[2] for state in begin])
    fractions = (np.array([1.0, 0.0, 0.0]) if geodesic
                 else _shares(np.array(rest), after, kept, limits))
    bounds = limits if allowed is None else np.array([allowed, limits[1], limits[2]])
    # The check's slow-down of each axis's limits (rows: axes; columns: omega, alpha, jerk).
    scale = np.ones((3, 3))
    tried = []  # the main axis's velocity scale and the excess of |omega| it gave
    for _ in range(CHECK_ROUNDS):
        axes = tuple(_fitted_axis(k, begin[k], rest[k], speeds[k], accelerations[k],
                                  prefix[k] if prefix else [],
                                  fractions[k] * scale[k] * limits if fractions[k] > 0.0
                                  else np.zeros(3), targets[k])
                     for k in range(3))
        motion = Moving(start, frame, axes, angle, geodesic)
        sampled = _sample(motion, t, limits)
        excess = np.maximum(sampled.peaks / bounds, 1.0)
        if geodesic or np.all(excess <= 1.0 + CHECK_SLACK):
            return motion, sampled
        # Too fast: where an axis across the geodesic still brakes from a start above its
        # share while the main axis speeds up; the main axis makes the room.  alpha and the
        # jerk exceed by the chart's bending: every axis slows.
        if excess[0] > 1.0 + CHECK_SLACK:
            if not sampled.room > 0.0:  # the axes across alone are too fast: not this way
                return None
            tried.append((scale[0, 0], excess[0]))
            if len(tried) < 2:
                scale[0, 0] *= sampled.room
            else:
                # Lowering the cap moves the worst point earlier, where the axes across are
                # faster: the secant through the last two tries, not the room, gets there.
                (low, at_low), (high, at_high) = tried[-2], tried[-1]
                if not at_high < at_low:  # the main axis is not what is too fast
                    return None
                step = (at_high - 1.0) * (high - low) / (at_high - at_low)
                scale[0, 0] = min(high * sampled.room, high - step) * (1.0 - CHECK_STEP)
        scale[:, 1:] /= excess[1:] ** (1.0 + CHECK_MARGIN)
        # Twice for the main axis: where the axes across start with much of the
        # acceleration, its ramp up meets their ramp down.
        scale[0, 1:] /= excess[1:] ** (1.0 + CHECK_MARGIN)
    return None


def _fitted_axis(k: int, begin, rest: float, speed: float, start_acceleration: float,
                 prefix, limits: np.ndarray, target: float) -> Axis:
    """Return axis ``k``'s motion: ``prefix``, then from its state ``begin`` to rest."""
    if not (limits[0] > 0.0 or speed != 0.0 or start_acceleration != 0.0):
        return _axis((0.0, 0.0, 0.0), [], None, 0.0)  # still, with no share: stays so
    if not prefix:
        return _plan_axis(target, speed, start_acceleration, *limits)
    pieces = _third_order(rest, begin[1], begin[2], *limits)
    return _axis((0.0, speed, start_acceleration), list(prefix) + pieces, None, target)


@dataclass(frozen=True)
class Sampled:
    """A moving start's samples: times, orientations and rates, and the peaks of its rates."""

    tau: np.ndarray  # (N,) s
    quaternions: np.ndarray  # (N, 4)
    omega: np.ndarray  # (N, 3)
    alpha: np.ndarray  # (N, 3)
    chart: Tuple[np.ndarray, ...]  # a, a' and a'' (N, 3) at tau_i, in the chart's frame
    peaks: np.ndarray  # (3,) the largest |omega|, |alpha|, |jerk| (0 without a jerk limit)
    # Where the chart's speed |a'| (which bounds |omega|) is largest: the fraction of the
    # main axis's speed there that leaves the velocity limit to the axes across it.
    room: float


def _sample(motion: Moving, t: np.ndarray, limits: np.ndarray) -> Sampled:
    """Sample ``motion`` at t_i T, its peaks taken there, at its corners and on a grid."""
    duration = motion.duration
    tau = t * duration
    grid = np.concatenate([tau, motion.corners(), np.linspace(0.0, duration, CHECK_POINTS)])
    jerk = not math.isinf(limits[2])
    states, omega, alpha, third = motion.rates(grid, jerk)
    n = t.size
    peaks = np.array([math.sqrt(float(np.max(np.einsum('ij,ij->i', rate, rate))))
                      if rate is not None else 0.0 for rate in (omega, alpha, third)])
    if motion.geodesic and jerk:
        # On the geodesic omega is the main axis's speed, and the jerk its own, exactly:
        # the differences would only add their rounding.
        peaks[2] = float(np.max(np.abs(motion.axes[0].j)))
    chart = tuple(state[:n] for state in states)
    speeds = states[1]
    worst = int(np.argmax(np.einsum('ij,ij->i', speeds, speeds)))
    across = float(speeds[worst, 1:] @ speeds[worst, 1:])
    main = abs(float(speeds[worst, 0]))
    room = math.sqrt(max(limits[0]**2 - across, 0.0)) / main if main > 0 else 1.0
    return Sampled(tau, _orientations(motion.start, chart[0] @ motion.frame.T), omega[:n],
                   alpha[:n], chart, peaks, min(room, 1.0))
