"""The geodesic (shortest) curve R_a Rot(v, t theta) between two rotations (thesis 3.38-3.39)."""

from functools import lru_cache
import math

import numpy as np

from ..rotations.axis_angle import log_rotation, rodrigues
from ..rotations.matrices import check_rotation, from_entries, vector_norm
from ..rotations.quaternions import matrix_from_quaternion, quaternion_from_rotation
from ..rotations.validation import as_float_array, Number

#: The most samples of one path, a guard against a mistyped count that would fill memory.
MAX_SAMPLES = 100_000
#: What a sample count N is: an integer in [2, MAX_SAMPLES], both ends of the path included.
SAMPLES = Number(2, MAX_SAMPLES, integer=True)
#: Boundaries whose relative angle is within this of pi are antipodal: two geodesics
#: (axes v and -v) are equally short, and the one :func:`so3_interp.rotations.axis_angle.log` picks
#: is used.
ANTIPODAL_TOL = 1e-9


def sample_times(samples: int) -> np.ndarray:
    """Return the thesis's sample times t_i = i / (N - 1), i = 0 ... N - 1 (N in SAMPLES)."""
    return _grid(SAMPLES.check(samples, 'samples')).copy()


@lru_cache(maxsize=64)
def _grid(samples: int) -> np.ndarray:
    # Kept, as linspace costs a small plan more than the copy the caller gets.
    return np.linspace(0.0, 1.0, samples)


def relative_rotation_vector(start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Return theta * v (..., 3) of R_a^T R_b: the body-frame motion from ``start`` to ``goal``."""
    return log_rotation(np.swapaxes(start, -1, -2) @ goal)


def is_antipodal(rotation_vector: np.ndarray) -> np.ndarray:
    """Flag where the relative angle is pi (within ANTIPODAL_TOL): the geodesic is not unique."""
    return vector_norm(rotation_vector) >= np.pi - ANTIPODAL_TOL


def geodesic_path(start: np.ndarray, rotation_vector: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Sample start Rot(v, t theta) as (..., N, 3, 3) for validated arrays; no checks."""
    if start.ndim == 2 and rotation_vector.ndim == 1:
        # One geodesic, as a plan of two orientations has: through its quaternions, in a
        # third of the numpy calls of the entries (equal to rounding).
        return matrix_from_quaternion(geodesic_quaternions(quaternion_from_rotation(start),
                                                           rotation_vector, t))
    return from_entries(geodesic_entries(start, rotation_vector, t))


def geodesic_entries(start: np.ndarray, rotation_vector: np.ndarray,
                     t: np.ndarray) -> np.ndarray:
    """Do :func:`geodesic_path` entry-first, as (9, ..., N) (see ``from_entries``)."""
    lead = rotation_vector.shape[:-1]
    steps = np.stack(rodrigues(rotation_vector[..., None, :] * t[:, None]), axis=-2)
    # Rows of all N steps side by side: one 3 x 3 by 3 x 3N product per geodesic, not N.
    entries = start @ steps.reshape(lead + (3, 3 * t.size))
    return np.moveaxis(entries.reshape(lead + (9, t.size)), -2, 0)


def geodesic_quaternions(start: np.ndarray, rotation_vector: np.ndarray,
                         t: np.ndarray) -> np.ndarray:
    """
    Sample :func:`geodesic_path` as unit quaternions (N, 4) (x, y, z, w): q_a exp(t r / 2).

    ``start`` is a unit quaternion (4,) of the start matrix, ``rotation_vector`` r (3,);
    sample 0 is ``start`` itself and the samples follow it without sign jumps (slerp).
    """
    # np.linalg.norm's value for one vector, without its cost in a small plan.
    angle = math.sqrt(float(rotation_vector.dot(rotation_vector)))
    half = 0.5 * t * angle
    steps = np.empty((t.size, 4))
    # sin(t theta / 2) r / theta: r / theta is the unit axis, exact as theta -> 0.
    steps[:, :3] = (np.sin(half)[:, None] * (rotation_vector / angle) if angle > 0.0
                    else 0.0)
    steps[:, 3] = np.cos(half)
    x, y, z, w = start.tolist()
    # Rows of left multiplication by q_a: one product for all N samples.
    left = np.array([[w, -z, y, x], [z, w, -x, y], [-y, x, w, z], [-x, -y, -z, w]])
    return steps @ left.T


def geodesic(start, goal, t) -> np.ndarray:
    """
    Sample the geodesic from ``start`` to ``goal`` (..., 3, 3) at t (N,): (..., N, 3, 3).

    Identical boundaries give a constant path; antipodal ones follow the deterministic
    axis of :func:`so3_interp.rotations.axis_angle.log` (see :func:`is_antipodal`).
    """
    start = check_rotation(start, 'start')
    goal = check_rotation(goal, 'goal')
    t = as_float_array(t, 't')
    if t.ndim != 1:
        raise ValueError(f't must be one-dimensional, got shape {t.shape}')
    return geodesic_path(start, relative_rotation_vector(start, goal), t)
