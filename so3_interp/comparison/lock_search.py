"""
The best member of a gimbal-locked boundary's family for each of the 8 Euler combinations.

At a locked end only a + sign * c is fixed, so each candidate has a free angle there (two
when both ends are locked), and it uses the member whose total distance D is smallest.  Its
start angles and steps are affine in the free angles as long as no step crosses the end of
its way's range (S: [-pi, pi]; L: [pi, 2 pi] or [-2 pi, -pi]); D is smooth on each such
piece and jumps between them.  The search:

1. scans a grid of members on a few samples, and the members just beside every jump, and
   picks starts among them (:func:`_scan`; with two free angles from each side of a jump
   first, :func:`_spread`);
2. with one free angle (:func:`_one_free`), zooms into each start on the first level's
   samples: the best of a few members around it (:func:`_zoom`), as the norms 1, inf and
   angle split a basin into nearby minima; then, for the best start of each combination,
   a finer zoom and a close-in on a sign change of D' with its exact derivative
   (:func:`_bracket`), which stops exactly at the piece's end where D keeps falling
   towards a jump;
3. with two (:func:`_two_free`), Newton steps in a trust region with D's exact gradient and
   Hessian from every start, then a compass search (:func:`_compass`) from the best of each
   combination (from more, and for more rounds, where few samples make D kinky), both
   sliding along a piece's end; where the compass search ends on a piece's end, the search
   of step 2 along it (:func:`_along_ends`), as the zoom and the bracket work on any line;
4. refines once more on more samples (:data:`LEVELS`).

The levels' sample counts are capped, so beyond them the search costs the same at any N;
only the 8 chosen lines are measured on the N samples.  A locked end's solution sets 1 and 2
belong to the same family, and the set-2 map (a + pi, -b or pi - b, c + pi) sends a line to
a line through the same matrices, so all four transitions share these 8 optima
(:func:`locked_candidates`).
"""

import copy
from typing import Sequence, Tuple

import numpy as np

from ..paths.geodesic import geodesic_entries
from ..paths.lines import GOAL_ROWS, LONG_WAY, measure_euler_lines, short_and_long, START_ROWS
from ..paths.metrics import entries_distance
from ..rotations.euler import euler_to_entries, GimbalLock, normalize_angles, TWO_PI
from ..rotations.matrices import entries_relative_angle
from ..rotations.sequences import parse_sequence

#: Samples of the grid scan (one free angle, two; at most N) and the grid's size per free
#: angle.
SCAN_SAMPLES = (33, 17)
GRID = (64, 16)
#: Starts per combination (one free angle, two): the best of the grid minima and the
#: points beside the jumps, the best beside each angle's jumps, and whether the first take
#: the best of each side first (:func:`_spread`; with one free angle that loses the second
#: best minimum of a side too often).
STARTS = ((3, 0, False), (2, 1, True))
#: The refinement's levels: samples (at most N) and rounds.  The first refines the
#: starts, the second the best of each combination.  On more than the last
#: level's samples the optimum moves by about 1e-4 rad at most (the sum over t_i tends to
#: an integral), which changes D by far less than 1e-6 relative, so no level uses N itself.
LEVELS = ((129, 4), (513, 4))
#: How far the optimum of a level may lie from that of the level before (rad): with N
#: samples the sum over t_i moves it by O(1 / N^2), seen up to 0.02 from 64 samples.
SHIFT = 0.05
#: How far beside a jump of a step the scan looks (rad).  The refinement then goes on to the
#: jump itself where D falls towards it; a piece narrower than twice this is not scanned,
#: so that one a rounding of the input opens up (two jumps that coincide for the exact
#: input) does not change the answer.
EDGE = 1e-6
#: The compass search's first distance (rad), its rounds at least and at most, and per
#: combination its samples per start and its samples times starts per round: few samples
#: give D more kinks and narrow valleys, so there it runs from more starts, and for more
#: rounds, measuring no more matrices than at N = 100 (two free angles).
COMPASS = (0.02, (18, 36), 32, 1800)
#: The zoom around each start (one free angle): its half width (rad), its members'
#: matrices at most (members times samples), and its members at least and at most.
ZOOM = (2 * TWO_PI / GRID[0], 800, 9, 33)
#: The squared Frobenius distance, the search's own norm for finding where a line follows
#: the geodesic (:func:`_two_free`).
SQUARED = 'fro squared'
#: Members along a piece's end (two free angles), and the minima among them zoomed into.
ALONG, ALONG_STARTS = 32, 2
#: Its Newton steps towards a vertex.
VERTEX_STEPS = 4
#: Samples per block of the evaluation, to bound the memory of the derivatives.
BLOCK = 1024
#: Below this, sin(angle) is taken as 0 and the angle norms' derivatives as 0 (a sample
#: where the path touches the geodesic).
TINY = 1e-12


