"""Compile plain-Python kernels with numba, lazily, keeping the Python source as reference.

A kernel is an ordinary module-level function written with the numpy subset numba
supports. :func:`jit` returns compiled copies whose global names resolve to the other
compiled kernels, so kernels call each other; numba caches the machine code on disk
(the first call in a fresh checkout compiles, later processes load it).
"""

from __future__ import annotations

import hashlib
import inspect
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
        g = types.FunctionType(f.__code__, ns, name, f.__defaults__)
        # numba's cache is keyed by the qualified name and checked against the mtime of
        # the kernel's own file only: a changed helper kernel of another module, or a
        # changed constant imported from one, would load stale machine code. The
        # fingerprint of everything the kernel reads makes the key change with them.
        g.__qualname__ = f"{name}_{fingerprint(g)}"
        out[name] = ns[name] = numba.njit(cache=True)(g)
    return types.SimpleNamespace(**out)


def fingerprint(f: types.FunctionType) -> str:
    """Short hash of ``f``'s source, the numbers it reads and the kernels it calls."""
    h = hashlib.sha256()
    seen: set[int] = set()

    def add(func) -> None:
        func = getattr(func, "py_func", func)  # a compiled kernel: its Python source
        if id(func) in seen:
            return
        seen.add(id(func))
        h.update(inspect.getsource(func).encode())
        for global_name in func.__code__.co_names:
            value = func.__globals__.get(global_name)
            if isinstance(value, (bool, int, float)):
                h.update(f"{global_name}={value!r};".encode())
            elif isinstance(value, types.FunctionType) or hasattr(value, "py_func"):
                add(value)

    add(f)
    return h.hexdigest()[:12]
