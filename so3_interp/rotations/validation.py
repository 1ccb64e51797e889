"""
Argument checks shared by every layer: each failure is a ValueError naming the argument.

:class:`Number` is the one rule for a single number, used by the API, the command line and
the node's parameters alike: an int or a float (numpy's too), never a bool or a string,
finite, and within a documented range; an integer may be given as an integral float.
"""

from dataclasses import dataclass
import math
import numbers
import re
from typing import Any, Union

import numpy as np

#: The longest description of a value an error message carries.
DESCRIBE_CHARS = 200
_LONG_INTEGER = re.compile(r'\d{25,}')


def describe(value: Any) -> str:
    """Return a short, single-line description of a value for an error message."""
    if isinstance(value, np.ndarray) and value.size > 12:
        return f'array of shape {value.shape}'
    text = repr(value)
    if isinstance(value, (np.ndarray, list, tuple)):
        try:
            text = np.array2string(np.asarray(value), precision=6, separator=', ')
        except (TypeError, ValueError, OverflowError):  # ragged, or ints beyond float
            pass
    # An integer far beyond float range is told by its size, not by its hundreds of digits.
    text = _LONG_INTEGER.sub(lambda found: f'<an integer of {len(found[0])} digits>',
                             ' '.join(text.split()))
    return text if len(text) <= DESCRIBE_CHARS else text[:DESCRIBE_CHARS - 3] + '...'


def _is_real(value: Any) -> bool:
    """Return True for an int or float (Python's or numpy's), False for a bool or anything else."""
    if type(value) in (float, int):  # most values: skip the slower abstract-class checks
        return True
    return (isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
            and not isinstance(value, np.timedelta64))


def _text(value: float) -> str:
    return f'{value:g}'


@dataclass(frozen=True)
class Number:
    """
    What one numeric argument accepts: a finite number in [low, high], in words and as a check.

    ``low_open`` excludes ``low``; ``off`` also accepts 0 below ``low`` (0: no limit);
    ``integer`` asks for an integral value, returned as an int.
    """

    low: float
    high: float
    unit: str = ''  # 'seconds', 'rad/s', ...: how the range is spoken of
    low_open: bool = False
    off: bool = False
    integer: bool = False

    def words(self, scale: float = 1.0, unit: str = '') -> str:
        """Describe the accepted values, the bounds divided by ``scale`` and in ``unit``."""
        unit = unit or self.unit
        kind = 'an integer' if self.integer else (unit or 'a number')
        # An integer's bounds are told in full: 1000000, not 1e+06.
        text = (lambda bound: str(int(bound))) if self.integer else _text
        span = (f"{'(' if self.low_open else '['}{text(self.low / scale)},"
                f' {text(self.high / scale)}]')
        text = f'{kind} in {span}' if not self.integer or not unit else \
            f'{kind} in {span} ({unit})'
        return text + (', or 0: no limit' if self.off else '')

    def check(self, value: Any, name: str, scale: float = 1.0,
              unit: str = '') -> Union[int, float]:
        """
        Return ``value`` times ``scale`` if it is an accepted number, else raise ValueError.

        ``scale`` converts the caller's unit (degrees at the command line) to the one of the
        bounds; the message speaks the caller's unit, ``unit``.
        """
        if isinstance(value, np.ndarray) and value.shape == ():
            value = value[()]
        number = None
        if _is_real(value):
            try:
                number = float(value) * scale
            except OverflowError:  # an int beyond float range
                pass
        if (number is None or not math.isfinite(number)
                or (self.integer and number != math.floor(number))
                or not ((number > self.low if self.low_open else number >= self.low)
                        and number <= self.high or (self.off and number == 0))):
            # The words only where they are needed: a check that passes is most of a plan's.
            raise ValueError(f'{name} must be {self.words(scale, unit)}, got {describe(value)}')
        return int(number) if self.integer else number


def as_float_array(value: Any, name: str, trailing: tuple = ()) -> np.ndarray:
    """Convert to a finite float64 array whose last dimensions equal ``trailing``."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f'{name} must be numeric, got {describe(value)}')
    try:
        array = np.asarray(value, dtype=np.float64)
    except OverflowError:  # a Python int beyond float range
        raise ValueError(f'{name} must be finite, got {describe(value)}') from None
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be numeric, got {describe(value)}') from None
    if array.ndim < len(trailing) or array.shape[array.ndim - len(trailing):] != trailing:
        shape = '(..., ' + ', '.join(str(n) for n in trailing) + ')'
        raise ValueError(f'{name} must have shape {shape}, got shape {array.shape}')
    if not np.isfinite(array).all():
        raise ValueError(f'{name} must be finite, got {describe(value)}')
    return array


def exact(value: Any, name: str, shape: tuple) -> np.ndarray:
    """Convert to a finite float64 array of exactly ``shape``: () for a number, (n,) a vector."""
    if (type(value) in (tuple, list) and len(shape) == 1 and len(value) == shape[0]
            and all(isinstance(v, float) and math.isfinite(v) for v in value)):
        # Finite floats (Python's or numpy's float64), as a request carries its vectors:
        # checked without numpy's cost per call.
        return np.array(value)
    array = as_float_array(value, name)
    if array.shape != shape:
        wanted = 'a single number' if shape == () else f'shape {shape}'
        raise ValueError(f'{name} must be {wanted}, got {describe(value)}')
    return array


def choice(value: Any, name: str, allowed: tuple) -> str:
    """Return ``value`` if it is one of ``allowed`` (exact, case-sensitive strings)."""
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f'{name} must be one of {", ".join(allowed)}; got {value!r}')
    return value


def integer(value: Any, name: str, low: int, high: int) -> int:
    """Return ``value`` as an int if it is an integer in [low, high] (:class:`Number`)."""
    return Number(low, high, integer=True).check(value, name)
