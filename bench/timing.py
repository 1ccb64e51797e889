#!/usr/bin/env python3
"""
The time-optimal timing (issue 23) against independent oracles: accuracy, jerk, cost, trapezoid.

Limits |omega| <= 90 deg/s and |alpha| <= 180 deg/s^2 (Euclidean norms, fixed frame), and
720 deg/s^3 for the jerk; every duration of so3_interp comes from ``plan()``.

1. Accuracy of ``timing='optimal'``: its duration over an oracle's, on the thesis pair's
   geodesic (ZYZ (30, 50, 70) deg to (70, 150, 80) deg, intrinsic), its best ZYZ line, the
   spline through the five orientations of doc/waypoints.md and the spline through 20
   Haar-random (seeded) sets of 6.  The oracle is written here and shares no code with
   so3_interp's timing: reachability on x = s'^2 on a fine uniform grid of s (toppra's
   scheme: the limits at each node on (x_i, u_i), u constant over the interval, each step's
   bound in closed form), run at two grid sizes to show its own convergence.  The path model
   is the package's analytic rates (the best line's, the spline's); the geodesic's come from
   scipy.  Then toppra 0.6 (if importable) on the same rates: omega_s and alpha_s lie in one
   plane at each s, so the norm limits are 2-D there, a 200-gon (100 directions, each a
   JointAccelerationConstraint row) circumscribing the circle of radius alpha_max, and the
   velocity limit exact along omega_s.  Goal: ratio <= 1.002 for each.
2. Jerk: along the geodesic from rest to rest, ``optimal`` with ``max_angular_jerk`` against
   Ruckig's one-DoF result for the same angle and limits (goal 1e-6 relative, the thesis's
   105.27 degrees and shorter turns); on the best ZYZ line and the splines, the jerk-limited
   duration over the jerk-free one (goal <= 1.25) and the peak jerk within the limit.
3. Cost: ``plan()`` of two orientations at N = 100 with ``optimal`` against ``quintic`` (both
   limits; goal <= 2x), and through 6 waypoints along the spline at N = 1000 against toppra's
   solve on a grid of N - 1 intervals (goal: ours <= 1/5 of toppra's), the least of many
   interleaved runs.
4. The trapezoid: with both limits, ``trapezoidal`` equals ``optimal`` on the geodesic (goal
   1e-12 relative), and its ratio to ``optimal`` on the best ZYZ line.

It prints figures and verdicts and asserts only that the plans are served.  toppra (built
from source by ``pip install toppra``) and ruckig are benchmark-only dependencies; without
them their rows say so.  ``--quick`` is a CI smoke of every code path in seconds (coarse
oracle grids, 3 random sets, short timings), not for quoting:

    python3 bench/timing.py [--quick]
"""

import argparse
import functools
import logging
import math
import statistics
import sys
import time

# First: common puts this checkout on sys.path.
from common import least_times, machine, table, verdict

import numpy as np  # noqa: I100
from scipy.spatial.transform import Rotation
from so3_interp import compare, plan, PlanRequest
from so3_interp.trajectory.optimal import Limits, optimal_law, SPLINE_GRID
from so3_interp.trajectory.rates import candidate_rates
from so3_interp.trajectory.spline import RotationSpline

try:
    import toppra
    import toppra.algorithm
    import toppra.constraint
except ImportError:
    toppra = None
try:
    import ruckig
except ImportError:
    ruckig = None

VELOCITY = math.radians(90.0)
ACCELERATION = math.radians(180.0)
JERK = math.radians(720.0)
THESIS = ((30.0, 50.0, 70.0), (70.0, 150.0, 80.0))  # ZYZ, intrinsic, degrees
#: The five orientations of doc/waypoints.md, ZYZ degrees: the thesis pair and three between.
FIVE = ((30, 50, 70), (-40, 100, 20), (10, 60, -90), (120, 30, 45), (70, 150, 80))
SEED = 23
#: toppra's 2-D norm: a polygon of 2 DIRECTIONS facets around the circle.
DIRECTIONS = 100


class Case:
    """A path: the plan request that times it and its rates (omega_s, alpha_s) in s in [0, 1]."""

    def __init__(self, name, request, rates):
        self.name, self.request, self.rates = name, request, rates

    def plan(self, **fields):
        """Plan the request with both limits and ``fields``; it must be served."""
        request = dict(self.request, max_angular_velocity=VELOCITY,
                       max_angular_acceleration=ACCELERATION)
        request.update(fields)
        result = plan(PlanRequest(**request))
        assert result.ok, (self.name, fields, result.message)
        return result


