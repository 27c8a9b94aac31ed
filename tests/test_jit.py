"""The compiled kernels: one stderr line says when they are being compiled (once per process)."""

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


def _stderr(tmp_path, *calls: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", RUN, str(tmp_path / "kernels.py"), *calls], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    return done.stderr


def test_compiling_is_announced_once_per_process_and_never_from_the_cache(tmp_path):
    (tmp_path / "kernels.py").write_text(KERNELS)
    # nothing before the first call; two kernels compiled, one line
    assert _stderr(tmp_path, "twice", "thrice") == f"built\n{_jit.COMPILING_NOTICE}\n"
    assert _stderr(tmp_path, "twice", "thrice") == "built\n"  # a later process loads both from the cache
    assert _stderr(tmp_path) == "built\n"


def test_a_process_with_every_kernel_cached_prints_nothing():
    code = (
        "import numpy as np, equilibrium as eq; "
        "eq.are_stable(np.zeros((1, 3)), [[0, 0, 1.0]], 0.5, np.zeros((1, 3)), mass=1.0)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)  # compiles (or loads) the lean path
    again = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert _jit.COMPILING_NOTICE not in again.stderr
