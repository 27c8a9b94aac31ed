"""Test 1 (section VI-A, Table I, Fig. 4): quasi-flat biped contacts on a 1 cm CoM grid.

Two feet of four points each, centres in the 1 x 1 x 0.5 m box, random yaw, tilt such
that every (circular) friction cone contains the vertical, ``mu = 0.3``. Each method
computes its support polygon from raw arrays (timed); every point of a 1 cm grid over
the exact region's bounding box is then classified.

Ground truth. The paper approximated the true region by the union of the three
polygons; here it is exact: a grid point is in the true region (circular cones) iff the
``socp`` test says so. To keep that cheap, the section with 64-sided inscribed pyramids
(inside the true region) and with 64-sided circumscribed pyramids (``mu / cos(pi/64)``,
outside it) bracket the region, and only grid points between the two go to ``socp``.
The tilt is drawn below ``atan(mu cos(pi/64))`` so that the vertical is inside even the
64-sided inscribed cones, which the ``qf`` check needs (a 0.1 % smaller range than the
paper's ``atan(mu)``).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import ContactSet, make_test
from ..files import save_figure_atomic, write_text_atomic
from ..polygon import contains
from .progress import Progress
from .sampling import MASS, MU, feet

GRID_STEP = 0.01
#: Generators of the bracketing pyramids of the exact region.
BRACKET_GENERATORS = 64
MAX_TILT = 0.999 * np.arctan(MU * np.cos(np.pi / BRACKET_GENERATORS))
#: (label, method, generators): the paper's three methods, then ours.
METHODS = (("QF", "qf", BRACKET_GENERATORS), ("PP4", "pp", 4), ("PP8", "pp", 8), ("IPR8", "ipr", 8), ("SV8", "sv", 8))
PAPER = {"QF": (1.2, 49.2, 0.14), "PP4": (13.7, 100.0, 4.86), "PP8": (1.0, 100.0, 22.57)}
PROXY = ("QF", "PP4", "PP8")


@dataclass(frozen=True)
class Test1Options:
    """``configs`` random biped configurations, ``seed``."""

    configs: int = 1000
    seed: int = 0


def _grid(poly: np.ndarray, z: float) -> np.ndarray:
    lo = np.floor(poly.min(0) / GRID_STEP) * GRID_STEP - GRID_STEP
    hi = poly.max(0) + 2 * GRID_STEP
    xs, ys = np.arange(lo[0], hi[0], GRID_STEP), np.arange(lo[1], hi[1], GRID_STEP)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, z)])


def exact_region(points: np.ndarray, normals: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Grid (n, 3), its true-region mask, and how many points ``socp`` decided."""
    inscribed = ContactSet(points, normals, MU)
    circumscribed = ContactSet(points, normals, MU / np.cos(np.pi / BRACKET_GENERATORS))
    inner = make_test("sv", inscribed, mass=MASS, generators=BRACKET_GENERATORS)
    outer = make_test("sv", circumscribed, mass=MASS, generators=BRACKET_GENERATORS)
    grid = _grid(outer.support_polygon(), points[:, 2].mean() + 0.8)
    truth = inner.are_stable(grid)
    band = np.flatnonzero(outer.are_stable(grid) & ~truth)
    if len(band):
        truth[band] = make_test("socp", inscribed, mass=MASS).are_stable(grid[band])
    return grid, truth, len(band)


def run(options: Test1Options) -> dict:
    """Run Test 1: per configuration, each method's false negatives and time."""
    rng = np.random.default_rng(options.seed)
    warm_points, warm_normals = feet(np.random.default_rng(99), 2, MAX_TILT)
    for _, method, m in METHODS:  # load / compile before timing
        make_test(method, ContactSet(warm_points, warm_normals, MU), mass=MASS, generators=m).support_polygon()
    rows = []
    with Progress(options.configs, "test1") as bar:
        for _ in range(options.configs):
            points, normals = feet(rng, 2, MAX_TILT)
            grid, truth, band = exact_region(points, normals)
            row = {"points": points.tolist(), "normals": normals.tolist(), "grid": len(grid), "true": int(truth.sum())}
            row["socp_decided"] = band
            inside = {}
            for label, method, m in METHODS:
                t0 = time.perf_counter()
                poly = make_test(method, ContactSet(points, normals, MU), mass=MASS, generators=m).support_polygon()
                row[f"{label}_ms"] = 1e3 * (time.perf_counter() - t0)
                inside[label] = contains(poly, grid[:, :2], 1e-9) if len(poly) else np.zeros(len(grid), bool)
                row[f"{label}_polygon"] = poly.tolist()
            proxy = np.any([inside[label] for label in PROXY], axis=0)
            for label in inside:
                row[f"{label}_fn"] = 100.0 * np.sum(truth & ~inside[label]) / truth.sum()
                row[f"{label}_fp"] = int(np.sum(inside[label] & ~truth))
                row[f"{label}_fn_proxy"] = 100.0 * np.sum(proxy & ~inside[label]) / max(proxy.sum(), 1)
            row["proxy_missed"] = 100.0 * np.sum(truth & ~proxy) / truth.sum()
            rows.append(row)
            bar.step()
    return {"options": {"configs": options.configs, "seed": options.seed}, "rows": rows}


