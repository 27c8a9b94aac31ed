"""Argument checks shared by the public constructors (clear errors, never numpy tracebacks)."""

from __future__ import annotations

import math
import numbers

import numpy as np


def float_array(name: str, value, ndim: int, last: int | None = None, finite: bool = True) -> np.ndarray:
    """``value`` as a float64 array with ``ndim`` dimensions (and last axis ``last``).

    Finite unless ``finite=False`` (for callers that check finiteness themselves).
    """
    if isinstance(value, (str, bytes)) or value is None:
        raise TypeError(f"{name} must be an array of numbers, got {type(value).__name__}")
    if type(value) is np.ndarray and value.dtype == np.float64:
        arr = value.copy()  # the common case: half the cost of np.array's conversion
    else:
        try:
            arr = np.array(value, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{name} must be an array of numbers ({exc})") from None
    if arr.ndim != ndim or (last is not None and arr.shape[-1] != last):
        want = f"({'n, ' if ndim == 2 else ''}{last})" if last is not None else f"{ndim}-D"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")
    if finite and not (all(map(math.isfinite, arr.flat)) if arr.size <= 8 else np.isfinite(arr).all()):
        raise ValueError(f"{name} must be finite (no NaN or inf), got {value!r}")
    return arr


_F64 = np.dtype(np.float64)


def float_rows(name: str, value) -> np.ndarray:
    """``value`` as a C-contiguous float64 (n, 3) array, the array itself when it is one
    already (not copied; finiteness is left to the caller, a compiled kernel)."""
    if type(value) is np.ndarray and value.dtype is _F64 and value.ndim == 2 and value.shape[1] == 3:
        return value if value.flags.c_contiguous else np.ascontiguousarray(value)
    return float_array(name, value, 2, 3, finite=False)


def positive_float(name: str, value, allow_zero: bool = False) -> float:
    """``value`` as a finite float that is > 0 (or >= 0 when ``allow_zero``)."""
    if type(value) is float and value < math.inf and (value > 0.0 or (allow_zero and value == 0.0)):
        return value  # the common case, without the ABC check
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    out = float(value)
    if not np.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if out < 0.0 or (out == 0.0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return out


def freeze(arr: np.ndarray) -> np.ndarray:
    """Mark a freshly computed array read-only in place (no copy: nothing else refers to it)."""
    arr.setflags(write=False)  # (half the cost of ``arr.flags.writeable = False``)
    return arr


def readonly(arr: np.ndarray) -> np.ndarray:
    """A read-only copy of ``arr`` (values stored in frozen dataclasses stay frozen)."""
    out = np.array(arr, dtype=np.float64, copy=True)
    out.flags.writeable = False
    return out


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (..., 3) arrays (``np.cross`` without its axis shuffling)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def seeds_of(text: str) -> tuple[int, ...]:
    """Seeds from ``"0-99"``, ``"3"`` or ``"0-9,20,30-34"`` (ranges inclusive), in order, once
    each; ``ValueError`` naming ``--seeds`` otherwise."""
    seeds: list[int] = []
    for part in str(text).split(","):
        part = part.strip()
        try:
            lo, _, hi = part.partition("-")
            lo_i = int(lo)
            hi_i = int(hi) if hi else lo_i
        except ValueError:
            raise ValueError(f"--seeds: expected integers and ranges such as 0-99 or 0,3,7-9, got {text!r}") from None
        if lo_i < 0 or hi_i < lo_i:
            raise ValueError(f"--seeds: {part!r} is an empty or negative range (expected a-b with 0 <= a <= b)")
        seeds.extend(s for s in range(lo_i, hi_i + 1) if s not in seeds)
    if not seeds:
        raise ValueError(f"--seeds: no seeds in {text!r}")
    return tuple(seeds)
