"""
The node's executor: quick callbacks on the spinning thread, long ones on a pool of threads.

rclpy's MultiThreadedExecutor hands every callback to a pool, which costs each small request a
thread handoff and the GIL going back and forth (0.4 to 0.75 ms a round trip, measured; see
doc/benchmarks.md).  Here a callback runs on the spinning thread unless ``slow(entity)`` says
it may take long; those go to the pool, so that they hold up neither the parameter services
nor the quick callbacks of other channels.  Callback groups keep their meaning: a mutually
exclusive group's callbacks never run at once, wherever they run.
"""

from concurrent.futures import Future, ThreadPoolExecutor, wait
from typing import Any, Callable, List, Optional, Tuple

from rclpy.context import Context
from rclpy.executors import (ConditionReachedException, Executor, ShutdownException,
                             TimeoutException)
from rclpy.task import Task


class HandoffExecutor(Executor):
    """Run a ready callback here, or on one of ``threads`` pool threads if ``slow(entity)``."""

    def __init__(self, threads: int, slow: Callable[[Any], bool], *,
                 context: Optional[Context] = None) -> None:
        super().__init__(context=context)
        self._slow = slow
        self._pool = ThreadPoolExecutor(threads, thread_name_prefix='so3_interp')
        self._handed: List[Tuple[Future, Task]] = []  # the pool's future of each task

    def spin_once(self, timeout_sec: Optional[float] = None) -> None:
        """Wait up to ``timeout_sec`` for one ready callback and run it, or hand it off."""
        try:
            handler, entity, _node = self.wait_for_ready_callbacks(timeout_sec)
        except (ShutdownException, TimeoutException, ConditionReachedException):
            pass
        else:
            if self._slow(entity):
                self._handed.append((self._pool.submit(handler), handler))
            else:
                handler()
                handler.result()  # raises what the callback raised
        ended = [pair for pair in self._handed if pair[0].done()]
        self._handed = [pair for pair in self._handed if not pair[0].done()]
        for _, task in ended:
            task.result()

    def finish(self, timeout_sec: float) -> None:
        """
        After the context has been shut down: wait up to ``timeout_sec`` for handed-off work.

        A callback cut short by the shutdown raises where its response can no longer be sent;
        that is the shutdown's doing, and is dropped here.
        """
        wait([future for future, _ in self._handed], timeout=timeout_sec)
        for _, task in self._handed:
            if task.done():
                task.exception()
        self._pool.shutdown(wait=False)
