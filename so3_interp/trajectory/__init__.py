"""
Trajectory: a compared path in time, with its angular velocity and acceleration.

Built on :mod:`so3_interp.comparison`.  ``timing`` (the profiles s(tau) ``linear``, ``cubic``,
``quintic``, ``trapezoidal``, and the shortest duration under velocity and acceleration
limits) and ``rates`` (the analytic omega and alpha of every kind of path, fixed frame).
"""

from .rates import candidate_path, candidate_rates
from .timing import profile, PROFILES, time_path, Timed

__all__ = ['candidate_path', 'candidate_rates', 'profile', 'PROFILES', 'time_path', 'Timed']