class _Problem:
    """
    The 8 combinations' lines of one pair as affine functions of the free angles p (F,).

    Start angles u(p) = u0 + U p and goal angles g(p) = g0 + G p, U and G (3, F): a locked
    end's member is (k - sign x, middle, x), a regular end keeps its set 1.  On a piece the
    steps are s(p) = s0 + (G - U) p and angle j moves as u_j (1 - t) + (g_j + 2 pi n_j) t.
    """

    def __init__(self, sets: Sequence[np.ndarray], locks: Sequence[GimbalLock]) -> None:
        ends = [end for end in (0, 1) if bool(locks[end].singular)]
        self.free = len(ends)
        bases, slopes = [], []
        for end in (0, 1):
            lock = locks[end]
            slope = np.zeros((3, self.free))
            if end in ends:
                bases.append(np.array([float(lock.invariant), float(lock.middle), 0.0]))
                slope[:, ends.index(end)] = (-float(lock.sign), 0.0, 1.0)
            else:
                bases.append(np.asarray(sets[end][0], dtype=np.float64))
            slopes.append(slope)
        (self.u0, self.g0), (self.U, self.G) = bases, slopes
        self.S = self.G - self.U

    def starts(self, p: np.ndarray) -> np.ndarray:
        """Start angles (..., 3) at the free angles p (..., F)."""
        return self.u0 + p @ self.U.T

    def wrapped_steps(self, p: np.ndarray) -> np.ndarray:
        """Return the 8 combinations' steps (8, ..., 3) at p (..., F), by the S/L rule."""
        short, long = short_and_long(self.starts(p), self.g0 + p @ self.G.T)
        way = LONG_WAY.reshape((8,) + (1,) * (p.ndim - 1) + (3,))
        return np.where(way, long, short)

    def coefficients(self, t: np.ndarray) -> np.ndarray:
        """Return d theta_j(t) / dp_f (2, F, M) of the first and last angle at the times t."""
        return np.stack([np.outer(self.U[j], 1.0 - t) + np.outer(self.G[j], t)
                         for j in (0, 2)])