def quaternions(angles) -> np.ndarray:
    """Return the unit (x, y, z, w) of intrinsic ZYZ angles in degrees."""
    return Rotation.from_euler('ZYZ', np.asarray(angles, dtype=float), degrees=True).as_quat()


def geodesic_case(start, goal, name='geodesic') -> Case:
    """Return the geodesic between two quaternions, omega_s = R_a log(R_a^T R_b) by scipy."""
    ends = Rotation.from_quat(np.stack([start, goal]))
    omega = ends[0].as_matrix() @ (ends[0].inv() * ends[1]).as_rotvec()

    def rates(s):
        return np.tile(omega, (s.size, 1)), np.zeros((s.size, 3))

    return Case(name, {'start': tuple(start), 'goal': tuple(goal)}, rates)


def line_case(start, goal) -> Case:
    """Return the best of the 32 ZYZ lines between two quaternions, its rates analytic."""
    matrices = Rotation.from_quat(np.stack([start, goal])).as_matrix()
    comparison = compare(matrices[0], matrices[1], 'ZYZ', 100, '1')
    return Case(f'best ZYZ line ({comparison.best.label})',
                {'start': tuple(start), 'goal': tuple(goal), 'parameterization': 'ZYZ'},
                functools.partial(candidate_rates, comparison, comparison.best))


def spline_case(points, name) -> Case:
    """Return the spline through quaternions (K, 4), knots spaced as the geodesic angles."""
    rotations = Rotation.from_quat(points)
    angles = (rotations[:-1].inv() * rotations[1:]).magnitude()
    knots = np.concatenate([[0.0], np.cumsum(angles)]) / np.sum(angles)
    knots[-1] = 1.0
    spline = RotationSpline(knots, rotations.as_matrix())

    def rates(s):
        return spline(s)[1:]

    # The grid the package's optimal law is found on: SPLINE_GRID per segment, the knots
    # among its nodes.
    rates.nodes = np.concatenate([np.linspace(a, b, SPLINE_GRID + 1)[:-1]
                                  for a, b in zip(knots[:-1], knots[1:])] + [[1.0]])
    return Case(name, {'start': tuple(points[0]), 'goal': tuple(points[-1]),
                       'parameterization': 'spline',
                       'waypoints': [tuple(q) for q in points[1:-1]]}, rates)


def random_sets(count: int):
    """Return ``count`` Haar-random sets of 6 orientations, seeded."""
    return [Rotation.random(6, random_state=SEED + k).as_quat() for k in range(count)]


def oracle(rates, intervals: int, velocity=VELOCITY, acceleration=ACCELERATION) -> float:
    """
    Return the time-optimal rest-to-rest duration on a uniform grid of ``intervals`` in s.

    With x = s'^2 and u = s'' constant on each interval (x_i+1 = x_i + 2 u h), the limits
    at node i on (x_i, u_i) are |omega_s| sqrt(x) <= w and |alpha_s x + omega_s u| <= a, so
    for each x the u allowed is (-(alpha_s . omega_s) x +- sqrt(|omega_s|^2 a^2 - |alpha_s x
    omega_s|^2 x^2)) / |omega_s|^2.  Backward from rest at s = 1: the largest x_i whose
    least u lands within the largest controllable x_i+1 (a quadratic); forward from rest at
    s = 0: the largest u, clipped to what is controllable.  T = sum 2 h / (sqrt x_i + sqrt
    x_i+1).
    """
    h = 1.0 / intervals
    omega, alpha = rates(np.linspace(0.0, 1.0, intervals + 1))
    b2 = np.maximum(np.einsum('ij,ij->i', omega, omega), 1e-300)
    ab = np.einsum('ij,ij->i', alpha, omega)
    cross2 = np.maximum(np.einsum('ij,ij->i', alpha, alpha) * b2 - ab * ab, 0.0)
    with np.errstate(divide='ignore'):
        top = np.minimum(velocity**2 / b2,
                         np.where(cross2 > 0, acceleration * np.sqrt(b2 / cross2), np.inf))
    top[0] = top[-1] = 0.0
    # Backward: x + 2 h u_low(x) <= k, squared: (p x - k)^2 = c^2 (b2 a^2 - cross2 x^2).
    c = 2.0 * h / b2
    p = 1.0 - c * ab
    quadratic = p * p + c * c * cross2
    reach = c * c * b2 * acceleration**2
    p, quadratic, reach, top_list = (v.tolist() for v in (p, quadratic, reach, top))
    controllable = [0.0] * (intervals + 1)
    k = 0.0
    for i in range(intervals - 1, -1, -1):
        discriminant = p[i] * p[i] * k * k - quadratic[i] * (k * k - reach[i])
        x = top_list[i]
        if discriminant >= 0.0:
            x = min(x, (p[i] * k + math.sqrt(discriminant)) / quadratic[i])
        k = max(x, 0.0)
        controllable[i] = k
    # Forward: the largest u at node i, x_i+1 = x_i + 2 h u within the controllable set.
    shift, room, bend = (ab / b2).tolist(), (b2 * acceleration**2).tolist(), cross2.tolist()
    inverse = (1.0 / b2).tolist()
    x, total, root = 0.0, 0.0, 0.0
    for i in range(intervals):
        high = -shift[i] * x + math.sqrt(max(room[i] - bend[i] * x * x, 0.0)) * inverse[i]
        x = max(min(controllable[i + 1], x + 2.0 * h * high), 0.0)
        following = math.sqrt(x)
        total += 2.0 * h / (root + following)
        root = following
    return total