def summary(result: dict) -> dict:
    """Mean / max false negatives (exact and union proxy) and mean time per method."""
    rows, out = result["rows"], {}
    for label, _, _ in METHODS:
        fn = np.array([r[f"{label}_fn"] for r in rows])
        out[label] = {
            "mean_fn_pct": float(fn.mean()),
            "max_fn_pct": float(fn.max()),
            "mean_fn_proxy_pct": float(np.mean([r[f"{label}_fn_proxy"] for r in rows])),
            "false_positive_points": int(sum(r[f"{label}_fp"] for r in rows)),
            "mean_ms": float(np.mean([r[f"{label}_ms"] for r in rows])),
            "median_ms": float(np.median([r[f"{label}_ms"] for r in rows])),
        }
    out["proxy_missed_pct"] = float(np.mean([r["proxy_missed"] for r in rows]))
    return out


def table(result: dict) -> str:
    s = summary(result)
    lines = [
        f"Table I ({len(result['rows'])} configurations; false negatives (FN) against the exact region, "
        "% of its grid points)",
        f"{'method':>6} {'mean FN':>9} {'max FN':>8} {'FN (union proxy)':>17} {'FP pts':>7} {'mean ms':>9} "
        f"{'median':>8}   paper: mean FN / max FN / ms",
    ]
    for label, _, _ in METHODS:
        r = s[label]
        paper = "   {:.1f} % / {:.1f} % / {:.2f}".format(*PAPER[label]) if label in PAPER else ""
        lines.append(
            f"{label:>6} {r['mean_fn_pct']:8.1f}% {r['max_fn_pct']:7.1f}% {r['mean_fn_proxy_pct']:16.1f}% "
            f"{r['false_positive_points']:7d} {r['mean_ms']:9.3f} {r['median_ms']:8.3f}{paper}"
        )
    lines.append(
        f"The paper's union-of-polygons proxy misses {s['proxy_missed_pct']:.2f} % of the exact region on average, "
        "so it under-counts false negatives by about that much."
    )
    return "\n".join(lines)


def save(result: dict, out: Path) -> list[Path]:
    payload = {"summary": summary(result), "result": result}
    return [write_text_atomic(out / "test1.json", json.dumps(payload, indent=1))]


def figures(result: dict, out: Path) -> list[Path]:
    """Fig. 4: the configurations with the most false negatives of QF, PP4 and PP8."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result["rows"]
    picks = []
    for label in PROXY:
        order = np.argsort([-r[f"{label}_fn"] for r in rows])
        picks.append(next((i for i in order if i not in picks), order[0]))
    colours = {"QF": "tab:blue", "PP4": "tab:cyan", "PP8": "tab:green", "IPR8": "tab:orange", "SV8": "tab:red"}
    fig, axes = plt.subplots(1, len(picks), figsize=(5 * len(picks), 5))
    for ax, i in zip(np.atleast_1d(axes), picks, strict=True):
        r = rows[i]
        points = np.array(r["points"])
        grid, truth, _ = exact_region(points, np.array(r["normals"]))
        ax.scatter(grid[truth, 0], grid[truth, 1], s=1, c="0.85", label="exact region")
        for (label, _, _), size in zip(METHODS[:3], (10, 5, 2), strict=True):  # smaller on top: overlaps show
            poly = np.array(r[f"{label}_polygon"]).reshape(-1, 2)
            inside = contains(poly, grid[:, :2], 1e-9) if len(poly) else np.zeros(len(grid), bool)
            miss = truth & ~inside
            ax.scatter(
                grid[miss, 0], grid[miss, 1], s=size, c=colours[label], label=f"{label} FN {r[f'{label}_fn']:.0f} %"
            )
        ax.plot(points[:, 0], points[:, 1], "k.", ms=6)
        ax.set_aspect("equal")
        ax.set_title(f"configuration {i}")
        ax.legend(fontsize=7, loc="upper right", markerscale=4)
    fig.suptitle("Test 1 (Fig. 4): false negatives of QF, PP4, PP8 against the exact region")
    return [save_figure_atomic(fig, out / "test1_fig4.png")]
