"""
Angular velocity and acceleration of every candidate path, analytic, as functions of s.

A path R(s), s in [0, 1], has the angular velocity omega(s) with dR/ds = [omega]x R and the
angular acceleration alpha(s) = d omega / ds, both in the fixed (request, space) frame; the
body-frame ones are R^T omega and R^T alpha.  Each is derived from the path's formula, never
by differencing samples:

- an Euler line (angles a_k linear in s, intrinsic R = R_1(a_1) R_2(a_2) R_3(a_3)): each axis
  carried through the rotations before it, u_k = R_1 ... R_(k-1) e_k, so omega = sum a_k' u_k
  and alpha = sum over j < k of a_j' a_k' u_j x u_k; extrinsic R_C(c) R_B(b) R_A(a) is the
  intrinsic C-B-A with the angles reversed;
- the geodesic R_a Rot(v, s theta): omega = theta R_a v, alpha = 0;
- the rotation-vector line exp(r(s)), r linear: omega = J_l(r) r' with the left Jacobian
  J_l = I + b(theta) [r]x + c(theta) [r]x^2, and alpha its derivative;
- nlerp q = p / |p|, p linear: omega = 2 vec(p' p*) / |p|^2, alpha = -2 (p . p') / |p|^2 omega.

Everything is float64 radians, vectorized over the leading dimensions of the boundaries;
rates have shape (..., N, 3) for parameters s of shape (N,).
"""

from typing import Optional, Tuple

import numpy as np

from ..comparison.candidates import Candidate, Comparison, straight_line
from ..paths.geodesic import geodesic_path
from ..paths.lines import euler_line
from ..rotations.axis_angle import log_rotation
from ..rotations.matrices import vector_cross
from ..rotations.quaternions import quaternion_from_rotation
from ..rotations.sequences import parse_sequence

Rates = Tuple[np.ndarray, np.ndarray]
#: Below this angle (rad) the rotation-vector coefficients use their Taylor series: the
#: closed forms lose digits to cancellation (relative 1e-16 / theta^5 at worst).
SERIES_ANGLE = 0.1
#: A unit axis' component 1 in :func:`euler_rates`, whose products skip it (x * 1.0 is x).
_ONE = 1.0


def euler_rates(start: np.ndarray, step: np.ndarray, s: np.ndarray, sequence: str,
                extrinsic: bool = False) -> Rates:
    """Return omega and alpha (..., N, 3) of the Euler line start + s * step (..., 3)."""
    # Extrinsic A-B-C with angles (a, b, c) is intrinsic C-B-A with angles (c, b, a).
    letters = parse_sequence(sequence).name[::-1 if extrinsic else 1]
    order = [2, 1, 0] if extrinsic else [0, 1, 2]
    start, step = np.asarray(start, dtype=np.float64), np.asarray(step, dtype=np.float64)
    speeds = [step[..., None, m] for m in order]
    # Only the first two rotations carry axes; the third angle moves none of them.
    first, second = (start[..., None, m] + s * step[..., None, m] for m in order[:2])
    i0, i1, i2 = ('XYZ'.index(letter) for letter in letters)
    c0, s0 = np.cos(first), np.sin(first)
    # The axes, component by component (None for an exact 0): numpy's cross and matmul
    # wrappers on (N, 3) cost more than this arithmetic.
    unit = [None] * 3
    unit[i0] = _ONE
    axes = [unit, _column(i0, i1, c0, s0),
            _turned(i0, c0, s0, _column(i1, i2, np.cos(second), np.sin(second)))]
    shape = np.broadcast_shapes(c0.shape, speeds[0].shape)
    omega, alpha = np.zeros(shape + (3,)), np.zeros(shape + (3,))
    for r in range(3):
        omega[..., r] = _sum(_times(speeds[k], axes[k][r]) for k in range(3))
        p, q = (r + 1) % 3, (r + 2) % 3
        alpha[..., r] = _sum(_times(speeds[j] * speeds[k],
                                    _minus(_times(axes[j][p], axes[k][q]),
                                           _times(axes[j][q], axes[k][p])))
                             for j, k in ((0, 1), (0, 2), (1, 2)))
    return omega, alpha


def _column(axis: int, j: int, cos, sin) -> list:
    """Return column j (not ``axis``) of elementary(axis, angle) as components, None for 0."""
    p, q = (axis + 1) % 3, (axis + 2) % 3
    out = [None] * 3
    out[p], out[q] = (cos, sin) if j == p else (-sin, cos)
    return out


def _turned(axis: int, cos, sin, vector: list) -> list:
    """Return elementary(axis, angle) @ vector for components, None for 0."""
    p, q = (axis + 1) % 3, (axis + 2) % 3
    out = list(vector)
    out[p] = _minus(_times(cos, vector[p]), _times(sin, vector[q]))
    out[q] = _sum((_times(sin, vector[p]), _times(cos, vector[q])))
    return out


def _times(x, y):
    """Return x * y, None where either is 0."""
    if x is None or y is None:
        return None
    return y if x is _ONE else x if y is _ONE else x * y