def _way_bounds(steps: np.ndarray, long_way: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Return the range (lo, hi) of each step's way (S: [-pi, pi]; L: its side)."""
    lo = np.where(long_way, np.where(steps > 0, np.pi, -TWO_PI), -np.pi)
    hi = np.where(long_way, np.where(steps > 0, TWO_PI, -np.pi), np.pi)
    return lo, hi


def _operator(axis: int, left: bool) -> Tuple[np.ndarray, np.ndarray]:
    """
    Entries (index, sign) of [e]x R (left) or R [e]x: out[k] = sign[k] * R[index[k]].

    Either product only permutes the entries of R with signs: the derivative of a factor
    about ``axis`` at the left or right end of the product.
    """
    skew = np.zeros((3, 3))
    i, j = (axis + 1) % 3, (axis + 2) % 3
    skew[j, i], skew[i, j] = 1.0, -1.0
    index, sign = np.zeros(9, dtype=int), np.zeros(9)
    for r in range(3):
        for c in range(3):
            line = skew[r] if left else skew[:, c]
            if line.any():
                s = int(np.flatnonzero(line)[0])
                index[3 * r + c] = 3 * s + c if left else 3 * r + s
                sign[3 * r + c] = skew[r, s] if left else skew[s, c]
    return index, sign


def _apply(operator: Tuple[np.ndarray, np.ndarray], entries: np.ndarray) -> np.ndarray:
    index, sign = operator
    return sign.reshape((9,) + (1,) * (entries.ndim - 1)) * entries[index]


class _Measure:
    """D, and its derivatives in p, of a pair's lines on fixed sample times."""

    def __init__(self, problem: _Problem, sequence: str, extrinsic: bool, t: np.ndarray,
                 geodesic, norm: str) -> None:
        self.sequence, self.extrinsic, self.norm, self.t = sequence, extrinsic, norm, t
        self.reference = geodesic_entries(*geodesic, t)
        self.coefficients = problem.coefficients(t)
        # theta_1 turns the left factor intrinsic, the right one extrinsic; theta_3 the other.
        self.first = _operator('XYZ'.index(sequence[0]), not extrinsic)
        self.last = _operator('XYZ'.index(sequence[2]), extrinsic)

    def in_norm(self, norm: str) -> '_Measure':
        """Return this measure in another norm: the same times, reference and operators."""
        other = copy.copy(self)
        other.norm = norm
        return other

    def _blocks(self, starts, steps):
        """Yield the lines' entries (9, ..., B), the reference (9, 1, B) and the block."""
        t = self.t
        for low in range(0, t.size, BLOCK):
            block = slice(low, min(low + BLOCK, t.size))
            angles = [a[..., None] + d[..., None] * t[block] for a, d in zip(starts, steps)]
            entries = euler_to_entries(angles, self.sequence, self.extrinsic)
            reference = self.reference[:, block]
            yield (entries, reference.reshape((9,) + (1,) * (entries.ndim - 2) + (-1,)),
                   block)

    def totals(self, starts, steps) -> np.ndarray:
        """
        D of the lines with start angles and steps (3, P): D (P,).

        Or each angle's start angles and steps, three arrays each that broadcast to the
        lines' shape: D has that shape, and an angle's lines that several lines share are
        taken through cos and sin once.
        """
        total = 0.0
        for entries, reference, _ in self._blocks(starts, steps):
            total = total + np.sum(_norm(entries, reference, self.norm), axis=-1)
        return total

    def _terms(self, starts, steps, hessian: bool):
        """Yield per block d (P, B), its derivatives dp and, if asked, dpq (pairs f <= g)."""
        for entries, reference, block in self._blocks(starts, steps):
            d1, d3 = _apply(self.first, entries), _apply(self.last, entries)
            twice = ((_apply(self.first, d1), _apply(self.first, d3), _apply(self.last, d3))
                     if hessian else ())
            yield _norm_derivatives(entries, reference, (d1, d3), twice,
                                    self.coefficients[:, :, None, block], self.norm)

    def slopes(self, starts, steps):
        """D and its gradient (..., F) in the free angles, of lines given as to totals."""
        total = gradient = 0.0
        for d, dp, _ in self._terms(starts, steps, hessian=False):
            total = total + np.sum(d, axis=-1)
            gradient = gradient + np.stack([np.sum(x, axis=-1) for x in dp], axis=-1)
        return total, gradient

    def derivatives(self, starts: np.ndarray, steps: np.ndarray):
        """D (P,), its gradient (P, F) and its Hessian (P, F, F) in the free angles."""
        free = self.coefficients.shape[1]
        pairs = [(f, g) for f in range(free) for g in range(f, free)]
        total = np.zeros(starts.shape[1])
        gradient = np.zeros((starts.shape[1], free))
        hessian = np.zeros((starts.shape[1], free, free))
        for d, dp, dpq in self._terms(starts, steps, hessian=True):
            total += np.sum(d, axis=-1)
            gradient += np.stack([np.sum(x, axis=-1) for x in dp], axis=-1)
            for (f, g), value in zip(pairs, dpq):
                hessian[:, f, g] += np.sum(value, axis=-1)
                hessian[:, g, f] = hessian[:, f, g]
        return total, gradient, hessian


def _norm(entries: np.ndarray, reference: np.ndarray, norm: str) -> np.ndarray:
    """Return d = ||R - G|| of entry-first matrices (9, ...)."""
    if norm in ('angle', '2'):
        angle = entries_relative_angle(reference, entries)
        return angle if norm == 'angle' else 2.0 * np.sin(0.5 * angle)
    if norm == SQUARED:
        diff = entries - reference
        return np.sum(diff * diff, axis=0)
    return entries_distance(entries, reference, norm)


def _sums(diff: np.ndarray, norm: str) -> np.ndarray:
    """Column ('1') or row ('inf') sums of |R - G|, (3, ...)."""
    return np.abs(diff).reshape((3, 3) + diff.shape[1:]).sum(axis=0 if norm == '1' else 1)


def _norm_derivatives(entries: np.ndarray, reference: np.ndarray, turned, twice,
                      coefficients: np.ndarray, norm: str):
    """
    Return d, its derivatives dp (F of them) and dpq (pairs f <= g) from the entries' parts.

    dR/dp_f = c1_f R1 + c3_f R3 with ``turned`` = (R1, R3), R turned by the first and last
    factors' generators, and likewise the second derivatives from ``twice`` = (R11, R13, R33)
    (empty: no dpq).  Every sum over the entries is taken of these parts, and only then
    weighted by ``coefficients`` (2, F, ..., B), which differ by sample alone: that spares
    forming each derivative's nine entries.
    """
    c1, c3 = coefficients
    pairs = [(f, g) for f in range(len(c1)) for g in range(f, len(c1))] if twice else []

    def along(weights, parts):
        """Sum over the entries weights times each part."""
        return [np.sum(weights * part, axis=0) for part in parts]

    def first(sums):
        return [c1[f] * sums[0] + c3[f] * sums[1] for f in range(len(c1))]

    def second(sums):
        return [c1[f] * c1[g] * sums[0] + (c1[f] * c3[g] + c3[f] * c1[g]) * sums[1]
                + c3[f] * c3[g] * sums[2] for f, g in pairs]

    def products():
        """Sum over the entries dR/dp_f dR/dp_g (pairs f <= g)."""
        r1, r3 = turned
        return second([np.sum(r1 * r1, axis=0), np.sum(r1 * r3, axis=0),
                       np.sum(r3 * r3, axis=0)]) if pairs else []

    diff = entries - reference
    if norm in ('1', 'inf'):
        # Where no entry changes sign the largest sum is linear in R: weights +-1 or 0.
        sums = _sums(diff, norm)
        pick = np.arange(3).reshape((3,) + (1,) * (sums.ndim - 1)) == np.argmax(sums, axis=0)
        chosen = pick[None] if norm == '1' else pick[:, None]
        weights = (np.sign(diff).reshape((3, 3) + diff.shape[1:]) * chosen).reshape(diff.shape)
        return (np.max(sums, axis=0), first(along(weights, turned)),
                second(along(weights, twice)))
    if norm == SQUARED:
        return (np.sum(diff * diff, axis=0), first(along(2.0 * diff, turned)),
                [2.0 * (m + e) for m, e in zip(products(), second(along(diff, twice)))])
    if norm == 'fro':
        d = np.sqrt(np.sum(diff * diff, axis=0))
        inverse = np.where(d > TINY, 1.0 / np.maximum(d, TINY), 0.0)
        dp = [x * inverse for x in first(along(diff, turned))]
        dpq = [(m + e - dp[f] * dp[g]) * inverse
               for (f, g), m, e in zip(pairs, products(), second(along(diff, twice)))]
        return d, dp, dpq
    angle = entries_relative_angle(reference, entries)
    sin, cos = np.sin(angle), np.cos(angle)
    inverse = np.where(sin > TINY, 1.0 / np.maximum(sin, TINY), 0.0)
    # cos(angle) = (<G, R> - 1) / 2, so angle' = -<G, R'> / (2 sin(angle)).
    ap = [-0.5 * x * inverse for x in first(along(reference, turned))]
    apq = [-(0.5 * e + cos * ap[f] * ap[g]) * inverse
           for (f, g), e in zip(pairs, second(along(reference, twice)))]
    if norm == 'angle':
        return angle, ap, apq
    half_sin, half_cos = np.sin(0.5 * angle), np.cos(0.5 * angle)
    return (2.0 * half_sin, [half_cos * a for a in ap],
            [half_cos * a - 0.5 * half_sin * ap[f] * ap[g] for (f, g), a in zip(pairs, apq)])


def _level(t: np.ndarray, samples: int) -> np.ndarray:
    """Return a search level's times: t itself, or ``samples`` spread over [0, 1]."""
    return t if t.size <= samples else np.linspace(0.0, 1.0, samples)


def _edges(problem: _Problem, axis: np.ndarray) -> np.ndarray:
    """
    Free angles (K, F) just beside each piece's end, where a step's way jumps.

    A step of an S way jumps where the difference of its angles is pi, one of an L way
    also where it is 0.  A narrow piece, or D falling towards such a jump, holds no grid
    point, so the scan adds the points EDGE away from the jump on both sides (along the
    jump's line for two free angles, at the grid's values of the other angle).  A locked
    end's family turns both its first and last angle, so both steps move: the first half of
    the points is the first angle's, the second half the last angle's.
    """
    raw = problem.g0 - problem.u0
    points = []
    for j in (0, 2):
        slope = problem.S[j]
        f = int(np.argmax(np.abs(slope)))
        others = np.meshgrid(*([axis] * (problem.free - 1)), indexing='ij')
        others = [o.ravel() for o in others] if others else []
        for jump in (0.0, np.pi):
            for side in (-EDGE, EDGE):
                rest = sum(slope[g] * o for g, o in zip(
                    [g for g in range(problem.free) if g != f], others)) if others else 0.0
                value = (jump + side - raw[j] - rest) / slope[f]
                columns = list(others)
                columns.insert(f, np.broadcast_to(value, axis.shape if others else ()))
                points.append(np.stack(np.broadcast_arrays(*columns), axis=-1).reshape(-1,
                              problem.free))
    return np.mod(np.concatenate(points), TWO_PI)


def _lines(starts: np.ndarray, steps: np.ndarray, axis: int = 0):
    """
    Return each angle's start angles and steps of lines (..., 3), as _Measure.totals takes.

    No free angle moves the middle angle, so the members along ``axis`` share its line,
    and its cosines, with the first of them.
    """
    first = [slice(None)] * (starts.ndim - 1)
    first[axis] = slice(0, 1)
    middle = tuple(first) + (1,)
    return ([starts[..., 0], starts[middle], starts[..., 2]],
            [steps[..., 0], steps[middle], steps[..., 2]])


#: The shapes that put angle j's two ways on axis j of three.
_AXES = ((2, 1, 1), (1, 2, 1), (1, 1, 2))


def _scan(problem: _Problem, measure: _Measure):
    """Return starting points: free angles (8, K, F) and steps (8, K, 3)."""
    free = problem.free
    size = GRID[free - 1]
    axis = np.arange(size) * (TWO_PI / size)
    grid = np.stack(np.meshgrid(*([axis] * free), indexing='ij'), axis=-1).reshape(-1, free)
    points = np.concatenate([grid, _edges(problem, axis)])
    steps = problem.wrapped_steps(points)
    starts = problem.starts(points)
    # Each angle's two ways on an axis of its own, in the order of COMBINATIONS (the
    # product of the angles' ways): the 8 combinations share each angle's cosines.
    ways = np.stack(short_and_long(starts, problem.g0 + points @ problem.G.T))
    totals = measure.totals(starts.T, [ways[:, :, j].reshape(_AXES[j] + (-1,))
                                       for j in range(3)]).reshape(8, -1)
    # A grid minimum is no higher than its neighbours along each free angle (a torus); the
    # points beside the jumps all compete.
    on_grid = totals[:, :grid.shape[0]].reshape((8,) + (size,) * free)
    minimum = np.ones(on_grid.shape, dtype=bool)
    for dim in range(1, free + 1):
        for shift in (1, -1):
            minimum &= on_grid <= np.roll(on_grid, shift, axis=dim)
    # The best member often lies on a jump (two free angles: anywhere on the jump's line),
    # and the scan may rank the points beside each angle's jumps, half of them (_edges),
    # below a grid minimum elsewhere: those get starts of their own.
    best, beside, spread = STARTS[free - 1]
    score = np.concatenate([np.where(minimum, on_grid, np.inf).reshape(8, -1),
                            totals[:, grid.shape[0]:]], axis=1)
    picks = [_spread(score, steps, best) if spread
             else np.argsort(score, axis=1, kind='stable')[:, :best]]
    half = (points.shape[0] - grid.shape[0]) // 2
    for low in (grid.shape[0], grid.shape[0] + half) if beside else ():
        picks.append(low + np.argsort(totals[:, low:low + half], axis=1,
                                      kind='stable')[:, :beside])
    pick = np.concatenate(picks, axis=1)
    return points[pick], np.take_along_axis(steps, pick[..., None], axis=1)


def _spread(score: np.ndarray, steps: np.ndarray, count: int) -> np.ndarray:
    """
    Return per combination (8, K) the ``count`` best points, the best of each side first.

    A side is the signs of the outer steps (8, K, 3): the two ranges of a long way, and
    the halves of a short one.  Otherwise a combination's starts can all lie on one side
    of a jump beside a better one.
    """
    order = np.argsort(score, axis=1, kind='stable')
    sides = (steps[..., 0] > 0) * 2 + (steps[..., 2] > 0)
    picks = []
    for k, (row, side) in enumerate(zip(order, np.take_along_axis(sides, order, axis=1))):
        first = np.zeros(row.size, dtype=bool)
        first[np.unique(side, return_index=True)[1]] = True
        first &= np.isfinite(score[k, row])
        picks.append(np.concatenate([row[first], row[~first]])[:count])
    return np.array(picks)


def _newton_step(gradient: np.ndarray, hessian: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """
    Return Newton's step (P, F), at most ``radius`` long.

    Where the Hessian is not positive definite, the steepest descent of that length.
    """
    free = gradient.shape[1]
    if free == 1:
        curvature = hessian[:, 0, 0]
        convex = curvature > 0
        newton = -gradient[:, 0] / np.where(convex, curvature, 1.0)
        step = np.where(convex, newton, -np.sign(gradient[:, 0]) * radius)
        return np.clip(step, -radius, radius)[:, None]
    det = np.linalg.det(hessian)
    convex = (det > 0) & (hessian[:, 0, 0] > 0)
    safe = np.where(convex[:, None, None], hessian, np.eye(free))
    newton = -np.linalg.solve(safe, gradient[..., None])[..., 0]
    norm = np.linalg.norm(gradient, axis=1, keepdims=True)
    descent = -gradient / np.maximum(norm, TINY) * radius[:, None]
    step = np.where(convex[:, None], newton, descent)
    length = np.linalg.norm(step, axis=1)
    return step * np.minimum(1.0, radius / np.maximum(length, TINY))[:, None]


def _feasible(delta: np.ndarray, steps: np.ndarray, lo: np.ndarray, hi: np.ndarray,
              slope: np.ndarray) -> np.ndarray:
    """
    Shorten ``delta`` (P, F) so that the steps stay in their ways' ranges [lo, hi].

    A step already at the end of its range that delta pushes further pins delta to that
    end: with two free angles delta then slides along it.
    """
    for _ in range(slope.shape[1]):
        change = delta @ slope.T
        room = np.where(change > 0, hi - steps, np.where(change < 0, lo - steps, np.inf))
        ratio = np.where(change != 0, room / np.where(change != 0, change, 1.0), np.inf)
        ratio = np.maximum(ratio, 0.0)
        blocked = np.argmin(ratio, axis=1)
        fraction = np.minimum(1.0, ratio[np.arange(len(ratio)), blocked])
        if slope.shape[1] == 1:
            return delta * fraction[:, None]
        # Pinned to a range's end: keep only delta's part along that end (2 free angles).
        row = slope[blocked]
        pinned = fraction <= 0.0
        along = delta - (np.sum(row * delta, axis=1) / np.maximum(
            np.sum(row * row, axis=1), TINY))[:, None] * row
        delta = np.where(pinned[:, None], along, delta)
        if not pinned.any():
            return delta * fraction[:, None]
    return delta * fraction[:, None]


def _refine(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray,
            bounds, radius: np.ndarray, count: int):
    """
    Newton steps in a trust region on each point's piece; return p, steps and D.

    ``count`` steps each cost one evaluation with derivatives; the last point is only
    measured.  A step that does not lower D is undone and the region shrinks.
    """
    lo, hi = bounds
    total, gradient, hessian = measure.derivatives(problem.starts(p).T, steps.T)
    for round_ in range(count):
        delta = _feasible(_newton_step(gradient, hessian, radius), steps, lo, hi, problem.S)
        trial_p = p + delta
        trial_steps = np.clip(steps + delta @ problem.S.T, lo, hi)
        if round_ == count - 1:
            trial = measure.totals(problem.starts(trial_p).T, trial_steps.T), None, None
        else:
            trial = measure.derivatives(problem.starts(trial_p).T, trial_steps.T)
        better = trial[0] < total
        length = np.linalg.norm(delta, axis=1)
        radius = np.where(better, np.maximum(radius, 2.0 * length), 0.25 * length + TINY)
        p = np.where(better[:, None], trial_p, p)
        steps = np.where(better[:, None], trial_steps, steps)
        total = np.where(better, trial[0], total)
        if trial[1] is not None:
            gradient = np.where(better[:, None], trial[1], gradient)
            hessian = np.where(better[:, None, None], trial[2], hessian)
    return p, steps, total


def _compass(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray,
             bounds, total: np.ndarray, rounds: int):
    """
    Two free angles: ``rounds`` of a compass search from p (D ``total``); return as _refine.

    Newton (:func:`_refine`) stalls at the vertex of a cone, which the norms 1 and inf give
    where a line can follow the geodesic; the compass search tries 8 directions at a
    distance that halves whenever none of them lowers D, so it closes in on a vertex as on
    a smooth minimum.
    """
    lo, hi = bounds
    angles = np.arange(8) * (np.pi / 4)
    directions = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (8, 2)
    size = np.full(len(p), COMPASS[0])
    each_lo, each_hi = np.repeat(lo, 8, axis=0), np.repeat(hi, 8, axis=0)
    for _ in range(rounds):
        # A direction that leaves the piece stops at its end, or slides along it: the best
        # member often lies on a jump's line.
        delta = _feasible((size[:, None, None] * directions).reshape(-1, 2),
                          np.repeat(steps, 8, axis=0), each_lo, each_hi,
                          problem.S).reshape(len(p), 8, 2)
        trial_p = p[:, None, :] + delta
        trial_steps = np.clip(steps[:, None, :] + delta @ problem.S.T, lo[:, None], hi[:, None])
        values = measure.totals(*_lines(problem.starts(trial_p), trial_steps, axis=1))
        pick = np.argmin(values, axis=1)
        rows = np.arange(len(p))
        better = values[rows, pick] < total
        p = np.where(better[:, None], trial_p[rows, pick], p)
        steps = np.where(better[:, None], np.clip(trial_steps[rows, pick], lo, hi), steps)
        total = np.where(better, values[rows, pick], total)
        size = np.where(better, size, 0.5 * size)
    return p, steps, total


def _along_ends(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray,
                bounds, total: np.ndarray):
    """
    Two free angles: search the piece's end that p lies on, as with one; return as _refine.

    The best member often lies on a jump's line, where the compass search slides to the
    first minimum along it.  Along the line the search is the one of one free angle: the
    best of ALONG members over the line's piece, a zoom, and the bracket.
    """
    for j in (0, 2):
        lo, hi = bounds
        slope = problem.S[j]
        on_end = np.flatnonzero((steps[:, j] <= lo[:, j]) | (steps[:, j] >= hi[:, j]))
        if not on_end.size or not slope.any():
            continue
        # Step j stays put along the line; a move of 2 pi in the larger component closes it.
        direction = np.array([-slope[1], slope[0]]) / np.max(np.abs(slope))
        change = problem.S @ direction
        ends = (lo[on_end], hi[on_end])
        back, ahead = _piece(change, steps[on_end], ends)
        offsets = back + (ahead - back) * np.linspace(0.0, 1.0, ALONG)[:, None]  # (K, P)
        trial_p = p[on_end] + offsets[..., None] * direction
        trial_steps = np.clip(steps[on_end] + offsets[..., None] * change, *ends)
        values = measure.totals(*_lines(problem.starts(trial_p), trial_steps))
        # The best few minima along the line: D repeats along some lines up to kinks.
        minimum = np.ones(values.shape, dtype=bool)
        minimum[1:] &= values[1:] <= values[:-1]
        minimum[:-1] &= values[:-1] <= values[1:]
        pick = np.argsort(np.where(minimum, values, np.inf), axis=0,
                          kind='stable')[:ALONG_STARTS]  # (S, P)
        rows = np.arange(on_end.size)
        line_p = trial_p[pick, rows].reshape(-1, 2)
        line_steps = trial_steps[pick, rows].reshape(-1, 3)
        wide = [np.tile(end, (ALONG_STARTS, 1)) for end in ends]
        spacing = np.max(ahead - back) / (ALONG - 1)
        line_p, line_steps, line_total, spacing = _zoom(
            problem, measure, line_p, line_steps, wide, direction, 2.0 * spacing,
            _members(measure))
        best = np.argmin(line_total.reshape(ALONG_STARTS, -1), axis=0) * on_end.size + rows
        line_p, line_steps, line_total = _close_in(problem, measure, line_p[best],
                                                   line_steps[best], ends, direction, spacing)
        better = line_total < total[on_end]
        keep = on_end[better]
        p, steps, total = p.copy(), steps.copy(), total.copy()
        p[keep], steps[keep], total[keep] = line_p[better], line_steps[better], \
            line_total[better]
    return p, steps, total


def _piece(slope: np.ndarray, steps: np.ndarray, bounds) -> Tuple[np.ndarray, np.ndarray]:
    """
    Offsets (P,) of the ends of each point's piece from it along a line of the free angles.

    ``slope`` (3,) is the steps' change per unit along the line.  A line on which no step
    changes (a piece's end where the ends' signs are equal) is one piece: a circle, whose
    offsets of +-pi reach every member.
    """
    moves = slope != 0.0
    ends = [(bound[:, moves] - steps[:, moves]) / slope[moves] for bound in bounds]
    return (np.max(np.minimum(*ends), axis=1, initial=-np.pi),
            np.min(np.maximum(*ends), axis=1, initial=np.pi))


def _zoom(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray, bounds,
          direction: np.ndarray, width: float, points: int):
    """
    On a line: the best of ``points`` members spread over p +- width direction on p's piece.

    ``direction`` (F,) is (1,) for one free angle.  Return the best's free angles (P, F),
    steps (P, 3) and D (P,), and the spacing.  The norms 1, inf and angle give D kinks that
    split a basin into minima a few hundredths of a radian apart, which a root of D' from
    the scan's point would not choose between.
    """
    lo, hi = bounds
    slope = problem.S @ direction
    back, ahead = _piece(slope, steps, bounds)
    offsets = np.clip(np.linspace(-width, width, points)[:, None], back, ahead)  # (K, P)
    trial_p = p + offsets[..., None] * direction
    trial = np.clip(steps + offsets[..., None] * slope, lo, hi)
    totals = measure.totals(*_lines(problem.starts(trial_p), trial))
    pick = np.argmin(totals, axis=0)
    rows = np.arange(len(p))
    return (trial_p[pick, rows], trial[pick, rows], totals[pick, rows],
            2.0 * width / (points - 1))


def _bracket(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray,
             bounds, direction: np.ndarray, radius: np.ndarray, count: int):
    """
    On a line: close in on a sign change of D' from each point; return as _refine.

    Where D falls towards the end of the piece the end is the answer, exactly.  Otherwise
    [a, b] holds D'(a) < 0 < D'(b), and each round measures three points in it: the root of
    D' interpolated linearly (exact for a parabola), the crossing of the tangents at a
    and b (exact for a V, which the norms 1 and inf give near the geodesic), and its
    midpoint.  x is the offset from p along ``direction`` (F,).
    """
    lo, hi = bounds
    slope = problem.S @ direction
    back, ahead = _piece(slope, steps, bounds)
    here = np.zeros(len(p))

    def at(x, cols):
        """D and D' (K, C) at the offsets x (K, C) of the points ``cols``: one evaluation."""
        trial = np.clip(steps[cols] + x[..., None] * slope, lo[cols], hi[cols])
        total, gradient = measure.slopes(
            *_lines(problem.starts(p[cols] + x[..., None] * direction), trial))
        return total, gradient @ direction

    # p and a step of twice the radius each way, so that one evaluation finds the descent.
    reaches = np.stack([here, np.minimum(ahead, 2.0 * radius),
                        np.maximum(back, -2.0 * radius)])
    (d0, d_ahead, d_back), (g0, g_ahead, g_back) = at(reaches, np.arange(len(p)))
    forward = g0 < 0
    reach = np.where(forward, reaches[1], reaches[2])
    d1, g1 = np.where(forward, d_ahead, d_back), np.where(forward, g_ahead, g_back)
    piece_end = np.where(forward, reach >= ahead, reach <= back)
    a = np.where(forward, here, reach)
    b = np.where(forward, reach, here)
    da, db = np.where(forward, d0, d1), np.where(forward, d1, d0)
    ga, gb = np.where(forward, g0, g1), np.where(forward, g1, g0)
    best_x = np.where(d1 < d0, reach, here)
    best_d = np.minimum(d0, d1)
    # Still falling at the piece's end: that end is the optimum.  Falling at the window's
    # end: the next round looks on to the piece's end.
    open_ = np.where(forward, g1 < 0, g1 > 0) & ~piece_end
    for _ in range(count):
        # At its piece's end with D falling towards it a point has a = b: it is done (most
        # of those the second level refines are).
        cols = np.flatnonzero(b > a)
        if not cols.size:
            break
        width = b - a
        secant = a - ga * width / np.where(gb > ga, gb - ga, 1.0)
        tangent = (db - da + ga * a - gb * b) / np.where(ga < gb, ga - gb, -1.0)
        # The midpoint at least halves [a, b] whatever the models make of it.
        inner = [np.clip(x, a + 1e-3 * width, b - 1e-3 * width)
                 for x in (secant, tangent, a + 0.5 * width)]
        inner[1] = np.where(open_, np.where(forward, ahead, back), inner[1])
        inner[0] = np.where(open_, 0.5 * (inner[1] + reach), inner[0])
        inner = np.stack(inner)
        values, slopes = np.full(inner.shape, np.inf), np.zeros(inner.shape)
        values[:, cols], slopes[:, cols] = at(inner[:, cols], cols)
        for x, d, g in zip(inner, values, slopes):
            better = d < best_d
            best_x, best_d = np.where(better, x, best_x), np.minimum(d, best_d)
            left = g < 0
            a, da, ga = np.where(left & (x > a), x, a), np.where(left & (x > a), d, da), \
                np.where(left & (x > a), g, ga)
            right = ~left & (x < b)
            b, db, gb = np.where(right, x, b), np.where(right, d, db), np.where(right, g, gb)
        open_ = np.zeros_like(open_)
    best_steps = np.clip(steps + best_x[:, None] * slope, lo, hi)
    return p + best_x[:, None] * direction, best_steps, best_d


def _members(measure: _Measure) -> int:
    """Members per start of a zoom on ``measure``'s samples, within ZOOM's budget."""
    return int(np.clip(ZOOM[1] // measure.t.size, *ZOOM[2:]))


def _close_in(problem: _Problem, measure: _Measure, p: np.ndarray, steps: np.ndarray,
              bounds, direction: np.ndarray, spacing: float):
    """On a line: the best of ZOOM[2] members within ``spacing``, then the bracket."""
    p, steps, _, spacing = _zoom(problem, measure, p, steps, bounds, direction, spacing,
                                 ZOOM[2])
    return _bracket(problem, measure, p, steps, bounds, direction,
                    np.full(len(p), spacing), LEVELS[0][1])


def best_lines(sets: Sequence[np.ndarray], locks: Sequence[GimbalLock], sequence: str,
               extrinsic: bool, t: np.ndarray, geodesic, norm: str):
    """
    Start angles and steps (8, 3), in COMBINATIONS order, of the best lines of one pair.

    ``sets`` are the ends' solution sets (2, 3), ``locks`` their GimbalLock (one at least
    singular), ``geodesic`` the start matrix and rotation vector of the reference.  A
    regular end keeps its set 1; a locked end moves over its family.
    """
    problem = _Problem(sets, locks)
    free = problem.free

    def measure(samples: int) -> _Measure:
        return _Measure(problem, sequence, extrinsic, _level(t, samples), geodesic, norm)

    p, steps = _scan(problem, measure(SCAN_SAMPLES[free - 1]))
    p, steps = p.reshape(-1, free), steps.reshape(-1, 3)
    bounds = _way_bounds(steps, np.repeat(LONG_WAY, p.shape[0] // 8, axis=0))
    search = _one_free if free == 1 else _two_free
    p, steps = search(problem, measure, p, steps, bounds, t.size)
    return normalize_angles(problem.starts(p)), steps


def _best_of_each(total: np.ndarray, *arrays, count: int = 1):
    """Return the rows of ``arrays`` (8 K, ...) of each combination's ``count`` lowest."""
    per = len(total) // 8
    order = np.argsort(total.reshape(8, -1), axis=1, kind='stable')[:, :count]
    best = (order + np.arange(8)[:, None] * per).ravel()
    return [array[best] for array in arrays]


def _one_free(problem: _Problem, measure, p: np.ndarray, steps: np.ndarray, bounds,
              samples: int):
    """
    Zoom into the scan's starts, then refine the best of each combination on two levels.

    Return its free angle (8, 1) and steps (8, 3).
    """
    level = measure(LEVELS[0][0])
    axis = np.ones(1)
    p, steps, total, spacing = _zoom(problem, level, p, steps, bounds, axis, ZOOM[0],
                                     _members(level))
    p, steps, lo, hi = _best_of_each(total, p, steps, *bounds)
    p, steps, _ = _close_in(problem, level, p, steps, (lo, hi), axis, spacing)
    if samples > level.t.size:
        p, steps, _ = _bracket(problem, measure(LEVELS[1][0]), p, steps, (lo, hi), axis,
                               np.full(len(p), SHIFT), LEVELS[1][1])
    return p, steps


def _two_free(problem: _Problem, measure, p: np.ndarray, steps: np.ndarray, bounds,
              samples: int):
    """
    Refine the scan's starts on two levels, with the compass search on the first.

    Return the free angles (8, 2) and steps (8, 3).  Where a member's line can follow the
    geodesic, D is a cone around it (every d_i vanishes there), which the compass search
    only creeps towards; the squared Frobenius distance is smooth there, and Newton's steps
    on it reach the vertex, so each combination also tries where those lead.
    """
    level = measure(LEVELS[0][0])
    p, steps, total = _refine(problem, level, p, steps, bounds,
                              np.full(len(p), TWO_PI / GRID[1]), LEVELS[0][1])
    # With few samples D has more kinks, and the best start's basin is less often the best
    # one: the compass search then runs from more starts and for more rounds, measuring no
    # more matrices than at N = 100.
    count = int(np.clip(COMPASS[2] // level.t.size, 1, len(p) // 8))
    rounds = int(np.clip(COMPASS[3] // (count * level.t.size), *COMPASS[1]))
    p, steps, total, lo, hi = _best_of_each(total, p, steps, total, *bounds, count=count)
    p, steps, total = _compass(problem, level, p, steps, (lo, hi), total, rounds)
    p, steps, total = _along_ends(problem, level, p, steps, (lo, hi), total)
    p, steps, total, lo, hi = _best_of_each(total, p, steps, total, lo, hi)
    vertex, vertex_steps, _ = _refine(problem, level.in_norm(SQUARED), p, steps, (lo, hi),
                                      np.full(len(p), COMPASS[0]), VERTEX_STEPS)
    closer = level.totals(problem.starts(vertex).T, vertex_steps.T) < total
    p = np.where(closer[:, None], vertex, p)
    steps = np.where(closer[:, None], vertex_steps, steps)
    if samples > level.t.size:
        p, steps, _ = _refine(problem, measure(LEVELS[1][0]), p, steps, (lo, hi),
                              np.full(len(p), SHIFT), LEVELS[1][1])
    return p, steps


def _set_two(starts: np.ndarray, steps: np.ndarray, proper: bool):
    """Write the same lines from the other solution sets: (a + pi, m - b, c + pi)."""
    mirror = 0.0 if proper else np.pi
    other = np.stack([starts[:, 0] + np.pi, mirror - starts[:, 1], starts[:, 2] + np.pi], -1)
    return normalize_angles(other), steps * np.array([1.0, -1.0, 1.0])


def locked_candidates(sets: Sequence[np.ndarray], locks: Sequence[GimbalLock], sequence: str,
                      extrinsic: bool, t: np.ndarray, geodesic, norm: str,
                      lengths: bool = False):
    """
    Start angles, steps (4, 8, 3), distances (4, 8, N) and lengths (4, 8) or None.

    The 32 candidates of one pair with a locked end, in table order: the 8 best lines
    (:func:`best_lines`) stand for every transition.  Where the other end is regular, the
    transitions to its set 2 get the same lines written through the set-2 map.
    """
    starts, steps = best_lines(sets, locks, sequence, extrinsic, t, geodesic, norm)
    d, length = measure_euler_lines(starts.T, steps.T, t, sequence, extrinsic, geodesic, norm,
                                    lengths)
    regular = [end for end in (0, 1) if not bool(locks[end].singular)]
    rows = np.zeros(4, dtype=bool)
    if regular:
        rows = (GOAL_ROWS if regular[0] == 1 else START_ROWS) == 1
    proper = parse_sequence(sequence).proper
    other_starts, other_steps = _set_two(starts, steps, proper)
    a = np.where(rows[:, None, None], other_starts, starts)
    step = np.where(rows[:, None, None], other_steps, steps)
    d = np.broadcast_to(d, (4,) + d.shape).copy()
    length = np.broadcast_to(length, (4, 8)).copy() if lengths else None
    return a, step, d, length
