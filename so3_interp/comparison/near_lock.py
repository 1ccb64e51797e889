"""
Boundaries within a tolerance of gimbal lock, handled as locked.

Rounded or noisy input (float32, 7 printed digits) puts a locked orientation a little off its
lock, where its two solution sets split the fixed angle sum at random and the answer jumps.
Within ``lock_tolerance`` of the lock (the middle angle's distance from it, which is also the
rotation angle between the matrix and the nearest locked one), the boundary is replaced by
that nearest locked matrix, and the distance between the two is reported: the path then
starts or ends that far, at most the tolerance, from the requested orientation.
"""

import math
from typing import List, Tuple

import numpy as np

from ..rotations.euler import euler_to_matrix, GimbalLock, SINGULAR_TOL, solve_euler
from ..rotations.matrices import relative_angle
from ..rotations.sequences import parse_sequence
from ..rotations.validation import Number

#: The default tolerance (rad): ten times what float32 rounding of a unit quaternion moves a
#: rotation by (about 1.2e-7), and twice the rounding of each component to 7 decimals.
LOCK_TOLERANCE = 1e-6
#: The largest tolerance accepted (rad), a guard against a mistyped unit.
MAX_LOCK_TOLERANCE = 0.01
LOCK_TOLERANCES = Number(0.0, MAX_LOCK_TOLERANCE, 'radians')


def check_lock_tolerance(value, name: str = 'lock_tolerance') -> float:
    """Validate a lock tolerance, called ``name`` in errors: radians in [0, MAX_LOCK_TOLERANCE]."""
    return LOCK_TOLERANCES.check(value, name)


def snap_to_lock(matrix: np.ndarray, sequence: str, extrinsic: bool,
                 tolerance: float) -> Tuple[np.ndarray, float]:
    """
    Return the boundary to use for a validated rotation (3, 3) and its distance (rad).

    That is the nearest locked matrix and the angle to it where the middle angle is within
    ``tolerance`` of the lock but not already at it; else the matrix itself and 0.
    """
    sets, lock = solve_euler(matrix, sequence, extrinsic)
    if bool(lock.singular) or tolerance <= SINGULAR_TOL:
        return matrix, 0.0
    first, middle, third = sets[0]
    gap, locked = _gap(middle, parse_sequence(sequence).proper)
    if gap > tolerance:
        return matrix, 0.0
    # On the lock only first + sign * third matters; of the two signs, the nearer matrix is
    # the one that keeps the combination the matrix itself has (the other is far off).
    candidates = euler_to_matrix(np.array([[first + sign * third, locked, 0.0]
                                           for sign in (1.0, -1.0)]), sequence, extrinsic)
    offsets = relative_angle(candidates, matrix)
    best = int(np.argmin(offsets))
    return candidates[best], float(offsets[best])


def _gap(middle: float, proper: bool) -> Tuple[float, float]:
    """Return the distance of set 1's middle angle (rad) from the nearest lock, and that lock."""
    if proper:
        return min(middle, math.pi - middle), 0.0 if middle < 0.5 * math.pi else math.pi
    signed = middle if middle <= math.pi else middle - 2.0 * math.pi
    return 0.5 * math.pi - abs(signed), math.copysign(0.5 * math.pi, signed)


def snap_ends(start: np.ndarray, goal: np.ndarray, sequence: str, extrinsic: bool,
              tolerance: float) -> Tuple[List[np.ndarray], List[float],
                                         Tuple[np.ndarray, GimbalLock]]:
    """
    Do :func:`snap_to_lock` for both validated ends (3, 3) of a comparison.

    Return the boundaries, their distances (rad) from the given ones and
    :func:`so3_interp.rotations.euler.solve_euler` of the boundaries stacked (2, 3, 3): one
    solve tells whether an end is near a lock at all, and only then is it snapped and are
    the boundaries solved again.
    """
    ends, offsets = [start, goal], [0.0, 0.0]
    solved = solve_euler(np.array(ends), sequence, extrinsic)
    if tolerance <= SINGULAR_TOL:
        return ends, offsets, solved
    sets, lock = solved
    proper = parse_sequence(sequence).proper
    near = [k for k in (0, 1)
            if not lock.singular[k] and _gap(sets[k, 0, 1], proper)[0] <= tolerance]
    for k in near:
        ends[k], offsets[k] = snap_to_lock(ends[k], sequence, extrinsic, tolerance)
    if near:
        solved = solve_euler(np.array(ends), sequence, extrinsic)
    return ends, offsets, solved
