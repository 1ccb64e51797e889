"""
The command line's edge: its parser, boundary orientations and output files.

Every bad argument becomes a ValueError whose message names the argument and its value;
:func:`so3_interp.cli.main` prints it as one line and exits with code 2.
"""

import argparse
import csv
import io
import json
import os
import re
import tempfile
from typing import BinaryIO, Callable, List, Optional, Tuple

import numpy as np

from ..rotations.euler import euler_to_matrix
from ..rotations.matrices import check_rotation, project_to_so3
from ..rotations.quaternions import matrix_from_quaternion, normalize_quaternion, UNIT_TOL
from ..rotations.sequences import SEQUENCES
from ..trajectory.timing import MAX_DURATION

#: How far a matrix given on the command line may be from a rotation before projection:
#: loose enough for matrices printed with 4 decimals, as in the thesis (error ~1e-4).
MATRIX_TOL = 1e-3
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
    norm = float(np.linalg.norm(q))
    warnings = [f'{flag} {shown(q)} has norm {norm:.6g} and was normalized'] \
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
                        help='the K knot times (s) of start, waypoints and goal, strictly'
                        ' increasing (shifted to start at 0); they replace --duration')


def knot_times(values, flag: str, count: int) -> List[float]:
    """Return ``count`` finite, strictly increasing times spanning at most MAX_DURATION."""
    times = numbers(list(values), flag, count, 'the times of start, waypoints and goal')
    if np.any(np.diff(times) <= 0):
        raise ValueError(f'{flag} must be strictly increasing, got {shown(times)}')
    if times[-1] - times[0] > MAX_DURATION:
        raise ValueError(f'{flag} must span at most {MAX_DURATION:g} s, got {shown(times)}')
    return times.tolist()


def _json_rows(text: str, where: str) -> List[dict]:
    try:
        rows = json.loads(text)
    except json.JSONDecodeError as error:
        raise ValueError(f'{where} is not JSON: {error.msg} at line {error.lineno}') from None
    if not isinstance(rows, list):
        raise ValueError(f'{where} must be a JSON list of rows')
    out = []
    for i, row in enumerate(rows):
        if isinstance(row, list):
            row = dict(zip('xyzw' if len(row) == 4 else 'abc', row)) if len(row) in (3, 4) \
                else {'?': row}
        if not isinstance(row, dict) or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in row.values()):
            raise ValueError(f'{where} row {i + 1} must be an object of numbers (x y z w or'
                             f' a b c, and time) or a list of 3 or 4 numbers, got {row!r}')
        out.append({str(k): float(v) for k, v in row.items()})
    return out


def _csv_rows(text: str, where: str) -> List[dict]:
    lines = [line for line in csv.reader(io.StringIO(text)) if any(c.strip() for c in line)]
    if not lines:
        raise ValueError(f'{where} is empty')
    header = [name.strip() for name in lines[0]]
    out = []
    for i, line in enumerate(lines[1:]):
        if len(line) != len(header):
            raise ValueError(f'{where} row {i + 1} has {len(line)} cells, the header'
                             f' {len(header)}: {",".join(line)}')
        try:
            # An empty cell is no value: a time column empty on some rows is refused below.
            out.append({name: float(cell) for name, cell in zip(header, line) if cell.strip()})
        except ValueError:
            raise ValueError(f'{where} row {i + 1} must be numbers, got'
                             f' {",".join(line)}') from None
    return out


def read_waypoints(path: str, sequence: Optional[str], why: str, degrees: bool
                   ) -> Tuple[List[np.ndarray], Optional[List[float]], List[str]]:
    """
    Return the K rotation matrices of a --waypoints file, its times (or None) and warnings.

    The times are as given, not yet checked (:func:`knot_times`).  The file is JSON if its
    text begins with ``[``, else CSV with a header row.
    """
    where = f'--waypoints {path!r}'
    try:
        with open(path, encoding='utf-8') as stream:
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
    matrices, warnings = [], []
    for i, row in enumerate(rows):
        label = f'{where} row {i + 1}'
        keys = sorted(set(row) - {'time'})
        if keys == sorted('xyzw'):
            matrix, more = unit_quaternion([row[k] for k in 'xyzw'], label)
            matrices.append(matrix)
            warnings += more
        elif keys == sorted('abc'):
            matrices.append(euler([row[k] for k in 'abc'], label, sequence, why, degrees))
        else:
            raise ValueError(f'{label} must hold x y z w (a quaternion) or a b c (Euler'
                             f' angles), and optionally time; got {" ".join(keys) or "nothing"}')
    return matrices, [row['time'] for row in rows] if all(timed) else None, warnings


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


def write_atomic(path: str, flag: str, write: Callable[[BinaryIO], None]) -> None:
    """Write ``path`` through a temporary file beside it, so it is whole or untouched."""
    directory = os.path.dirname(os.path.abspath(path))
    try:
        handle, temporary = tempfile.mkstemp(dir=directory, prefix='.so3-interp-')
    except OSError as error:
        raise ValueError(f'{flag} {path!r} cannot be written: {error.strerror}') from None
    try:
        with os.fdopen(handle, 'wb') as stream:
            write(stream)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600, as an ordinary new file
        os.replace(temporary, path)
    except OSError as error:
        os.unlink(temporary)
        raise ValueError(f'{flag} {path!r} cannot be written: {error.strerror}') from None
    except BaseException:
        os.unlink(temporary)
        raise
