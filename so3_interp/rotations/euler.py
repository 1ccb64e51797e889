"""
Three-angle parameterizations: angles to matrix, both inverse solution sets, gimbal lock.

Intrinsic composition R = R_A(a) R_B(b) R_C(c), as in the thesis (scipy's upper-case
sequences); extrinsic R = R_C(c) R_B(b) R_A(a), rotations about the fixed axes in the given
order (scipy's lower case).  Both kinds reduce to the canonical XYZ / XYX closed forms
through the axis table of :mod:`so3_interp.rotations.sequences`.
"""

from typing import NamedTuple, Tuple

import numpy as np

from .matrices import check_rotation
from .sequences import parse_sequence, Sequence, SEQUENCES
from .validation import as_float_array, describe

TWO_PI = 2.0 * np.pi
#: |cos b| (ABC) or |sin b| (ABA) at or below which a matrix counts as gimbal-locked.  At
#: this size the outer angles are individually meaningless while their sum or difference
#: stays exact; snapping b onto the lock and fixing the third angle at 0 then moves the
#: matrix by about this much, well inside the 1e-12 round-trip bar.
SINGULAR_TOL = 1e-13


def normalize_angles(angles) -> np.ndarray:
    """Wrap angles into [0, 2 pi) (the thesis's normalization), exactly 0 instead of 2 pi."""
    wrapped = np.mod(angles, TWO_PI)
    # np.mod rounds a tiny negative angle up to 2 pi itself (never beyond): that is 0.
    return np.where(wrapped >= TWO_PI, 0.0, wrapped)


def _resolve(sequence: str, extrinsic: bool) -> Sequence:
    """Intrinsic sequence equivalent to the request: extrinsic ABC is intrinsic CBA reversed."""
    return parse_sequence(sequence[::-1] if extrinsic else sequence)