class PlanePath(toppra.interpolator.AbstractGeometricPath if toppra else object):
    """
    A path for toppra whose joints are omega_s and alpha_s projected on directions of a plane.

    At each s, e_1 = omega_s / |omega_s| and e_2 the part of alpha_s across it span the plane
    of omega and alpha = alpha_s x + omega_s u; joint j is the projection on direction j of
    ``count`` spread over a half turn, so a box of +-a on every joint is a 2 ``count``-gon
    with its facets tangent to the circle of radius a (at most 1 / cos(pi / (2 count))
    outside it), and the box of +-w on joint 0 is |omega| <= w exactly.
    """

    def __init__(self, rates, count: int):
        self.rates = rates
        angles = np.pi * np.arange(count) / count
        self.directions = np.stack([np.cos(angles), np.sin(angles)], axis=1)

    def __call__(self, path_positions, order=0):
        s = np.atleast_1d(np.asarray(path_positions, dtype=float))
        omega, alpha = self.rates(s)
        speed = np.linalg.norm(omega, axis=1)
        along = np.einsum('ij,ij->i', alpha, omega) / speed
        across = np.sqrt(np.maximum(np.einsum('ij,ij->i', alpha, alpha) - along**2, 0.0))
        plane = [np.zeros((s.size, 2)), np.stack([speed, np.zeros_like(speed)], axis=1),
                 np.stack([along, across], axis=1)][order]
        values = plane @ self.directions.T
        return values[0] if np.ndim(path_positions) == 0 else values

    @property
    def dof(self) -> int:
        return self.directions.shape[0]

    @property
    def path_interval(self):
        return np.array([0.0, 1.0])


def toppra_problem(rates, intervals: int, count: int = DIRECTIONS):
    """Return toppra's TOPPRA instance for the path with ``rates`` (constraints built)."""
    path = PlanePath(rates, count)
    constraints = [toppra.constraint.JointVelocityConstraint(np.full(count, VELOCITY)),
                   toppra.constraint.JointAccelerationConstraint(np.full(count, ACCELERATION))]
    return toppra.algorithm.TOPPRA(constraints, path,
                                   gridpoints=np.linspace(0.0, 1.0, intervals + 1),
                                   solver_wrapper='seidel')


def toppra_duration(problem) -> float:
    """Solve and return the duration sum 2 h / (s'_i + s'_i+1)."""
    _, speed, _ = problem.compute_parameterization(0.0, 0.0)
    if speed is None:
        raise RuntimeError('toppra found the path not controllable')
    return float(np.sum(2.0 * np.diff(problem.gridpoints) / (speed[:-1] + speed[1:])))


