"""
Timing a path: the profile s(tau), tau in [0, T], its duration under rate limits, the rates.

A profile is s(tau) = sigma(tau / T) with sigma(0) = 0, sigma(1) = 1:

- ``linear``: sigma = u, today's uniform motion; its speed jumps at both ends;
- ``cubic``: 3u^2 - 2u^3, zero velocity at both ends;
- ``quintic``: 10u^3 - 15u^4 + 6u^5 (minimum jerk), zero velocity and acceleration at both ends;
- ``trapezoidal``: constant acceleration for the first ACCEL_FRACTION of T, cruise, then the
  mirror-image deceleration.

With u = tau / T, s' = sigma'(u) / T and s'' = sigma''(u) / T^2, so by the chain rule
omega(tau) = omega(s) s' and alpha(tau) = alpha(s) s'^2 + omega(s) s'': the peak |omega|
scales as 1 / T and the peak |alpha| as 1 / T^2, and the shortest T within the limits
follows in closed form from the peaks at T = 1.
"""

from dataclasses import dataclass
import math
from typing import Callable, Optional, Tuple

import numpy as np

from .optimal import angular_jerk, Law, Limits, motion, optimal_law, seven_phase, stretch
from ..rotations.matrices import largest_norm, vector_norm
from ..rotations.validation import choice, Number

PROFILES = ('linear', 'cubic', 'quintic', 'trapezoidal', 'optimal')
#: How a refusal speaks of the bounds on s' and s'' when the caller names them no better.
SPEED_NAMES = ('an angle rate limit', 'an angle acceleration limit')
#: The profiles whose jerk is bounded, so that a jerk limit can hold.
JERK_PROFILES = ('quintic', 'optimal')
#: The trapezoid's acceleration (and deceleration) phase, a fraction of T: thirds, so its
#: peak sigma' is 1.5, as the cubic's, and its peak sigma'' 4.5, below the cubic's 6.
ACCEL_FRACTION = 1.0 / 3.0
#: When a limit is set, the peaks are found on the samples, both sides of the trapezoid's
#: corners (where its sigma'' jumps) and COARSE_GRID points u_i = i / (COARSE_GRID - 1), then
#: on LOCAL_GRID points across the two coarse cells beside the largest |omega| and the
#: largest |alpha|.  The local spacing, 1.2e-4, leaves the continuous peak of a smooth |f|
#: (h^2 / 8) |f''| / |f| above the found one, below 1e-7 relative for the thesis pair's
#: candidates (test_timing checks 1e-6 against a uniform grid of 20010 points).
COARSE_GRID = 257
LOCAL_GRID = 65
#: The longest duration accepted (s): one day, a guard against a mistyped unit; a limit that
#: would need longer is refused too.
MAX_DURATION = 86400.0
#: The shortest duration accepted (s): a microsecond keeps every rate of the sharpest path
#: (about 1e2 rad/s at T = 1) and its acceleration (1e14 rad/s^2 at most) finite.
MIN_DURATION = 1e-6
#: The rate limits accepted (rad/s, rad/s^2), besides 0 for none: below MIN_RATE no turn fits
#: in MAX_DURATION, above MAX_RATE the unit is surely mistyped.
MIN_RATE = 1e-6
MAX_RATE = 1e6
DURATION = Number(MIN_DURATION, MAX_DURATION, 'seconds')
ANGULAR_VELOCITY = Number(MIN_RATE, MAX_RATE, 'rad/s', off=True)
ANGULAR_ACCELERATION = Number(MIN_RATE, MAX_RATE, 'rad/s^2', off=True)
ANGULAR_JERK = Number(MIN_RATE, MAX_RATE**1.5, 'rad/s^3', off=True)
#: The joint limits of an Euler path's angles, each: rad/s and rad/s^2.
ANGLE_RATE = Number(MIN_RATE, MAX_RATE, 'rad/s', off=True)
ANGLE_ACCELERATION = Number(MIN_RATE, MAX_RATE, 'rad/s^2', off=True)
#: Points, uniform in time, on which a law's limits are checked besides its samples and
#: corners (:func:`time_law`).
LAW_CHECK = 1025

