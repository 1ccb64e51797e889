"""Unit quaternions in ROS order (x, y, z, w), to and from rotation matrices."""

import math

import numpy as np

from .matrices import check_rotation
from .validation import as_float_array, describe

#: A quaternion whose norm differs from 1 by more than this is reported as non-unit.
UNIT_TOL = 1e-6
#: Up to this many quaternions or matrices are converted in Python floats: numpy's cost per
#: call is then most of the work, and the same operations in the same order give the same
#: bits as the vectorized code (the sign of w at a half turn decides an axis downstream).
FEW = 4
#: Where 4 q_p (x, y, z, w) is among the terms of quaternion_from_matrix for pivot p:
#: 4 q_p^2 (0-3: x, y, z, w), then m10 + m01, m20 + m02, m21 + m12, m21 - m12, m02 - m20,
#: m10 - m01 (4-9).
_PIVOT_TERMS_ROWS = ((0, 4, 5, 7), (4, 1, 6, 8), (5, 6, 2, 9), (7, 8, 9, 3))
_PIVOT_TERMS = np.array(_PIVOT_TERMS_ROWS)
#: The matrix of a unit quaternion entry by entry, row-major, as
#: BASE + SCALE (p[FIRST] + SIGN p[SECOND]) of the products p[4 i + j] = q_i q_j.
_FIRST = np.array([5, 1, 2, 1, 0, 6, 2, 6, 0])  # yy, xy, xz, xy, xx, yz, xz, yz, xx
_SECOND = np.array([10, 14, 13, 14, 10, 12, 13, 12, 5])  # zz, wz, wy, wz, zz, wx, wy, wx, yy
_SIGN = np.array([1.0, -1.0, 1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0])
_SCALE = np.array([-2.0, 2.0, 2.0, 2.0, -2.0, 2.0, 2.0, 2.0, -2.0])
_BASE = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])


def normalize_quaternion(q, name: str = 'quaternion') -> np.ndarray:
    """
    Return unit quaternions (..., 4); a zero one (largest component < 1e-12) is a ValueError.

    Dividing by the largest component first keeps huge quaternions from overflowing.
    """
    q = as_float_array(q, name, (4,))
    if q.size <= FEW * 4:  # a few: Python floats (see quaternion_from_rotation)
        units = [_one_unit(row, name, q) for row in q.reshape(-1, 4).tolist()]
        return np.array(units).reshape(q.shape)
    scale = np.abs(q).max(axis=-1, keepdims=True)
    if (scale < 1e-12).any():
        raise ValueError(f'{name} has zero length and is no rotation: {describe(q)}')
    q = q / scale
    # np.linalg.norm's own sum, without its wrapper: the same bits.
    return q / np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))


def _one_unit(q: list, name: str, given: np.ndarray) -> list:
    """Return :func:`normalize_quaternion` of one quaternion, by the same operations."""
    x, y, z, w = q
    scale = max(abs(x), abs(y), abs(z), abs(w))
    if not scale >= 1e-12:
        raise ValueError(f'{name} has zero length and is no rotation: {describe(given)}')
    x, y, z, w = x / scale, y / scale, z / scale, w / scale
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    return [x / norm, y / norm, z / norm, w / norm]


def matrix_from_quaternion(q) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of quaternions (..., 4) (x, y, z, w), normalized first."""
    q = normalize_quaternion(q, 'q')
    if q.size <= FEW * 4:
        return np.array([_one_matrix(*row) for row in q.reshape(-1, 4).tolist()]).reshape(
            q.shape[:-1] + (3, 3))
    # Entry k is BASE + SCALE (q_a q_b +- q_c q_d): 1 - 2 (yy + zz), 2 (xy - wz), ...; the
    # 16 products at once, so that many matrices cost a handful of numpy calls, not 25.
    products = (q[..., :, None] * q[..., None, :]).reshape(q.shape[:-1] + (16,))
    entries = _BASE + _SCALE * (products[..., _FIRST] + _SIGN * products[..., _SECOND])
    return entries.reshape(q.shape[:-1] + (3, 3))


def _one_matrix(x: float, y: float, z: float, w: float) -> list:
    """Return the 9 entries of :func:`matrix_from_quaternion` of one unit quaternion."""
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    return [1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)]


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
    lead = m.shape[:-2]
    if not lead:  # one matrix, as every plan converts a few: Python floats (see FEW)
        return np.array(_one_quaternion(m.ravel().tolist()))
    # Rows of 9 entries, and plain gathers on them: take_along_axis and fancy indexing of
    # the trailing axis cost a small plan more than the arithmetic.
    f = m.reshape(-1, 9)
    trace = f[:, 0] + f[:, 4] + f[:, 8]
    terms = np.empty((f.shape[0], 10))
    terms[:, :3] = f[:, ::4]
    terms[:, 3] = trace
    pivot = np.argmax(terms[:, :4], axis=-1)
    terms[:, :3] *= 2
    terms[:, :3] += 1
    terms[:, :3] -= trace[:, None]  # 1 + 2 m_ii - trace, as the squares were
    terms[:, 3] += 1
    terms[:, 4], terms[:, 5], terms[:, 6] = f[:, 3] + f[:, 1], f[:, 6] + f[:, 2], f[:, 7] + f[:, 5]
    terms[:, 7], terms[:, 8], terms[:, 9] = f[:, 7] - f[:, 5], f[:, 2] - f[:, 6], f[:, 3] - f[:, 1]
    q = terms[np.arange(f.shape[0])[:, None], _PIVOT_TERMS[pivot]]
    q /= np.sqrt(np.add.reduce(q * q, axis=-1, keepdims=True))
    return canonical_quaternion(q.reshape(lead + (4,)))


def _one_quaternion(f: list) -> tuple:
    """Return :func:`quaternion_from_rotation` of one matrix given as its 9 entries."""
    trace = f[0] + f[4] + f[8]
    diagonal = (f[0], f[4], f[8], trace)
    pivot = diagonal.index(max(diagonal))
    terms = (1 + 2 * f[0] - trace, 1 + 2 * f[4] - trace, 1 + 2 * f[8] - trace, 1 + trace,
             f[3] + f[1], f[6] + f[2], f[7] + f[5], f[7] - f[5], f[2] - f[6], f[3] - f[1])
    x, y, z, w = (terms[k] for k in _PIVOT_TERMS_ROWS[pivot])
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    first = x if x != 0 else (y if y != 0 else z)
    if w < 0 or (w == 0 and first < 0):
        return -x, -y, -z, -w
    return x, y, z, w


def canonical_quaternion(q: np.ndarray) -> np.ndarray:
    """
    Choose the sign of unit quaternions (..., 4) so that w >= 0.

    At w = 0 (180 degrees) the first nonzero of x, y, z is made positive, so one rotation
    always has one representative.
    """
    w = q[..., 3]
    x, y, z = q[..., 0], q[..., 1], q[..., 2]
    first = np.where(x != 0, x, np.where(y != 0, y, z))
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
