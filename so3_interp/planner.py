"""
ROS-free planning: a plain request in, the sampled plan and its report out as plain data.

This holds everything the node does apart from ROS plumbing: validation, the choice of the
candidate, the samples, their timing and rates (:mod:`so3_interp.trajectory.timing`,
:mod:`so3_interp.trajectory.rates`) and the report.  :func:`plan` never raises on bad input;
it answers with ``level == "ERROR"``, empty samples and the reason.

A request with ``waypoints`` or ``times``, or for the ``spline``, goes through K >= 2
orientations (:mod:`so3_interp.trajectory.through`): each segment its best line of the
parameterization, the Euler sets chosen by dynamic programming
(:mod:`so3_interp.comparison.piecewise`), or the C2 spline through all of them.  Without
them a request is the two-orientation plan it always was.
"""

from dataclasses import dataclass, field
from functools import partial
import math
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from .comparison.candidates import compare_rotations, Comparison, LABELS, PARAMETERIZATIONS
from .comparison.near_lock import check_lock_tolerance, LOCK_TOLERANCE
from .comparison.piecewise import best_piecewise, Piecewise
from .paths.geodesic import (geodesic_quaternions, relative_rotation_vector, sample_times,
                             SAMPLES)
from .paths.lines import COMBINATIONS, TRANSITIONS
from .paths.metrics import distance, NORMS, path_length
from .paths.waypoints import geodesic_on_grid, knot_times, sample_grid, segment_samples
from .rotations.quaternions import (canonical_quaternion, matrix_from_quaternion,
                                    normalize_quaternion, quaternion_from_rotation,
                                    same_hemisphere, UNIT_TOL)
from .rotations.sequences import SEQUENCES
from .rotations.validation import as_float_array, choice, describe, exact, Number
from .trajectory.online import check_moving_start, moving_start, START_SLACK
from .trajectory.rates import candidate_path, candidate_rates
from .trajectory.spline import RotationSpline
from .trajectory.through import Through, time_piecewise, time_spline
from .trajectory.timing import (ANGLE_ACCELERATION, angle_names, ANGLE_RATE,
                                ANGULAR_ACCELERATION, ANGULAR_JERK, ANGULAR_VELOCITY, DURATION,
                                MAX_DURATION, MAX_RATE, PROFILES, speed_bounds, time_path, Timed)

#: Every parameterization of a plan: those compared, and the spline through the waypoints.
PLAN_PARAMETERIZATIONS = PARAMETERIZATIONS + ('spline',)
#: The largest deviation from the geodesic a request may allow (rad); 0: no limit.
TOLERANCE = Number(0.0, math.inf, 'radians')
#: The largest |coordinate| of a position (m), so that its velocity over the shortest
#: duration stays finite: a million kilometres.
MAX_POSITION = 1e9