Rates = Callable[[np.ndarray], Tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Timed:
    """
    A path in time at tau_i = t_i T: parameters, their rates and the angular rates.

    The peaks are over the samples, and with a limit over the search points of COARSE_GRID
    and LOCAL_GRID too; linear's steps at tau = 0 and T are not in its peak |alpha|.
    """

    tau: np.ndarray  # (N,) s
    s: np.ndarray  # (N,) the path's parameter at tau_i
    speed: np.ndarray  # (N,) ds / dtau, 1/s
    acceleration: np.ndarray  # (N,) d^2 s / dtau^2, 1/s^2
    angular_velocity: np.ndarray  # (N, 3) rad/s, fixed frame
    angular_acceleration: np.ndarray  # (N, 3) rad/s^2, fixed frame
    duration: float  # T, s
    peak_angular_velocity: float  # rad/s
    peak_angular_acceleration: float  # rad/s^2
    peak_angular_jerk: float = 0.0  # rad/s^3, where a jerk limit is set (else 0: not found)
    peak_speed: float = 0.0  # the largest ds/dtau, over the same points as the peaks
    peak_speed_rate: float = 0.0  # the largest |d^2 s / dtau^2|


def profile(name: str, u: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return sigma, sigma', sigma'' of profile ``name`` at normalized times u in [0, 1]."""
    choice(name, 'timing', PROFILES)
    u = np.asarray(u, dtype=np.float64)
    if name == 'linear':
        return u, np.ones(u.shape), np.zeros(u.shape)
    square, rest = u * u, 1 - u
    if name == 'cubic':
        return square * (3 - 2 * u), 6 * u * rest, 6 - 12 * u
    if name == 'quintic':
        return (square * u * (10 + u * (6 * u - 15)), 30 * square * rest * rest,
                60 * u * rest * (1 - 2 * u))
    f = ACCEL_FRACTION
    top = 1 / (1 - f)  # the cruise speed: the area under sigma' is 1
    rise = top / f
    sigma = np.where(u < f, 0.5 * rise * square,
                     np.where(rest < f, 1 - 0.5 * rise * rest * rest, top * (u - 0.5 * f)))
    speed = np.where(u < f, rise * u, np.where(rest < f, rise * rest, top))
    acceleration = np.where(u < f, rise, np.where(rest < f, -rise, 0.0))
    return sigma, speed, acceleration


def _corners() -> np.ndarray:
    """Return the trapezoid's corners and their neighbours inside the acceleration phases."""
    f = ACCEL_FRACTION
    return np.array([np.nextafter(f, 0.0), f, 1 - f, np.nextafter(1 - f, 1.0)])


def shortest_duration(peak_velocity: float, peak_acceleration: float, duration: float,
                      max_angular_velocity: float, max_angular_acceleration: float,
                      span: float = 1.0) -> float:
    """
    Return the shortest T >= ``duration`` within the limits (0: none), from peaks at T = 1.

    Peak |omega| is ``peak_velocity`` / T and peak |alpha| ``peak_acceleration`` / T^2.  A
    limit that needs more than MAX_DURATION times ``duration`` / ``span`` is a ValueError
    naming it; ``span`` is the duration the peaks are for, so the answer is a factor for
    a path timed already (the spline) and seconds for a unit-time profile (span 1).
    """
    least = duration
    for name, limit, needed in (
            ('max_angular_velocity', max_angular_velocity,
             lambda: peak_velocity / max_angular_velocity),
            ('max_angular_acceleration', max_angular_acceleration,
             lambda: math.sqrt(peak_acceleration / max_angular_acceleration))):
        if limit > 0:
            least = max(least, needed())
            if least * span > MAX_DURATION:
                raise ValueError(f'{name} {limit!r} needs a duration of {least * span:.6g} s'
                                 f' for this path, more than {MAX_DURATION:g} s: raise the'
                                 ' limit')
    return least


def time_path(rates: Rates, name: str, t: np.ndarray, duration: float,
              max_angular_velocity: float = 0.0, max_angular_acceleration: float = 0.0,
              max_angular_jerk: float = 0.0, max_speed: float = math.inf,
              max_speed_rate: float = math.inf,
              speed_names: Tuple[str, str] = SPEED_NAMES) -> Timed:
    """
    Time a path whose rates in s are ``rates(s)`` under profile ``name``, sampled at t_i T.

    ``t`` are the normalized sample times (N,) in [0, 1]; T is ``duration``, or longer where
    a limit (rad/s, rad/s^2, rad/s^3; 0: none) needs it; ``max_speed`` and
    ``max_speed_rate`` bound ds/dtau and |d^2 s / dtau^2| (an Euler path's joint limits, over
    its steps; ``speed_names`` are how a refusal speaks of those two).  ``optimal`` is the
    fastest motion within the limits, whatever ``duration``; ``trapezoidal`` with both rate
    limits takes its phases from them.  An
    acceleration limit with ``linear``, or a jerk limit with a profile whose jerk is
    unbounded, is a ValueError.
    """
    choice(name, 'timing', PROFILES)
    limits = Limits(max_angular_velocity, max_angular_acceleration, max_angular_jerk,
                    max_speed, max_speed_rate)
    if name == 'linear' and (max_angular_acceleration > 0 or max_speed_rate < math.inf):
        what = (f'max_angular_acceleration {max_angular_acceleration!r}'
                if max_angular_acceleration > 0 else speed_names[1])
        raise ValueError(f'{what} needs a timing that starts and stops at rest (cubic, quintic,'
                         ' trapezoidal or optimal): linear steps its velocity at both ends')
    if max_angular_jerk > 0 and name not in JERK_PROFILES:
        raise ValueError(f'max_angular_jerk {max_angular_jerk!r} needs timing quintic or'
                         f' optimal: the jerk of {name} is unbounded')
    if name == 'optimal':
        if not (max_angular_acceleration > 0 or max_speed_rate < math.inf):
            raise ValueError('timing optimal needs max_angular_acceleration > 0 (or, on an'
                             ' Euler path, max_angle_acceleration): without an acceleration'
                             ' limit the fastest motion is no motion in time')
        # As fast as the limits allow: the duration asked for does not slow it, but a path
        # that does not move rests for it.
        law = optimal_law(rates, limits)
        return time_law(rates, law, t, duration if law.duration == 0.0 else 0.0, limits)
    if name == 'trapezoidal' and max_angular_velocity > 0 and max_angular_acceleration > 0:
        return time_law(rates, _trapezoid(rates, limits), t, duration, limits, fit=True)
    n = t.size
    limited = (max_angular_velocity > 0 or max_angular_acceleration > 0 or max_angular_jerk > 0
               or max_speed < math.inf or max_speed_rate < math.inf)
    u = np.concatenate([t, _corners(), np.linspace(0.0, 1.0, COARSE_GRID)]) if limited else t
    s, speed, acceleration, omega, alpha = _unit_rates(rates, name, u)
    if limited:
        cell = 1.0 / (COARSE_GRID - 1)
        local = np.clip(np.concatenate([
            u[np.argmax(vector_norm(rate))] + np.linspace(-cell, cell, LOCAL_GRID)
            for rate in (omega, alpha)]), 0.0, 1.0)
        refined = _unit_rates(rates, name, local)
        omega = np.concatenate([omega, refined[3]])
        alpha = np.concatenate([alpha, refined[4]])
    # The peaks at T = 1 only where a rate limit reads them.
    peaks = ((largest_norm(omega), largest_norm(alpha))
             if max_angular_velocity > 0 or max_angular_acceleration > 0 else (0.0, 0.0))
    total = shortest_duration(*peaks, duration, max_angular_velocity, max_angular_acceleration)
    peak_speed, peak_rate = ((1.0, 0.0) if name == 'linear' else  # s' = 1, s'' = 0
                             (float(np.max(np.abs(speed))), float(np.max(np.abs(acceleration)))))
    jerk = _unit_jerk(rates, u) if max_angular_jerk > 0 else 0.0
    total = _at_least(total, ((f'max_angular_jerk {max_angular_jerk!r}', max_angular_jerk,
                               (jerk, 3)),
                              (speed_names[0], max_speed, (peak_speed, 1)),
                              (speed_names[1], max_speed_rate, (peak_rate, 2))))
    # T scales the rates at T = 1; the peaks are taken after scaling, as the samples are.
    omega = omega / total
    alpha = alpha / total**2
    return Timed(t * total, s[:n], speed[:n] / total, acceleration[:n] / total**2,
                 omega[:n], alpha[:n], total, largest_norm(omega),
                 largest_norm(alpha), jerk / total**3,
                 peak_speed / total, peak_rate / total**2)


def angle_names(max_angle_rate: float, max_angle_acceleration: float) -> Tuple[str, str]:
    """Return how a refusal names the joint limits: their fields and values."""
    return (f'max_angle_rate {max_angle_rate!r}',
            f'max_angle_acceleration {max_angle_acceleration!r}')


def speed_bounds(step: Optional[np.ndarray], max_angle_rate: float,
                 max_angle_acceleration: float) -> Tuple[float, float]:
    """
    Return the bounds on ds/dtau and |d^2 s / dtau^2| of an Euler line's joint limits.

    Its angles move by ``step`` (3,) as s goes from 0 to 1, so each angle's rate is its step
    times s' and its acceleration its step times s''; 0 (no limit) or no step gives inf.
    """
    bounds = []
    for limit in (max_angle_rate, max_angle_acceleration):
        moving = np.abs(step)[np.abs(step) > 0] if step is not None and limit > 0 else ()
        bounds.append(float(limit / np.max(moving)) if len(moving) else math.inf)
    return bounds[0], bounds[1]


def _at_least(total: float, needs) -> float:
    """Raise T to what each further limit needs: (its words, the limit, (peak at T = 1, power))."""
    for name, limit, (peak, power) in needs:
        if 0 < limit < math.inf:
            total = max(total, (peak / limit) ** (1.0 / power))
            if total > MAX_DURATION:
                raise ValueError(f'{name} needs a duration of {total:.6g} s for this path,'
                                 f' more than {MAX_DURATION:g} s: raise the limit')
    return total


def _unit_jerk(rates: Rates, u: np.ndarray) -> float:
    """Return the peak |d alpha / d tau| of the quintic at T = 1 over u (chain rule)."""
    s, speed, acceleration = profile('quintic', u)
    third = 60 + u * (360 * u - 360)
    jerk = angular_jerk(rates, s, speed, acceleration, third, *rates(s))
    return largest_norm(jerk)


def _trapezoid(rates: Rates, limits: Limits) -> Law:
    """Bang-coast-bang in s with its cruise speed and acceleration from the limits."""
    peak = float(np.max(np.linalg.norm(rates(np.linspace(0.0, 1.0, COARSE_GRID))[0], axis=-1)))
    if peak == 0.0:
        return seven_phase(1.0, 1.0, 4.0)  # no motion: any shape, rates are zero
    return seven_phase(1.0, min(limits.velocity / peak, limits.speed),
                       min(limits.acceleration / peak, limits.speed_rate))


def time_law(rates: Rates, law: Law, t: np.ndarray, duration: float, limits: Limits,
             fit: bool = False, place: Optional[Callable[[Law], np.ndarray]] = None) -> Timed:
    """
    Sample a law at tau_i = t_i T, slowed just enough to hold the limits; never below duration.

    ``place(law)``, if given, returns the sample times instead.  The limits are checked on
    the samples, the law's corners (both sides of each) and LAW_CHECK points uniform in time,
    and the law is slowed uniformly by the factor that brings the largest excess back
    (``fit``: also sped up, so that the tightest limit holds with equality); the peaks are
    those of the same points.
    """
    if law.duration == 0.0:  # the path does not move: rest for the duration
        law = seven_phase(1.0, math.inf, 4.0 / duration**2)
    samples = t * law.duration if place is None else place(law)
    n = samples.size
    if law.node_rates is None:  # few pieces: their corners and a dense grid in time
        corners = np.concatenate([law.t, np.nextafter(law.t[1:-1], 0.0),
                                  np.linspace(0.0, law.duration, LAW_CHECK)])
        tau = np.clip(np.concatenate([samples, corners]), 0.0, law.duration)
        s, speed, acceleration, omega, alpha, jerk = motion(rates, law, tau, limits.jerk > 0)
    else:
        s, speed, acceleration, omega, alpha, jerk = motion(
            rates, law, np.clip(samples, 0.0, law.duration), limits.jerk > 0)
        tau = samples
        # A law found on a grid is checked at every node, with the s'' of either side, from
        # the rates the law was found with, and at the middle of every interval, where x is
        # the mean of its ends: what is left between is of third order in the interval.
        node_omega, node_alpha = law.node_rates
        node_speed = np.append(law.v, 0.0)
        ends = np.append(law.s, 1.0)
        middle_omega, middle_alpha = rates((ends[:-1] + ends[1:]) / 2)
        middle_x = (node_speed[:-1]**2 + node_speed[1:]**2) / 2
        checks = [(node_omega, node_alpha, node_speed, np.append(law.a, law.a[-1])),
                  (node_omega, node_alpha, node_speed, np.insert(law.a, 0, law.a[0])),
                  (middle_omega, middle_alpha, np.sqrt(middle_x), law.a)]
        for at_omega, at_alpha, at_speed, side in checks:
            omega = np.concatenate([omega, at_omega * at_speed[:, None]])
            alpha = np.concatenate([alpha, at_alpha * (at_speed**2)[:, None]
                                    + at_omega * side[:, None]])
            speed = np.concatenate([speed, at_speed])
            acceleration = np.concatenate([acceleration, side])
    factor = stretch(speed, acceleration, omega, alpha, jerk, limits)
    factor = factor if fit or factor > 1.0 else 1.0
    total = law.duration * factor
    if total < duration:  # exactly the duration asked for, not a rounding step below it
        total, factor = duration, duration / law.duration
    if total > MAX_DURATION:
        named = [f'{name} {value!r}' for name, value in (
            ('max_angular_velocity', limits.velocity),
            ('max_angular_acceleration', limits.acceleration),
            ('max_angular_jerk', limits.jerk)) if value > 0]
        if limits.speed < math.inf or limits.speed_rate < math.inf:
            named.append('the angle limits')
        raise ValueError(f'{" and ".join(named)} need a duration of {total:.6g} s for this'
                         f' path, more than {MAX_DURATION:g} s: raise them')
    # Slowing by c divides s' by c, s'' and alpha by c^2, the jerk by c^3.
    speed, acceleration = speed / factor, acceleration / factor**2
    omega, alpha = omega / factor, alpha / factor**2
    return Timed(tau[:n] * factor, s[:n], speed[:n], acceleration[:n], omega[:n], alpha[:n],
                 total, largest_norm(omega),
                 largest_norm(alpha),
                 0.0 if jerk is None else largest_norm(jerk)
                 / factor**3, float(np.max(np.abs(speed))), float(np.max(np.abs(acceleration))))


def _unit_rates(rates: Rates, name: str, u: np.ndarray):
    """Return s, s', s'', omega and alpha (chain rule) at normalized times u, for T = 1."""
    s, speed, acceleration = profile(name, u)
    omega, alpha = rates(s)
    if name == 'linear':  # s' = 1 and s'' = 0: the chain rule leaves the rates as they are
        return s, speed, acceleration, omega, alpha
    alpha = alpha * (speed * speed)[:, None] + omega * acceleration[:, None]
    return s, speed, acceleration, omega * speed[:, None], alpha
