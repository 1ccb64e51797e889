"""Distances between a path and the geodesic, sample by sample (thesis 3.46-3.47)."""

import numpy as np

from ..rotations.matrices import from_entries, relative_angle
from ..rotations.validation import choice

#: "1": max column sum (MATLAB's norm(X, 1), the thesis's choice); "2": spectral norm;
#: "inf": max row sum; "fro": Frobenius; "angle": geodesic angle between the two (radians).
NORMS = ('1', '2', 'inf', 'fro', 'angle')
#: Largest sin(angle / 2) (here 60 degrees) at which :func:`entries_path_length` takes a
#: neighbour's angle from the chord |R' - R|_F = sqrt(8) sin(angle / 2), where asin is
#: well conditioned; farther neighbours get the atan2 formula.
CHORD_LIMIT = 0.5


def distance(path: np.ndarray, reference: np.ndarray, norm: str = '1') -> np.ndarray:
    """d(t_i) = ||R(t_i) - R_geo(t_i)|| for matrices (..., 3, 3), broadcast; shape (...)."""
    choice(norm, 'norm', NORMS)
    if norm == 'angle':
        return relative_angle(path, reference)
    if norm == '2':
        # R - G = G (G^T R - I) and G^T R - I is normal with singular values 0 and
        # |e^(i phi) - 1| twice, so the spectral norm is 2 sin(phi / 2).
        return 2.0 * np.sin(0.5 * relative_angle(path, reference))
    diff = np.subtract(path, reference)
    np.abs(diff, out=diff)
    if norm == '1':
        return np.max(np.sum(diff, axis=-2), axis=-1)
    if norm == 'inf':
        return np.max(np.sum(diff, axis=-1), axis=-1)
    return np.sqrt(np.sum(diff * diff, axis=(-2, -1)))


def entries_distance(path: np.ndarray, reference: np.ndarray, norm: str = '1') -> np.ndarray:
    """
    Return :func:`distance` of matrices given entry-first (9, ...) (see ``from_entries``).

    The sums run in :func:`distance`'s order, so the results agree to the bit; one row of
    the difference at a time, in one buffer, keeps the temporaries at a third of the
    matrices.
    """
    choice(norm, 'norm', NORMS)
    if norm in ('angle', '2'):
        return distance(from_entries(path), from_entries(reference), norm)
    diff = np.empty((3,) + np.broadcast_shapes(path.shape, reference.shape)[1:])
    columns = np.zeros(diff.shape) if norm == '1' else None
    rows, squares = [], []
    for first in (0, 3, 6):
        np.subtract(path[first:first + 3], reference[first:first + 3], out=diff)
        np.abs(diff, out=diff)
        if norm == '1':
            columns += diff
        elif norm == 'inf':
            rows.append(diff[0] + diff[1] + diff[2])
        else:
            squares.extend(diff * diff)
    if norm == '1':
        return np.max(columns, axis=0)
    if norm == 'inf':
        return np.max(rows, axis=0)
    s = squares  # in np.sum's order over 9 contiguous numbers: 8 pairwise, then the ninth
    return np.sqrt((((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + s[8])


def path_length(path: np.ndarray) -> np.ndarray:
    """Length along SO(3) of sampled paths (..., N, 3, 3): the sum of neighbour angles."""
    return np.sum(relative_angle(path[..., :-1, :, :], path[..., 1:, :, :]), axis=-1)


def entries_path_length(path: np.ndarray) -> np.ndarray:
    """
    Return :func:`path_length` of sampled paths given entry-first (9, ..., N), to rounding.

    A neighbour's angle comes from the chord, one subtraction of the entries, instead of
    the product r1^T r2: 3 x 3 products cost numpy a BLAS call each.
    """
    chord = np.empty((3,) + path.shape[1:-1] + (path.shape[-1] - 1,))
    squares = 0.0
    for first in (0, 3, 6):  # a row at a time, as entries_distance
        np.subtract(path[first:first + 3, ..., 1:], path[first:first + 3, ..., :-1], out=chord)
        squares = squares + np.sum(np.multiply(chord, chord, out=chord), axis=0)
    half = np.sqrt(squares) / np.sqrt(8.0)
    if np.any(half > CHORD_LIMIT):
        return path_length(from_entries(path))
    return np.sum(2.0 * np.arcsin(half), axis=-1)
