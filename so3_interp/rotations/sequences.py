"""
The twelve three-angle axis sequences as a small table of axis indices and handedness.

Every sequence A-B-C is the canonical XYZ (for ABC) or XYX (for ABA) sequence seen in a
relabelled frame: with P the permutation matrix sending x, y, z to the axes A, B, k (k the
axis not in A, B), R_ABC(a, b, c) = P R_XYZ(e a, e b, e c) P^T, where e = det P = +1 for a
cyclic order (XYZ, YZX, ZXY, XYX, YZY, ZXZ, ...) and -1 otherwise.  One algorithm per kind,
driven by this table, serves all twelve sequences.
"""

from typing import NamedTuple

from .validation import choice

ABC_SEQUENCES = ('XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX')
ABA_SEQUENCES = ('XYX', 'XZX', 'YXY', 'YZY', 'ZXZ', 'ZYZ')
SEQUENCES = ABC_SEQUENCES + ABA_SEQUENCES


class Sequence(NamedTuple):
    """An axis sequence resolved to the indices the generic algorithms use."""

    name: str
    proper: bool  # True for ABA (proper Euler), False for ABC (Tait-Bryan)
    axes: tuple  # (i, j, k): first axis, middle axis, the remaining third axis
    sign: float  # +1.0 when (i, j, k) is a cyclic permutation of (0, 1, 2), else -1.0


def parse_sequence(sequence: str) -> Sequence:
    """Resolve one of the twelve upper-case names, e.g. ``"ZYZ"``; anything else is an error."""
    choice(sequence, 'sequence', SEQUENCES)
    i, j = ('XYZ'.index(sequence[0]), 'XYZ'.index(sequence[1]))
    k = 3 - i - j
    sign = 1.0 if (j - i) % 3 == 1 else -1.0
    return Sequence(sequence, sequence[0] == sequence[2], (i, j, k), sign)