#: Flat index (3 row + column) in each sequence's matrix of the canonical matrix's entries in
#: row-major order: P R P^T only relabels rows and columns (see
#: :mod:`so3_interp.rotations.sequences`).
_FLAT_INDEX = {name: tuple(3 * seq.axes[k // 3] + seq.axes[k % 3] for k in range(9))
               for name, seq in ((name, parse_sequence(name)) for name in SEQUENCES)}


def _canonical_matrix(cos, sin, proper: bool, out) -> None:
    """
    Write the row-major entries of R_XYX (proper) or R_XYZ, composed from (2.5)-(2.7).

    ``cos`` and ``sin`` hold the three angles' arrays, which may broadcast (lines sharing an
    angle share its cosine); ``out`` holds nine arrays of the full shape.  Each entry is
    evaluated in the order of its plain formula, e.g. ca cc - (sa cb) sc, so the bits do not
    depend on the sharing; -(x + y) equals -x - y and -(x y) equals (-x) y exactly, so a
    negated entry negates a shared factor instead of all its products.
    """
    ca, cb, cc = cos
    sa, sb, sc = sin
    mul = np.multiply
    scratch = np.empty_like(out[0])
    if proper:
        sacb, cacb, minus_ca = sa * cb, ca * cb, -ca
        np.copyto(out[0], cb)
        mul(sb, sc, out=out[1])
        mul(sb, cc, out=out[2])
        mul(sa, sb, out=out[3])
        np.subtract(mul(ca, cc, out=out[4]), mul(sacb, sc, out=scratch), out=out[4])
        np.subtract(mul(minus_ca, sc, out=out[5]), mul(sacb, cc, out=scratch), out=out[5])
        mul(minus_ca, sb, out=out[6])
        np.add(mul(sa, cc, out=out[7]), mul(cacb, sc, out=scratch), out=out[7])
        np.subtract(mul(cacb, cc, out=out[8]), mul(sa, sc, out=scratch), out=out[8])
        return
    sasb, casb, minus_cb = sa * sb, ca * sb, -cb
    mul(cb, cc, out=out[0])
    mul(minus_cb, sc, out=out[1])
    np.copyto(out[2], sb)
    np.add(mul(ca, sc, out=out[3]), mul(sasb, cc, out=scratch), out=out[3])
    np.subtract(mul(ca, cc, out=out[4]), mul(sasb, sc, out=scratch), out=out[4])
    mul(sa, minus_cb, out=out[5])
    np.subtract(mul(sa, sc, out=out[6]), mul(casb, cc, out=scratch), out=out[6])
    np.add(mul(sa, cc, out=out[7]), mul(casb, sc, out=scratch), out=out[7])
    mul(ca, cb, out=out[8])


def euler_to_entries(angles, sequence: str, extrinsic: bool = False) -> np.ndarray:
    """
    Return the row-major entries (9, ...) of the matrices of angles given angle-first.

    ``angles`` is three arrays (first, middle, last angle, radians, validated) that
    broadcast together; an angle that several matrices share is taken through cos and sin
    once.  Entry k of the result equals ``euler_to_matrix(...)[..., k // 3, k % 3]``.
    """
    seq = _resolve(sequence, extrinsic)
    if extrinsic:
        angles = angles[::-1]
    signed = [-angle for angle in angles] if seq.sign < 0 else angles
    out = np.empty((9,) + np.broadcast_shapes(*(angle.shape for angle in angles)))
    _canonical_matrix([np.cos(x) for x in signed], [np.sin(x) for x in signed], seq.proper,
                      [out[k, ...] for k in _FLAT_INDEX[seq.name]])
    return out


def euler_to_matrix(angles, sequence: str, extrinsic: bool = False) -> np.ndarray:
    """Rotation matrices (..., 3, 3) for angle triples (..., 3) in radians."""
    angles = as_float_array(angles, 'angles', (3,))
    entries = euler_to_entries((angles[..., 0], angles[..., 1], angles[..., 2]), sequence,
                               extrinsic)
    out = np.empty(angles.shape[:-1] + (9,))
    # Computing entry-first and transposing once beats nine writes with a 72-byte stride.
    out[...] = entries.transpose(tuple(range(1, entries.ndim)) + (0,))
    return out.reshape(angles.shape[:-1] + (3, 3))


def _canonical_angles(m: np.ndarray, proper: bool, tol: float):
    """
    One solution a, b, c (...) of the canonical XYX / XYZ sequence and the gimbal-lock mask.

    ``m`` holds the canonical matrices' row-major entries last (..., 9).  a and b come from
    one column of the matrix with atan2 (never acos/asin), c from the residual rotation
    R_B(b)^T R_A(a)^T R, so the triple reproduces the matrix to rounding error even next to
    gimbal lock.  At gimbal lock b is snapped onto the lock (0 or pi, +-pi/2), c = 0 and a
    absorbs the sum/difference.
    """
    if proper:
        off = np.hypot(m[..., 3], m[..., 6])
        b = np.arctan2(off, m[..., 0])
        a = np.arctan2(m[..., 3], -m[..., 6])
    else:
        off = np.hypot(m[..., 5], m[..., 8])
        b = np.arctan2(m[..., 2], off)
        a = np.arctan2(-m[..., 5], m[..., 8])
    singular = off <= tol
    # Away from lock, the usual case, the masked replacements would change nothing.
    locked = np.count_nonzero(singular) > 0
    if locked:
        if proper:
            b = np.where(singular, np.where(m[..., 0] >= 0.0, 0.0, np.pi), b)
        else:
            b = np.where(singular, np.copysign(0.5 * np.pi, m[..., 2]), b)
        a = np.where(singular, np.arctan2(m[..., 7], m[..., 4]), a)
    ca, sa = np.cos(a), np.sin(a)
    cos_c = ca * m[..., 4] + sa * m[..., 7]
    if proper:
        sin_c = -(ca * m[..., 5] + sa * m[..., 8])
    else:
        sin_c = ca * m[..., 3] + sa * m[..., 6]
    c = np.arctan2(sin_c, cos_c)
    if locked:
        c = np.where(singular, 0.0, c)
    return a, b, c, singular


def _solve(matrix: np.ndarray, sequence: str, extrinsic: bool, tol: float):
    """Both solution sets (..., 2, 3), unnormalized and in intrinsic order, plus the mask."""
    seq = _resolve(sequence, extrinsic)
    lead = matrix.shape[:-2]
    # P R P^T only relabels rows and columns: one gather of the flat entries makes it.
    canonical = matrix.reshape(lead + (9,))[..., _FLAT_INDEX[seq.name]]
    a, b, c, singular = _canonical_angles(canonical, seq.proper, tol)
    if seq.sign < 0:
        a, b, c = -a, -b, -c
    # Set 2 is (a + pi, -b, c + pi) for ABA, (a + pi, pi - b, c + pi) for ABC.
    first, second = (a, b, c), (a + np.pi, (0.0 if seq.proper else np.pi) - b, c + np.pi)
    if seq.proper and seq.sign < 0:
        # Negation left b in [-pi, 0]; the other set has b in [0, pi] and is set 1.  At gimbal
        # lock b is 0 or pi either way and set 1 keeps the member with the third angle 0.
        locked = np.count_nonzero(singular)
        if not locked:
            first, second = second, first
        elif locked < np.size(singular):
            swap = ~singular
            first, second = ([np.where(swap, y, x) for x, y in zip(first, second)],
                             [np.where(swap, x, y) for x, y in zip(first, second)])
    sets = np.empty(lead + (2, 3))
    for k in range(3):
        sets[..., 0, k] = first[k]
        sets[..., 1, k] = second[k]
    return seq, sets, singular


def matrix_to_euler(matrix, sequence: str, extrinsic: bool = False,
                    tol: float = SINGULAR_TOL) -> np.ndarray:
    """
    Both solution sets (..., 2, 3) of angles in [0, 2 pi) for matrices (..., 3, 3).

    Set 1 has the middle angle in its principal range before normalizing ([0, pi] for ABA,
    [-pi/2, pi/2] for ABC); set 2 is the other one.  At gimbal lock (see
    :func:`gimbal_lock`) set 1 is the member of the one-parameter family whose third angle
    (intrinsic; the first angle for extrinsic, i.e. the rightmost factor) is 0, and set 2
    its image under the set-2 map; both reproduce the matrix.
    """
    _, sets, _ = _solve(check_rotation(matrix, 'matrix'), sequence, extrinsic, tol)
    return _caller_sets(sets, extrinsic)


def _caller_sets(sets: np.ndarray, extrinsic: bool) -> np.ndarray:
    """Put solved sets in the caller's angle order and normalize them."""
    return normalize_angles(sets[..., ::-1] if extrinsic else sets)


class GimbalLock(NamedTuple):
    """
    Gimbal-lock description of matrices (..., 3, 3) for one sequence.

    Where ``singular`` holds, only ``a + sign * c`` is fixed: every triple
    (a, middle, c) with a + sign * c = invariant (mod 2 pi) gives the same matrix.
    """

    singular: np.ndarray  # bool (...,)
    middle: np.ndarray  # the middle angle in [0, 2 pi): 0 or pi (ABA), pi/2 or 3 pi/2 (ABC)
    sign: np.ndarray  # +1.0: the sum a + c is fixed, -1.0: the difference a - c
    invariant: np.ndarray  # a + sign * c in [0, 2 pi)


def gimbal_lock(matrix, sequence: str, extrinsic: bool = False,
                tol: float = SINGULAR_TOL) -> GimbalLock:
    """
    Say where matrices are gimbal-locked for ``sequence`` and which angle combination is fixed.

    Away from lock the fields other than ``singular`` describe set 1 and carry no meaning.
    """
    return _lock(*_solve(check_rotation(matrix, 'matrix'), sequence, extrinsic, tol), extrinsic)


def solve_euler(matrix: np.ndarray, sequence: str, extrinsic: bool = False,
                tol: float = SINGULAR_TOL) -> Tuple[np.ndarray, GimbalLock]:
    """Return :func:`matrix_to_euler` and :func:`gimbal_lock` of validated rotations at once."""
    seq, sets, singular = _solve(matrix, sequence, extrinsic, tol)
    return _caller_sets(sets, extrinsic), _lock(seq, sets, singular, extrinsic)


def _lock(seq: Sequence, sets: np.ndarray, singular: np.ndarray, extrinsic: bool) -> GimbalLock:
    """Describe the gimbal lock from solved sets (see :func:`gimbal_lock`)."""
    a, b, c = sets[..., 0, 0], sets[..., 0, 1], sets[..., 0, 2]
    if seq.proper:
        sign = np.where(np.cos(b) >= 0.0, 1.0, -1.0)
    else:
        sign = np.where(seq.sign * np.sin(b) >= 0.0, 1.0, -1.0)
    # The reversed sequence's family c' + s a' = k is, in the caller's order, a + s c = s k.
    first, third = (c, a) if extrinsic else (a, c)
    invariant = first + sign * third
    return GimbalLock(singular, normalize_angles(b), sign, normalize_angles(invariant))


def gimbal_family(lock: GimbalLock, third) -> np.ndarray:
    """Members (..., K, 3) of the gimbal-lock family for third angles ``third`` (K,)."""
    if not isinstance(lock, GimbalLock):
        raise ValueError(f'lock must be a GimbalLock (from gimbal_lock), got {describe(lock)}')
    third = as_float_array(third, 'third')
    shape = np.broadcast_shapes(lock.invariant.shape + (1,), third.shape)
    first = lock.invariant[..., None] - lock.sign[..., None] * third
    middle = np.broadcast_to(lock.middle[..., None], shape)
    return normalize_angles(np.stack([first, middle, np.broadcast_to(third, shape)], axis=-1))
