"""Compile plain-Python kernels with numba, lazily, keeping the Python source as reference.

A kernel is an ordinary module-level function written with the numpy subset numba
supports. :func:`jit` returns compiled copies whose global names resolve to the other
compiled kernels, so kernels call each other; numba caches the machine code on disk
(the first call in a fresh checkout compiles, later processes load it). Compiling takes
about 20 s for all the kernels, once per checkout: the first time it happens in a
process, one line on stderr says so (:func:`announce_compiling`).
"""

from __future__ import annotations

import hashlib
import marshal
import sys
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
    announce_compiling(out.values())
    return types.SimpleNamespace(**out)


#: The stderr line printed once per process when numba starts compiling one of our kernels.
COMPILING_NOTICE = "equilibrium: compiling the numba kernels, once (about 20 s; later runs load them from the cache)"
_ours: set[int] = set()
_announced = False
_listening = False


def announce_compiling(dispatchers) -> None:
    """Print :data:`COMPILING_NOTICE` when numba compiles one of ``dispatchers`` (once per process).

    A numba "numba:compile" event listener (numba's documented event API): the event is
    fired on a cache miss only, so a process that loads every kernel from the cache
    prints nothing, and neither does one that never calls an uncached kernel.
    """
    global _listening
    _ours.update(id(d) for d in dispatchers)
    if _listening:
        return
    from numba.core import event

    class Notice(event.Listener):
        def on_start(self, ev) -> None:
            global _announced
            if not _announced and id(ev.data.get("dispatcher")) in _ours:
                _announced = True
                print(COMPILING_NOTICE, file=sys.stderr, flush=True)

        def on_end(self, ev) -> None:
            pass

    event.register("numba:compile", Notice())
    _listening = True


def fingerprint(f: types.FunctionType) -> str:
    """Short hash of ``f``'s code, the numbers it reads and the kernels it calls."""
    h = hashlib.sha256()
    seen: set[int] = set()

    def add(func) -> None:
        func = getattr(func, "py_func", func)  # a compiled kernel: its Python source
        if id(func) in seen:
            return
        seen.add(id(func))
        h.update(marshal.dumps(func.__code__))  # bytecode, constants, names: fast, unlike the source
        for global_name in func.__code__.co_names:
            value = func.__globals__.get(global_name)
            if isinstance(value, (bool, int, float)):
                h.update(f"{global_name}={value!r};".encode())
            elif isinstance(value, types.FunctionType) or hasattr(value, "py_func"):
                add(value)

    add(f)
    return h.hexdigest()[:12]