def ruckig_duration(distance: float) -> float:
    """Ruckig's rest-to-rest duration over ``distance`` (rad), one DoF, the three limits."""
    generator = ruckig.Ruckig(1)
    given = ruckig.InputParameter(1)
    given.current_position, given.target_position = [0.0], [distance]
    given.current_velocity = given.current_acceleration = [0.0]
    given.target_velocity = given.target_acceleration = [0.0]
    given.max_velocity, given.max_acceleration, given.max_jerk = [VELOCITY], [ACCELERATION], [JERK]
    trajectory = ruckig.Trajectory(1)
    result = generator.calculate(given, trajectory)
    assert result in (ruckig.Result.Working, ruckig.Result.Finished), result
    return float(trajectory.duration)


def build_cases(quick: bool):
    """Return the thesis geodesic, its best ZYZ line, the five-point spline and the random."""
    start, goal = quaternions(THESIS)
    fixed = [geodesic_case(start, goal, 'thesis pair, geodesic'), line_case(start, goal),
             spline_case(quaternions(FIVE), 'spline through the 5 of doc/waypoints.md')]
    randoms = [spline_case(points, f'random set {k}')
               for k, points in enumerate(random_sets(3 if quick else 20))]
    return fixed, randoms


def dense_check(case, samples: int):
    """
    Return the largest |omega| / w - 1 and |alpha| / a - 1 of a served plan, by differences.

    Independent of the plan's own rates: omega at each midpoint is log(R_i+1 R_i^T) over the
    step in time (fixed frame), alpha the difference of those over the mean step.  Both
    estimates are second-order, so read them to about 1e-5 at N = 4001.
    """
    result = case.plan(timing='optimal', samples=samples)
    rotations = Rotation.from_quat(result.quaternions)
    steps = np.diff(result.tau)
    omega = (rotations[1:] * rotations[:-1].inv()).as_rotvec() / steps[:, None]
    alpha = np.diff(omega, axis=0) / (0.5 * (steps[1:] + steps[:-1]))[:, None]
    return (float(np.max(np.linalg.norm(omega, axis=1))) / VELOCITY - 1.0,
            float(np.max(np.linalg.norm(alpha, axis=1))) / ACCELERATION - 1.0)


def spread(case) -> float:
    """Return the largest relative difference of the duration between N = 10, 100 and 1001."""
    durations = [case.plan(timing='optimal', samples=n).duration for n in (10, 100, 1001)]
    return (max(durations) - min(durations)) / min(durations)


def bench_accuracy(fixed, randoms, quick: bool) -> str:
    intervals, dense = (2000, 401) if quick else (20000, 4001)
    grid, count = (400, 16) if quick else (10000, DIRECTIONS)
    rows, ratios, checks = [], {'oracle': [], 'toppra': []}, []
    for case in fixed + randoms:
        ours = case.plan(timing='optimal').duration
        reference = oracle(case.rates, intervals)
        ratio = ours / reference
        ratios['oracle'].append(ratio)
        row = [case.name, f'{ours:.6f}', f'{reference:.6f}']
        if case in fixed:
            finer = oracle(case.rates, 2 * intervals)
            row.append(f'{abs(finer - reference) / finer:.0e}')
        else:
            row.append('')
        row += [f'{ratio:.6f}', verdict(ratio <= 1.002)]
        if toppra is not None:
            theirs = toppra_duration(toppra_problem(case.rates, grid, count))
            ratios['toppra'].append(ours / theirs)
            row += [f'{theirs:.6f}', f'{ours / theirs:.6f}', verdict(ours / theirs <= 1.002)]
        checks.append(dense_check(case, dense))
        row.append(f'{checks[-1][0]:+.0e}, {checks[-1][1]:+.0e}')
        if case in fixed:
            row.append(f'{spread(case):.0e}')
            rows.append(row)
    header = ['case', 'optimal T (s)', f'oracle T (s), {intervals} intervals',
              f'oracle change at {2 * intervals}', 'optimal / oracle', 'goal <= 1.002']
    if toppra is not None:
        header += [f'toppra T (s), {grid} intervals', 'optimal / toppra', 'goal <= 1.002']
    header += [f'max abs(omega) / w - 1, abs(alpha) / a - 1 (N = {dense})',
               'T spread, N = 10, 100, 1001']
    mine = ratios['oracle'][len(fixed):]
    summary = [f'{len(randoms)} random sets of 6, spline', '', '', '',
               f'median {statistics.median(mine):.6f}, max {max(mine):.6f}',
               verdict(max(mine) <= 1.002)]
    if toppra is not None:
        theirs = ratios['toppra'][len(fixed):]
        summary += ['', f'median {statistics.median(theirs):.6f}, max {max(theirs):.6f}',
                    verdict(max(theirs) <= 1.002)]
    summary += ['max ' + ', '.join(f'{max(c[k] for c in checks[len(fixed):]):+.0e}'
                                   for k in (0, 1)), '']
    rows.append(summary)
    worst = max(ratios['oracle'])
    note = (f'Worst optimal / oracle over all {len(ratios["oracle"])} cases: {worst:.6f}'
            f" ({verdict(worst <= 1.002)}). Oracle: this script's reachability on x = s'^2,"
            f' {intervals} intervals, the change at twice as many its own error. ')
    if toppra is None:
        note += 'toppra: not installed, not measured.'
    else:
        note += (f'toppra {toppra_version()}: seidel solver, {grid} intervals, the norms in the'
                 f' plane of omega_s and alpha_s: abs(omega) <= w exact, abs(alpha) <= a as a'
                 f' {2 * count}-gon tangent to the circle (at most'
                 f' {1 / math.cos(math.pi / (2 * count)) - 1:.1e} outside it).')
    note += (f' The limits: the served plan at N = {dense}, its rates by differences of its'
             ' quaternions (second-order: about 1e-5 is the resolution); + is above the'
             ' limit. The spread: of optimal T between N = 10, 100 and 1001 (the goal of'
             ' issue 23 item 1 is 1e-6).')
    return ('### 1. Accuracy of optimal (abs(omega) <= 90 deg/s, abs(alpha) <= 180 deg/s^2)\n\n'
            + table(header, rows) + '\n\n' + note)


