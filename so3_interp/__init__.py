"""
so3_interp: straight lines in rotation parameterizations against the SO(3) geodesic.

The layers, each a subpackage that imports only from those before it: ``rotations`` ->
``paths`` -> ``comparison`` -> ``trajectory`` -> ``planner`` (one request, one plan) and
``study`` (random pairs).  The adapters ``cli`` (the ``so3-interp`` command) and ``ros`` (the
ROS 2 node) sit on top; nothing imports them.  The names below are the public Python API.
"""

from .comparison import Candidate, compare, Comparison, PARAMETERIZATIONS
from .paths import COMBINATIONS, distance, geodesic, NORMS, path_length, sample_times, TRANSITIONS
from .planner import Plan, plan, PlanRequest
from .rotations import (axis_angle_from_matrix, check_rotation, elementary, euler_to_matrix, exp,
                        gimbal_family, gimbal_lock, GimbalLock, log, matrix_from_axis_angle,
                        matrix_from_quaternion, matrix_to_euler, project_to_so3,
                        quaternion_from_matrix, relative_angle, SEQUENCES)

__all__ = [
    'axis_angle_from_matrix', 'Candidate', 'check_rotation', 'COMBINATIONS', 'compare',
    'Comparison', 'distance', 'elementary', 'euler_to_matrix', 'exp', 'geodesic',
    'gimbal_family', 'gimbal_lock', 'GimbalLock', 'log', 'matrix_from_axis_angle',
    'matrix_from_quaternion', 'matrix_to_euler', 'NORMS', 'PARAMETERIZATIONS', 'path_length',
    'plan', 'Plan', 'PlanRequest', 'project_to_so3', 'quaternion_from_matrix',
    'relative_angle', 'sample_times', 'SEQUENCES', 'TRANSITIONS',
]
