"""
A C2 cubic spline on SO(3) through K >= 2 waypoints, with its angular velocity and acceleration.

The construction is scipy's ``RotationSpline`` (scipy 1.17): on [t_k, t_k+1], with h_k its
length and tau = t - t_k,

    R(t) = R_k exp(p_k(tau)),  p_k a cubic with p_k(0) = 0, p_k(h_k) = d_k = log(R_k^T R_k+1),
    p_k'(0) = w_k,  p_k'(h_k) = J_r(d_k)^-1 w_k+1,

where w_k is the body-frame angular velocity at knot k and J_r(r) = I - b [r]x + c [r]x^2 the
right Jacobian (b = (1 - cos theta) / theta^2, c = (theta - sin theta) / theta^3); its inverse
is I + [r]x / 2 + k [r]x^2 with k = (1 - (theta / 2) cot(theta / 2)) / theta^2.  The body
rate J_r(p) p' is then w_k at both ends of the pieces that meet at knot k, so omega is
continuous by construction.  Equal body angular accelerations J_r(p) p'' + N(p, p') on both
sides of the interior knots j = 1 ... K - 2 give the block-tridiagonal equations

    2 J_r(d_j-1) w_j-1 / h_j-1 + 4 (1 / h_j-1 + 1 / h_j) w_j + 2 J_r(d_j)^-1 w_j+1 / h_j
        = 6 d_j-1 / h_j-1^2 + 6 d_j / h_j^2 - N(d_j-1, J_r(d_j-1)^-1 w_j),

nonlinear through N, the part of the acceleration quadratic in p'.  The end conditions are
scipy's: w_0 = d_0 / h_0 and w_K-1 = d_K-2 / h_K-2, the first and the last knot move at the
constant rate of the geodesic to their neighbour (neither the natural nor the not-a-knot
end).  K = 2 is the geodesic itself at constant speed.  A ``start_rate`` (omega at the first
knot, fixed frame, rad/s in the spline's own time) replaces the first condition: w_0 =
R_0^-1 start_rate, known as the end rates are, so it moves to the right-hand side of the
first interior knot's equation and only the interior rates stay unknown; the spline leaves
its first waypoint along start_rate at that speed (against its first segment, if so: it
turns back within the first piece), C2 at the interior knots as before.  K = 2 with a start
rate is the cubic p_0 from w_0 to w_1 = d_0 / h_0, no longer a geodesic.

Rates are in the fixed frame, as everywhere in the package: dR/dt = [omega]x R, omega =
R_k J_l(p) p' and alpha = d omega / dt = R_k (J_l(p) p'' + d J_l(p) / dt p'), with the left
Jacobian J_l(p) = I + b [p]x + c [p]x^2.  scipy's ``RotationSpline(t, 1)`` and ``(t, 2)`` are
the body-frame R^T omega and R^T alpha.  Where this module differs from scipy, on purpose:

- Newton's method on the knot rates, from w = 0 (its first step is the spline without N),
  with N's exact Jacobian: N is a quadratic form in w_j alone, so the Jacobian adds to the
  diagonal blocks only.  It stops when what is left, estimated from the last two steps as
  if the convergence were only linear, is at most TOLERANCE times the largest knot rate:
  4 to 7 steps for Haar-random waypoints at spacings drawn in [0.2, 2] s, K = 3 to 1000.
  scipy iterates on N as a fixed point, at most 10 times to 1e-9, and such waypoints need
  20 to 50 of its iterations: it stops early, and its alpha jumps across the knots by 1e-5
  to 1e-2 of the largest alpha (bench/spline.py).  Spacings of 0.01 s or 1 s, drawn at
  random, with large turns (hundreds of rad/s) take Newton 8 to 47 steps, and 4 of 60 draws
  of K = 50 do not converge in MAX_ITERATIONS, a ValueError (0.001 s or 1 s: 6 of 60);
  scipy's alpha comes out NaN on 50 (60) of the same 60.
- Block cyclic reduction for each Newton step's linear system, where scipy calls
  ``solve_banded`` (numpy has no banded solver): log2(K / DENSE_BLOCKS) levels of batched
  3 x 3 eliminations, then LAPACK on the dense rest.  0.75 ms at K = 1000, against 23 ms
  for a Python loop of the block Thomas algorithm.
- d_k from the package's ``log`` (through the quaternion, accurate near a half turn), and
  b, c, their derivatives and k as Taylor series below SERIES_ANGLE (0.1 rad).  scipy
  switches at 1e-4 rad, where its closed forms of b' / theta and c' / theta are off by
  factors of 3 and 160 (harmless there, as they multiply terms of order theta^2), and its
  series for c' / theta reads 12604 for 1260.
- Times outside [t_0, t_K-1] are refused with a ValueError; scipy extrapolates the end
  pieces' cubics.

Everything is float64 and vectorized over the samples and the knots; the Python loops are
the Newton steps and the cyclic reduction's levels.
"""