@dataclass(frozen=True)
class PlanRequest:
    """What a caller asks for; quaternions in ROS order (x, y, z, w), positions in metres."""

    start: Sequence[float]
    goal: Sequence[float]
    parameterization: str = 'geodesic'
    combination: str = 'best'
    transition: str = 'best'
    samples: int = 100
    norm: str = '1'
    tolerance: float = 0.0  # largest geodesic-angle deviation allowed (rad); 0: no limit
    start_position: Sequence[float] = (0.0, 0.0, 0.0)
    goal_position: Sequence[float] = (0.0, 0.0, 0.0)
    timing: str = 'linear'  # the profile s(tau), see so3_interp.trajectory.timing
    duration: float = 1.0  # T (s), unless a limit needs longer
    max_angular_velocity: float = 0.0  # rad/s; 0: no limit
    max_angular_acceleration: float = 0.0  # rad/s^2; 0: no limit
    max_angular_jerk: float = 0.0  # rad/s^3; 0: no limit (quintic and optimal only)
    # Joint limits of an Euler path, each of its three angles: rad/s and rad/s^2; 0: none.
    max_angle_rate: float = 0.0
    max_angle_acceleration: float = 0.0
    lock_tolerance: float = LOCK_TOLERANCE  # rad: this near gimbal lock counts as locked
    # Orientations (x, y, z, w) to pass between start and goal, in order (None: none).
    waypoints: Optional[Sequence[Sequence[float]]] = ()
    # Knot times (s) of start, waypoints and goal, strictly increasing, at least MIN_STEP
    # apart; they replace duration.  Empty or None: spaced in proportion to the geodesic
    # angles over duration.
    times: Optional[Sequence[float]] = ()
    # Positions (m) of the waypoints, one per waypoint; empty or None: on the line from
    # start to goal, by knot time.
    waypoint_positions: Optional[Sequence[Sequence[float]]] = ()
    # The motion at the start (rad/s, rad/s^2, fixed frame); not zero only with timing
    # optimal on the geodesic or the spline (so3_interp.trajectory.online).
    start_angular_velocity: Sequence[float] = (0.0, 0.0, 0.0)
    start_angular_acceleration: Sequence[float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Plan:
    """
    The answer: samples at tau_i = t_i T (empty when refused) and a report of key/value strings.

    ``level`` is ``"OK"``, ``"WARN"`` (served, with warnings) or ``"ERROR"`` (refused).
    The samples are at the path parameters s(tau_i) of the timing (s = t for ``linear``);
    ``distances`` are the thesis's d(t_i), on the grid t_i whatever the timing.  Rates are
    in the fixed frame (dR/dtau = [omega]x R), rad/s and rad/s^2.
    """

    level: str
    message: str
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    quaternions: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    angles: Optional[np.ndarray] = None  # (N, 3) for Euler sequences
    distances: np.ndarray = field(default_factory=lambda: np.zeros(0))
    report: Tuple[Tuple[str, str], ...] = ()
    comparison: Optional[Comparison] = None
    tau: np.ndarray = field(default_factory=lambda: np.zeros(0))  # s
    angular_velocity: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    angular_acceleration: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    linear_velocity: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # m/s
    linear_acceleration: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    duration: float = 0.0  # T, s
    s: np.ndarray = field(default_factory=lambda: np.zeros(0))  # the path's parameter s(tau_i)
    peak_angular_velocity: float = 0.0  # rad/s
    peak_angular_acceleration: float = 0.0  # rad/s^2
    peak_angular_jerk: float = 0.0  # rad/s^3, found where a jerk limit is set (else 0)
    # Each Euler angle's largest |rate| (rad/s) and |acceleration| (rad/s^2); None otherwise.
    peak_angle_rates: Optional[np.ndarray] = None
    peak_angle_accelerations: Optional[np.ndarray] = None
    knots: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (K,) waypoints' times, s
    piecewise: Optional[Piecewise] = None  # through waypoints: each segment's chosen line

    @property
    def ok(self) -> bool:
        """Return True unless the request was refused."""
        return self.level != 'ERROR'


def _refuse(reason: str) -> Plan:
    """Build an ERROR plan with no samples."""
    return Plan(level='ERROR', message=reason, report=(('error', reason),))


def _number(value: float) -> str:
    """Full-precision text of a float, as the report carries it."""
    return repr(float(value))


def plan(request: PlanRequest) -> Plan:
    """
    Validate ``request``, choose the candidate, sample it and report; never raises.

    A served plan is finite in every field: the bounds on the request's numbers see to it,
    and a plan that is not (a defect of this package, never of the request) is refused.
    """
    try:
        # The bounds keep the arithmetic finite; numpy's warnings on a path that is
        # refused below anyway would only be noise on the caller's stderr.
        with np.errstate(all='ignore'):
            result = _plan(request)
    except ValueError as error:
        return _refuse(str(error))
    except Exception as error:  # a defect: the caller (the node) must keep serving
        return _refuse(f'internal error, please report it: {type(error).__name__}: {error}')
    broken = _not_finite(result)
    if broken:
        return _refuse(f"internal error, please report it: the plan's {broken} is not finite")
    return result


#: The fields of a served Plan that hold numbers, each of which must be finite.
NUMERIC_FIELDS = ('t', 'quaternions', 'positions', 'angles', 'distances', 'tau',
                  'angular_velocity', 'angular_acceleration', 'linear_velocity',
                  'linear_acceleration', 'duration', 's', 'peak_angular_velocity',
                  'peak_angular_acceleration', 'peak_angular_jerk', 'peak_angle_rates',
                  'peak_angle_accelerations', 'knots')


def _not_finite(result: Plan) -> str:
    """Return the name of the first field of ``result`` that is not finite, else ''."""
    values = [getattr(result, name) for name in NUMERIC_FIELDS]
    # One check of all the arrays: a check per field costs a small plan a tenth of its time.
    arrays = [v.ravel() for v in values if isinstance(v, np.ndarray)]
    if (np.isfinite(np.concatenate(arrays)).all()
            and all(math.isfinite(v) for v in values if isinstance(v, float))):
        return ''
    return next(name for name, value in zip(NUMERIC_FIELDS, values)
                if value is not None and not np.isfinite(value).all())


def _sequence(value, name: str) -> Sequence:
    """Return an optional sequence field: None is empty; a string or a number is refused."""
    if value is None:
        return ()
    if isinstance(value, (str, bytes)) or not hasattr(value, '__len__'):
        raise ValueError(f'{name} must be a sequence (or empty), got {describe(value)}')
    return value


def _position(value, name: str) -> np.ndarray:
    """Return a position (3,) in metres, finite and within MAX_POSITION of the origin."""
    position = exact(value, name, (3,))
    if max(map(abs, position.tolist())) > MAX_POSITION:
        raise ValueError(f'{name} must be metres within +-{MAX_POSITION:g}, got'
                         f' {describe(position)}')
    return position


def _start_rate(value, name: str, limit_name: str, limit: float) -> np.ndarray:
    """Return a start rate (3,): finite, and within its limit (``limit_name``) if one is set."""
    rate = exact(value, name, (3,))
    norm = math.hypot(*rate)
    bound = limit if limit > 0 else MAX_RATE
    # A state read off a plan at its limit may exceed it by rounding.
    if norm > bound * (1.0 + START_SLACK):
        within = f'{limit_name} {limit!r}' if limit > 0 else f'{MAX_RATE:g}'
        raise ValueError(f'{name} {describe(rate)} has norm {norm:.6g}, more than {within}')
    return rate


def _plan(request: PlanRequest) -> Plan:
    choice(request.parameterization, 'parameterization', PLAN_PARAMETERIZATIONS)
    choice(request.combination, 'combination', COMBINATIONS + ('best',))
    choice(request.transition, 'transition', TRANSITIONS + ('best',))
    samples = SAMPLES.check(request.samples, 'samples')
    choice(request.norm, 'norm', NORMS)
    tolerance = TOLERANCE.check(request.tolerance, 'tolerance')
    choice(request.timing, 'timing', PROFILES)
    duration = DURATION.check(request.duration, 'duration')
    max_velocity = ANGULAR_VELOCITY.check(request.max_angular_velocity, 'max_angular_velocity')
    max_acceleration = ANGULAR_ACCELERATION.check(request.max_angular_acceleration,
                                                  'max_angular_acceleration')
    max_jerk = ANGULAR_JERK.check(request.max_angular_jerk, 'max_angular_jerk')
    angle_rate = ANGLE_RATE.check(request.max_angle_rate, 'max_angle_rate')
    angle_acceleration = ANGLE_ACCELERATION.check(request.max_angle_acceleration,
                                                  'max_angle_acceleration')
    for name, value in (('max_angle_rate', angle_rate),
                        ('max_angle_acceleration', angle_acceleration)):
        if value > 0 and request.parameterization not in SEQUENCES:
            raise ValueError(f'{name} {value!r} is for the angles of an Euler sequence:'
                             f' parameterization {request.parameterization} has none')
    lock_tolerance = check_lock_tolerance(request.lock_tolerance)
    start_rates = (_start_rate(request.start_angular_velocity, 'start_angular_velocity',
                               'max_angular_velocity', max_velocity),
                   _start_rate(request.start_angular_acceleration, 'start_angular_acceleration',
                               'max_angular_acceleration', max_acceleration))
    moving = bool(start_rates[0].any() or start_rates[1].any())
    if moving:
        check_moving_start(request.parameterization, request.timing, *start_rates,
                           max_acceleration)
    waypoints = _sequence(request.waypoints, 'waypoints')
    times = _sequence(request.times, 'times')
    waypoint_positions = _sequence(request.waypoint_positions, 'waypoint_positions')
    warnings = []
    names = ['start'] + [f'waypoints[{i}]' for i in range(len(waypoints))] + ['goal']
    raws = np.stack([exact(raw, f'{name} quaternion', (4,)) for name, raw in
                     zip(names, [request.start, *waypoints, request.goal])])
    try:
        quats = normalize_quaternion(raws)  # all K at once, row by row the same bits
    except ValueError:  # a zero one: refused naming it
        for name, q in zip(names, raws):
            normalize_quaternion(q, f'{name} quaternion')
        raise
    for name, q in zip(names, raws.tolist()):
        length = math.hypot(*q)  # no overflow for huge components
        if abs(length - 1.0) > UNIT_TOL:
            warnings.append(f'{name} quaternion {describe(np.array(q))} had norm'
                            f' {length:.6g} and was normalized')
    positions = [_position(p, f'{name} position') for name, p in
                 (('start', request.start_position), ('goal', request.goal_position))]
    if len(waypoint_positions):
        # One per waypoint, whether or not the plan goes through waypoints.
        middle = as_float_array(waypoint_positions, 'waypoint_positions', (3,))
        if middle.shape != (len(waypoints), 3):
            raise ValueError(f'waypoint_positions must have shape ({len(waypoints)}, 3), one'
                             f' per waypoint, got shape {middle.shape}')
        for k, row in enumerate(middle):
            _position(row, f'waypoint_positions[{k}]')
    limits = (max_velocity, max_acceleration, max_jerk, angle_rate, angle_acceleration)
    if moving and not (len(waypoints) or len(times) or request.parameterization == 'spline'):
        return _plan_moving(request, quats, positions, samples, tolerance, limits[:3],
                            start_rates, warnings)
    if len(waypoints) or len(times) or request.parameterization == 'spline':
        name, rate = (('start_angular_velocity', start_rates[0]) if np.any(start_rates[0])
                      else ('start_angular_acceleration', start_rates[1]))
        if moving and request.parameterization != 'spline':
            raise ValueError(f'{name} {describe(rate)} through waypoints needs'
                             ' parameterization spline: the segments of'
                             f' {request.parameterization} each start at rest')
        if np.any(start_rates[1]) and max_jerk > 0:
            raise ValueError(f'start_angular_acceleration {describe(start_rates[1])} with'
                             f' max_angular_jerk {max_jerk!r} is planned on the geodesic only:'
                             " the spline's shape fixes alpha at its start")
        return _plan_through(request, quats, positions, samples, duration, tolerance, limits,
                             lock_tolerance, warnings, times, waypoint_positions,
                             start_rates[0] if moving else None)
    # Rotations of quaternions just normalized: compare's checks of them would be redundant.
    # Normalized once more, as the matrices always were: an Euler line between ends equal
    # to rounding takes its long way by the sign of that rounding.
    start, goal = matrix_from_quaternion(quats)
    comparison = compare_rotations(start, goal, request.parameterization,
                                   sample_times(samples), request.norm,
                                   lock_tolerance=lock_tolerance)
    candidate = comparison.select(request.transition, request.combination)
    if request.parameterization == 'geodesic':
        # Its distances are 0 in every norm, so they are its angle deviations too.
        angles, matrices, deviations = None, None, candidate.distances
    else:
        angles, matrices = comparison.path(candidate)
        deviations = (candidate.distances if request.norm == 'angle'
                      else distance(matrices, comparison.reference(), 'angle'))
    deviation = float(deviations.max())
    if tolerance > 0 and deviation > tolerance:
        raise ValueError(f'path deviates {deviation:.6g} rad from the geodesic, more than'
                         f' tolerance {tolerance!r}')
    bounds = speed_bounds(candidate.step, angle_rate, angle_acceleration)
    timed = time_path(partial(candidate_rates, comparison, candidate), request.timing,
                      comparison.t, duration, max_velocity, max_acceleration, max_jerk, *bounds,
                      angle_names(angle_rate, angle_acceleration))
    if matrices is not None and request.timing != 'linear':
        # The same path, sampled at s(tau_i) instead of on the thesis's grid t_i.
        angles, matrices = candidate_path(comparison, candidate, timed.s)
    quaternions = _quaternions(quats[0], comparison, matrices, timed.s)
    t = comparison.t
    delta = positions[1] - positions[0]
    along = positions[0] + timed.s[:, None] * delta
    report = _report(request, comparison, candidate, deviation, timed, warnings)
    level = 'WARN' if warnings else 'OK'
    message = '; '.join(warnings) or f'{samples} samples, total {candidate.total:.6g}'
    steps = None if candidate.step is None else np.abs(candidate.step)
    return _served(timed, delta, level=level, message=message, t=t, quaternions=quaternions,
                   positions=along, angles=angles, distances=candidate.distances,
                   report=report, comparison=comparison, knots=np.array([0.0, timed.duration]),
                   peak_angle_rates=None if steps is None else steps * timed.peak_speed,
                   peak_angle_accelerations=None if steps is None
                   else steps * timed.peak_speed_rate)


def _plan_moving(request: PlanRequest, quats: np.ndarray, positions: list, samples: int,
                 tolerance: float, limits: Tuple[float, float, float],
                 start_rates: Tuple[np.ndarray, np.ndarray], warnings: list) -> Plan:
    """Plan from a moving start to rest at the goal (:mod:`so3_interp.trajectory.online`)."""
    t = sample_times(samples)
    motion, sampled = moving_start(quats[0], quats[1], *start_rates, *limits, t)
    duration = motion.duration
    # The path's parameter: how far along the geodesic's axis (past 1 where it overshoots).
    if motion.angle > 0.0:
        s, speed, rate = (sampled.chart[k][:, 0] / motion.angle for k in range(3))
    else:  # no way to go but back: the positions move at a constant speed
        s, speed, rate = t, np.full(samples, 1.0 / duration if duration > 0 else 0.0), 0 * t
    # The geodesic where the path has got to along its axis, exp(s a_g) R_0: slerp of the
    # body-frame rotation vector R_0^T a_g.
    quaternions = sampled.quaternions
    body = matrix_from_quaternion(quats[0]).T @ (motion.angle * motion.frame[:, 0])
    reference = geodesic_quaternions(quats[0], body, np.clip(s, 0.0, 1.0))
    deviations = _angles(quaternions, reference)
    if request.norm == 'angle':
        distances = deviations
    else:
        matrices = matrix_from_quaternion(np.concatenate([quaternions, reference]))
        distances = distance(matrices[:samples], matrices[samples:], request.norm)
    deviation = float(np.max(deviations))
    if tolerance > 0 and deviation > tolerance:
        raise ValueError(f'path deviates {deviation:.6g} rad from the geodesic, more than'
                         f' tolerance {tolerance!r}')
    delta = positions[1] - positions[0]
    path = 'geodesic' if motion.geodesic else 'chart curve'
    rows = (
        ('parameterization', request.parameterization), ('combination', 'n/a'),
        ('transition', 'n/a'), ('norm', request.norm), ('samples', str(samples)),
        ('total', _number(np.sum(distances))), ('max', _number(np.max(distances))),
        ('mean', _number(np.mean(distances))), ('geodesic_angle', _number(motion.angle)),
        ('path_length', _number(np.sum(_angles(quaternions[1:], quaternions[:-1])))),
        ('max_angle_deviation', _number(deviation)), ('start_singular', 'false'),
        ('goal_singular', 'false'), ('start_lock_offset', _number(0.0)),
        ('goal_lock_offset', _number(0.0)), ('antipodal', 'false'),
        ('timing', request.timing), ('duration', _number(duration)),
        ('peak_angular_velocity', _number(sampled.peaks[0])),
        ('peak_angular_acceleration', _number(sampled.peaks[1])),
        ('peak_angular_jerk', _number(sampled.peaks[2])),
        ('start_angular_velocity', ' '.join(_number(v) for v in start_rates[0])),
        ('start_angular_acceleration', ' '.join(_number(v) for v in start_rates[1])),
        ('path', path),
    ) + tuple(('warning', w) for w in warnings)
    message = '; '.join(warnings) or (f'{samples} samples from a moving start on the {path},'
                                      f' arriving in {duration:.6g} s')
    return Plan(level='WARN' if warnings else 'OK', message=message, t=t,
                quaternions=sampled.quaternions, positions=positions[0] + s[:, None] * delta,
                distances=distances, report=rows, tau=sampled.tau,
                angular_velocity=sampled.omega, angular_acceleration=sampled.alpha,
                linear_velocity=speed[:, None] * delta,
                linear_acceleration=rate[:, None] * delta, duration=duration, s=s,
                peak_angular_velocity=float(sampled.peaks[0]),
                peak_angular_acceleration=float(sampled.peaks[1]),
                peak_angular_jerk=float(sampled.peaks[2]), knots=np.array([0.0, duration]))


def _angles(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Return the rotation angles (N,) between unit quaternions (N, 4), either sign."""
    near = np.where((np.einsum('ij,ij->i', first, second) < 0)[:, None], -second, second)
    # From the chord, exact for small angles where arccos of the dot product is not: the
    # quaternions are apart by half the angle, the chord and its sum by its sine and cosine.
    return 4.0 * np.arctan2(np.linalg.norm(first - near, axis=-1),
                            np.linalg.norm(first + near, axis=-1))


def _served(timed: Union[Timed, Through], delta: np.ndarray, **fields) -> Plan:
    """Build a served Plan: ``fields`` and the times and rates of ``timed``."""
    return Plan(tau=timed.tau, angular_velocity=timed.angular_velocity,
                angular_acceleration=timed.angular_acceleration,
                linear_velocity=timed.speed[:, None] * delta,
                linear_acceleration=timed.acceleration[:, None] * delta,
                duration=timed.duration, s=timed.s,
                peak_angular_velocity=timed.peak_angular_velocity,
                peak_angular_acceleration=timed.peak_angular_acceleration,
                peak_angular_jerk=timed.peak_angular_jerk, **fields)


def _plan_through(request: PlanRequest, quats: np.ndarray, ends: list, samples: int,
                  duration: float, tolerance: float, limits: Tuple[float, ...],
                  lock_tolerance: float, warnings: list, times: Sequence,
                  waypoint_positions: Sequence, start_rate: Optional[np.ndarray] = None) -> Plan:
    """
    Plan through the K orientations ``quats``: a piecewise line or the spline.

    ``start_rate``, the spline's only, is omega at the first waypoint (None: at rest).
    """
    matrices = matrix_from_quaternion(quats)
    given = len(times) > 0
    knots = knot_times(matrices, None if given else duration, times if given else None)
    if knots[-1] > MAX_DURATION:
        raise ValueError(f'times must span at most {MAX_DURATION:g} s, got {knots[-1]!r}')
    counts = segment_samples(knots, samples)
    grid = sample_grid(knots, counts)
    positions = _waypoint_positions(waypoint_positions, ends, knots)
    if request.parameterization == 'spline':
        if request.timing not in ('linear', 'optimal'):
            raise ValueError(f'timing {request.timing} is not for the spline: it keeps its knot'
                             ' times (linear), stretched as a whole only where a limit needs'
                             ' it, or moves along it as fast as the limits allow (optimal)')
        # The waypoints are checked and the grid made: the spline and the reference reuse
        # them, and the segments' motions, rather than check and compute them again.
        motion = relative_rotation_vector(matrices[:-1], matrices[1:])
        piecewise = None
        reference = geodesic_on_grid(matrices, motion, grid.segment, grid.s)
        spline = RotationSpline.from_checked(knots, matrices, motion=motion)
        through = time_spline(spline, grid.tau, *limits[:3],
                              timing=request.timing, start_angular_velocity=start_rate)
        sampled, distances = through.matrices, distance(through.matrices, reference,
                                                        request.norm)
    else:
        piecewise = best_piecewise(matrices, request.parameterization, counts, request.norm,
                                   lock_tolerance=lock_tolerance,
                                   combination=request.combination,
                                   transition=request.transition)
        reference = geodesic_on_grid(piecewise.waypoints,
                                     np.stack([c.rotation_vector for c in piecewise.comparisons]),
                                     grid.segment, grid.s)
        through = time_piecewise(piecewise, knots, request.timing, *limits)
        sampled, distances = piecewise.sample()[1], piecewise.distances()
        if piecewise.sets is not None:  # each angle's rate is its segment's step times s'
            steps = np.abs(np.stack([line.step for line in piecewise.segments]))
            angle_peaks = tuple(np.max(steps * through.segment_peaks[:, k, None], axis=0)
                                for k in range(2))
    if through.duration > MAX_DURATION:  # each segment within it, their sum not
        raise ValueError(f'max_angular_velocity {limits[0]!r} and max_angular_acceleration'
                         f' {limits[1]!r} need {through.duration:.6g} s through the waypoints,'
                         f' more than {MAX_DURATION:g} s: raise the limits')
    deviation = float(np.max(distance(sampled, reference, 'angle')))
    if tolerance > 0 and deviation > tolerance:
        raise ValueError(f'path deviates {deviation:.6g} rad from the geodesic, more than'
                         f' tolerance {tolerance!r}')
    if piecewise is None or piecewise.sets is None:
        angle_peaks = (None, None)
    quaternions = canonical_quaternion(quaternion_from_rotation(through.matrices))
    if np.dot(quaternions[0], quats[0]) < 0:
        quaternions[0] = -quaternions[0]
    delta = np.diff(positions, axis=0)[grid.segment]
    report = _through_report(request, piecewise, through, distances, deviation,
                             float(path_length(sampled)), float(path_length(reference)),
                             warnings, angle_peaks)
    if start_rate is not None:
        report += (('start_angular_velocity', ' '.join(_number(v) for v in start_rate)),)
    total = float(np.sum(distances)) if piecewise is None else piecewise.total
    message = '; '.join(warnings) or (f'{samples} samples through {len(quats)} waypoints,'
                                      f' total {total:.6g}')
    return _served(through, delta, level='WARN' if warnings else 'OK', message=message,
                   t=grid.tau / knots[-1], quaternions=same_hemisphere(quaternions),
                   positions=positions[grid.segment] + through.s[:, None] * delta,
                   angles=through.angles, distances=distances, report=report,
                   knots=through.knots, piecewise=piecewise, peak_angle_rates=angle_peaks[0],
                   peak_angle_accelerations=angle_peaks[1])


def _waypoint_positions(given: Sequence, ends: list, knots: np.ndarray) -> np.ndarray:
    """Return the K positions (K, 3): given (checked), else on the start-goal line by time."""
    inner = len(knots) - 2
    if len(given) == 0:
        fraction = knots[1:-1, None] / knots[-1]
        middle = ends[0] + fraction * (ends[1] - ends[0])
    else:
        middle = exact(given, 'waypoint_positions', (inner, 3))
    return np.concatenate([ends[0][None], middle.reshape(inner, 3), ends[1][None]])


def _quaternions(start: np.ndarray, comparison: Comparison, matrices: Optional[np.ndarray],
                 s: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) of the samples, from the caller's start sign on without jumps."""
    if matrices is None:  # the geodesic: slerp's samples follow the start already
        return geodesic_quaternions(start, comparison.rotation_vector, s)
    quaternions = canonical_quaternion(quaternion_from_rotation(matrices))
    if np.dot(quaternions[0], start) < 0:
        quaternions[0] = -quaternions[0]
    return same_hemisphere(quaternions)


def _through_report(request: PlanRequest, piecewise: Optional[Piecewise], through: Through,
                    distances: np.ndarray, deviation: float, length: float,
                    geodesic_length: float, warnings: list,
                    angle_peaks: tuple) -> Tuple[Tuple[str, str], ...]:
    """Key/value rows of a plan through waypoints; for a piecewise Euler path, its choices."""
    euler = piecewise is not None and piecewise.sets is not None
    # The keys of a two-orientation plan first, then those of the waypoints; a label that
    # differs between segments is "mixed", and each segment's follows below.
    labels = [sorted({getattr(line, name) for line in piecewise.segments}) if euler else ['n/a']
              for name in ('combination', 'transition')]
    offsets = piecewise.offsets if piecewise is not None else np.zeros(through.knots.size)
    antipodal = piecewise is not None and any(c.antipodal for c in piecewise.comparisons)
    rows = [
        ('parameterization', request.parameterization),
        ('combination', labels[0][0] if len(labels[0]) == 1 else 'mixed'),
        ('transition', labels[1][0] if len(labels[1]) == 1 else 'mixed'),
        ('norm', request.norm),
        ('samples', str(distances.size)),
        ('total', _number(np.sum(distances) if piecewise is None else piecewise.total)),
        ('max', _number(np.max(distances))),
        ('mean', _number(np.mean(distances))),
        ('geodesic_angle', _number(geodesic_length)),
        ('path_length', _number(length)),
        ('max_angle_deviation', _number(deviation)),
        ('start_singular', str(euler and piecewise.sets[0] == 'locked').lower()),
        ('goal_singular', str(euler and piecewise.sets[-1] == 'locked').lower()),
        ('start_lock_offset', _number(offsets[0])),
        ('goal_lock_offset', _number(offsets[-1])),
        ('antipodal', str(antipodal).lower()),
        ('timing', request.timing),
        ('duration', _number(through.duration)),
        ('peak_angular_velocity', _number(through.peak_angular_velocity)),
        ('peak_angular_acceleration', _number(through.peak_angular_acceleration)),
        ('peak_angular_jerk', _number(through.peak_angular_jerk)),
        ('waypoints', str(through.knots.size)),
        ('largest_angular_velocity_jump', _number(np.max(through.jumps))),
        ('knot_times', ' '.join(_number(t) for t in through.knots)),
    ]
    if euler:
        rows += [(key, ' '.join(_number(v) for v in peaks)) for key, peaks in
                 zip(('peak_angle_rates', 'peak_angle_accelerations'), angle_peaks)]
        rows.append(('sets', ' '.join(str(s) for s in piecewise.sets)))
        rows.append(('locked_waypoints', ' '.join(str(k) for k in piecewise.locked) or 'none'))
        # At a locked waypoint the angles may jump within its family; the rotation does not.
        rows += [(f'waypoint.{k}.angle_jump', _number(np.max(np.abs(piecewise.jumps[k]))))
                 for k in piecewise.locked]
        for k, line in enumerate(piecewise.segments):
            rows += [(f'segment.{k}.transition', line.transition),
                     (f'segment.{k}.combination', line.combination),
                     (f'segment.{k}.total', _number(line.total))]
    rows += [('warning', w) for w in warnings]
    return tuple(rows)


def _report(request: PlanRequest, comparison: Comparison, candidate, deviation: float,
            timed: Timed, warnings: list) -> Tuple[Tuple[str, str], ...]:
    """Key/value rows; with a "best" choice, the whole 32-candidate table too."""
    euler = comparison.start_sets is not None  # an Euler sequence, with its 32 candidates
    rows = [
        ('parameterization', comparison.parameterization),
        ('combination', candidate.combination if euler else 'n/a'),
        ('transition', candidate.transition if euler else 'n/a'),
        ('norm', comparison.norm),
        ('samples', str(comparison.samples)),
        ('total', _number(candidate.total)),
        ('max', _number(candidate.max)),
        ('mean', _number(candidate.mean)),
        ('geodesic_angle', _number(comparison.geodesic_angle)),
        ('path_length', _number(candidate.length)),
        ('max_angle_deviation', _number(deviation)),
        ('start_singular', str(bool(euler and comparison.start_lock.singular)).lower()),
        ('goal_singular', str(bool(euler and comparison.goal_lock.singular)).lower()),
        ('start_lock_offset', _number(comparison.start_offset)),
        ('goal_lock_offset', _number(comparison.goal_offset)),
        ('antipodal', str(comparison.antipodal).lower()),
        ('timing', request.timing),
        ('duration', _number(timed.duration)),
        ('peak_angular_velocity', _number(timed.peak_angular_velocity)),
        ('peak_angular_acceleration', _number(timed.peak_angular_acceleration)),
        ('peak_angular_jerk', _number(timed.peak_angular_jerk)),
    ]
    if euler:
        steps = np.abs(candidate.step)
        rows += [('peak_angle_rates', ' '.join(_number(v) for v in steps * timed.peak_speed)),
                 ('peak_angle_accelerations',
                  ' '.join(_number(v) for v in steps * timed.peak_speed_rate))]
    if euler and 'best' in (request.combination, request.transition):
        # From the totals: building the 32 candidates would cost the report most of its time.
        rows += [(f'table.{transition}.{combination}', _number(total))
                 for (transition, combination), total in zip(LABELS, comparison.totals)]
    rows += [('warning', w) for w in warnings]
    return tuple(rows)