def toppra_version() -> str:
    try:
        from importlib.metadata import version
        return version('toppra')
    except Exception:  # a build without metadata
        return 'unknown version'


def bench_jerk(fixed, randoms) -> str:
    geodesic = fixed[0]
    theta = float(np.linalg.norm(geodesic.rates(np.zeros(1))[0]))
    rows = []
    worst = 0.0
    for degrees in (2.0, 20.0, 60.0, math.degrees(theta)):
        angle = math.radians(degrees)
        if degrees == math.degrees(theta):
            case, name = geodesic, f'thesis pair, {degrees:.2f} deg'
        else:
            goal = Rotation.from_rotvec(angle * np.array([1.0, 2.0, 2.0]) / 3.0).as_quat()
            case, name = geodesic_case((0.0, 0.0, 0.0, 1.0), goal), f'{degrees:g} deg'
        ours = case.plan(timing='optimal', max_angular_jerk=JERK)
        if ruckig is None:
            rows.append([name, f'{ours.duration:.6f}', 'ruckig: not installed, not measured',
                         '', ''])
            continue
        theirs = ruckig_duration(angle)
        difference = abs(ours.duration - theirs) / theirs
        worst = max(worst, difference)
        rows.append([name, f'{ours.duration:.7f}', f'{theirs:.7f}', f'{difference:.1e}',
                     verdict(difference <= 1e-6)])
    first = ('### 2. Jerk (720 deg/s^3)\n\nAlong the geodesic, rest to rest, against Ruckig'
             f' {ruckig_version()}, one DoF with the same three limits:\n\n'
             + table(['turn', 'optimal T (s)', 'Ruckig T (s)', 'relative difference',
                      'goal <= 1e-6'], rows))
    rows, ratios, peaks = [], [], []
    for case in fixed[1:] + randoms:
        free = case.plan(timing='optimal').duration
        limited = case.plan(timing='optimal', max_angular_jerk=JERK)
        ratios.append(limited.duration / free)
        peaks.append(limited.peak_angular_jerk / JERK)
        if case in fixed:
            rows.append([case.name, f'{free:.6f}', f'{limited.duration:.6f}',
                         f'{ratios[-1]:.4f}', verdict(ratios[-1] <= 1.25),
                         f'{peaks[-1]:.9f}'])
    spread = ratios[len(fixed) - 1:]
    rows.append([f'{len(randoms)} random sets of 6, spline', '', '',
                 f'median {statistics.median(spread):.4f}, max {max(spread):.4f}',
                 verdict(max(spread) <= 1.25), f'max {max(peaks[len(fixed) - 1:]):.9f}'])
    second = ('On curved paths, the jerk-limited optimal against the jerk-free one:\n\n'
              + table(['case', 'optimal T (s)', 'with the jerk limit T (s)', 'ratio',
                       'goal <= 1.25', 'peak jerk / limit'], rows))
    return first + '\n\n' + second