import functools
from typing import List, Optional, Tuple

import numpy as np

from .rates import SERIES_ANGLE
from ..paths.geodesic import relative_rotation_vector
from ..paths.waypoints import check_steps, MIN_STEP
from ..rotations.matrices import check_rotation
from ..rotations.validation import as_float_array, describe, exact

#: Newton stops once what its steps leave is at most this times the largest knot rate.
TOLERANCE = 1e-13
#: More Newton steps than this is a ValueError (see the module docstring).
MAX_ITERATIONS = 50
#: Cyclic reduction stops at this many block rows and LAPACK solves what is left, dense:
#: 32 rows cost about 85 us so, against about 360 us for the levels down to one row.
DENSE_BLOCKS = 32
#: Entry (i, j) of a 3 x 3 matrix's adjugate is m[A] m[B] - m[C] m[D] over these flat
#: indices: the cofactor of (j, i), from the rows j + 1, j + 2 and columns i + 1, i + 2
#: (mod 3), whose cyclic order carries the sign.
_COFACTORS = np.array([[3 * ((j + row) % 3) + (i + column) % 3
                        for i in range(3) for j in range(3)]
                       for row, column in ((1, 1), (2, 2), (1, 2), (2, 1))])
#: The block rows of the knots' equations are [L | U | b | D], columns 0-2, 3-5, 6, 7-9.
#: Where an eliminated row's products go in its neighbours: from the row on the left (L y,
#: y = D^-1 [L, U, b]) into L, D and b; from the row on the right (U y) into D, U and b.
_FROM_LEFT = np.array([0, 1, 2, 7, 8, 9, 6])
_FROM_RIGHT = np.array([7, 8, 9, 3, 4, 5, 6])
#: What a kept row keeps of itself, b and D (its L and U are refilled); a row's blocks.
_KEEP = np.array([0.0] * 6 + [1.0] * 4)
_BLOCKS = np.array([0, 1, 2, 3, 4, 5, 7, 8, 9])
#: Where [d]x has +d (rows, columns, from d_0 d_1 d_2); -d sits at the transposed places.
_SKEW_AT = (np.array([2, 0, 1]), np.array([1, 2, 0]))
_IDENTITY = np.eye(3)[..., None]
#: The Horner rows of :class:`RotationSpline` from (cubic, square, linear), and their factors.
_HORNER = np.array([0, 0, 0, 1, 1, 1, 2])
_HORNER_MULTIPLES = np.array([1.0, 3.0, 6.0, 1.0, 2.0, 2.0, 1.0])[:, None]
#: The Taylor series of b, c, b' / theta and c' / theta below SERIES_ANGLE, in s = theta^2,
#: nested as the closed forms' cancellations need: b = 1/2 - s (1/24 - s (1/720 - s (1/40320
#: - s / 3628800))), c alike; b' / theta = -(1/12 - s (1/180 - s (1/6720 - s / 453600))),
#: c' / theta alike.  The divisors of the innermost terms, then each level's constants.
_SERIES_DIVISORS = np.array([[3628800.0], [39916800.0], [453600.0], [4989600.0]])
_SERIES_LEVELS = tuple(np.array(level)[:, None] for level in (
    (1 / 40320, 1 / 362880, 1 / 6720, 1 / 60480), (1 / 720, 1 / 5040, 1 / 180, 1 / 1260),
    (1 / 24, 1 / 120, 1 / 12, 1 / 60)))
