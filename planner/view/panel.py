"""The 2-D panel of a state (matplotlib): what a person reads to judge its robustness.

Top view, to scale (world x, y in metres, on the axes): the nominal and the robust support
sections, the contact points (per limb), the CoM's vertical projection, the root's heading
(an arrow from the CoM), and the state's robustness
against e_max and its CoM-to-border distance written on it. Drawn from a
:class:`~planner.view.overlay.StateOverlay`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from scenarios.files import pyplot, save_figure_atomic

from .overlay import StateOverlay, heading_arrow
from .palette import NOMINAL_REGION_COLOR, POINT_COLOR, ROBUST_REGION_COLOR, css, verdict_color


def draw_panel(ax, o: StateOverlay) -> None:
    """Draw the panel of ``o`` into the matplotlib axes ``ax``."""
    from matplotlib.patches import Polygon

    for poly, colour, label in (
        (o.nominal_section, css(NOMINAL_REGION_COLOR), "nominal section"),
        (o.robust_section, css(ROBUST_REGION_COLOR), f"robust section (e_max {o.e_max:g} N)"),
    ):
        if len(poly) >= 3:
            ax.add_patch(Polygon(poly, closed=True, facecolor=colour, edgecolor=colour, alpha=0.45, label=label))
        elif len(poly):
            ax.plot(poly[:, 0], poly[:, 1], "-o", color=colour, label=label)
    if len(o.points):
        ax.plot(o.points[:, 0], o.points[:, 1], "s", color=css(POINT_COLOR), ms=3, label="contact points")
    colour = css(verdict_color(o.robust))
    ax.plot(*o.com[:2], "o", color=colour, ms=9, mec="k", label="CoM (projection)")
    ax.set_aspect("equal")
    pts = np.vstack([p for p in (o.nominal_section, o.points[:, :2], o.com[None, :2]) if len(p)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.1 * max(float(np.max(hi - lo)), 0.1)
    arrow = heading_arrow(o, 0.25 * max(float(np.max(hi - lo)), 0.1))
    ax.annotate(
        "",
        xy=arrow[1],
        xytext=arrow[0],
        arrowprops={"arrowstyle": "->", "color": "k", "lw": 1.2},
        annotation_clip=False,
    )
    ax.plot([], [], "k", lw=1.2, label=f"heading {o.heading_deg:.0f} deg")
    ax.set(xlim=(lo[0] - pad, hi[0] + pad), ylim=(lo[1] - pad, hi[1] + pad), xlabel="x (m)", ylabel="y (m)")
    verdict = "robust" if o.robust else "NOT robust"
    ax.set_title(
        f"{o.plan_name}: state {o.index} of {o.total}, from 0 ({o.kind}{', ' + o.moving if o.moving else ''})\n"
        f"robustness {o.robustness:.2f} N vs e_max {o.e_max:g} N: {verdict}; "
        f"CoM-border {100 * o.border_distance:.1f} cm",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)


def panel_png(o: StateOverlay, path) -> Path:
    """Write the panel of ``o`` to ``path`` (PNG, atomic); the path."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(5.2, 4.6))
    draw_panel(ax, o)
    return save_figure_atomic(fig, path)
