"""Compile plain-Python kernels with numba, lazily, keeping the Python source as reference.

A kernel is an ordinary module-level function written with the numpy subset numba
supports. :func:`jit` returns compiled copies whose global names resolve to the other
compiled kernels, so kernels call each other; numba caches the machine code on disk
(the first call in a fresh checkout compiles, later processes load it).
"""

from __future__ import annotations

import types


def jit(namespace: dict, names: tuple[str, ...], compiled_helpers: dict | None = None) -> types.SimpleNamespace:
    """numba-compiled copies of the functions ``names`` of a module namespace, as attributes."""
    try:
        import numba
    except ImportError as exc:  # pragma: no cover - numba is a declared dependency
        raise ImportError("the compiled equilibrium kernels need numba: pip install numba") from exc
    ns = dict(namespace)
    ns.update(compiled_helpers or {})
    out = {}
    for name in names:
        f = namespace[name]
        out[name] = ns[name] = numba.njit(cache=True)(types.FunctionType(f.__code__, ns, name, f.__defaults__))
    return types.SimpleNamespace(**out)