_SERIES_FIRST = np.array([[1 / 2], [1 / 6]])
#: exp(p) entry by entry (row-major): b p_i p_j from the upper triangle's products (so that
#: both of a symmetric pair are one number), plus one of [cos, sinc p, -sinc p].
_OUTER = (np.array([0, 0, 0, 0, 1, 1, 0, 1, 2]), np.array([0, 1, 2, 1, 1, 2, 2, 2, 2]))
_TURN = np.array([0, 6, 2, 3, 0, 4, 5, 1, 0])

Samples = Tuple[np.ndarray, np.ndarray, np.ndarray]
#: The pieces (n,) and times into them (n,) of samples, their R (n, 3, 3) or None and their
#: omega and alpha (n, 3) each, or None: what :meth:`RotationSpline.evaluate` returns.
Evaluated = Tuple[np.ndarray, np.ndarray, Optional[np.ndarray],
                  Optional[Tuple[np.ndarray, np.ndarray]]]


class RotationSpline:
    """
    The C2 spline through rotations ``matrices`` (K, 3, 3) at knot ``times`` (K,) in s.

    ``times`` must be finite and strictly increasing, K >= 2, and each matrix a rotation
    (``check_rotation``); anything else is a ValueError naming the argument.  Attributes,
    read-only copies: ``times`` (K,), ``steps`` (K - 1,) between them, ``matrices``
    (K, 3, 3) and ``knot_angular_velocities`` (K, 3), omega at the knots in rad/s, fixed
    frame.  ``start_rate`` (3,), finite, rad/s in
    the fixed frame, is omega at the first knot instead of scipy's end condition there
    (module docstring); None keeps scipy's.  Calling it samples it (see
    :meth:`__call__`): at the knots it gives the waypoints back, exactly but for the last,
    R_K-2 exp(d_K-2), which meets it to rounding (to check_rotation's 1e-6 for matrices
    that far from SO(3)).  Neighbours exactly a half turn apart are joined about the axis
    the package's ``log`` picks.
    """

    def __init__(self, times, matrices, start_rate: Optional[np.ndarray] = None) -> None:
        """Check the waypoints and solve for the knot rates (see the module docstring)."""
        times, steps = _knot_times(times)
        matrices = check_rotation(matrices, 'matrices')
        if matrices.shape != (times.size, 3, 3):
            raise ValueError(f'matrices must have shape ({times.size}, 3, 3), one rotation per'
                             f' time, got shape {matrices.shape}')
        first = None if start_rate is None else exact(start_rate, 'start_rate', (3,))
        self._solve(times, matrices, steps, relative_rotation_vector(matrices[:-1], matrices[1:]),
                    first)

    @classmethod
    def from_checked(cls, times: np.ndarray, matrices: np.ndarray,
                     start_rate: Optional[np.ndarray] = None,
                     motion: Optional[np.ndarray] = None) -> 'RotationSpline':
        """
        Return the spline of waypoints checked already: the fast path of callers that did.

        The constructor checks its arguments for public callers; the planner and a moving
        start's retries (:meth:`with_start_rate`) have checked them, and need not pay for
        it, nor for the segments' d again, which ``motion`` (K - 1, 3) gives if not None
        (``relative_rotation_vector(matrices[:-1], matrices[1:])``).  ``times`` must be
        float64 (K,), K >= 2, at least MIN_STEP apart, ``matrices`` float64 rotations
        (K, 3, 3) and ``start_rate`` finite (3,) or None: nothing here checks them.
        """
        spline = cls.__new__(cls)
        spline._solve(times, matrices, times[1:] - times[:-1],
                      relative_rotation_vector(matrices[:-1], matrices[1:]) if motion is None
                      else motion, start_rate)
        return spline

    def with_start_rate(self, start_rate: np.ndarray) -> 'RotationSpline':
        """Return the spline through the same waypoints leaving at ``start_rate`` (3,)."""
        return RotationSpline.from_checked(self.times, self.matrices, start_rate, self._deltas.T)

    def _solve(self, times: np.ndarray, matrices: np.ndarray, steps: np.ndarray,
               motion: np.ndarray, start_rate: Optional[np.ndarray]) -> None:
        """Solve for the knot rates and the pieces' cubics of checked waypoints."""
        # Copies, read-only: sampling relies on them, and the caller's arrays stay theirs.
        self.times, self.matrices = np.array(times), np.array(matrices)
        for array in (self.times, self.matrices):
            array.setflags(write=False)
        # Component-first, segment or knot last, here and below: numpy loops along the
        # segments, not over 3 x 3 blocks.
        self.steps, self._deltas = np.array(steps), np.ascontiguousarray(motion.T)
        self.steps.setflags(write=False)
        deltas = self._deltas
        first = None
        if start_rate is not None:
            # R_0 w_0 is omega at the first knot: solving for w_0, rather than taking R_0^T,
            # gives start_rate back to rounding even for a matrix check_rotation let pass
            # 1e-6 off SO(3).
            first = np.linalg.solve(matrices[0], start_rate)
        rates, inverse = _knot_rates(steps, deltas, first)
        self._rates = rates
        # p_k'(h_k), then the cubics' coefficients of tau, tau^2 and tau^3 (Hermite form),
        # with the multiples Horner's rule takes for p, p' and p'' (cubic, 3 cubic, 6 cubic,
        # square, 2 square twice, linear): (3, 7, K - 1), gathered at once per sample.
        start, end = rates[:, :-1], np.einsum('ijn,jn->in', inverse, rates[:, 1:])
        square = (3 * deltas - steps * (2 * start + end)) / steps**2
        cubic = (steps * (start + end) - 2 * deltas) / steps**3
        self._horner = (np.stack([cubic, square, start], axis=1)[:, _HORNER]
                        * _HORNER_MULTIPLES)
        self._starts = np.ascontiguousarray(matrices[:-1].transpose(1, 2, 0))

    @functools.cached_property
    def knot_angular_velocities(self) -> np.ndarray:
        """Return omega (K, 3) at the knots, rad/s, fixed frame (read-only)."""
        omega = np.einsum('nij,jn->ni', self.matrices, self._rates)
        omega.setflags(write=False)
        return omega

    def __call__(self, t) -> Samples:
        """
        Return R (..., 3, 3), omega (..., 3) in rad/s and alpha (..., 3) in rad/s^2 at t (...).

        Fixed frame: dR/dt = [omega]x R, alpha = d omega / dt.  Every t must lie in
        [times[0], times[-1]]: the spline is not extrapolated.  At an interior knot the
        piece that starts there is used; the two pieces agree there, omega by construction
        and alpha as far as the knot rates have converged.
        """
        t = as_float_array(t, 't')
        _, _, matrices, rates = self.evaluate(self.check_times(t))
        return (matrices.reshape(t.shape + (3, 3)), rates[0].reshape(t.shape + (3,)),
                rates[1].reshape(t.shape + (3,)))

    def check_times(self, t: np.ndarray) -> np.ndarray:
        """Return finite float64 times t (...) flat (n,) if within the knots, else ValueError."""
        flat = t.reshape(-1)
        outside = (flat < self.times[0]) | (flat > self.times[-1])
        if outside.any():
            first, last = float(self.times[0]), float(self.times[-1])
            raise ValueError(f't must lie in [{first!r}, {last!r}], the knot times, got t ='
                             f' {float(flat[np.argmax(outside)])!r}')
        return flat

    def evaluate(self, t: np.ndarray, matrices: bool = True, rates: bool = True) -> Evaluated:
        """
        Sample the spline at checked times t (n,) within the knots (:meth:`__call__`).

        Return each sample's piece and time into it, and R and (omega, alpha) where asked
        for, else None: the timing asks for the rates alone, often.
        """
        # t >= times[0] puts every piece at 0 or above; t = times[-1] is the last piece's end.
        piece = np.searchsorted(self.times, t, side='right') - 1
        np.minimum(piece, self.times.size - 2, out=piece)
        tau = t - self.times[piece]
        horner = np.take(self._horner, piece, axis=-1)
        # p, p' and p'' (3, 3, n) by Horner's rule, the three at once.
        values = horner[:, :3] * tau + horner[:, 3:6]
        values[:, :2] *= tau
        values[:, :2] += horner[:, 6:7]
        values[:, 0] *= tau
        p = values[:, 0]
        # einsum's sums round by the layout of their operands (its SIMD paths fuse): p, and
        # p' below, sample-major, the layout with which the plans were recorded.
        major = np.asfortranarray(p)
        angle2 = np.einsum('in,in->n', major, major)
        coefficients = _coefficients(np.sqrt(angle2))
        starts = self._starts[..., piece]
        rotations = moving = None
        if matrices:
            # exp(p) = cos I + sinc [p]x + b p p^T: cos = 1 - theta^2 b, sinc = 1 - theta^2 c.
            cos, sinc = 1 - angle2 * coefficients[:2]
            turn = sinc * p
            parts = np.concatenate([cos[None], turn, -turn])[_TURN]
            step = (coefficients[0] * p)[_OUTER[0]] * p[_OUTER[1]] + parts
            # R_k times the piece's exp(p), sample-first.
            rotations = np.einsum('iln,ljn->nij', starts, step.reshape(3, 3, -1))
        if rates:
            moving = _rates(starts, np.concatenate([values, values[:2]]), coefficients,
                            np.einsum('in,in->n', major, np.asfortranarray(values[:, 1])))
        return piece, tau, rotations, moving


