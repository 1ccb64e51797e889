"""Axis-angle (Rodrigues, thesis 2.9 and 3.33-3.37) and rotation vectors: exp and log of SO(3)."""

import math
from typing import Tuple

import numpy as np

from .matrices import check_rotation, vector_norm
from .quaternions import quaternion_from_rotation
from .validation import as_float_array, describe

#: The axis reported for the identity, where any axis is valid.
DEFAULT_AXIS = np.array([1.0, 0.0, 0.0])


def exp(rotation_vector) -> np.ndarray:
    """
    Rotation matrices (..., 3, 3) of rotation vectors theta * v (..., 3) (Rodrigues).

    The coefficients sin(t)/t and (1 - cos t)/t^2 are evaluated through sinc, which keeps
    them exact as t -> 0.
    """
    r = as_float_array(rotation_vector, 'rotation_vector', (3,))
    return np.stack(rodrigues(r), axis=-1).reshape(r.shape[:-1] + (3, 3))


def rodrigues(r: np.ndarray) -> list:
    """Return :func:`exp` of validated rotation vectors (..., 3) as its 9 row-major entries."""
    theta = vector_norm(r)
    a = np.sinc(theta / np.pi)
    b = 0.5 * np.sinc(theta / (2 * np.pi)) ** 2
    c = np.cos(theta)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    ax, ay, az = a * x, a * y, a * z
    bxy, bxz, byz = b * (x * y), b * (x * z), b * (y * z)
    # cos(t) I + sin(t)/t K + (1 - cos t)/t^2 r r^T, the rotation-vector form of (2.9),
    # entry by entry, so numpy loops over the vectors rather than over 3 x 3 blocks.
    return [c + b * (x * x), bxy - az, ay + bxz,
            az + bxy, c + b * (y * y), byz - ax,
            bxz - ay, ax + byz, c + b * (z * z)]


def log(matrix) -> np.ndarray:
    """
    Rotation vectors theta * v (..., 3) with theta in [0, pi] of rotation matrices.

    Goes through the unit quaternion (w >= 0): theta = 2 atan2(|xyz|, w) is accurate near
    0 and near pi alike.  At exactly pi the axis sign is the quaternion's canonical one (its
    first nonzero component positive); its relative signs come from the off-diagonal terms.
    A matrix that is not a rotation is a ValueError.
    """
    return log_rotation(check_rotation(matrix, 'matrix'))


def log_rotation(m: np.ndarray) -> np.ndarray:
    """Do :func:`log` for float64 rotations (..., 3, 3) already checked."""
    q = quaternion_from_rotation(m)
    if q.ndim == 1:  # one rotation: Python floats, as quaternion_from_rotation says why
        return np.array(_one_log(*q.tolist()))
    vec, w = q[..., :3], q[..., 3]
    s = vector_norm(vec)
    theta = 2.0 * np.arctan2(s, w)
    # theta / s -> 2 / w as s -> 0; w >= 0 and w = 1 there, so the switch is smooth.
    scale = np.where(s > 1e-8, theta / np.where(s > 1e-8, s, 1.0), 2.0 / np.maximum(w, 1e-300))
    r = scale[..., None] * vec
    # A half turn must not come out one rounding step longer than pi.
    length = vector_norm(r, keepdims=True)
    return np.where(length > np.pi, r * (np.nextafter(np.pi, 0.0) / np.maximum(length, np.pi)),
                    r)


def _one_log(x: float, y: float, z: float, w: float) -> tuple:
    """Return :func:`log_rotation` of one unit quaternion, w >= 0, by the same operations."""
    s = math.sqrt(x * x + y * y + z * z)
    theta = 2.0 * math.atan2(s, w)
    scale = theta / s if s > 1e-8 else 2.0 / max(w, 1e-300)
    r = scale * x, scale * y, scale * z
    length = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    if length > math.pi:
        factor = math.nextafter(math.pi, 0.0) / length
        return tuple(v * factor for v in r)
    return r


def axis_angle_from_matrix(matrix) -> Tuple[np.ndarray, np.ndarray]:
    """Return unit axes (..., 3) and angles (...,) in [0, pi]; the identity gets DEFAULT_AXIS."""
    r = log(matrix)
    theta = vector_norm(r)
    safe = np.where(theta > 0, theta, 1.0)[..., None]
    axis = np.where(theta[..., None] > 0, r / safe, DEFAULT_AXIS)
    return axis, np.minimum(theta, np.pi)


def matrix_from_axis_angle(axis, angle) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of unit axes (..., 3) by angles (...) (thesis 3.13)."""
    axis = as_float_array(axis, 'axis', (3,))
    angle = as_float_array(angle, 'angle')
    norm = vector_norm(axis)
    if np.any(np.abs(norm - 1.0) > 1e-6):
        raise ValueError(f'axis must have unit length, got {describe(axis)}')
    return exp(axis / norm[..., None] * angle[..., None])
