"""The yardstick: the authors' C++ library ``hpp-centroidal-dynamics`` (benchmark only).

Its PyPI wheel puts its shared libraries in ``<site-packages>/cmeel.prefix/lib``, which
the dynamic loader does not search: :func:`reexec_with_library_path` restarts the
benchmark with ``LD_LIBRARY_PATH`` set, so ``python -m equilibrium.bench ...`` works as
written. Its LICENSE file is GPL-2: it is called, never copied, and never imported by
``equilibrium`` itself.

Conventions (measured): generators at ``pi/4 + 2 pi j/m`` with ``t1 = n x e_y``
(``n x e_x`` when degenerate), ``t2 = n x t1``; :func:`library_tangents` gives our
:class:`ContactSet` the same tangents so both sides test the same cones. Its
robustness is ``l mu / sqrt(1 + mu^2)`` (N) for a uniform apex shift ``l``.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import numpy as np

INSTALL_HINT = "pip install -e '.[bench]'  (or: pip install hpp-centroidal-dynamics)"
_MARK = "EQUILIBRIUM_BENCH_REEXEC"


def _lib_dir() -> Path | None:
    spec = importlib.util.find_spec("hpp_centroidal_dynamics")
    if spec is None or not spec.origin:
        return None
    for parent in Path(spec.origin).resolve().parents:
        candidate = parent / "cmeel.prefix" / "lib"
        if candidate.is_dir():
            return candidate
    return None


def reexec_with_library_path(argv: list[str]) -> None:
    """Restart ``python -m equilibrium.bench argv`` with the library's folder on the loader path."""
    lib = _lib_dir()
    if lib is None or os.environ.get(_MARK):
        return
    paths = os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep)
    if str(lib) in paths:
        return
    env = dict(os.environ, LD_LIBRARY_PATH=os.pathsep.join([str(lib), *[p for p in paths if p]]), **{_MARK: "1"})
    sys.stdout.flush()
    os.execve(sys.executable, [sys.executable, "-m", "equilibrium.bench", *argv], env)


def load():
    """The ``hpp_centroidal_dynamics`` module, or ``None`` (with the reason) when unavailable."""
    try:
        import hpp_centroidal_dynamics as hcd
    except ImportError as exc:
        return None, f"hpp-centroidal-dynamics not available ({exc}); install it with {INSTALL_HINT}"
    return hcd, ""


def library_tangents(normals: np.ndarray) -> np.ndarray:
    """``t1 = n x e_y`` normalised (``n x e_x`` when n is along y), the library's choice."""
    t1 = np.cross(normals, [0.0, 1.0, 0.0])
    small = np.linalg.norm(t1, axis=1) < 1e-6
    t1[small] = np.cross(normals[small], [1.0, 0.0, 0.0])
    return t1 / np.linalg.norm(t1, axis=1, keepdims=True)


class Library:
    """One ``Equilibrium`` object per generator count, DLP and PP as in the paper's Test 2."""

    def __init__(self, hcd, mass: float, generators: int) -> None:
        self.hcd = hcd
        self.eq = hcd.Equilibrium(
            "bench", float(mass), int(generators), hcd.SolverLP.SOLVER_LP_QPOASES, True, 10, False
        )
        self.algorithms = {
            "DLP": hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_DLP,
            "PP": hcd.EquilibriumAlgorithm.EQUILIBRIUM_ALGORITHM_PP,
        }

    def run(self, algorithm: str, points: np.ndarray, normals: np.ndarray, mu: float, coms: np.ndarray) -> np.ndarray:
        """Set a new contact configuration, then test each CoM. Verdicts: 1, 0, or -1 (error)."""
        eq, hcd = self.eq, self.hcd
        out = np.empty(len(coms), dtype=np.int8)
        if not eq.setNewContacts(points, normals, mu, self.algorithms[algorithm]):
            out[:] = -1
            return out
        ok = hcd.LP_status.LP_STATUS_OPTIMAL
        if algorithm == "PP":
            for i, c in enumerate(coms):
                status, stable = eq.checkRobustEquilibrium(c)
                out[i] = int(bool(stable)) if status == ok else -1
        else:
            for i, c in enumerate(coms):
                status, robustness = eq.computeEquilibriumRobustness(c)
                out[i] = (
                    int(robustness >= 0.0)
                    if status == ok
                    else (0 if status == hcd.LP_status.LP_STATUS_INFEASIBLE else -1)
                )
        return out

    def robustness(self, points, normals, mu, coms) -> np.ndarray:
        """The library's DLP robustness (N) of each CoM (nan on solver errors)."""
        eq, hcd = self.eq, self.hcd
        eq.setNewContacts(points, normals, mu, self.algorithms["DLP"])
        out = np.full(len(coms), np.nan)
        for i, c in enumerate(coms):
            status, r = eq.computeEquilibriumRobustness(c)
            if status == hcd.LP_status.LP_STATUS_OPTIMAL:
                out[i] = r
        return out
