"""``python -m equilibrium demo``: every method on a built-in biped stance, table and PNG.

The stance: HRP-2-sized feet (0.24 x 0.14 m, 4 corner points each), the left foot flat,
the right one on a block 10 cm higher tilted by 15 degrees, mu = 0.6, mass 58 kg.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .contacts import ContactSet
from .errors import NotQuasiFlatError
from .files import save_figure_atomic
from .registry import available_methods, make_test

MASS = 58.0
SOLE = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])


def demo_contacts(tilt_deg: float = 15.0) -> ContactSet:
    """The built-in stance (world frame, metres)."""
    R = Rotation.from_euler("x", tilt_deg, degrees=True).as_matrix()  # the right sole rolled
    left = SOLE + [0.0, 0.12, 0.0]
    right = SOLE @ R.T + [0.15, -0.14, 0.10]
    normals = np.vstack([np.tile([0.0, 0.0, 1.0], (4, 1)), np.tile(R[:, 2], (4, 1))])
    tangents = np.vstack([np.tile([1.0, 0.0, 0.0], (4, 1)), np.tile(R[:, 0], (4, 1))])
    return ContactSet(np.vstack([left, right]), normals, 0.6, tangents=tangents)


def run(out_dir: Path, e_max: float = 10.0, generators: int = 4) -> Path:
    """Print a verdict table of every method and write ``support_regions.png``; returns its path."""
    contacts = demo_contacts()
    coms = np.array([[0.05, 0.0, 0.8], [0.0, 0.15, 0.8], [0.2, -0.2, 0.8], [0.12, 0.22, 0.8], [0.4, 0.0, 0.8]])
    header = f"{'method':7s} {'e_max':>6s} " + " ".join(f"c{i}" for i in range(len(coms))) + "   build+test [ms]"
    print(f"CoMs (x, y) in m: {', '.join(f'c{i}=({c[0]:.2f},{c[1]:.2f})' for i, c in enumerate(coms))}")
    print(header)
    polygons: dict[str, np.ndarray] = {}
    for method in available_methods():
        for e in (0.0, e_max):
            t0 = time.perf_counter()
            try:
                test = make_test(method, contacts, mass=MASS, generators=generators, e_max=e)
            except NotQuasiFlatError:
                print(f"{method:7s} {e:6.1f}  (not quasi-flat: refused)")
                continue
            verdicts = test.are_stable(coms)
            ms = 1e3 * (time.perf_counter() - t0)
            print(f"{method:7s} {e:6.1f} " + " ".join(" Y" if v else " ." for v in verdicts) + f"   {ms:8.2f}")
            if method == "pp":
                polygons[f"pp e_max={e:g} N"] = test.support_polygon()
    return _plot(out_dir, contacts, coms, polygons, generators)


def _plot(out_dir: Path, contacts: ContactSet, coms: np.ndarray, polygons: dict, generators: int) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 6))
    socp = make_test("socp", contacts, mass=MASS)
    xs = np.linspace(-0.25, 0.45, 36)
    ys = np.linspace(-0.35, 0.35, 36)
    grid = np.array([[x, y, 0.8] for x in xs for y in ys])
    ok = socp.are_stable(grid)
    ax.scatter(grid[ok, 0], grid[ok, 1], s=4, c="0.75", label="exact cones (socp)")
    for (label, poly), colour in zip(polygons.items(), ("tab:blue", "tab:red"), strict=False):
        if len(poly):
            closed = np.vstack([poly, poly[:1]])
            ax.plot(closed[:, 0], closed[:, 1], color=colour, lw=2, label=f"{label}, m={generators}")
    p = contacts.points
    ax.scatter(p[:, 0], p[:, 1], c="k", marker="s", s=20, label="contact points")
    ax.scatter(coms[:, 0], coms[:, 1], c="tab:green", marker="x", s=60, label="query CoMs")
    for i, c in enumerate(coms):
        ax.annotate(f"c{i}", c[:2], textcoords="offset points", xytext=(4, 4))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Support section: flat left foot, right foot +10 cm, tilted 15 deg")
    ax.legend(loc="lower left", fontsize=8)
    return save_figure_atomic(fig, out_dir / "support_regions.png", dpi=110)
