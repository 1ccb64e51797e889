"""
The so3-interp command line: the thesis experiment, sampled paths, a random-pair study.

``so3-interp compare`` prints the 4 x 8 table of thesis Table 5.1 for two boundary
orientations (with --timing and a limit, each candidate's least duration T beside it),
``so3-interp path`` the samples of one candidate path, ``so3-interp study``
the best candidate's distance over random pairs for every parameterization.  ``compare``
and ``path`` also go through waypoints (--via, --via-quat, --waypoints, --times).  All the math
is the core's; this module parses, calls and prints.  No ROS is imported on this path.
Bad arguments give one line on stderr and exit code 2.
"""

import argparse
from functools import partial
import math
import os
import re
import sys
import time
from typing import Any, Callable, Dict, List, NamedTuple, Optional, TextIO

import numpy as np

from . import formats, plots
from .args import (add_boundaries, add_start_state, add_waypoints, boundary, check_distinct,
                   check_output, euler, euler_sequence, knot_times, Parser, read_waypoints,
                   shown, START_STATE, start_state, unit_quaternion, write_files)
from .. import study
from ..comparison.candidates import compare, Comparison, MAX_SAMPLES
from ..comparison.near_lock import check_lock_tolerance, LOCK_TOLERANCE, MAX_LOCK_TOLERANCE
from ..paths.lines import COMBINATIONS, TRANSITIONS
from ..paths.metrics import NORMS
from ..planner import Plan, plan, PLAN_PARAMETERIZATIONS, PlanRequest
from ..rotations.quaternions import quaternion_from_matrix
from ..rotations.sequences import SEQUENCES
from ..rotations.validation import integer, Number
from ..trajectory.rates import candidate_rates
from ..trajectory.timing import (ACCEL_FRACTION, ANGLE_ACCELERATION, ANGLE_RATE,
                                 ANGULAR_ACCELERATION, ANGULAR_JERK, ANGULAR_VELOCITY, DURATION,
                                 MAX_DURATION, MIN_DURATION, PROFILES, speed_bounds, time_path)

PROG = 'so3-interp'
DEGREES_HELP = ('Euler angles given and all angles printed are in degrees (default: radians);'
                " distances d and totals D stay in the norm's units")
PATH_DEGREES_HELP = (DEGREES_HELP + '; rates are then in deg/s and deg/s^2, the limits'
                     ' (--max-angular-velocity, --max-angular-acceleration, --max-angular-jerk,'
                     ' --max-angle-rate, --max-angle-acceleration) in deg/s, deg/s^2, deg/s^3 too')
COMPARE_DEGREES_HELP = (DEGREES_HELP + '; rates and the limits are then in deg/s, deg/s^2 and'
                        ' deg/s^3')
TIMING_HELP = ('the motion along the path in time s(tau): linear (uniform, the default), cubic'
               ' (at rest at both ends), quintic (minimum jerk), trapezoidal (accelerate,'
               ' cruise, decelerate: with both --max-angular-velocity and'
               ' --max-angular-acceleration the exact bang-coast-bang of those limits, its'
               f' phases taken from both, else {round(100 * ACCEL_FRACTION)} percent of the'
               ' duration each way), optimal (as fast as the limits allow, from rest to rest,'
               ' whatever --duration; needs --max-angular-acceleration or, on an Euler path,'
               ' --max-angle-acceleration)')
NORM_HELP = ("matrix norm of d(t_i) = ||R(t_i) - R_geo(t_i)||: 1 (max column sum, the thesis's"
             ' choice), 2, inf, fro, or angle (geodesic angle, radians); default 1')


