"""
The command line's edge: its parser, boundary orientations and output files.

Every bad argument becomes a ValueError whose message names the argument and its value;
:func:`so3_interp.cli.main` prints it as one line and exits with code 2.
"""

import argparse
from collections import Counter
import contextlib
import csv
import io
import json
import math
import os
import re
import sys
import tempfile
from typing import List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from ..paths.waypoints import MIN_STEP
from ..rotations.euler import euler_to_matrix
from ..rotations.matrices import check_rotation, project_to_so3
from ..rotations.quaternions import matrix_from_quaternion, normalize_quaternion, UNIT_TOL
from ..rotations.sequences import SEQUENCES
from ..rotations.validation import describe
from ..trajectory.timing import MAX_DURATION

#: How far a matrix given on the command line may be from a rotation before projection:
#: loose enough for matrices printed with 4 decimals, as in the thesis (error ~1e-4).
MATRIX_TOL = 1e-3
#: The longest text of a file's row an error message quotes.
QUOTED_CHARS = 200
#: Numbers, including 1e-3, inf and nan, that argparse would otherwise take for options
#: when negative; nan and inf get through to the finiteness check and its message.
NUMBER = re.compile(r'^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$', re.I)


class UsageError(ValueError):
    """A bad command line, as argparse finds it."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are exceptions (one line each) and that reads -1e-3."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        # argparse's own pattern misses exponents; this private attribute is what it uses.
        self._negative_number_matcher = NUMBER

    def error(self, message: str):
        """Raise instead of printing the usage and exiting."""
        raise UsageError(message)


def add_boundaries(parser: argparse.ArgumentParser, angles: str, required: bool = True) -> None:
    """
    Add --start/--goal, --start-quat/--goal-quat and --start-matrix/--goal-matrix.

    With ``required=False`` (where --waypoints may hold both ends) :func:`boundary` asks for
    the missing form in argparse's own words.
    """
    unless = '' if required else '; one of the three forms, unless --waypoints gives it'
    for end in ('start', 'goal'):
        group = parser.add_mutually_exclusive_group(required=required)
        group.add_argument(f'--{end}', nargs='+', type=float, metavar='A',
                           help=f'the {end} as three Euler angles {angles}{unless}')
        group.add_argument(f'--{end}-quat', nargs='+', type=float, metavar='Q',
                           help=f'the {end} as a quaternion x y z w (ROS order; normalized)')
        group.add_argument(f'--{end}-matrix', nargs='+', type=float, metavar='M',
                           help=f'the {end} as a rotation matrix, 9 numbers row-major; within'
                           f' {MATRIX_TOL:g} of a rotation (4 decimals, as in the thesis, are'
                           ' enough) and projected to the nearest one')


def shown(values) -> str:
    """Return numbers as one types them: ``30 50 nan``."""
    return ' '.join(f'{float(v):g}' for v in np.ravel(values))


def numbers(values: List[float], flag: str, count: int, what: str) -> np.ndarray:
    """Return ``values`` as a finite array of ``count`` numbers."""
    if len(values) != count:
        raise ValueError(f'{flag} needs {count} numbers ({what}), got {len(values)}:'
                         f' {shown(values)}')
    array = np.array(values, dtype=np.float64)
    if not np.all(np.isfinite(array)):
        raise ValueError(f'{flag} must be finite numbers, got {shown(array)}')
    return array


def boundary(args: argparse.Namespace, end: str, sequence: Optional[str],
             why: str) -> Tuple[np.ndarray, str, List[str]]:
    """
    Return the rotation matrix of ``end`` ('start' or 'goal'), its input kind and warnings.

    Euler angles are in ``sequence`` (None: refused, ``why`` says which option names it) and
    in degrees with --degrees.
    """
    flag = f'--{end}'
    if getattr(args, end) is not None:
        return euler(getattr(args, end), flag, sequence, why, args.degrees), 'euler', []
    quaternion = getattr(args, f'{end}_quat')
    if quaternion is not None:
        matrix, warnings = unit_quaternion(quaternion, f'{flag}-quat')
        return matrix, 'quaternion', warnings
    if getattr(args, f'{end}_matrix') is None:
        raise ValueError(f'one of the arguments {flag} {flag}-quat {flag}-matrix is required')
    matrix = numbers(getattr(args, f'{end}_matrix'), f'{flag}-matrix', 9,
                     'a 3x3 matrix, row-major').reshape(3, 3)
    # A rotation's entries are in [-1, 1]; refusing larger ones first also keeps the
    # products R R^T of the rotation check from overflowing on entries like 1e300.
    if np.max(np.abs(matrix)) > 1.0 + MATRIX_TOL:
        raise ValueError(f'{flag}-matrix is not a rotation: its entries must be in'
                         f' [-{1 + MATRIX_TOL:g}, {1 + MATRIX_TOL:g}], got {shown(matrix)}')
    check_rotation(matrix, f'{flag}-matrix', MATRIX_TOL)
    return project_to_so3(matrix), 'matrix', []


def euler(values: List[float], flag: str, sequence: Optional[str], why: str,
          degrees: bool) -> np.ndarray:
    """Return the rotation matrix of three Euler angles of ``sequence`` given as ``flag``."""
    angles = numbers(values, flag, 3, 'Euler angles')
    if sequence is None:
        raise ValueError(f'{flag} {shown(angles)} gives Euler angles: {why}')
    return euler_to_matrix(np.radians(angles) if degrees else angles, sequence)


def unit_quaternion(values: List[float], flag: str) -> Tuple[np.ndarray, List[str]]:
    """Return the rotation matrix of a quaternion x y z w given as ``flag``, and warnings."""
    q = numbers(values, flag, 4, 'quaternion x y z w')
    unit = normalize_quaternion(q, flag)
    # hypot scales as it sums, so 1e300 components give their norm, not an overflow.
    norm = math.hypot(*q)
    size = f'{norm:.6g}' if math.isfinite(norm) else f'above {sys.float_info.max:.6g}'
    warnings = [f'{flag} {shown(q)} has norm {size} and was normalized'] \
        if abs(norm - 1.0) > UNIT_TOL else []
    return matrix_from_quaternion(unit), warnings


class Via(argparse.Action):
    """Append (flag, numbers) to one list, so --via and --via-quat keep their order."""

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        """Append this occurrence after those before it, whichever flag they used."""
        setattr(namespace, self.dest,
                list(getattr(namespace, self.dest) or []) + [(option_string, values)])


WAYPOINTS_HELP = (
    'a CSV file (a header row) or a JSON list of rows holding ALL K orientations in order,'
    ' the start first and the goal last (then no --start, --goal, --via); each row a'
    ' quaternion (columns or keys x y z w, normalized) or Euler angles of the sequence'
    ' (a b c, degrees with --degrees), with an optional time (s) on every row or none')


def add_waypoints(parser: argparse.ArgumentParser, angles: str) -> None:
    """Add --via, --via-quat, --waypoints and --times."""
    parser.add_argument('--via', dest='via', action=Via, nargs='+', type=float, metavar='A',
                        help=f'a waypoint between start and goal as three Euler angles'
                        f' {angles}; repeatable, in the order given (with --via-quat)')
    parser.add_argument('--via-quat', dest='via', action=Via, nargs='+', type=float,
                        metavar='Q', help='a waypoint as a quaternion x y z w (normalized);'
                        ' repeatable, in the order given (with --via)')
    parser.add_argument('--waypoints', metavar='FILE', help=WAYPOINTS_HELP)
    parser.add_argument('--times', nargs='+', type=float, metavar='T',
                        help='the K knot times (s) of start, waypoints and goal, increasing,'
                        f' at least {MIN_STEP:g} s apart and spanning at most {MAX_DURATION:g}'
                        ' s (shifted to start at 0); they replace --duration')


#: The flags of the start's motion (path): the PlanRequest field each fills, what it is, its
#: metavar and its unit's power of the second.
START_STATE = (('--start-rate', 'start_angular_velocity', 'angular velocity', 'W', 's'),
               ('--start-acceleration', 'start_angular_acceleration', 'angular acceleration',
                'A', 's^2'))


def add_start_state(parser: argparse.ArgumentParser) -> None:
    """Add --start-rate and --start-acceleration, the motion the path leaves the start in."""
    for flag, _, what, metavar, unit in START_STATE:
        parser.add_argument(flag, nargs='+', type=float, metavar=metavar,
                            help=f'the {what} x y z at the start (fixed frame, rad/{unit};'
                            f' deg/{unit} with --degrees): the path leaves the start moving so'
                            ' and arrives at rest at the goal; --timing optimal on geodesic or'
                            ' spline only, within the limits (with --waypoints: at its first'
                            ' row); default 0 0 0, at rest')


def start_state(args: argparse.Namespace) -> dict:
    """
    Return the PlanRequest fields of --start-rate and --start-acceleration, in radians.

    Each is three finite numbers, in degrees with --degrees; one not given is left out, at
    rest.
    """
    state = {}
    for flag, field, what, _, unit in START_STATE:
        typed = getattr(args, flag[2:].replace('-', '_'))
        if typed is not None:
            values = numbers(typed, flag, 3, f'{what} x y z,'
                             f' {"deg" if args.degrees else "rad"}/{unit}')
            state[field] = tuple((np.radians(values) if args.degrees else values).tolist())
    return state


def knot_times(values, flag: str, count: int) -> List[float]:
    """
    Return ``count`` finite, increasing knot times spanning at most MAX_DURATION.

    Consecutive times must be at least MIN_STEP apart once shifted to start at 0, as the
    planner shifts them; the times are returned as given.
    """
    times = numbers(list(values), flag, count, 'the times of start, waypoints and goal')
    # Compared, not subtracted, and the span in Python floats: the difference of -1e308 and
    # 1e308 is inf, which numpy would also warn about.
    if np.any(times[1:] <= times[:-1]):
        raise ValueError(f'{flag} must be strictly increasing, got {shown(times)}')
    if float(times[-1]) - float(times[0]) > MAX_DURATION:
        raise ValueError(f'{flag} must span at most {MAX_DURATION:g} s, got {shown(times)}')
    steps = np.diff(times - times[0])
    if np.any(steps < MIN_STEP):
        i = int(np.argmin(steps))
        raise ValueError(f'{flag} must be at least {MIN_STEP:g} s apart, got'
                         f' {float(times[i])!r} then {float(times[i + 1])!r} (times {i + 1}'
                         f' and {i + 2})')
    return times.tolist()


def _quoted(text: str) -> str:
    """Return ``text`` cut to QUOTED_CHARS for an error message."""
    return text if len(text) <= QUOTED_CHARS else text[:QUOTED_CHARS - 3] + '...'


def _finite(row: dict, label: str) -> dict:
    """Return a row of floats if every value is finite, else refuse it naming the key."""
    for key, value in row.items():
        if not math.isfinite(value):
            raise ValueError(f'{label} must be finite numbers (a number beyond'
                             f' {sys.float_info.max:.6g} reads as inf), got {_quoted(key)} ='
                             f' {value!r}')
    return row


class _Pairs(tuple):
    """A JSON object as its (key, value) pairs, so that a repeated key can be refused."""


def _json_rows(text: str, where: str) -> List[dict]:
    try:
        # Integers are read as floats: 10**400 becomes inf, refused by name below, instead of
        # an int that float() cannot convert or one too long for int() to parse at all.
        rows = json.loads(text, parse_int=float, object_pairs_hook=_Pairs)
    except json.JSONDecodeError as error:
        raise ValueError(f'{where} is not JSON: {error.msg} at line {error.lineno}') from None
    except RecursionError:
        raise ValueError(f'{where} is not a list of rows: it is nested too deeply') from None
    if not isinstance(rows, list):
        raise ValueError(f'{where} must be a JSON list of rows')
    out = []
    for i, row in enumerate(rows, 1):
        if isinstance(row, _Pairs):
            keys = [key for key, _ in row]
            repeated = [key for key, count in Counter(keys).items() if count > 1]
            if repeated:
                raise ValueError(f'{where} row {i} has the key {_quoted(repeated[0])!r} more'
                                 ' than once')
            row = dict(row)
        elif isinstance(row, list):
            row = dict(zip('xyzw' if len(row) == 4 else 'abc', row)) if len(row) in (3, 4) \
                else {'?': row}
        if not isinstance(row, dict) or not all(
                isinstance(v, float) for v in row.values()):
            raise ValueError(f'{where} row {i} must be an object of numbers (x y z w or'
                             f' a b c, and time) or a list of 3 or 4 numbers, got'
                             f' {describe(row)}')
        out.append(_finite(row, f'{where} row {i}'))
    return out


def _csv_rows(text: str, where: str) -> List[dict]:
    header, out = None, []
    try:
        for line in csv.reader(io.StringIO(text)):
            if not any(cell.strip() for cell in line):
                continue
            if header is None:
                header = [name.strip() for name in line]
                repeated = [name for name, count in Counter(header).items()
                            if name and count > 1]
                if repeated:
                    raise ValueError(f'{where} header names the column'
                                     f' {_quoted(repeated[0])!r} more than once')
                continue
            label = f'{where} row {len(out) + 1}'
            if len(line) != len(header):
                raise ValueError(f'{label} has {len(line)} cells, the header {len(header)}:'
                                 f' {_quoted(",".join(line))}')
            try:
                # An empty cell is no value: a time column empty on some rows is refused
                # below.
                row = {name: float(cell) for name, cell in zip(header, line) if cell.strip()}
            except ValueError:
                raise ValueError(f'{label} must be numbers, got'
                                 f' {_quoted(",".join(line))}') from None
            out.append(_finite(row, label))
    except csv.Error as error:  # a cell over the csv module's field limit, say
        place = 'header' if header is None else f'row {len(out) + 1}'
        raise ValueError(f'{where} {place} is not CSV: {error}') from None
    if header is None:
        raise ValueError(f'{where} is empty')
    return out


class Waypoints(NamedTuple):
    """The orientations of a --waypoints file, start first and goal last."""

    matrices: List[np.ndarray]  # K rotation matrices (3, 3)
    kinds: List[str]  # each row's form: 'quaternion' or 'euler'
    times: Optional[List[float]]  # as given, not yet checked (knot_times); None: no column
    warnings: List[str]


def read_waypoints(path: str, sequence: Optional[str], why: str, degrees: bool) -> Waypoints:
    """
    Return the K orientations of a --waypoints file, their forms, times and warnings.

    The file is JSON if its text begins with ``[``, else CSV with a header row; a UTF-8
    byte-order mark before either is skipped.
    """
    where = f'--waypoints {path!r}'
    try:
        with open(path, encoding='utf-8-sig') as stream:
            text = stream.read()
    except OSError as error:
        raise ValueError(f'{where} cannot be read: {error.strerror}') from None
    except UnicodeDecodeError:
        raise ValueError(f'{where} is not UTF-8 text') from None
    rows = _json_rows(text, where) if text.lstrip().startswith('[') else _csv_rows(text, where)
    if len(rows) < 2:
        raise ValueError(f'{where} needs at least 2 rows (start and goal), got {len(rows)}')
    timed = ['time' in row for row in rows]
    if any(timed) and not all(timed):
        raise ValueError(f'{where} has a time on row {timed.index(True) + 1} but not on'
                         f' row {timed.index(False) + 1}: give one on every row or none')
    matrices, kinds, warnings = [], [], []
    for i, row in enumerate(rows):
        label = f'{where} row {i + 1}'
        keys = sorted(set(row) - {'time'})
        if keys == sorted('xyzw'):
            matrix, more = unit_quaternion([row[k] for k in 'xyzw'], label)
            matrices.append(matrix)
            kinds.append('quaternion')
            warnings += more
        elif keys == sorted('abc'):
            matrices.append(euler([row[k] for k in 'abc'], label, sequence, why, degrees))
            kinds.append('euler')
        else:
            raise ValueError(f'{label} must hold x y z w (a quaternion) or a b c (Euler'
                             f' angles), and optionally time; got'
                             f' {_quoted(" ".join(keys)) or "nothing"}')
    return Waypoints(matrices, kinds, [row['time'] for row in rows] if all(timed) else None,
                     warnings)


def euler_sequence(args: argparse.Namespace) -> Optional[str]:
    """Return the sequence Euler-angle boundaries of ``path`` are in (None: none named)."""
    if args.parameterization in SEQUENCES:
        if args.sequence not in (None, args.parameterization):
            raise ValueError(f'--sequence {args.sequence} differs from --parameterization'
                             f' {args.parameterization}, the sequence of the Euler angles')
        return args.parameterization
    return args.sequence


def check_output(path: Optional[str], flag: str) -> None:
    """Refuse, before any work, an output file that could not be written."""
    if path is None:
        return
    directory = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f'{flag} {path!r} is a directory')
    if not os.path.isdir(directory):
        raise ValueError(f'{flag} {path!r} is in a directory that does not exist')
    if not os.access(directory, os.W_OK):
        raise ValueError(f'{flag} {path!r} is in a directory that is not writable')


def _same_file(first: str, second: str) -> bool:
    """Return True if two paths name one file: the same after links, or hard links."""
    if os.path.realpath(first) == os.path.realpath(second):
        return True
    try:
        return os.path.samefile(first, second)
    except OSError:  # one does not exist yet, so they differ
        return False


def check_distinct(files: Sequence[Tuple[str, Optional[str]]]) -> None:
    """Refuse, before any work, two (flag, path) files that are one file however spelled."""
    named = [(flag, path) for flag, path in files if path is not None]
    for i, (flag, path) in enumerate(named):
        for other, before in named[:i]:
            if _same_file(before, path):
                raise ValueError(f'{other} {before!r} and {flag} {path!r} are the same file:'
                                 ' name two')


def _temporary(path: str, flag: str, data: bytes) -> str:
    """Write ``data`` to a new temporary file beside ``path``, as an ordinary file; its name."""
    directory = os.path.dirname(os.path.abspath(path))
    try:
        handle, temporary = tempfile.mkstemp(dir=directory, prefix='.so3-interp-')
    except OSError as error:
        raise ValueError(f'{flag} {path!r} cannot be written: {error.strerror}') from None
    try:
        with os.fdopen(handle, 'wb') as stream:
            stream.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600, as an ordinary new file
    except OSError as error:
        os.unlink(temporary)
        raise ValueError(f'{flag} {path!r} cannot be written: {error.strerror}') from None
    except BaseException:
        os.unlink(temporary)
        raise
    return temporary


def write_files(files: Sequence[Tuple[str, str, bytes]]) -> None:
    """
    Write every (path, flag, data) whole, or none of them.

    Each is written to a temporary file beside its path first, and only once all are
    written are they renamed into place, so a file that cannot be written (a full disk, a
    directory that refuses it) leaves every path as it was.  Only a rename can still fail
    after another succeeded, in a race with whoever changes the directory meanwhile.
    """
    pending = []  # (temporary, path, flag), not renamed yet
    try:
        for path, flag, data in files:
            pending.append((_temporary(path, flag, data), path, flag))
        while pending:
            temporary, path, flag = pending[0]
            try:
                os.replace(temporary, path)
            except OSError as error:
                raise ValueError(f'{flag} {path!r} cannot be written: {error.strerror}'
                                 ) from None
            pending.pop(0)
    finally:
        for temporary, _, _ in pending:
            with contextlib.suppress(OSError):
                os.unlink(temporary)
