"""Argument checks shared by the core: every failure is a ValueError naming the argument."""

from typing import Any

import numpy as np


def describe(value: Any) -> str:
    """Return a short, single-line description of a value for an error message."""
    if isinstance(value, np.ndarray) and value.size > 12:
        return f'array of shape {value.shape}'
    text = np.array2string(np.asarray(value), precision=6, separator=', ') \
        if isinstance(value, (np.ndarray, list, tuple)) else repr(value)
    return ' '.join(text.split())


def as_float_array(value: Any, name: str, trailing: tuple = ()) -> np.ndarray:
    """Convert to a finite float64 array whose last dimensions equal ``trailing``."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be numeric, got {describe(value)}') from None
    if array.ndim < len(trailing) or array.shape[array.ndim - len(trailing):] != trailing:
        shape = '(..., ' + ', '.join(str(n) for n in trailing) + ')'
        raise ValueError(f'{name} must have shape {shape}, got shape {array.shape}')
    if not np.all(np.isfinite(array)):
        raise ValueError(f'{name} must be finite, got {describe(value)}')
    return array


def exact(value: Any, name: str, shape: tuple) -> np.ndarray:
    """Convert to a finite float64 array of exactly ``shape``: () for a number, (n,) a vector."""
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
    """Return ``value`` as an int if it is an integer in [low, high]."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f'{name} must be an integer in [{low}, {high}], got {value!r}')
    if not low <= value <= high:
        raise ValueError(f'{name} must be an integer in [{low}, {high}], got {value!r}')
    return int(value)
