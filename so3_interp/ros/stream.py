"""
The realtime stream: a thread of its own publishes each sample when it falls due.

Needs rclpy only for its clock and context.  The executor's threads would hold a sample back
for as long as a callback of the same thread runs (the lock search's 9 ms at N = 100, seconds
for 100,000 samples); here only the GIL is shared.
"""

import threading
from typing import Callable

from rclpy.clock import Clock
from rclpy.context import Context

from .schedule import NS_PER_S, Schedule


class Stream:
    """
    Publish sample i at tau_i after the start, from a thread of its own, until done or stopped.

    ``publish(indices)`` builds and publishes the samples ``indices`` (a range), those due at
    one wake-up, so each message is made when it is due; what it reads must stay as it is
    until :meth:`stop` has returned.
    """

    def __init__(self, schedule: Schedule, clock: Clock, publish: Callable[[range], None],
                 context: Context) -> None:
        self._schedule, self._clock, self._publish = schedule, clock, publish
        self._context = context
        self._stopped = threading.Event()
        self._started = clock.now().nanoseconds
        self._thread = threading.Thread(target=self._run, name='so3_interp stream',
                                        daemon=True)
        self._thread.start()

    def _elapsed(self) -> float:
        return (self._clock.now().nanoseconds - self._started) / NS_PER_S

    def _run(self) -> None:
        schedule = self._schedule
        while True:
            indices = schedule.due(self._elapsed())
            if self._stopped.is_set():
                return
            try:
                self._publish(indices)
            except Exception:
                if self._context.ok():
                    raise
                return  # Ctrl-C or SIGTERM shut the context down under the stream
            if schedule.done or self._stopped.wait(schedule.until_next(self._elapsed())):
                return

    def stop(self) -> None:
        """Stop publishing; return when the thread has ended."""
        self._stopped.set()
        self._thread.join()