def _minus(x, y):
    """Return x - y, None standing for 0."""
    if y is None:
        return x
    return -y if x is None else x - y


def _sum(terms):
    """Return the sum of the terms left to right, None standing for 0, and 0.0 for none."""
    total = None
    for term in terms:
        if term is not None:
            total = term if total is None else total + term
    return 0.0 if total is None else total


def geodesic_rates(start: np.ndarray, rotation_vector: np.ndarray, s: np.ndarray) -> Rates:
    """Return omega = R_a theta v and alpha = 0 (..., N, 3) of start Rot(v, s theta)."""
    omega = np.einsum('...ij,...j->...i', start, rotation_vector)
    omega = np.repeat(omega[..., None, :], s.size, axis=-2)
    return omega, np.zeros(omega.shape)


def _jacobian_coefficients(theta: np.ndarray):
    """Return b, c of J_l and b'/theta, c'/theta, series below SERIES_ANGLE."""
    small = theta < SERIES_ANGLE
    t = np.where(small, SERIES_ANGLE, theta)
    t2 = theta * theta
    sin, cos = np.sin(t), np.cos(t)
    closed = ((1 - cos) / t**2, (t - sin) / t**3, (t * sin - 2 + 2 * cos) / t**4,
              (t * (1 - cos) - 3 * (t - sin)) / t**5)
    series = (1 / 2 - t2 / 24 + t2**2 / 720 - t2**3 / 40320 + t2**4 / 3628800,
              1 / 6 - t2 / 120 + t2**2 / 5040 - t2**3 / 362880 + t2**4 / 39916800,
              -1 / 12 + t2 / 180 - t2**2 / 6720 + t2**3 / 453600,
              -1 / 60 + t2 / 1260 - t2**2 / 60480 + t2**3 / 4989600)
    return [np.where(small, near, far) for near, far in zip(series, closed)]


def rotation_vector_rates(start: np.ndarray, goal: np.ndarray, s: np.ndarray) -> Rates:
    """Return omega and alpha (..., N, 3) of the line exp(log R_a + s (log R_b - log R_a))."""
    ra, rb = log_rotation(start), log_rotation(goal)
    speed = (rb - ra)[..., None, :]
    r = ra[..., None, :] + s[:, None] * speed
    theta = np.linalg.norm(r, axis=-1)
    b, c, db, dc = (k[..., None] for k in _jacobian_coefficients(theta))
    cross = vector_cross(r, speed)
    double = vector_cross(r, cross)
    omega = speed + b * cross + c * double
    # d theta / ds = (r . r') / theta: with b'/theta and c'/theta no division by theta.
    dot = np.sum(r * speed, axis=-1, keepdims=True)
    alpha = dot * (db * cross + dc * double) + c * vector_cross(speed, cross)
    return omega, alpha


def quaternion_rates(start: np.ndarray, goal: np.ndarray, s: np.ndarray) -> Rates:
    """Return omega and alpha (..., N, 3) of nlerp between the boundaries (shortest way)."""
    qa, qb = quaternion_from_rotation(start), quaternion_from_rotation(goal)
    qb = np.where(np.sum(qa * qb, axis=-1, keepdims=True) < 0, -qb, qb)
    speed = (qb - qa)[..., None, :]
    p = qa[..., None, :] + s[:, None] * speed
    squared = np.sum(p * p, axis=-1, keepdims=True)
    # vec(p' p*) for quaternions (x, y, z, w): w_p v_p' - w_p' v_p - v_p' x v_p.
    vec = (p[..., 3:] * speed[..., :3] - speed[..., 3:] * p[..., :3]
           - vector_cross(speed[..., :3], p[..., :3]))
    omega = 2 * vec / squared
    alpha = -2 * np.sum(p * speed, axis=-1, keepdims=True) / squared * omega
    return omega, alpha


def candidate_rates(comparison: Comparison, candidate: Candidate, s: np.ndarray) -> Rates:
    """Return omega and alpha (N, 3) of ``candidate``'s path at the parameters s (N,)."""
    name = comparison.parameterization
    if candidate.start is not None:
        return euler_rates(candidate.start, candidate.step, s, name, comparison.extrinsic)
    if name == 'geodesic':
        return geodesic_rates(comparison.start, comparison.rotation_vector, s)
    if name == 'rotation_vector':
        return rotation_vector_rates(comparison.start, comparison.goal, s)
    return quaternion_rates(comparison.start, comparison.goal, s)


def candidate_path(comparison: Comparison, candidate: Candidate,
                   s: np.ndarray) -> Tuple[Optional[np.ndarray], np.ndarray]:
    """Return angles (N, 3) or None and matrices (N, 3, 3) of ``candidate`` at any s (N,)."""
    name = comparison.parameterization
    if candidate.start is not None:
        return euler_line(candidate.start, candidate.step, s, name, comparison.extrinsic)
    if name == 'geodesic':
        return None, geodesic_path(comparison.start, comparison.rotation_vector, s)
    return None, straight_line(name, comparison.start, comparison.goal, s)