class Progress:
    """Pairs done, shown on stderr if it is a terminal, once a study has run DELAY seconds."""

    DELAY = 1.0

    def __init__(self, total: int, stream: Optional[TextIO] = None,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.total = total
        self.stream = sys.stderr if stream is None else stream
        self.clock = clock
        self.started = clock()
        self.width = 0

    def __call__(self, done: int) -> None:
        """Show ``done`` of the pairs, overwriting the previous line."""
        elapsed = self.clock() - self.started
        if elapsed < self.DELAY or not self.stream.isatty():
            return
        text = f'{PROG} study: {done}/{self.total} pairs, {elapsed:.0f} s'
        self.stream.write('\r' + text.ljust(self.width))
        self.stream.flush()
        self.width = len(text)

    def close(self) -> None:
        """Erase the line, if one was shown."""
        if self.width:
            self.stream.write('\r' + ' ' * self.width + '\r')
            self.stream.flush()


def _warn(message: str) -> None:
    sys.stderr.write(f'{PROG}: warning: {message}\n')


def _dest(flag: str) -> str:
    """Return the attribute of ``flag`` on the parsed arguments: --max-x-y is max_x_y."""
    return flag[2:].replace('-', '_')


class Output(NamedTuple):
    """What a command made, to be written only once all of it is made."""

    text: str  # for stdout or --output
    figure: Any  # the matplotlib Figure for --plot, or None
    warnings: List[str]  # for stderr, on success only


def _samples(args: argparse.Namespace) -> int:
    return integer(args.samples, '--samples', 2, MAX_SAMPLES)


def _limit(args: argparse.Namespace, flag: str, rule: Number) -> float:
    """Return a rate limit in radians within ``rule`` (0: none), in degrees with --degrees."""
    value = getattr(args, _dest(flag))
    if value is None:
        return 0.0
    if not math.isfinite(value) or value < 0:
        raise ValueError(f'{flag} must be a finite number >= 0 (0: no limit), got {value:g}')
    if args.degrees:
        return rule.check(value, flag, math.radians(1.0), rule.unit.replace('rad', 'deg'))
    return rule.check(value, flag)


def _prepare_plot(args: argparse.Namespace) -> None:
    """Fail before any work if --plot cannot be done."""
    if args.plot is not None:
        plots.plot_format(args.plot)
        plots.require_matplotlib()
        check_output(args.plot, '--plot')


def _ends(args: argparse.Namespace, sequence: Optional[str], why: str, warnings: List[str]):
    """Return the two boundary matrices and their input kinds; warnings join ``warnings``."""
    matrices, kinds = [], []
    for end in ('start', 'goal'):
        matrix, kind, more = boundary(args, end, sequence, why)
        warnings += more
        matrices.append(matrix)
        kinds.append(kind)
    return matrices, kinds


def _through(args: argparse.Namespace) -> bool:
    """Return True if the command line names waypoints or knot times."""
    return bool(args.via) or args.waypoints is not None or args.times is not None


def _orientations(args: argparse.Namespace, sequence: Optional[str], why: str,
                  warnings: List[str]):
    """
    Return the K >= 2 rotation matrices, start to goal, their input kinds and knot times.

    They come from --start, the --via and --via-quat in command-line order and --goal, or
    all from a --waypoints file; the times are None without --times or a time column.
    Warnings join ``warnings``.
    """
    times = None
    if args.waypoints is not None:
        where = f'--waypoints {args.waypoints!r}'
        for end in ('start', 'goal'):
            for form in ('', '_quat', '_matrix'):
                if getattr(args, end + form) is not None:
                    raise ValueError(f"--{end}{form.replace('_', '-')} is not for {where}: the"
                                     ' file holds every orientation, start and goal too')
        if args.via:
            flag, values = args.via[0]
            raise ValueError(f'{flag} {shown(values)} is not for {where}: the file holds'
                             ' every orientation, the waypoints too')
        matrices, kinds, times, more = read_waypoints(args.waypoints, sequence, why,
                                                      args.degrees)
        warnings += more
        if times is not None and args.times is not None:
            raise ValueError(f'--times {shown(args.times)} is not for {where}, which has a'
                             ' time column: give the times once')
        if times is not None:
            times = knot_times(times, f'{where} time', len(matrices))
    else:
        (start, goal), (first, last) = _ends(args, sequence, why, warnings)
        middle, kinds = [], [first]
        for flag, values in args.via or []:
            if flag == '--via':
                middle.append(euler(values, flag, sequence, why, args.degrees))
                kinds.append('euler')
            else:
                matrix, more = unit_quaternion(values, flag)
                middle.append(matrix)
                kinds.append('quaternion')
                warnings += more
        matrices = [start, *middle, goal]
        kinds.append(last)
    if args.times is not None:
        times = knot_times(args.times, '--times', len(matrices))
    if _through(args) and args.samples < len(matrices):
        raise ValueError(f'--samples must be at least {len(matrices)} through'
                         f' {len(matrices)} orientations (an interval per segment), got'
                         f' {args.samples}')
    return matrices, kinds, times


def _duration(args: argparse.Namespace, times) -> float:
    """Return --duration (default 1), checked: seconds within DURATION, not with ``times``."""
    if args.duration is None:
        return 1.0
    if times is not None:
        raise ValueError(f'--duration {args.duration:g} is not for knot times (--times or'
                         ' the time column of --waypoints): they give the duration')
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ValueError(f'--duration must be a finite number of seconds > 0, got'
                         f' {args.duration:g}')
    return DURATION.check(args.duration, '--duration')


class Limits(NamedTuple):
    """The limits of a timed path, in radians (rad/s, rad/s^2, rad/s^3); 0: none."""

    velocity: float = 0.0
    acceleration: float = 0.0
    jerk: float = 0.0
    angle_rate: float = 0.0  # each Euler angle's
    angle_acceleration: float = 0.0

    def any_set(self) -> bool:
        """Return True if any limit is set."""
        return any(value > 0 for value in self)


#: The flags of the limits, in the order of :class:`Limits`, and the rule of each number.
LIMIT_FLAGS = (('--max-angular-velocity', ANGULAR_VELOCITY),
               ('--max-angular-acceleration', ANGULAR_ACCELERATION),
               ('--max-angular-jerk', ANGULAR_JERK), ('--max-angle-rate', ANGLE_RATE),
               ('--max-angle-acceleration', ANGLE_ACCELERATION))


def _timing(args: argparse.Namespace, timing: str, spline: bool) -> Limits:
    """Return the limits in radians, each checked, and against --timing."""
    limits = Limits(*(_limit(args, flag, rule) for flag, rule in LIMIT_FLAGS))
    if timing == 'linear' and limits.acceleration > 0 and not spline:
        raise ValueError(f'--max-angular-acceleration {args.max_angular_acceleration:g} needs'
                         ' --timing cubic, quintic, trapezoidal or optimal: linear steps its'
                         ' velocity at both ends')
    return limits


def _request(args: argparse.Namespace, matrices, times, parameterization: str, samples: int,
             duration: float, limits: Limits, tolerance: float, **options) -> PlanRequest:
    """Return the planner's request through ``matrices`` (K, 3, 3)."""
    quaternions = [quaternion_from_matrix(m) for m in matrices]
    return PlanRequest(
        start=quaternions[0], goal=quaternions[-1], parameterization=parameterization,
        samples=samples, norm=args.norm, duration=duration,
        max_angular_velocity=limits.velocity, max_angular_acceleration=limits.acceleration,
        max_angular_jerk=limits.jerk, max_angle_rate=limits.angle_rate,
        max_angle_acceleration=limits.angle_acceleration, lock_tolerance=tolerance,
        waypoints=quaternions[1:-1], times=() if times is None else times, **options)


#: The planner's names of the numbers it may refuse that come from a flag, and the flags;
#: also its words for the joint limits in some of its reasons.
PLANNED_FLAGS = {'max_angular_velocity': '--max-angular-velocity',
                 'max_angular_acceleration': '--max-angular-acceleration',
                 'max_angular_jerk': '--max-angular-jerk', 'max_angle_rate': '--max-angle-rate',
                 'max_angle_acceleration': '--max-angle-acceleration',
                 'an angle rate limit': '--max-angle-rate',
                 'an angle acceleration limit': '--max-angle-acceleration'}
#: A number as the planner writes one (repr or :g).
PLANNED_NUMBER = r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?'
PLANNED_NAME = re.compile(r'(?<![\w-])(?P<name>' + '|'.join(map(re.escape, PLANNED_FLAGS))
                          + rf')(?![\w-])(?: (?P<value>{PLANNED_NUMBER})(?![\w.]))?')
#: The planner's names of the start's motion, with their value (``[1.0 0.0 0.0]``, radians)
#: and, where it is too large, its norm and the bound it exceeds if that is no flag's.
PLANNED_START = re.compile(r'(?<![\w-])(?P<name>'
                           + '|'.join(field for _, field, *_ in START_STATE)
                           + r')(?![\w-])(?: (?P<value>\[[^\]]*\])'
                           rf'(?P<norm> has norm {PLANNED_NUMBER}'
                           rf'(?:, more than (?P<bound>{PLANNED_NUMBER})(?![\w.]))?)?)?')
PLANNED_CHOICE = re.compile(r'(?<![\w-])(?P<name>timing|parameterization)'
                            r' (?P<value>' + '|'.join(PROFILES + PLAN_PARAMETERIZATIONS)
                            + r')(?![\w-])')


def _reworded(args: argparse.Namespace, reason: str) -> str:
    """
    Return the planner's ``reason`` in the command line's words: its flags, values as typed.

    The planner names its fields (``max_angle_rate 1.0471975511965976``, in rad/s with
    --degrees too), the start's motion (``start_angular_velocity [0.0 1.0471975511965976
    0.0]``) and the choices (``timing optimal``); the user typed ``--max-angle-rate 60``,
    ``--start-rate 0 60 0`` and ``--timing optimal``.
    """
    def flag(match) -> str:
        name = PLANNED_FLAGS[match.group('name')]
        typed = getattr(args, _dest(name), None)
        if match.group('value') is None and not match.group('name').startswith('an '):
            return name  # a field spoken of, not its value: ``needs max_x > 0``
        return f'{name} {0.0 if typed is None else typed:g}'

    def start(match) -> str:
        name = next(flag for flag, field, *_ in START_STATE if field == match.group('name'))
        typed = getattr(args, _dest(name), None)
        if match.group('value') is None or typed is None:
            return name
        text = f'{name} {shown(typed)}'
        if match.group('norm') is not None:
            # The norm of the numbers typed, so in deg/s with --degrees, as is the bound.
            text += f' has norm {math.hypot(*typed):.6g}'
            if match.group('bound') is not None:
                bound = float(match.group('bound'))
                text += f', more than {math.degrees(bound) if args.degrees else bound:g}'
        return text

    text = PLANNED_START.sub(start, reason)
    text = PLANNED_NAME.sub(flag, text)
    text = PLANNED_CHOICE.sub(lambda m: f"--{m.group('name')} {m.group('value')}", text)
    # 'duration' is a word of the reasons too ('needs a duration of'): only as their first.
    words = text.split(' ', 2)
    if len(words) == 3 and words[0] == 'duration' and re.fullmatch(PLANNED_NUMBER, words[1]):
        text = f'--duration {args.duration:g} {words[2]}' if args.duration is not None else \
            text
    return text


def _planned(args: argparse.Namespace, request: PlanRequest) -> Plan:
    """Return the planner's plan of ``request``; a refusal is a ValueError for the user."""
    result = plan(request)
    if result.ok:
        return result
    raise ValueError(_reworded(args, result.message))


#: The rows of ``compare`` through waypoints, in this order.
THROUGH_ROWS = SEQUENCES + ('geodesic', 'rotation_vector', 'quaternion', 'spline')
#: The rows of ``compare`` through waypoints that have no Euler angles.
ANGLELESS_ROWS = THROUGH_ROWS[len(SEQUENCES):]
COMPARE_WHY = 'name their sequence with --sequence'


def _typed_limits(args: argparse.Namespace) -> Dict[str, float]:
    """Return each limit flag and its value as typed (deg with --degrees), 0 for none."""
    return {flag: float(getattr(args, _dest(flag)) or 0.0) for flag, _ in LIMIT_FLAGS}


def run_compare_through(args: argparse.Namespace, samples: int, matrices, times,
                        warnings: List[str]) -> Output:
    """
    Plan every parameterization through K >= 3 orientations; their table or JSON.

    The joint limits hold for the Euler rows, the others having no angles; the spline is
    timed linear (stretched as a whole by a limit, without the jerk limit), or optimal.
    """
    timing = 'linear' if args.timing is None else args.timing
    limits = _timing(args, timing, spline=False)
    if timing == 'optimal' and limits.acceleration == 0 and limits.angle_acceleration > 0:
        raise ValueError(f'--timing optimal with --max-angle-acceleration'
                         f' {args.max_angle_acceleration:g} alone is not for compare through'
                         f' waypoints: its rows {", ".join(ANGLELESS_ROWS)} have no angles, so'
                         ' they need --max-angular-acceleration too')
    duration = _duration(args, times)
    _prepare_plot(args)
    tolerance = check_lock_tolerance(args.lock_tolerance, '--lock-tolerance')
    results = {}
    for name in THROUGH_ROWS:
        row_timing, row_limits = timing, limits
        if name not in SEQUENCES:
            row_limits = row_limits._replace(angle_rate=0.0, angle_acceleration=0.0)
        if name == 'spline' and timing != 'optimal':
            row_timing, row_limits = 'linear', row_limits._replace(jerk=0.0)
        results[name] = _planned(args, _request(
            args, matrices, times, name, samples, duration, row_limits, tolerance,
            timing=row_timing, transition='best', combination='best'))
    document = formats.through_comparison_document(results, args.sequence, args.norm,
                                                   samples, timing, args.degrees,
                                                   _typed_limits(args))
    figure = None if args.plot is None else plots.through_figure(
        {f'{args.sequence} best piecewise': results[args.sequence],
         'geodesic': results['geodesic'], 'spline': results['spline']},
        np.stack(matrices), args.degrees)
    text = formats.to_json(document) if args.json else formats.through_comparison_text(document)
    return Output(text, figure, warnings)


LIMITS_NAMED = ', '.join(flag for flag, _ in LIMIT_FLAGS[:-1]) + f' or {LIMIT_FLAGS[-1][0]}'


def _table_timing(args: argparse.Namespace) -> Optional[Limits]:
    """
    Return the limits of the durations table between two orientations, or None for none.

    The durations need --timing and at least one limit: each is the least T of a candidate
    under them.  --duration, which would only raise that least, is refused.
    """
    if args.duration is not None:
        raise ValueError(f'--duration {args.duration:g} is not for the table between two'
                         " orientations: its durations T are each candidate's least under"
                         ' --timing and the limits, and the thesis table has no time;'
                         ' --duration is for compare through waypoints (3 or more'
                         ' orientations: --via, --via-quat, or a --waypoints file of 3 or more'
                         ' rows)')
    given = [flag for flag, _ in LIMIT_FLAGS if getattr(args, _dest(flag)) is not None]
    if given and args.timing is None:
        flag = given[0]
        raise ValueError(f'{flag} {getattr(args, _dest(flag)):g} needs --timing between two'
                         " orientations: the table's durations T are those of a timing"
                         f' ({", ".join(PROFILES)}) under the limits')
    if args.timing is None:
        return None
    limits = _timing(args, args.timing, spline=False)
    if not limits.any_set():
        raise ValueError(f'--timing {args.timing} between two orientations needs a limit'
                         f" ({LIMITS_NAMED}, > 0): the table then gives each candidate's"
                         ' least duration T under them, and without a limit a duration means'
                         ' nothing (any T will do)')
    return limits


def candidate_durations(args: argparse.Namespace, comparison: Comparison,
                        limits: Limits) -> np.ndarray:
    """
    Return the least duration T (s) of each of the 32 candidates (4, 8) under the limits.

    Each is the candidate's path timed by --timing (as the planner times it, at the least
    duration it accepts); the joint limits bound its angles through its steps.  A candidate
    that does not move takes 0 s.
    """
    durations = []
    for candidate in comparison.candidates:
        if not np.any(candidate.step):
            durations.append(0.0)
            continue
        bounds = speed_bounds(candidate.step, limits.angle_rate, limits.angle_acceleration)
        try:
            timed = time_path(partial(candidate_rates, comparison, candidate), args.timing,
                              comparison.t, MIN_DURATION, limits.velocity,
                              limits.acceleration, limits.jerk, *bounds)
        except ValueError as error:
            # A limit that needs too long says so of this path: name the candidate.
            reason = _reworded(args, str(error)).replace(
                'for this path', f'for candidate {candidate.label}')
            raise ValueError(reason) from None
        durations.append(timed.duration)
    return np.reshape(durations, comparison.table.shape)


def run_compare(args: argparse.Namespace) -> Output:
    """
    Compare all 32 candidates of --sequence between two orientations, or go through more.

    Two orientations are the thesis experiment however they are given (--start and --goal,
    with or without two --times, or a --waypoints file of two rows): its table is on the
    grid t_i and has no time, so knot times are only checked.  With --timing and a limit
    each candidate's least duration T under them joins the table.
    """
    samples = _samples(args)
    warnings = []
    matrices, kinds, times = _orientations(args, args.sequence, COMPARE_WHY, warnings)
    if len(matrices) > 2:
        return run_compare_through(args, samples, matrices, times, warnings)
    limits = _table_timing(args)
    _prepare_plot(args)
    tolerance = check_lock_tolerance(args.lock_tolerance, '--lock-tolerance')
    start, goal = matrices
    comparison = compare(start, goal, args.sequence, samples, args.norm,
                         lock_tolerance=tolerance)
    alternatives = {name: compare(start, goal, name, samples, args.norm).best.total
                    for name in ('rotation_vector', 'quaternion')}
    document = formats.comparison_document(comparison, kinds, alternatives, args.degrees)
    if limits is not None:
        document.update(formats.durations_document(
            candidate_durations(args, comparison, limits), args.timing, _typed_limits(args)))
    figure = None if args.plot is None else plots.comparison_figure(comparison)
    text = formats.to_json(document) if args.json else formats.comparison_text(document)
    return Output(text, figure, warnings)


def run_path(args: argparse.Namespace) -> Output:
    """Sample one candidate path, as CSV or JSON."""
    samples = _samples(args)
    state = start_state(args)
    sequence = euler_sequence(args)
    if args.parameterization not in SEQUENCES:
        for flag in ('transition', 'combination'):
            if getattr(args, flag) != 'best':
                raise ValueError(f'--{flag} {getattr(args, flag)} applies to the Euler'
                                 f' sequences only, not --parameterization'
                                 f' {args.parameterization}')
    spline = args.parameterization == 'spline'
    if spline and args.timing not in ('linear', 'optimal'):
        raise ValueError(f'--timing {args.timing} is not for --parameterization spline: it'
                         ' keeps its knot times (linear), stretched as a whole where a limit'
                         ' needs it, or moves along as fast as the limits allow (optimal)')
    limits = _timing(args, args.timing, spline)
    why = (f'say in which sequence with --sequence (one of {", ".join(SEQUENCES)});'
           f' --parameterization {args.parameterization} has none of its own')
    warnings = []
    matrices, _, times = _orientations(args, sequence, why, warnings)
    duration = _duration(args, times)
    _prepare_plot(args)
    tolerance = check_lock_tolerance(args.lock_tolerance, '--lock-tolerance')
    result = _planned(args, _request(args, matrices, times, args.parameterization, samples,
                                     duration, limits, tolerance,
                                     combination=args.combination,
                                     transition=args.transition, timing=args.timing,
                                     **state))
    candidate = None if result.comparison is None else \
        result.comparison.select(args.transition, args.combination)
    if args.plot is None:
        figure = None
    elif any(np.any(rate) for rate in state.values()):
        # A moving start bends the path off the line it would follow from rest, which the
        # other figures measure it against; this one draws the samples themselves.
        figure = plots.moving_start_figure(result, matrices[-1], args.degrees)
    elif candidate is None:  # through waypoints or knot times, or the spline
        figure = plots.through_figure({args.parameterization: result}, np.stack(matrices),
                                      args.degrees)
    else:
        figure = plots.path_figure(result, candidate, args.degrees)
    if args.format == 'csv':
        text = formats.path_csv(result, args.degrees)
    elif candidate is not None:
        text = formats.to_json(formats.path_document(result, candidate, args.degrees))
    elif 'waypoints' in dict(result.report):
        text = formats.to_json(formats.through_document(result, args.degrees))
    else:  # from a moving start between two orientations: no candidate, no waypoints
        text = formats.to_json(formats.moving_document(result, args.degrees))
    return Output(text, figure, warnings)


def run_study(args: argparse.Namespace) -> Output:
    """Run the random-pair study: its table or JSON."""
    pairs = integer(args.pairs, '--pairs', 1, study.MAX_PAIRS)
    seed = integer(args.seed, '--seed', 0, study.MAX_SEED)
    samples = _samples(args)
    _prepare_plot(args)
    progress = None if args.json else Progress(pairs)
    try:
        result = study.run(pairs, seed, samples, args.norm, progress)
    finally:
        if progress is not None:
            progress.close()
    figure = None if args.plot is None else plots.study_figure(result)
    document = formats.study_document(result)
    text = formats.to_json(document) if args.json else formats.study_text(document)
    return Output(text, figure, [])


def _common(parser: argparse.ArgumentParser, plot: bool) -> None:
    parser.add_argument('--samples', type=int, default=100, metavar='N',
                        help=f'number N of samples t_i = i / (N - 1), 2 to {MAX_SAMPLES};'
                        ' default 100')
    parser.add_argument('--norm', choices=NORMS, default='1', help=NORM_HELP)
    if plot:
        parser.add_argument('--plot', metavar='FILE',
                            help='also draw the figure into FILE, in the format its suffix'
                            ' names: .png, .pdf or .svg (needs matplotlib: pip install'
                            " 'so3_interp[plot]'); not the file of -o")
    parser.add_argument('-o', '--output', metavar='FILE',
                        help='write to FILE instead of stdout; FILE and the --plot file are'
                        ' written once all is done, whole or not at all')


def _lock_tolerance(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--lock-tolerance', type=float, default=LOCK_TOLERANCE, metavar='RAD',
                        help='an Euler boundary this close to gimbal lock (radians, also with'
                        ' --degrees) is handled as locked, moved onto the lock by at most'
                        f' that much; 0 to {MAX_LOCK_TOLERANCE:g}, default {LOCK_TOLERANCE:g}')


def _timing_options(parser: argparse.ArgumentParser, compare: bool) -> None:
    only = ' (through 3 or more orientations only)' if compare else ''
    table = (" (between two orientations, with --timing: each candidate's least duration T"
             ' joins the table)') if compare else ''
    parser.add_argument('--timing', choices=PROFILES, default=None if compare else 'linear',
                        help=TIMING_HELP + (' (between two orientations, with a limit: each'
                                            " candidate's least duration T under it)"
                                            if compare else ''))
    parser.add_argument('--duration', type=float, default=None, metavar='T',
                        help='seconds from the first to the last sample,'
                        f' {DURATION.low:g} to {DURATION.high:g};'
                        ' with a limit, the least (the path takes longer where a limit needs'
                        f' it, up to {MAX_DURATION:g} s); not with --times; default 1{only}')
    default = None if compare else 0.0
    parser.add_argument('--max-angular-velocity', type=float, default=default,
                        metavar='W', help='largest |omega| of the timed path,'
                        f' {ANGULAR_VELOCITY.words()} (deg/s with --degrees); default 0{table}')
    parser.add_argument('--max-angular-acceleration', type=float, default=default, metavar='A',
                        help='largest |alpha| of the timed path,'
                        f' {ANGULAR_ACCELERATION.words()} (deg/s^2 with --degrees); not with'
                        f' --timing linear (but for the spline); default 0{table}')
    parser.add_argument('--max-angular-jerk', type=float, default=default, metavar='J',
                        help='largest |d alpha / dtau| of the timed path,'
                        f' {ANGULAR_JERK.words()} (deg/s^3 with --degrees); --timing quintic or'
                        f' optimal only; default 0{table}')
    parser.add_argument('--max-angle-rate', type=float, default=default, metavar='R',
                        help="largest |rate| of each Euler angle (a gimbal's joint limit),"
                        f' {ANGLE_RATE.words()} (deg/s with --degrees); Euler sequences only;'
                        f' default 0{table}')
    parser.add_argument('--max-angle-acceleration', type=float, default=default, metavar='A',
                        help='largest |acceleration| of each Euler angle,'
                        f' {ANGLE_ACCELERATION.words()} (deg/s^2 with --degrees); Euler'
                        f' sequences only, not with --timing linear; default 0{table}')


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of all commands; each sets ``run`` to its function."""
    parser = Parser(prog=PROG, allow_abbrev=False, description=__doc__.strip().split('\n')[0])
    commands = parser.add_subparsers(dest='command', required=True, metavar='COMMAND')

    sub = commands.add_parser(
        'compare', allow_abbrev=False, help='the 4 x 8 table of thesis Table 5.1',
        description='Measure all 32 candidate straight lines of an Euler sequence against the'
        ' geodesic between two orientations, as thesis Table 5.1, and mark the best.  Through'
        ' waypoints (--via, --via-quat, --waypoints, --times): one row per parameterization,'
        ' each its best path through them, and the sets chosen for the path of --sequence.')
    sub.add_argument('--sequence', required=True, choices=SEQUENCES,
                     help='the Euler sequence compared, and that of Euler-angle boundaries')
    add_boundaries(sub, 'of --sequence', required=False)
    add_waypoints(sub, 'of --sequence')
    sub.add_argument('--degrees', action='store_true', help=COMPARE_DEGREES_HELP)
    sub.add_argument('--json', action='store_true', help='print one JSON object')
    _lock_tolerance(sub)
    _timing_options(sub, compare=True)
    _common(sub, plot=True)
    sub.set_defaults(run=run_compare)

    sub = commands.add_parser(
        'path', allow_abbrev=False, help='the samples of one candidate path',
        description='Sample one path: t, quaternion x y z w, the angles (Euler sequences),'
        ' d(t_i), then the time tau, the angular velocity omega (fixed frame) and |alpha|,'
        ' one row per sample.  With a --timing other than linear the samples are uniform in'
        ' time (tau_i = i T / (N - 1)) and d(t_i) stays on the grid t_i = i / (N - 1).'
        '  Through waypoints (--via, --via-quat, --waypoints, --times) the path passes each at'
        ' its knot time, and t = tau / T.')
    sub.add_argument('--parameterization', required=True, choices=PLAN_PARAMETERIZATIONS,
                     help='an Euler sequence, geodesic, rotation_vector, quaternion or spline'
                     ' (through waypoints: the C2 spline, timing linear or optimal)')
    sub.add_argument('--combination', choices=COMBINATIONS + ('best',), default='best',
                     help='short/long way of each angle (Euler only); default best')
    sub.add_argument('--transition', choices=TRANSITIONS + ('best',), default='best',
                     help='solution sets at start and goal (Euler only); default best')
    sub.add_argument('--sequence', choices=SEQUENCES,
                     help='the sequence of Euler-angle boundaries when --parameterization is'
                     ' not one (for a sequence, the same one)')
    add_boundaries(sub, 'of the sequence (--parameterization, or --sequence)', required=False)
    add_waypoints(sub, 'of the sequence (--parameterization, or --sequence)')
    sub.add_argument('--degrees', action='store_true', help=PATH_DEGREES_HELP)
    sub.add_argument('--format', choices=('csv', 'json'), default='csv',
                     help='csv (a header row, then one row per sample) or json; default csv')
    _lock_tolerance(sub)
    _timing_options(sub, compare=False)
    add_start_state(sub)
    _common(sub, plot=True)
    sub.set_defaults(run=run_path)

    sub = commands.add_parser(
        'study', allow_abbrev=False, help='the best D over Haar-uniform random pairs',
        description='For Haar-uniform random boundary pairs, the distribution of the best'
        " candidate's D for every parameterization, and how often 1A1B SSS is not the best."
        ' The same seed gives the same output.')
    sub.add_argument('--pairs', type=int, default=1000,
                     help=f'number of random pairs, 1 to {study.MAX_PAIRS}; default 1000')
    sub.add_argument('--seed', type=int, default=0,
                     help='seed of numpy.random.default_rng; default 0')
    sub.add_argument('--json', action='store_true',
                     help='print one JSON object (and no progress on stderr)')
    _common(sub, plot=True)
    sub.set_defaults(run=run_study)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """
    Run the command line; return the exit code (2 for bad arguments).

    The output files are written only once the command's work is done, all or none, and
    its warnings and text only after them: a run that fails leaves one line on stderr.
    """
    try:
        args = build_parser().parse_args(argv)
        check_output(args.output, '--output')
        # An output over the --waypoints file would destroy the input it was made from.
        check_distinct([('--waypoints', getattr(args, 'waypoints', None)), ('--plot', args.plot),
                        ('--output', args.output)])
        output = args.run(args)
        files = []
        if output.figure is not None:
            files.append((args.plot, '--plot',
                          plots.render(output.figure, plots.plot_format(args.plot))))
        if args.output is not None:
            files.append((args.output, '--output', output.text.encode()))
        write_files(files)
        for warning in output.warnings:
            _warn(warning)
        if args.output is None:
            sys.stdout.write(output.text)
            sys.stdout.flush()
    except ValueError as error:
        sys.stderr.write(f'{PROG}: error: {" ".join(str(error).split())}\n')
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f'{PROG}: interrupted\n')
        return 130
    except BrokenPipeError:
        # The reader left (say, `| head`): stop without Python's complaint at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return 0