def ruckig_version() -> str:
    if ruckig is None:
        return '(not installed)'
    try:
        from importlib.metadata import version
        return version('ruckig')
    except Exception:  # a build without metadata
        return ''


def bench_cost(fixed, randoms, quick: bool) -> str:
    repeats, budget = (3, 0.01) if quick else (25, 0.1)
    rows = []
    for case in fixed[:2]:
        requests = [PlanRequest(**dict(case.request, samples=100, timing=timing,
                                       max_angular_velocity=VELOCITY,
                                       max_angular_acceleration=ACCELERATION))
                    for timing in ('optimal', 'quintic')]
        for request in requests:
            assert plan(request).ok
        mine, quintic = least_times([functools.partial(plan, r) for r in requests],
                                    repeats, budget)
        rows.append([f'{case.name}, N = 100', f'{mine * 1e3:.2f}',
                     f'quintic plan {quintic * 1e3:.2f}', f'{mine / quintic:.2f}', '<= 2',
                     verdict(mine / quintic <= 2)])
    samples = 1000
    case = randoms[0]
    request = PlanRequest(**dict(case.request, samples=samples, timing='optimal',
                                 max_angular_velocity=VELOCITY,
                                 max_angular_acceleration=ACCELERATION))
    assert plan(request).ok
    name = f'spline through 6 (random set 0), N = {samples}'
    stretched = PlanRequest(**dict(vars(request), timing='linear'))
    if toppra is None:
        mine, linear = least_times([functools.partial(plan, r) for r in (request, stretched)],
                                   repeats, budget)
        rows.append([name, f'{mine * 1e3:.2f}', 'toppra: not installed, not measured', '',
                     '<= 0.2', ''])
    else:
        problems = [toppra_problem(case.rates, samples - 1, count)
                    for count in (DIRECTIONS, 2)]
        mine, linear, polygon, box = least_times(
            [functools.partial(plan, r) for r in (request, stretched)]
            + [functools.partial(toppra_duration, p) for p in problems], repeats, budget)
        theirs = min(polygon, box)
        rows.append([name, f'{mine * 1e3:.2f}',
                     f'toppra solve, {samples - 1} intervals: {polygon * 1e3:.1f}'
                     f' ({2 * DIRECTIONS}-gon), {box * 1e3:.1f} (a square)',
                     f'{mine / theirs:.3f}', '<= 0.2', verdict(mine / theirs <= 0.2)])
        # The solves alone, on one grid: the package's law on its own nodes, toppra's on as
        # many intervals.
        intervals = case.rates.nodes.size - 1
        limits = Limits(VELOCITY, ACCELERATION)
        law, = least_times([functools.partial(optimal_law, case.rates, limits,
                                              case.rates.nodes)], repeats, budget)
        same = [toppra_problem(case.rates, intervals, count) for count in (DIRECTIONS, 2)]
        polygon, box = least_times([functools.partial(toppra_duration, p) for p in same],
                                   repeats, budget)
        theirs = min(polygon, box)
        rows.append([f'the optimal law alone, {intervals} intervals (the knots among them)',
                     f'{law * 1e3:.2f}', f'toppra solve, {intervals} intervals:'
                     f' {polygon * 1e3:.1f} ({2 * DIRECTIONS}-gon), {box * 1e3:.1f} (a square)',
                     f'{law / theirs:.3f}', '<= 0.2', verdict(law / theirs <= 0.2)])
        if not quick:
            reference, = least_times([functools.partial(toppra_duration, toppra_problem(
                case.rates, 2000, 2))], 5, budget)
            rows.append(['(toppra, 2000 intervals, a square)', '', f'{reference * 1e3:.1f}',
                         '', '', 'the issue: 65-78 ms'])
    rows.append(['(the same plan, timing linear: the spline stretched)', '',
                 f'{linear * 1e3:.2f}', '', '', ''])
    return ('### 3. Cost (least of interleaved runs)\n\n'
            + table(['plan()', 'optimal ms', 'against, ms', 'ratio', 'goal', ''], rows)
            + '\n\nOurs: the whole plan() call with both limits. toppra: compute_parameterization'
            ' alone (its constraints built beforehand); the ratio is to the faster of its two'
            ' constraint sets, the square (a box on the 2 coordinates of the plane) being its'
            ' cheapest, not an equivalent limit.')


