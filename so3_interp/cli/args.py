"""
The command line's edge: its parser, boundary orientations and output files.

Every bad argument becomes a ValueError whose message names the argument and its value;
:func:`so3_interp.cli.main` prints it as one line and exits with code 2.
"""

import argparse
import os
import re
import tempfile
from typing import BinaryIO, Callable, List, Optional, Tuple

import numpy as np

from ..rotations.euler import euler_to_matrix
from ..rotations.matrices import check_rotation, project_to_so3
from ..rotations.quaternions import matrix_from_quaternion, normalize_quaternion, UNIT_TOL
from ..rotations.sequences import SEQUENCES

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


def add_boundaries(parser: argparse.ArgumentParser, angles: str) -> None:
    """Add --start/--goal, --start-quat/--goal-quat and --start-matrix/--goal-matrix."""
    for end in ('start', 'goal'):
        group = parser.add_mutually_exclusive_group(required=True)
        group.add_argument(f'--{end}', nargs='+', type=float, metavar='A',
                           help=f'the {end} as three Euler angles {angles}')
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
        angles = numbers(getattr(args, end), flag, 3, 'Euler angles')
        if sequence is None:
            raise ValueError(f'{flag} {shown(angles)} gives Euler angles: {why}')
        if args.degrees:
            angles = np.radians(angles)
        return euler_to_matrix(angles, sequence), 'euler', []
    quaternion = getattr(args, f'{end}_quat')
    if quaternion is not None:
        q = numbers(quaternion, f'{flag}-quat', 4, 'quaternion x y z w')
        unit = normalize_quaternion(q, f'{flag}-quat')
        norm = float(np.linalg.norm(q))
        warnings = [f'{flag}-quat {shown(q)} has norm {norm:.6g} and was normalized'] \
            if abs(norm - 1.0) > UNIT_TOL else []
        return matrix_from_quaternion(unit), 'quaternion', warnings
    matrix = numbers(getattr(args, f'{end}_matrix'), f'{flag}-matrix', 9,
                     'a 3x3 matrix, row-major').reshape(3, 3)
    check_rotation(matrix, f'{flag}-matrix', MATRIX_TOL)
    return project_to_so3(matrix), 'matrix', []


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
