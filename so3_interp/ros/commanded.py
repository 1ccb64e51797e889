"""
The commanded state of a channel: where its latest plan has the orientation at any time.

ROS-free, so the rules are tested without rclpy; times are integer nanoseconds on the node's
clock, the plan's stamps (:func:`~so3_interp.ros.schedule.stamp_times`).  Every served plan of
a channel, from ``~/interpolate``, ``~/waypoints`` or ``~/goal``, becomes its commanded
motion; a goal is planned from the state of that motion at its takeover time.  The state
follows the clock whatever the ``stream`` parameter is: it is the plan's, not what was sent.
"""

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from .schedule import NS_PER_S, stamp_text
from ..planner import Plan
from ..rotations.quaternions import normalize_quaternion

#: A goal takes over the motion this long (s) after its planning starts: its plan's first
#: sample is the commanded state then, so the plan must be ready, and its stream started, by
#: that time, or the stream has a gap there (the old stream is held at the takeover, the new
#: one catches up at once).  It covers the planning (plan() of 100 samples, the online
#: timing: about 1 ms) and the filling of the samples with room for a loaded machine; longer
#: would only delay every goal's motion by as much.
TAKEOVER_LEAD = 0.003
#: How much longer than the longest of its last RECENT_PLANS planning times a channel's lead
#: is, where that is longer than TAKEOVER_LEAD, and the longest lead (s).
LEAD_FACTOR = 1.5
RECENT_PLANS = 20
MAX_LEAD = 0.05
#: Below this angle (rad, between the two quaternions as 4-vectors) slerp is the normalized
#: linear interpolation: the same to rounding, and sin(angle) is not divided by.
_SLERP_LINEAR = 1e-9


@dataclass(frozen=True)
class State:
    """The commanded motion at one time: orientation, rates (fixed frame) and position."""

    orientation: np.ndarray  # (4,) x, y, z, w, unit
    angular_velocity: np.ndarray  # (3,) rad/s
    angular_acceleration: np.ndarray  # (3,) rad/s^2
    position: np.ndarray  # (3,) m

    @property
    def moving(self) -> bool:
        """Whether a rate is not zero: only a plan that can start moving can go on from it."""
        return bool(np.any(self.angular_velocity) or np.any(self.angular_acceleration))


def at_rest(orientation: Sequence[float], position: Sequence[float] = (0.0, 0.0, 0.0)
            ) -> State:
    """Return the state at rest at ``orientation`` (normalized) and ``position``."""
    return State(normalize_quaternion(orientation, 'orientation'), np.zeros(3), np.zeros(3),
                 np.array(position, dtype=np.float64))


def takeover_time(now: int, recent: Sequence[float] = ()) -> int:
    """
    Return the takeover time (ns) of a goal whose planning starts at ``now`` (ns).

    TAKEOVER_LEAD after it, or LEAD_FACTOR times the longest of the channel's ``recent``
    planning times (s) where that is longer, up to MAX_LEAD: a plan that is not ready by the
    takeover leaves a gap in the stream, its first samples late.
    """
    lead = min(max(TAKEOVER_LEAD, LEAD_FACTOR * max(recent, default=0.0)), MAX_LEAD)
    return now + round(lead * NS_PER_S)


def slerp(a: np.ndarray, b: np.ndarray, fraction: float) -> np.ndarray:
    """
    Return the unit quaternion ``fraction`` of the way from ``a`` to ``b`` along the arc.

    The angle is taken from the chord (``2 atan2(|a - b|, |a + b|)``), which stays exact for
    the small angles between a plan's neighbouring samples, where ``arccos(a . b)`` loses
    half the digits.  ``a`` and ``b`` are not flipped into one hemisphere: a plan's samples
    already are, and the result keeps their sign.
    """
    angle = 2.0 * math.atan2(float(np.linalg.norm(a - b)), float(np.linalg.norm(a + b)))
    if angle < _SLERP_LINEAR:
        q = (1.0 - fraction) * a + fraction * b
    else:
        q = (math.sin((1.0 - fraction) * angle) * a + math.sin(fraction * angle) * b) \
            / math.sin(angle)
    return q / np.linalg.norm(q)


class Commanded:
    """
    The latest served plan of a channel and the times of its samples: the state at any time.

    Before the first sample, the state is the first sample's (a goal's plan starts moving);
    after the last, the last sample at rest; between two samples, the orientation is their
    slerp and the rates and the position their linear interpolation.  Before any plan it is
    the ``initial`` orientation given to :meth:`state`, at rest at position 0.
    """

    def __init__(self) -> None:
        self._plan: Optional[Plan] = None
        self._times = np.zeros(0, dtype=np.int64)
        self._frame: Optional[str] = None

    def follow(self, result: Plan, times: np.ndarray, frame: str) -> None:
        """Make ``result``, its samples stamped ``times`` (ns) in ``frame``, the motion."""
        self._plan, self._times, self._frame = result, np.asarray(times, dtype=np.int64), frame

    @property
    def frame(self) -> Optional[str]:
        """Return the frame of the latest plan, or None before any."""
        return self._frame

    def state(self, t: int, initial: Sequence[float]) -> State:
        """Return the state at ``t`` (ns); ``initial`` is the orientation before any plan."""
        result, times = self._plan, self._times
        if result is None:
            return at_rest(initial)
        if t <= times[0]:
            return self._sample(0)
        if t >= times[-1]:
            return at_rest(result.quaternions[-1], result.positions[-1])
        # times[i] <= t < times[i + 1], so the two stamps differ.
        i = int(np.searchsorted(times, t, side='right')) - 1
        fraction = (t - int(times[i])) / (int(times[i + 1]) - int(times[i]))

        def between(values: np.ndarray) -> np.ndarray:
            return (1.0 - fraction) * values[i] + fraction * values[i + 1]

        return State(slerp(result.quaternions[i], result.quaternions[i + 1], fraction),
                     between(result.angular_velocity), between(result.angular_acceleration),
                     between(result.positions))

    def _sample(self, index: int) -> State:
        result = self._plan
        return State(result.quaternions[index].copy(), result.angular_velocity[index].copy(),
                     result.angular_acceleration[index].copy(), result.positions[index].copy())


def numbers_text(values: Sequence[float]) -> str:
    """Write numbers as a report row does: full precision, separated by spaces."""
    return ' '.join(repr(float(value)) for value in values)


def takeover_rows(takeover: int, state: State) -> Tuple[Tuple[str, str], ...]:
    """Return a goal report's rows of its takeover at ``takeover`` (ns) from ``state``."""
    return (('takeover_time', stamp_text(*divmod(takeover, NS_PER_S))),
            ('takeover_orientation', numbers_text(state.orientation)),
            ('takeover_angular_velocity', numbers_text(state.angular_velocity)),
            ('takeover_angular_acceleration', numbers_text(state.angular_acceleration)))
