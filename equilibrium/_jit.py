"""Compile plain-Python kernels with numba, lazily, keeping the Python source as reference.

A kernel is an ordinary module-level function written with the numpy subset numba
supports. :func:`jit` returns compiled copies whose global names resolve to the other
compiled kernels, so kernels call each other.

The machine code is cached on disk outside the checkout (:func:`cache_dir`:
``$NUMBA_CACHE_DIR``, else ``$XDG_CACHE_HOME/robust-equilibrium/numba``, else
``~/.cache/robust-equilibrium/numba``), keyed by the content of the kernel's source file
and a fingerprint of everything it reads (:func:`fingerprint`), never by a path or a file
time. So a fresh clone, a new virtual environment or another checkout of the same code on
the same machine loads the kernels (about half a second) instead of compiling them; numba
itself keys each entry by its version and the CPU. Compiling every kernel takes about
35 s on a 2-core machine, once per machine and version of the kernels: the first time it
happens in a process, one line on stderr says so (:func:`announce_compiling`).
"""

from __future__ import annotations

import functools
import hashlib
import marshal
import os
import sys
import types
from pathlib import Path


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
        dispatcher = numba.njit(g)
        dispatcher._cache = _cache_class()(g)  # what njit(cache=True) does, with our locator
        out[name] = ns[name] = dispatcher
    announce_compiling(out.values())
    return types.SimpleNamespace(**out)


def cache_dir() -> Path:
    """Folder of the compiled kernels: ``$NUMBA_CACHE_DIR``, else the user's cache folder."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "robust-equilibrium" / "numba"


@functools.lru_cache(maxsize=1)
def _cache_class() -> type:
    """numba's function cache with a locator keyed by file content, in :func:`cache_dir`.

    Built on numba's documented cache-locator classes (``numba.core.caching``); when the
    folder cannot be written, numba's own locators (``__pycache__`` beside the source, then
    its user-wide folder) take over, as with ``cache=True``.
    """
    from numba.core.caching import CompileResultCacheImpl, FunctionCache, _CacheLocator

    class ContentLocator(_CacheLocator):
        def __init__(self, py_func, py_file: str) -> None:
            self._lineno = py_func.__code__.co_firstlineno
            self._stamp = hashlib.sha256(Path(py_file).read_bytes()).hexdigest()
            package = os.path.basename(os.path.dirname(py_file))
            module = os.path.splitext(os.path.basename(py_file))[0]
            self._path = str(cache_dir() / f"{package}.{module}-{self._stamp[:16]}")

        def get_cache_path(self) -> str:
            return self._path

        def get_source_stamp(self) -> str:
            return self._stamp

        def get_disambiguator(self) -> str:
            return str(self._lineno)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not os.path.isfile(py_file):
                return None
            self = cls(py_func, py_file)
            try:
                self.ensure_cache_path()
            except OSError:
                return None
            return self

    class Impl(CompileResultCacheImpl):
        _locator_classes = [ContentLocator, *CompileResultCacheImpl._locator_classes]

    class Cache(FunctionCache):
        _impl_class = Impl

    return Cache


#: The stderr line printed once per process when numba starts compiling one of our kernels.
COMPILING_NOTICE = (
    "equilibrium: compiling the numba kernels, once per machine (about 35 s on 2 cores; later runs, "
    "fresh clones included, load them from the cache in about 0.5 s)"
)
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
        h.update(marshal.dumps(_anywhere(func.__code__)))  # bytecode, constants, names: fast, unlike the source
        for global_name in func.__code__.co_names:
            value = func.__globals__.get(global_name)
            if isinstance(value, (bool, int, float)):
                h.update(f"{global_name}={value!r};".encode())
            elif isinstance(value, types.FunctionType) or hasattr(value, "py_func"):
                add(value)

    add(f)
    return h.hexdigest()[:12]


def _anywhere(code: types.CodeType) -> types.CodeType:
    """``code`` without its file name (nested code too): the same kernel in any checkout."""
    consts = tuple(_anywhere(c) if isinstance(c, types.CodeType) else c for c in code.co_consts)
    return code.replace(co_filename="", co_consts=consts)
