"""
What the node adds to a plan besides messages: frames, stamps, knot times, the stream schedule.

ROS-free, so the rules are tested without rclpy; times are integer nanoseconds.
"""

from typing import List, Optional, Sequence, Tuple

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


def resolve_goal_frame(goal: str, motion: str) -> Tuple[str, Optional[str]]:
    """
    Return the frame of a ~/goal's plan and None, or ``('', reason)`` if the frames differ.

    The plan goes on from the current motion, so it is in that motion's frame, ``motion``; a
    goal whose frame is set must name it.
    """
    if goal and goal != motion:
        return '', f"goal frame {goal!r} and the current motion's frame {motion!r} differ"
    return motion, None


def resolve_path_frame(path: str, poses: Sequence[str], default: str
                       ) -> Tuple[str, Optional[str]]:
    """
    Return the frame of a ~/waypoints Path and None, or ``('', reason)`` if frames differ.

    The frame is the Path header's, else that of its poses, else ``default``; every pose
    whose frame is set must name that frame.
    """
    frame, owner = path, 'Path'
    for index, pose in enumerate(poses):
        if pose and frame and pose != frame:
            return '', f'pose {index} frame {pose!r} and {owner} frame {frame!r} differ'
        if pose and not frame:
            frame, owner = pose, f'pose {index}'
    return frame or default, None


def pose_times(stamps_ns: Sequence[int]) -> Tuple[Tuple[float, ...], Optional[str]]:
    """
    Return the knot times (s) that the poses' stamps give and None, or ``((), reason)``.

    Only if every stamp is set (nonzero) are they the knot times, relative to the first;
    they must then be strictly increasing.  Otherwise ``()``: the planner spaces the knots
    over the duration.
    """
    if not stamps_ns or not all(stamps_ns):
        return (), None
    for index in range(1, len(stamps_ns)):
        later, earlier = stamps_ns[index], stamps_ns[index - 1]
        if later <= earlier:
            return (), (f'pose stamps must be strictly increasing when all are set; pose'
                        f' {index} at {stamp_text(*divmod(later, NS_PER_S))} is not after'
                        f' pose {index - 1} at {stamp_text(*divmod(earlier, NS_PER_S))}')
    return tuple((ns - stamps_ns[0]) / NS_PER_S for ns in stamps_ns), None


def stamp_text(sec: int, nanosec: int) -> str:
    """Write a stamp as the report echoes it: ``sec.nanosec``, nanosec in 9 digits."""
    return f'{sec}.{nanosec:09d}'


def refusal(reason: str) -> Plan:
    """Refuse with ``reason``, as the planner does: level ERROR, no samples."""
    return Plan(level='ERROR', message=reason, report=(('error', reason),))


def start_time(sec: int, nanosec: int, now_ns: int) -> int:
    """Return t0 in ns: the request's start stamp if it is set (nonzero), else now."""
    return sec * NS_PER_S + nanosec or now_ns


def stamp_times(t0_ns: int, tau: np.ndarray) -> np.ndarray:
    """
    Return the stamps t0 + tau_i in ns, an int64 array.

    ``tau`` are a plan's own sample times (s), ``Plan.tau``: uniform for two orientations,
    segment by segment through waypoints.
    """
    return t0_ns + np.round(np.asarray(tau, dtype=np.float64) * NS_PER_S).astype(np.int64)


def split_stamps(ns: np.ndarray) -> Tuple[List[int], List[int]]:
    """Return stamps in ns (:func:`stamp_times`) as two lists of ints: seconds, nanoseconds."""
    return (ns // NS_PER_S).tolist(), (ns % NS_PER_S).tolist()


def stamps(t0_ns: int, tau: np.ndarray) -> Tuple[List[int], List[int]]:
    """Return the stamps t0 + tau_i as two lists of ints: seconds, nanoseconds."""
    return split_stamps(stamp_times(t0_ns, tau))


class Schedule:
    """
    Which samples of a realtime stream are due: sample i at tau_i after the start.

    ``tau`` are the plan's own sample times (s), ``Plan.tau``, so a plan whose segments are
    timed one by one streams at its own times.  :meth:`due` hands out each index
    once, in order; :meth:`until_next` says how long to wait for the next one.

    A goal that takes over the motion holds the schedule at the takeover (:meth:`hold`)
    before it is planned, then ends it there (:meth:`end`) if it is served, or lets it go on
    as if nothing had happened (:meth:`resume`) if it is refused.
    """

    def __init__(self, tau: np.ndarray) -> None:
        self._offsets = np.asarray(tau, dtype=np.float64)
        self._next = 0
        self._end = len(self._offsets)  # the schedule ends before this index
        self._held: Optional[int] = None  # nothing from this index on until resume or end

    def hold(self, index: int) -> None:
        """Hand out no index from ``index`` on, until :meth:`resume` or :meth:`end`."""
        self._held = index

    def resume(self) -> None:
        """Undo :meth:`hold`: hand out every index as if it had not been held."""
        self._held = None

    def end(self) -> None:
        """Make :meth:`hold` final: the schedule ends where it is held."""
        if self._held is not None:
            self._end = min(self._end, self._held)
            self._held = None

    def _stop(self) -> int:
        """Return the first index not to hand out now."""
        return self._end if self._held is None else min(self._end, self._held)

    def due(self, elapsed: float) -> range:
        """Return the indices not yet handed out whose time is at most ``elapsed`` seconds."""
        last = min(int(np.searchsorted(self._offsets, elapsed + 1e-9, side='right')),
                   self._stop())
        start, self._next = self._next, max(self._next, last)
        return range(start, self._next)

    def until_next(self, elapsed: float) -> float:
        """Return the seconds from ``elapsed`` to the next sample's time, at least MIN_TICK."""
        if self._next >= self._stop():
            return MIN_TICK
        return max(float(self._offsets[self._next]) - elapsed, MIN_TICK)

    @property
    def done(self) -> bool:
        """Whether every index up to the end has been handed out."""
        return self._next >= self._end

    @property
    def held(self) -> bool:
        """Whether the schedule waits at a :meth:`hold` for :meth:`resume` or :meth:`end`."""
        return not self.done and self._next >= self._stop()
