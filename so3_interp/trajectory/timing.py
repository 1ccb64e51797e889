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
from typing import Callable, Tuple

import numpy as np

from ..rotations.validation import choice, Number

PROFILES = ('linear', 'cubic', 'quintic', 'trapezoidal')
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


def profile(name: str, u: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return sigma, sigma', sigma'' of profile ``name`` at normalized times u in [0, 1]."""
    choice(name, 'timing', PROFILES)
    u = np.asarray(u, dtype=np.float64)
    if name == 'linear':
        return u, np.ones_like(u), np.zeros_like(u)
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
              max_angular_velocity: float = 0.0, max_angular_acceleration: float = 0.0) -> Timed:
    """
    Time a path whose rates in s are ``rates(s)`` under profile ``name``, sampled at t_i T.

    ``t`` are the normalized sample times (N,) in [0, 1]; T is ``duration``, or longer where
    a limit (rad/s, rad/s^2; 0: none) needs it.  An acceleration limit with ``linear`` is a
    ValueError: its speed steps at both ends, which no duration bounds.
    """
    choice(name, 'timing', PROFILES)
    if name == 'linear' and max_angular_acceleration > 0:
        raise ValueError(f'max_angular_acceleration {max_angular_acceleration!r} needs a'
                         ' timing that starts and stops at rest (cubic, quintic or'
                         ' trapezoidal): linear steps its velocity at both ends')
    n = t.size
    limited = max_angular_velocity > 0 or max_angular_acceleration > 0
    u = np.concatenate([t, _corners(), np.linspace(0.0, 1.0, COARSE_GRID)]) if limited else t
    s, speed, acceleration, omega, alpha = _unit_rates(rates, name, u)
    if limited:
        cell = 1.0 / (COARSE_GRID - 1)
        local = np.clip(np.concatenate([
            u[np.argmax(np.linalg.norm(rate, axis=-1))] + np.linspace(-cell, cell, LOCAL_GRID)
            for rate in (omega, alpha)]), 0.0, 1.0)
        refined = _unit_rates(rates, name, local)
        omega = np.concatenate([omega, refined[3]])
        alpha = np.concatenate([alpha, refined[4]])
    total = shortest_duration(float(np.max(np.linalg.norm(omega, axis=-1))),
                              float(np.max(np.linalg.norm(alpha, axis=-1))), duration,
                              max_angular_velocity, max_angular_acceleration)
    # T scales the rates at T = 1; the peaks are taken after scaling, as the samples are.
    omega = omega / total
    alpha = alpha / total**2
    return Timed(t * total, s[:n], speed[:n] / total, acceleration[:n] / total**2,
                 omega[:n], alpha[:n], total, float(np.max(np.linalg.norm(omega, axis=-1))),
                 float(np.max(np.linalg.norm(alpha, axis=-1))))


def _unit_rates(rates: Rates, name: str, u: np.ndarray):
    """Return s, s', s'', omega and alpha (chain rule) at normalized times u, for T = 1."""
    s, speed, acceleration = profile(name, u)
    omega, alpha = rates(s)
    alpha = alpha * (speed * speed)[:, None] + omega * acceleration[:, None]
    return s, speed, acceleration, omega * speed[:, None], alpha
