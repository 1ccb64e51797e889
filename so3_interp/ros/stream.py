"""
The realtime stream: a thread of its own publishes each sample when it falls due.

Needs rclpy only for its clock and context.  The executor's threads would hold a sample back
for as long as a callback of the same thread runs (the lock search's 9 ms at N = 100, seconds
for 100,000 samples); here only the GIL is shared.
"""

import _thread
import threading
from typing import Callable, Optional

from rclpy.clock import Clock
from rclpy.context import Context

from .schedule import NS_PER_S, Schedule


class Stream:
    """
    Publish sample i at tau_i after the start, from a thread of its own, until done or stopped.

    ``publish(indices)`` builds and publishes the samples ``indices`` (a range), those due at
    one wake-up, so each message is made when it is due; what it reads must stay as it is
    until :meth:`stop` has returned.

    The start is now, or ``start`` (ns, on ``clock``): a goal's stream starts at its takeover
    time.  A stream that takes over from ``after`` publishes nothing before ``after`` has
    ended, so that a subscriber gets the samples in the order of their stamps even where the
    older stream runs late; :meth:`stop` stops ``after`` too.
    """

    def __init__(self, schedule: Schedule, clock: Clock, publish: Callable[[range], None],
                 context: Context, start: Optional[int] = None,
                 after: Optional['Stream'] = None) -> None:
        self._schedule, self._clock, self._publish = schedule, clock, publish
        self._context = context
        # The schedule is read by the thread and held, resumed or ended by the channel.
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._stopped = False
        self._after = after
        self._started = clock.now().nanoseconds if start is None else start
        self._ended = threading.Event()
        # Not threading.Thread: its start() waits until the new thread runs, which needs the
        # GIL from this one, 0.2 ms at the median and up to 5 ms (measured, switch interval
        # 0.5 ms), on a goal's way to its takeover; this one returns at once (0.02 ms).  Such
        # a thread is a daemon, as the stream's always was.
        _thread.start_new_thread(self._main, ())

    def _main(self) -> None:
        try:
            self._run()
        finally:
            self._ended.set()

    def _elapsed(self) -> float:
        return (self._clock.now().nanoseconds - self._started) / NS_PER_S

    def _run(self) -> None:
        after = self._after
        if after is not None:
            after.join()
            self._after = None  # a chain of goals' streams is not kept alive through this
        schedule = self._schedule
        while True:
            self._wake.clear()
            with self._lock:
                if self._stopped:
                    return
                indices = schedule.due(self._elapsed())
            try:
                self._publish(indices)
            except Exception:
                if self._context.ok():
                    raise
                return  # Ctrl-C or SIGTERM shut the context down under the stream
            with self._lock:
                if schedule.done:
                    return
                # Held: nothing is due until the channel resumes or ends the schedule.
                wait = None if schedule.held else schedule.until_next(self._elapsed())
            self._wake.wait(wait)

    def hold(self, index: int) -> None:
        """Publish no sample from ``index`` on until :meth:`resume` or :meth:`end`."""
        with self._lock:
            self._schedule.hold(index)
        self._wake.set()

    def resume(self) -> None:
        """Undo :meth:`hold`: go on as if it had not been held (none is lost)."""
        with self._lock:
            self._schedule.resume()
        self._wake.set()

    def end(self) -> None:
        """Make :meth:`hold` final: end once every sample before the held one is published."""
        with self._lock:
            self._schedule.end()
        self._wake.set()

    def join(self) -> None:
        """Return when the thread has ended (done, ended or stopped)."""
        self._ended.wait()

    def stop(self) -> None:
        """Stop publishing, and the stream taken over from; return when both have ended."""
        with self._lock:
            self._stopped = True
        self._wake.set()
        after = self._after
        if after is not None:
            after.stop()
        self._ended.wait()
