"""
Paths: curves in SO(3) sampled on t in [0, 1], and how far one lies from another.

Built on :mod:`so3_interp.rotations`.  ``geodesic`` (the shortest rotation, the reference),
``lines`` (straight lines in Euler angles with their short/long combinations and solution-set
transitions, in rotation vectors, and normalized lines in quaternions), and ``metrics`` (the
norms of R(t_i) - R_geo(t_i) and the length along SO(3)).
"""

from .geodesic import geodesic, sample_times
from .lines import COMBINATIONS, quaternion_line, rotation_vector_line, TRANSITIONS
from .metrics import distance, NORMS, path_length

__all__ = [
    'COMBINATIONS', 'distance', 'geodesic', 'NORMS', 'path_length', 'quaternion_line',
    'rotation_vector_line', 'sample_times', 'TRANSITIONS',
]