def bench_trapezoid(fixed) -> str:
    rows = []
    for case in fixed[:2]:
        optimal = case.plan(timing='optimal').duration
        trapezoid = case.plan(timing='trapezoidal').duration
        if case is fixed[0]:
            difference = abs(trapezoid - optimal) / optimal
            rows.append([case.name, f'{trapezoid:.10f}', f'{optimal:.10f}',
                         f'relative difference {difference:.1e}', '<= 1e-12',
                         verdict(difference <= 1e-12)])
        else:
            ratio = trapezoid / optimal
            rows.append([case.name, f'{trapezoid:.10f}', f'{optimal:.10f}',
                         f'ratio {ratio:.4f}', '>= 1 (optimal is fastest)',
                         verdict(ratio >= 1 - 1e-9)])
    return ('### 4. The trapezoid with both limits\n\n'
            + table(['case', 'trapezoidal T (s)', 'optimal T (s)', 'figure', 'goal', ''],
                    rows))


def figure(path: str) -> None:
    """Draw abs(omega), abs(alpha) and the jerk over time of the best ZYZ line (doc/timing.md)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    case = line_case(*quaternions([(30, 50, 70), (70, 150, 80)]))
    timings = [('optimal', {}), ('optimal', {'max_angular_jerk': JERK}), ('quintic', {})]
    panels, axes = plt.subplots(3, 1, figsize=(7.0, 7.5), sharex=True)
    for (timing, extra), style in zip(timings, ('-', '--', ':')):
        served = case.plan(timing=timing, samples=2001, **extra)
        tau = served.tau
        # The jerk by differences of the analytic alpha, at the middle of each interval.
        jerk = np.linalg.norm(np.diff(served.angular_acceleration, axis=0), axis=-1) / np.diff(tau)
        label = timing + (', jerk limited' if extra else '') + f' (T = {served.duration:.3f} s)'
        for axis, values, at in ((axes[0], served.angular_velocity, tau),
                                 (axes[1], served.angular_acceleration, tau)):
            axis.plot(at, np.degrees(np.linalg.norm(values, axis=-1)), style, label=label)
        axes[2].plot((tau[1:] + tau[:-1]) / 2, np.degrees(jerk), style, label=label)
    for axis, name, limit in ((axes[0], 'abs(omega) (deg/s)', VELOCITY),
                              (axes[1], 'abs(alpha) (deg/s^2)', ACCELERATION),
                              (axes[2], 'abs(jerk) (deg/s^3)', JERK)):
        axis.axhline(math.degrees(limit), color='grey', linewidth=0.8)
        axis.set_ylabel(name)
        axis.grid(alpha=0.3)
    # The jerk-free law steps its alpha: its jerk is unbounded there, off this scale.
    axes[2].set_ylim(0.0, 2.5 * math.degrees(JERK))
    axes[0].legend(fontsize=8)
    axes[0].set_title('Best ZYZ line of the thesis pair: 90 deg/s, 180 deg/s^2, 720 deg/s^3')
    axes[2].set_xlabel('tau (s)')
    panels.tight_layout()
    panels.savefig(path, dpi=80)


def main(argv=None) -> int:
    """Run the four items and print their tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--quick', action='store_true',
                        help='coarse grids, 3 random sets, short timings: a smoke run')
    parser.add_argument('--figure', metavar='FILE.png',
                        help="draw doc/timing.md's figure instead (needs matplotlib)")
    args = parser.parse_args(argv)
    if args.figure:
        figure(args.figure)
        return 0
    logging.getLogger('toppra').setLevel(logging.ERROR)
    begun = time.perf_counter()
    print('## Timing at the limits (issue 23)' + (' (--quick: not for quoting)'
                                                  if args.quick else ''))
    print()
    print(machine())
    print(f'- toppra: {toppra_version() if toppra else "not installed, not measured"};'
          f' ruckig: {ruckig_version() if ruckig else "not installed, not measured"}')
    fixed, randoms = build_cases(args.quick)
    for text in (bench_accuracy(fixed, randoms, args.quick), bench_jerk(fixed, randoms),
                 bench_cost(fixed, randoms, args.quick), bench_trapezoid(fixed)):
        print()
        print(text, flush=True)
    print()
    print(f'({time.perf_counter() - begun:.0f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
