"""Unit quaternions in ROS order (x, y, z, w), to and from rotation matrices."""

import numpy as np

from .matrices import check_rotation
from .validation import as_float_array, describe

#: A quaternion whose norm differs from 1 by more than this is reported as non-unit.
UNIT_TOL = 1e-6
#: Where 4 q_p (x, y, z, w) is among the terms of quaternion_from_matrix for pivot p:
#: 4 q_p^2 (0-3: x, y, z, w), then m10 + m01, m20 + m02, m21 + m12, m21 - m12, m02 - m20,
#: m10 - m01 (4-9).
_PIVOT_TERMS = np.array([[0, 4, 5, 7], [4, 1, 6, 8], [5, 6, 2, 9], [7, 8, 9, 3]])


def normalize_quaternion(q, name: str = 'quaternion') -> np.ndarray:
    """
    Return unit quaternions (..., 4); a zero one (largest component < 1e-12) is a ValueError.

    Dividing by the largest component first keeps huge quaternions from overflowing.
    """
    q = as_float_array(q, name, (4,))
    scale = np.max(np.abs(q), axis=-1, keepdims=True)
    if np.any(scale < 1e-12):
        raise ValueError(f'{name} has zero length and is no rotation: {describe(q)}')
    q = q / scale
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def matrix_from_quaternion(q) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of quaternions (..., 4) (x, y, z, w), normalized first."""
    x, y, z, w = np.moveaxis(normalize_quaternion(q, 'q'), -1, 0)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    rows = [1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)]
    return np.stack(rows, axis=-1).reshape(x.shape + (3, 3))


def quaternion_from_matrix(matrix) -> np.ndarray:
    """
    Convert rotation matrices (..., 3, 3) to unit quaternions (..., 4) (x, y, z, w), w >= 0.

    Picks, per matrix, the largest of 4w^2, 4x^2, 4y^2, 4z^2 as the pivot (Shepperd's
    method), so no division by a small number happens anywhere, including at 180 degrees.
    A matrix that is not a rotation is a ValueError.
    """
    return quaternion_from_rotation(check_rotation(matrix, 'matrix'))


def quaternion_from_rotation(m: np.ndarray) -> np.ndarray:
    """Do :func:`quaternion_from_matrix` for float64 rotations (..., 3, 3) already checked."""
    f = m.reshape(m.shape[:-2] + (9,))
    trace = f[..., 0] + f[..., 4] + f[..., 8]
    diag = np.concatenate([f[..., ::4], trace[..., None]], axis=-1)
    pivot = np.argmax(diag, axis=-1)
    sums = f[..., [3, 6, 7]] + f[..., [1, 2, 5]]  # m10 + m01, m20 + m02, m21 + m12
    diffs = f[..., [7, 2, 3]] - f[..., [5, 6, 1]]  # m21 - m12, m02 - m20, m10 - m01
    squares = 1 + 2 * diag[..., :3] - trace[..., None]
    terms = np.concatenate([squares, 1 + trace[..., None], sums, diffs], axis=-1)
    q = np.take_along_axis(terms, _PIVOT_TERMS[pivot], axis=-1)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return canonical_quaternion(q)


def canonical_quaternion(q: np.ndarray) -> np.ndarray:
    """
    Choose the sign of unit quaternions (..., 4) so that w >= 0.

    At w = 0 (180 degrees) the first nonzero of x, y, z is made positive, so one rotation
    always has one representative.
    """
    w = q[..., 3]
    first = np.take_along_axis(q[..., :3], np.argmax(q[..., :3] != 0, axis=-1)[..., None],
                               axis=-1)[..., 0]
    flip = (w < 0) | ((w == 0) & (first < 0))
    return np.where(flip[..., None], -q, q)


def same_hemisphere(q: np.ndarray) -> np.ndarray:
    """
    Flip signs along the second-last axis of quaternions (..., N, 4) so neighbours agree.

    Consecutive quaternions then have a non-negative dot product, as a smooth stream needs.
    """
    q = np.array(q, dtype=np.float64)
    dots = np.sum(q[..., 1:, :] * q[..., :-1, :], axis=-1)
    signs = np.cumprod(np.where(dots < 0, -1.0, 1.0), axis=-1)
    q[..., 1:, :] *= signs[..., None]
    return q
