"""The compiled kernels: one stderr line says when they are being compiled (once per process);
the cache is keyed by content, so a fresh clone elsewhere loads what another compiled."""

import os
import shutil
import subprocess
import sys
import textwrap

from equilibrium import _jit

KERNELS = """
import numpy as np


def twice(x):
    return 2.0 * x + 1.0


def thrice(x):
    return 3.0 * x
"""

RUN = textwrap.dedent(
    """
    import importlib.util, sys
    from equilibrium import _jit
    spec = importlib.util.spec_from_file_location("kernels", sys.argv[1])
    module = sys.modules["kernels"] = importlib.util.module_from_spec(spec)  # importable, as our modules are
    spec.loader.exec_module(module)
    kernels = _jit.jit(vars(module), ("twice", "thrice"))
    print("built", file=sys.stderr, flush=True)
    for name in sys.argv[2:]:
        getattr(kernels, name)(1.5)
    """
)


def _stderr(folder, *calls: str, cache=None) -> str:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache or folder / "cache")}
    done = subprocess.run(
        [sys.executable, "-c", RUN, str(folder / "kernels.py"), *calls], capture_output=True, text=True, env=env
    )
    assert done.returncode == 0, done.stderr
    return done.stderr


def test_compiling_is_announced_once_per_process_and_never_from_the_cache(tmp_path):
    (tmp_path / "kernels.py").write_text(KERNELS)
    # nothing before the first call; two kernels compiled, one line
    assert _stderr(tmp_path, "twice", "thrice") == f"built\n{_jit.COMPILING_NOTICE}\n"
    assert _stderr(tmp_path, "twice", "thrice") == "built\n"  # a later process loads both from the cache
    assert _stderr(tmp_path) == "built\n"


def test_a_fresh_clone_elsewhere_loads_the_kernels_another_compiled(tmp_path):
    """The cache key is the file's content and the kernels' fingerprint, not its path or mtime."""
    cache = tmp_path / "cache"
    first, clone = tmp_path / "a" / "pkg", tmp_path / "elsewhere" / "b" / "pkg"  # as equilibrium/ in two clones
    first.mkdir(parents=True)
    clone.mkdir(parents=True)
    (first / "kernels.py").write_text(KERNELS)
    assert _stderr(first, "twice", cache=cache) == f"built\n{_jit.COMPILING_NOTICE}\n"
    shutil.copy(first / "kernels.py", clone / "kernels.py")  # another path, another mtime
    os.utime(clone / "kernels.py", (1e9, 1e9))
    assert _stderr(clone, "twice", cache=cache) == "built\n"
    # changed code is a new key: compiled again, never the stale machine code
    (clone / "kernels.py").write_text(KERNELS.replace("2.0 * x", "4.0 * x"))
    assert _stderr(clone, "twice", cache=cache) == f"built\n{_jit.COMPILING_NOTICE}\n"
    assert [p.name.split("-")[0] for p in cache.iterdir()] == ["pkg.kernels"] * 2  # both versions kept


def test_the_cache_folder_is_outside_the_checkout(monkeypatch, tmp_path):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert _jit.cache_dir() == tmp_path / "robust-equilibrium" / "numba"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert _jit.cache_dir() == tmp_path / "mine"


def test_a_process_with_every_kernel_cached_prints_nothing():
    code = (
        "import numpy as np, equilibrium as eq; "
        "eq.are_stable(np.zeros((1, 3)), [[0, 0, 1.0]], 0.5, np.zeros((1, 3)), mass=1.0)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)  # compiles (or loads) the lean path
    again = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert _jit.COMPILING_NOTICE not in again.stderr
