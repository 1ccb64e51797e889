"""
ROS-free planning: a plain request in, the sampled plan and its report out as plain data.

This holds everything the node does apart from ROS plumbing: validation, the choice of the
candidate, the samples and the report.  :func:`plan` never raises on bad input; it answers
with ``level == "ERROR"``, empty samples and the reason.
"""

from dataclasses import dataclass, field
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from .compare import compare_rotations, Comparison, MAX_SAMPLES, PARAMETERIZATIONS
from .geodesic import geodesic_quaternions, sample_times
from .lines import COMBINATIONS, TRANSITIONS
from .metrics import distance, NORMS
from .quaternions import (canonical_quaternion, matrix_from_quaternion, normalize_quaternion,
                          quaternion_from_rotation, same_hemisphere, UNIT_TOL)
from .validation import choice, describe, exact, integer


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


@dataclass(frozen=True)
class Plan:
    """
    The answer: samples at t_i (empty when refused) and a report of key/value strings.

    ``level`` is ``"OK"``, ``"WARN"`` (served, with warnings) or ``"ERROR"`` (refused).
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
    """Validate ``request``, choose the candidate, sample it and report; never raises."""
    try:
        return _plan(request)
    except ValueError as error:
        return _refuse(str(error))


def _plan(request: PlanRequest) -> Plan:
    choice(request.parameterization, 'parameterization', PARAMETERIZATIONS)
    choice(request.combination, 'combination', COMBINATIONS + ('best',))
    choice(request.transition, 'transition', TRANSITIONS + ('best',))
    samples = integer(request.samples, 'samples', 2, MAX_SAMPLES)
    choice(request.norm, 'norm', NORMS)
    tolerance = float(exact(request.tolerance, 'tolerance', ()))
    if tolerance < 0:
        raise ValueError(f'tolerance must be >= 0 (0: no limit), got {tolerance!r}')
    warnings = []
    quats = []
    for name, raw in (('start', request.start), ('goal', request.goal)):
        q = exact(raw, f'{name} quaternion', (4,))
        unit = normalize_quaternion(q, f'{name} quaternion')
        length = math.hypot(*q)  # no overflow for huge components
        if abs(length - 1.0) > UNIT_TOL:
            warnings.append(f'{name} quaternion {describe(q)} had norm {length:.6g} and was'
                            ' normalized')
        quats.append(unit)
    positions = [exact(p, f'{name} position', (3,)) for name, p in
                 (('start', request.start_position), ('goal', request.goal_position))]
    # Rotations of quaternions just normalized: compare's checks of them would be redundant.
    start, goal = matrix_from_quaternion(np.stack(quats))
    comparison = compare_rotations(start, goal, request.parameterization,
                                   sample_times(samples), request.norm)
    candidate = comparison.select(request.transition, request.combination)
    if request.parameterization == 'geodesic':
        # Its distances are 0 in every norm, so they are its angle deviations too.
        angles, deviations = None, candidate.distances
        quaternions = geodesic_quaternions(quats[0], comparison.rotation_vector, comparison.t)
    else:
        angles, matrices = comparison.path(candidate)
        deviations = (candidate.distances if request.norm == 'angle'
                      else distance(matrices, comparison.reference(), 'angle'))
        quaternions = canonical_quaternion(quaternion_from_rotation(matrices))
        # Start at the caller's own sign of the start quaternion, then keep neighbours
        # aligned; slerp's samples already are.
        if np.dot(quaternions[0], quats[0]) < 0:
            quaternions[0] = -quaternions[0]
        quaternions = same_hemisphere(quaternions)
    deviation = float(np.max(deviations))
    if tolerance > 0 and deviation > tolerance:
        raise ValueError(f'path deviates {deviation:.6g} rad from the geodesic, more than'
                         f' tolerance {tolerance!r}')
    t = comparison.t
    along = positions[0] + t[:, None] * (positions[1] - positions[0])
    report = _report(request, comparison, candidate, deviation, warnings)
    level = 'WARN' if warnings else 'OK'
    message = '; '.join(warnings) or f'{samples} samples, total {candidate.total:.6g}'
    return Plan(level, message, t, quaternions, along, angles, candidate.distances,
                report, comparison)


def _report(request: PlanRequest, comparison: Comparison, candidate, deviation: float,
            warnings: list) -> Tuple[Tuple[str, str], ...]:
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
        ('antipodal', str(comparison.antipodal).lower()),
    ]
    if euler and 'best' in (request.combination, request.transition):
        rows += [(f'table.{c.transition}.{c.combination}', _number(c.total))
                 for c in comparison.candidates]
    rows += [('warning', w) for w in warnings]
    return tuple(rows)