def _rates(starts: np.ndarray, values: np.ndarray, coefficients: np.ndarray,
           along: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return omega and alpha (n, 3) of samples: R_k (3, 3, n), p, p' and p'' (5, 3, n).

    The components are doubled (x y z x y), so that u x v is u[1:4] v[2:5] - u[2:5] v[1:4];
    ``along`` (n,) is p . p'.  omega = R_k J_l(p) p', alpha = R_k (J_l(p) p'' + d J_l(p) / dt
    p'), through cross = p x p', inner = p x p'', double = p x cross, p x inner, p' x cross.
    """
    b, c, db, dc = coefficients
    p, derivatives = values[:, 0], values[:, 1:]
    dp = derivatives[:3, 0]
    first = p[1:4, None] * derivatives[2:5] - p[2:5, None] * derivatives[1:4]
    doubled = np.concatenate([first, first[:2]])
    second = p[1:4, None] * doubled[2:5] - p[2:5, None] * doubled[1:4]
    cross, double = first[:, 0], second[:, 0]
    turned = derivatives[1:4, 0] * doubled[2:5, 0] - derivatives[2:5, 0] * doubled[1:4, 0]
    # J_l(p) p'' plus d J_l(p) / dt p'; d theta / dt = (p . p') / theta, as in rates.py.
    alpha = (derivatives[:3, 1] + b * first[:, 1] + c * second[:, 1] + c * turned
             + along * (db * cross + dc * double))
    return (np.einsum('iln,ln->ni', starts, dp + b * cross + c * double),
            np.einsum('iln,ln->ni', starts, alpha))


def _knot_times(times) -> Tuple[np.ndarray, np.ndarray]:
    """Return ``times`` as float64 (K,) and their steps if K >= 2, finite and increasing."""
    times = as_float_array(times, 'times')
    if times.ndim != 1:
        raise ValueError(f'times must have shape (K,), got shape {times.shape}')
    if times.size < 2:
        raise ValueError(f'times must hold K >= 2 knots, got {describe(times)}')
    steps = times[1:] - times[:-1]
    shortest = steps.min()
    if shortest <= 0:
        i = int(np.argmax(steps <= 0))
        raise ValueError(f'times must be strictly increasing, got times[{i}] ='
                         f' {float(times[i])!r} then times[{i + 1}] = {float(times[i + 1])!r}')
    if shortest < MIN_STEP:
        check_steps(times)
    return times, steps


def _coefficients(theta: np.ndarray) -> np.ndarray:
    """
    Return b, c, b' / theta and c' / theta (4, n) at angles theta (n,) >= 0.

    J_l = I + b [r]x + c [r]x^2 and J_r = I - b [r]x + c [r]x^2.  Closed forms from
    SERIES_ANGLE up, through the half angle (1 - cos = 2 sin^2 of it); below, where they
    cancel, the Taylor series of rates.py, only where needed: sampling calls this per sample.
    """
    t = np.maximum(theta, SERIES_ANGLE)
    half = 0.5 * t
    half_sin = np.sin(half)
    twice = 2 * half_sin
    versine, sin = twice * half_sin, twice * np.cos(half)
    excess = t - sin
    t2 = t * t
    t4 = t2 * t2
    values = np.empty((4,) + theta.shape)
    np.divide(versine, t2, out=values[0])
    np.divide(excess, t2 * t, out=values[1])
    np.divide(t * sin - 2 * versine, t4, out=values[2])
    np.divide(t * versine - 3 * excess, t4 * t, out=values[3])
    small = theta < SERIES_ANGLE
    if small.any():
        s = theta[small] ** 2
        series = _SERIES_LEVELS[0] - s / _SERIES_DIVISORS
        for level in _SERIES_LEVELS[1:]:
            series = level - s * series
        # b and c take one level more; -(1/12 - s (...)) is -1/12 + s (...) to the bit.
        np.subtract(_SERIES_FIRST, s * series[:2], out=series[:2])
        np.negative(series[2:], out=series[2:])
        values[:, small] = series
    return values


def _inverse_coefficient(theta: np.ndarray) -> np.ndarray:
    """Return k of J_r^-1 = I + [r]x / 2 + k [r]x^2 at angles theta (n,) in [0, pi]."""
    t = np.maximum(theta, SERIES_ANGLE)
    k = (1 - 0.5 * t / np.tan(0.5 * t)) / (t * t)
    small = theta < SERIES_ANGLE
    if small.any():
        s = theta[small] ** 2
        # 1 - (t / 2) cot(t / 2) = t^2 / 12 + t^4 / 720 + ...: it cancels as b and c do.
        k[small] = 1 / 12 + s * (1 / 720 + s * (1 / 30240 + s * (1 / 1209600 + s / 47900160)))
    return k


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Return the products of 3 x 3 and 3 x m blocks given component-first, (3, 3 or m, n)."""
    return np.einsum('ijn,jkn->ikn', a, b)


def _knot_rates(steps: np.ndarray, deltas: np.ndarray,
                first: Optional[np.ndarray] = None) -> Tuple[np.ndarray, np.ndarray]:
    """
    Return the body-frame knot rates w (3, K) by Newton's method, and J_r(d)^-1 (3, 3, K - 1).

    ``deltas`` are the segments' d (3, K - 1); ``first`` (3,), if given, is w_0 instead of
    d_0 / h_0.  N(d, v) = (d . v) C v + c v x (d x v), with
    C = -b' / theta [d]x + c' / theta [d]x^2, is the body acceleration's term quadratic in
    v = p'(h) = A w, A = J_r(d)^-1, at the end of the segment before knot j; d is fixed, so
    N is an exact quadratic form Q_iab w_a w_b in the knot rate: with d . A w = d . w
    (A^T d = d), Q_iab = (C A)_ia d_b + c ((A e_a) x ([d]x A e_b))_i.
    """
    theta = np.linalg.norm(deltas, axis=0)
    b, c, db, dc = _coefficients(theta)
    skew = np.zeros((3,) + deltas.shape)
    skew[_SKEW_AT] = deltas
    skew[_SKEW_AT[::-1]] = -deltas
    square = _product(skew, skew)
    identity = _IDENTITY
    inverse = identity + 0.5 * skew + _inverse_coefficient(theta) * square
    rates = np.zeros((3, steps.size + 1))
    rates[:, 0] = deltas[:, 0] / steps[0] if first is None else first
    rates[:, -1] = deltas[:, -1] / steps[-1]
    if steps.size == 1:
        return rates, inverse
    # The interior knots' rows [L | U | b | D]: L and U stay, b and D take Newton's terms.
    part = slice(None, -1)  # the segment before each interior knot
    rows = np.empty((3, 10, steps.size - 1))
    rows[:, :3] = 2 * (identity - b[part] * skew[..., part] + c[part] * square[..., part]) \
        / steps[:-1]
    rows[:, 3:6] = 2 * inverse[..., 1:] / steps[1:]
    diagonal = (4 / steps[:-1] + 4 / steps[1:]) * identity
    rows[:, 7:] = diagonal
    known = 6 * (deltas[:, :-1] / steps[:-1]**2 + deltas[:, 1:] / steps[1:]**2)
    # The end rates are known: they move to the right-hand side.
    known[:, 0] -= rows[:, :3, 0] @ rates[:, 0]
    known[:, -1] -= rows[:, 3:6, -1] @ rates[:, -1]
    rows[:, :3, 0] = 0.0
    rows[:, 3:6, -1] = 0.0
    turned = _product(skew[..., part], inverse[..., part])
    # u x v of component-first vectors, their components doubled (x y z x y).
    vectors, turned = (np.concatenate([v, v[:2]]) for v in (inverse[..., part], turned))
    form = (_product(-db[part] * skew[..., part] + dc[part] * square[..., part],
                     inverse[..., part])[:, :, None] * deltas[None, None, :, part]
            + c[part] * (vectors[1:4, :, None] * turned[2:5, None]
                         - vectors[2:5, :, None] * turned[1:4, None]))
    form = 0.5 * (form + np.swapaxes(form, 1, 2))
    solve = _ReducedSolve(rows) if rows.shape[-1] > DENSE_BLOCKS else _DenseSolve(rows)
    ends = float(abs(rates).max())  # the end rates': the interior ones are 0 so far
    # The iterate stays in ``rates``, a layout einsum's sums below round with as recorded.
    interior = rates[:, 1:-1]
    previous = 0.0
    # From w = 0, where N and its Jacobian vanish, the first step solves M w = known.
    jacobian, right = diagonal, known
    for iteration in range(MAX_ITERATIONS):
        # N's Jacobian is 2 Q w, so N = (2 Q w) w / 2 and Newton's system for the new w is
        # (M + 2 Q w) w_new = known - N + 2 Q w w = known + N.
        if iteration:
            half = np.einsum('iabn,bn->ian', form, interior)
            right = known + np.einsum('ian,an->in', half, interior)
            jacobian = diagonal + 2 * half
        new = solve(jacobian, right)
        step = float(abs(new - interior).max())
        interior[...] = new
        # What is left after this step, were the convergence only linear at the rate seen,
        # r = step / previous: r / (1 - r) times the step.  Newton's leaves less.
        left = step if step >= previous else step * step / (previous - step)
        if left <= TOLERANCE * max(ends, float(abs(new).max())):
            return rates, inverse
        previous = step
    raise ValueError(f'times and matrices: the knot rates did not converge in {MAX_ITERATIONS}'
                     f' Newton steps (last step {step:.3g} rad/s)')


def _inverse(blocks: np.ndarray) -> np.ndarray:
    """Return the inverses of 3 x 3 blocks (3, 3, n) by cofactors: LAPACK's batch is slower."""
    flat = blocks.reshape(9, -1)
    factors = flat[_COFACTORS]
    adjugate = factors[0] * factors[1] - factors[2] * factors[3]
    # Expansion along row 0: its cofactors are the adjugate's column 0.
    determinant = np.einsum('jn,jn->n', flat[:3], adjugate[::3])
    return (adjugate / determinant).reshape(blocks.shape)


def _block_tridiagonal_solve(rows: np.ndarray) -> np.ndarray:
    """
    Solve L_j x_j-1 + D_j x_j + U_j x_j+1 = b_j for x (3, n), rows [L | U | b | D] (3, 10, n).

    L_0 and U_n-1 must be zero.  Block cyclic reduction: each level solves the odd rows for
    their unknowns in terms of their even neighbours, all at once, and leaves a system of
    the even rows half as long, until DENSE_BLOCKS rows or fewer are left for LAPACK; the
    odd unknowns then follow back up the levels.  No pivoting across blocks, as in block
    LU: the spline's system is block diagonally dominant (|J_r| <= 1, |J_r^-1| <= pi / 2).
    """
    levels: List[np.ndarray] = []
    while rows.shape[-1] > DENSE_BLOCKS:
        keep, drop = (rows.shape[-1] + 1) // 2, rows.shape[-1] // 2
        odd = rows[..., 1::2]
        # Odd row 2j + 1: x = y_b - y_L x_2j - y_U x_2j+2, with y = D^-1 [L, U, b]; its even
        # neighbours 2j + 2 (through their L) and 2j (through their U) take y in.
        solved = _product(_inverse(odd[:, 7:]), odd[:, :7])
        left = _product(rows[:, :3, 2::2], solved[..., :keep - 1])
        right = _product(rows[:, 3:6, 0:2 * drop:2], solved)
        levels.append(solved)
        rows = rows[..., ::2] * _KEEP[:, None]
        rows[:, _FROM_LEFT, 1:] -= left
        rows[:, _FROM_RIGHT, :drop] -= right
    x = _dense_solve(rows)
    for solved in reversed(levels):
        keep, drop = x.shape[-1], solved.shape[-1]
        # The last odd row has no right neighbour when n is even: x_n = 0 there.
        padded = np.concatenate([x, np.zeros((3, drop + 1 - keep))], axis=-1)
        neighbours = np.concatenate([padded[:, :drop], padded[:, 1:]])
        full = np.empty((3, keep + drop))
        full[:, ::2] = x
        full[:, 1::2] = solved[:, 6] - np.einsum('ijn,jn->in', solved[:, :6], neighbours)
        x = full
    return x


def _dense_solve(rows: np.ndarray) -> np.ndarray:
    """Do :func:`_block_tridiagonal_solve` for n <= DENSE_BLOCKS, as one dense system."""
    return _DenseSolve(rows)(rows[:, 7:], rows[:, 6])


class _ReducedSolve:
    """Solve the rows' system for its D blocks and b as given, by cyclic reduction."""

    def __init__(self, rows: np.ndarray) -> None:
        """Keep ``rows`` (3, 10, n), whose L and U stay, to fill in their D and b."""
        self._rows = rows

    def __call__(self, diagonal: np.ndarray, right: np.ndarray) -> np.ndarray:
        """Return x (3, n) for the D blocks ``diagonal`` (3, 3, n) and b ``right`` (3, n)."""
        self._rows[:, 6] = right
        self._rows[:, 7:] = diagonal
        return _block_tridiagonal_solve(self._rows)


class _DenseSolve:
    """
    :func:`_dense_solve` for systems of one L and U: only D and b change from call to call.

    Newton's steps on the knot rates are such systems; few knots (the plans' usual 3 to 10)
    cost little but numpy's calls, so each step writes its D blocks into the one matrix.
    """

    def __init__(self, rows: np.ndarray) -> None:
        """Lay out the L and U blocks of ``rows`` (3, 10, n), n <= DENSE_BLOCKS, dense."""
        count = rows.shape[-1]
        positions, sources, self._diagonal = _dense_positions(count)
        self._matrix = np.zeros(9 * count * count)
        self._matrix[positions] = np.ravel(rows)[sources]
        self._shape = (3 * count, 3 * count)

    def __call__(self, diagonal: np.ndarray, right: np.ndarray) -> np.ndarray:
        """Return x (3, n) for the D blocks ``diagonal`` (3, 3, n) and b ``right`` (3, n)."""
        self._matrix[self._diagonal] = diagonal
        return np.linalg.solve(self._matrix.reshape(self._shape),
                               right.T.reshape(-1)).reshape(-1, 3).T


@functools.lru_cache(maxsize=DENSE_BLOCKS)
def _dense_positions(count: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Return where the blocks of n = ``count`` rows (3, 10, n) go in the dense (3n, 3n), flat.

    The positions of the valid blocks, flat, with where each comes from in the rows, flat,
    and the positions of D alone (3, 3, n).
    """
    row, column, block = np.meshgrid(np.arange(3), np.arange(9), np.arange(count),
                                     indexing='ij')
    # L multiplies x_j-1, U x_j+1 and D x_j.
    other = block + np.repeat([-1, 1, 0], 3)[column]
    valid = (other >= 0) & (other < count)
    flat = (3 * block + row) * 3 * count + 3 * other + column % 3
    sources = (10 * row + _BLOCKS[column]) * count + block
    return flat[valid], sources[valid], flat[:, 6:]
