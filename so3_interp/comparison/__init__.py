"""
Comparison: every candidate straight line between two orientations, measured and ranked.

Built on :mod:`so3_interp.paths`.  ``candidates`` (the 32-candidate table of an Euler sequence,
2 x 2 solution-set transitions times 8 short/long combinations, or the one line of the other
parameterizations, and the best of them), ``lock_search`` (the best member of a gimbal-locked
end's one-parameter family, per combination), and ``near_lock`` (an end within
``lock_tolerance`` of a lock is handled as locked), and ``piecewise`` (the best piecewise line
through K >= 2 waypoints, the Euler choice by dynamic programming over the waypoints' sets,
its segments compared together by ``batched``).
"""

from .candidates import Candidate, compare, Comparison, PARAMETERIZATIONS
from .near_lock import LOCK_TOLERANCE
from .piecewise import best_piecewise, Piecewise

__all__ = ['best_piecewise', 'Candidate', 'compare', 'Comparison', 'LOCK_TOLERANCE',
           'PARAMETERIZATIONS', 'Piecewise']
