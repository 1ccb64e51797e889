"""
What the node adds to a plan besides messages: its frame, its stamps and the stream schedule.

ROS-free, so the rules are tested without rclpy; times are integer nanoseconds.
"""

from typing import List, Optional, Tuple

import numpy as np

from ..planner import Plan

#: The realtime stream never waits less than this between wake-ups (s); a wake-up
#: publishes every sample that is due, so a faster sample rate still ends on time.
MIN_TICK = 0.001
NS_PER_S = 1_000_000_000


def resolve_frame(start: str, goal: str, default: str) -> Tuple[str, Optional[str]]:
    """
    Return the frame of the answer and None, or ``('', reason)`` if the frames differ.

    A request's frame is that of its start, else that of its goal, else ``default``.
    """
    if start and goal and start != goal:
        return '', f'start frame {start!r} and goal frame {goal!r} differ'
    return start or goal or default, None


def refusal(reason: str) -> Plan:
    """Refuse with ``reason``, as the planner does: level ERROR, no samples."""
    return Plan(level='ERROR', message=reason, report=(('error', reason),))


def start_time(sec: int, nanosec: int, now_ns: int) -> int:
    """Return t0 in ns: the request's start stamp if it is set (nonzero), else now."""
    return sec * NS_PER_S + nanosec or now_ns


def stamps(t0_ns: int, t: np.ndarray, duration: float) -> Tuple[List[int], List[int]]:
    """Return the stamps t0 + t_i * duration as two lists of ints: seconds, nanoseconds."""
    ns = t0_ns + np.round(np.asarray(t, dtype=np.float64) * (duration * NS_PER_S)).astype(
        np.int64)
    return (ns // NS_PER_S).tolist(), (ns % NS_PER_S).tolist()


class Schedule:
    """
    Which samples of a realtime stream are due: sample i at t_i * duration after the start.

    :meth:`due` hands out each index once, in order; :meth:`until_next` says how long to
    wait for the next one.
    """

    def __init__(self, t: np.ndarray, duration: float) -> None:
        self._offsets = np.asarray(t, dtype=np.float64) * duration
        self._next = 0

    def due(self, elapsed: float) -> range:
        """Return the indices not yet handed out whose time is at most ``elapsed`` seconds."""
        last = int(np.searchsorted(self._offsets, elapsed + 1e-9, side='right'))
        start, self._next = self._next, max(self._next, last)
        return range(start, self._next)

    def until_next(self, elapsed: float) -> float:
        """Return the seconds from ``elapsed`` to the next sample's time, at least MIN_TICK."""
        if self.done:
            return MIN_TICK
        return max(float(self._offsets[self._next]) - elapsed, MIN_TICK)

    @property
    def done(self) -> bool:
        """Whether every index has been handed out."""
        return self._next >= len(self._offsets)
