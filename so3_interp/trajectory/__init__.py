"""
Trajectory: a compared path in time, with its angular velocity and acceleration.

Built on :mod:`so3_interp.comparison`.  ``timing`` (the profiles s(tau) ``linear``, ``cubic``,
``quintic``, ``trapezoidal`` and ``optimal``, and the shortest duration under velocity,
acceleration, jerk and joint limits), ``optimal`` (the time-optimal law s(tau) of any path
under those limits), ``rates`` (the analytic omega and alpha of every kind of path, fixed
frame), ``spline`` (the C2 cubic spline on SO(3) through K >= 2 waypoints, as scipy's) and
``through`` (a piecewise path or the spline through waypoints in time) and ``online`` (the
motion from a moving start to rest at a goal, in the rotation-vector chart at the start).
"""

from .optimal import Limits, optimal_law, seven_phase
from .rates import candidate_path, candidate_rates
from .spline import RotationSpline
from .through import Through, time_piecewise, time_spline
from .timing import profile, PROFILES, time_path, Timed

__all__ = ['candidate_path', 'candidate_rates', 'Limits', 'optimal_law', 'profile', 'PROFILES',
           'RotationSpline', 'seven_phase', 'Through', 'time_path', 'time_piecewise',
           'time_spline', 'Timed']
