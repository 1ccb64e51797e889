"""SO(3) basics: elementary rotations, the rotation check, projection and the angle metric."""

import math

import numpy as np

from .validation import as_float_array, describe

AXIS_NAMES = ('X', 'Y', 'Z')
ROTATION_TOL = 1e-6


def elementary(axis: str, angle) -> np.ndarray:
    """
    Rotate by ``angle`` (radians, any shape) about ``"X"``, ``"Y"`` or ``"Z"`` (thesis 2.5-2.7).

    Returns an array of shape ``angle.shape + (3, 3)``.
    """
    if axis not in AXIS_NAMES:
        raise ValueError(f'axis must be one of X, Y, Z; got {axis!r}')
    angle = as_float_array(angle, 'angle')
    i = AXIS_NAMES.index(axis)
    i1, i2 = (i + 1) % 3, (i + 2) % 3
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (3, 3))
    out[..., i, i] = 1.0
    out[..., i1, i1] = c
    out[..., i2, i2] = c
    out[..., i2, i1] = s
    out[..., i1, i2] = -s
    return out


def check_rotation(matrix, name: str = 'matrix', tol: float = ROTATION_TOL) -> np.ndarray:
    """
    Return ``matrix`` as float64 if every (..., 3, 3) entry is in SO(3) within ``tol``.

    Raises ValueError saying which condition failed: shape, finiteness, R R^T = I or det R = +1.
    """
    matrix = as_float_array(matrix, name, (3, 3))
    # A rotation's entries lie in [-1, 1]; far beyond, R R^T would overflow before it told.
    largest = float(np.max(np.abs(matrix), initial=0.0))
    if largest > 2.0:
        raise ValueError(f'{name} is not orthonormal: an entry of magnitude {largest:.6g}, where'
                         f' a rotation has at most 1, in {describe(matrix)}')
    error = matrix @ np.swapaxes(matrix, -1, -2)
    error -= np.eye(3)
    worst = float(np.max(np.abs(error, out=error), initial=0.0))
    if worst > tol:
        raise ValueError(f'{name} is not orthonormal: max |R R^T - I| = {worst:.3g} > {tol:g}'
                         f' for {describe(matrix)}')
    det = np.linalg.det(matrix)
    off = np.abs(det - 1.0)
    if np.max(off, initial=0.0) > tol:
        bad = float(det.flat[np.argmax(off)])
        raise ValueError(f'{name} is not a rotation: det R = {bad:.6g}, expected +1'
                         f' for {describe(matrix)}')
    return matrix


def project_to_so3(matrix) -> np.ndarray:
    """
    Nearest rotation (Frobenius sense) to each (..., 3, 3) matrix, for noisy inputs.

    Uses the SVD M = U S V^T and returns U diag(1, 1, det(U V^T)) V^T.  A matrix of rank
    below 2 has no unique nearest rotation and is rejected.
    """
    matrix = as_float_array(matrix, 'matrix', (3, 3))
    u, s, vt = np.linalg.svd(matrix)
    if np.any(s[..., 1] <= 1e-12 * np.maximum(s[..., 0], 1e-300)):
        raise ValueError(f'matrix has rank < 2 and no nearest rotation: {describe(matrix)}')
    d = np.sign(np.linalg.det(u @ vt))
    u[..., :, 2] *= d[..., None]
    return u @ vt


def vector_norm(v: np.ndarray, keepdims: bool = False) -> np.ndarray:
    """
    Return ``np.linalg.norm(v, axis=-1)`` of float64 vectors (..., n), to the bit.

    The same sum of squares without the wrapper, whose checks cost a small plan more than
    its arithmetic.
    """
    return np.sqrt(np.add.reduce(v * v, axis=-1, keepdims=keepdims))


def largest_norm(v: np.ndarray) -> float:
    """
    Return ``float(np.max(np.linalg.norm(v, axis=-1)))`` of float64 vectors (..., n), to the bit.

    sqrt is correctly rounded, so it is monotonic: the root of the largest sum of squares is
    the largest root, in one numpy call fewer.
    """
    return math.sqrt(float(np.add.reduce(v * v, axis=-1).max()))


def vector_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """
    Return ``np.cross(a, b)`` of float64 vectors (..., 3), broadcast, to the bit.

    The same products and differences, without the wrapper's axis handling, which costs
    a small plan more than the arithmetic.
    """
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def relative_angle(r1: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """
    Geodesic angle in [0, pi] between rotations ``r1`` and ``r2`` (..., 3, 3), broadcast.

    atan2 of the skew and trace parts of r1^T r2 keeps full accuracy near 0 and near pi.
    """
    q = np.swapaxes(r1, -1, -2) @ r2
    x = q[..., 2, 1] - q[..., 1, 2]
    y = q[..., 0, 2] - q[..., 2, 0]
    z = q[..., 1, 0] - q[..., 0, 1]
    trace = q[..., 0, 0] + q[..., 1, 1] + q[..., 2, 2]
    # |skew| summed as np.linalg.norm does, without stacking the components.
    return np.arctan2(0.5 * np.sqrt(x * x + y * y + z * z), 0.5 * (trace - 1.0))


def entries_relative_angle(r1: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """
    Return :func:`relative_angle` of matrices given entry-first (9, ...), to rounding.

    The trace and skew parts of r1^T r2 come from the entries' products directly: the
    batched 3 x 3 product and the copies into (..., 3, 3) cost several times as much.
    """
    trace = r1[0] * r2[0]
    for k in range(1, 9):
        trace = trace + r1[k] * r2[k]
    skew = []
    for i, j in ((2, 1), (0, 2), (1, 0)):
        # (r1^T r2)[i, j] - (r1^T r2)[j, i], summed over the rows k.
        part = r1[i] * r2[j] - r1[j] * r2[i]
        for k in (3, 6):
            part = part + (r1[k + i] * r2[k + j] - r1[k + j] * r2[k + i])
        skew.append(part)
    x, y, z = skew
    return np.arctan2(0.5 * np.sqrt(x * x + y * y + z * z), 0.5 * (trace - 1.0))


def from_entries(entries: np.ndarray) -> np.ndarray:
    """Copy entry-first matrices (9, ...) into a C-contiguous (..., 3, 3) array."""
    out = np.empty(entries.shape[1:] + (9,))
    out[...] = np.moveaxis(entries, 0, -1)
    return out.reshape(entries.shape[1:] + (3, 3))
