"""
Paths: curves in SO(3) sampled on t in [0, 1], and how far one lies from another.

Built on :mod:`so3_interp.rotations`.  ``geodesic`` (the shortest rotation, the reference),
``lines`` (straight lines in Euler angles with their short/long combinations and solution-set
transitions, in rotation vectors, and normalized lines in quaternions), and ``metrics`` (the
norms of R(t_i) - R_geo(t_i) and the length along SO(3)), and ``waypoints`` (K >= 2
waypoints: their knot times, the samples of each segment, the piecewise geodesic).
"""

from .geodesic import geodesic, sample_times
from .lines import COMBINATIONS, quaternion_line, rotation_vector_line, TRANSITIONS
from .metrics import distance, NORMS, path_length
from .waypoints import (Grid, knot_times, piecewise_geodesic, piecewise_geodesic_quaternions,
                        sample_grid, segment_samples)

__all__ = [
    'COMBINATIONS', 'distance', 'geodesic', 'Grid', 'knot_times', 'NORMS', 'path_length',
    'piecewise_geodesic', 'piecewise_geodesic_quaternions', 'quaternion_line',
    'rotation_vector_line', 'sample_grid', 'sample_times', 'segment_samples', 'TRANSITIONS',
]
