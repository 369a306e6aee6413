"""Validation helpers shared by every parameter dataclass of :mod:`ehsa`.

Each helper raises :class:`ValueError` whose message names the offending
field and the value, as the project's conventions require.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Real
from typing import Any

import numpy as np

__all__ = [
    "require_positive",
    "require_nonnegative",
    "require_finite",
    "require_efficiency",
    "require_choice",
    "require_increasing",
    "require_array",
    "float_array",
    "require_bool",
    "require_rate",
    "readonly_view",
]


def _as_float(name: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return x


def require_finite(name: str, value: Any) -> float:
    """Return ``value`` as a float; raise if it is not a finite real number."""
    return _as_float(name, value)


def require_positive(name: str, value: Any) -> float:
    """Return ``value`` as a float; raise ``ValueError`` unless it is > 0."""
    x = _as_float(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be positive, got {value!r}")
    return x


def require_nonnegative(name: str, value: Any) -> float:
    """Return ``value`` as a float; raise ``ValueError`` unless it is >= 0."""
    x = _as_float(name, value)
    if x < 0.0:
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return x


def require_efficiency(name: str, value: Any) -> float:
    """Return ``value`` as a float; raise ``ValueError`` unless 0 < value <= 1."""
    x = _as_float(name, value)
    if not 0.0 < x <= 1.0:
        raise ValueError(f"{name} must lie in (0, 1], got {value!r}")
    return x


def require_choice(name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value``; raise ``ValueError`` listing ``choices`` if it is not one."""
    choices = list(choices)
    if value not in choices:
        raise ValueError(
            f"unknown {name} {value!r}; valid values are: {', '.join(map(str, choices))}"
        )
    return value


def readonly_view(values: Any) -> np.ndarray:
    """``values`` as a C-contiguous float64 array, read-only: a view where it already is one, else a copy.

    What the compiled kernels are handed: numba compiles a kernel once per
    signature, and an array's read-only flag is part of it, so inputs marked
    read-only whatever the caller's flags give one signature for every caller.
    """
    a = np.ascontiguousarray(values, dtype=float).view()
    a.setflags(write=False)
    return a


def float_array(name: str, values: Any) -> np.ndarray:
    """Return ``values`` as a float array; raise ``ValueError`` naming ``name`` if they are not numbers."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must hold real numbers, got {values!r}") from None


def require_increasing(name: str, values: Any) -> np.ndarray:
    """Return ``values`` as a 1-D float array; raise unless strictly increasing."""
    arr = float_array(name, values)
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError(f"{name} must be a 1-D array of at least 2 values, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    bad = np.flatnonzero(np.diff(arr) <= 0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name} must be strictly increasing; {name}[{i}]={arr[i]!r} "
            f"and {name}[{i + 1}]={arr[i + 1]!r}"
        )
    return arr


def require_array(name: str, value: Any, ndim: int, min_size: int = 0) -> np.ndarray:
    """``value`` as a float array of ``ndim`` dimensions and at least ``min_size`` entries, every one finite.

    The messages name the array and, for a non-finite entry, its index and value.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of real numbers, got {type(value).__name__}") from None
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-D, got an array of shape {arr.shape}")
    if arr.size < min_size:
        raise ValueError(f"{name} must have at least {min_size} samples, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        index = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"{name} must be finite, but {name}[{', '.join(map(str, index))}] = {arr[index]!r}")
    return arr
def require_bool(name: str, value) -> bool:
    """Return ``value`` as a bool; raise ``TypeError`` unless it is one (``"no"`` is not False)."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise TypeError(f"{name} must be True or False, got {value!r}")


def require_rate(name: str, value) -> float:
    """Return ``value`` as a float rate, Hz; ``TypeError`` unless a real number, ``ValueError`` unless > 0."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number (Hz), got {value!r} ({type(value).__name__})")
    rate = float(value)
    if not math.isfinite(rate) or rate <= 0:
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return rate
