"""
Rotations: the representations of SO(3) and the conversions between them.

The bottom layer; it imports nothing else of the package.  One module per representation:
``sequences`` (the 12 Euler/RPY sequences), ``matrices`` (elementary rotations, the rotation
check, projection, the angle between rotations), ``euler`` (angles to matrices, both solution
sets, gimbal locks and their families), ``quaternions`` (x, y, z, w), ``axis_angle``
(rotation vectors, exp and log), and ``validation`` (the argument checks every layer uses).
"""

from .axis_angle import axis_angle_from_matrix, exp, log, matrix_from_axis_angle
from .euler import euler_to_matrix, gimbal_family, gimbal_lock, GimbalLock, matrix_to_euler
from .matrices import check_rotation, elementary, project_to_so3, relative_angle
from .quaternions import matrix_from_quaternion, quaternion_from_matrix
from .sequences import SEQUENCES

__all__ = [
    'axis_angle_from_matrix', 'check_rotation', 'elementary', 'euler_to_matrix', 'exp',
    'gimbal_family', 'gimbal_lock', 'GimbalLock', 'log', 'matrix_from_axis_angle',
    'matrix_from_quaternion', 'matrix_to_euler', 'project_to_so3', 'quaternion_from_matrix',
    'relative_angle', 'SEQUENCES',
]
