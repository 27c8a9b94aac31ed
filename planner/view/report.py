"""The plan report: a plan (or two) over its states, as one picture and a page.

Per plan, against the state index: the contact timeline (which limb is on which surface,
a bar per limb; feet on the scenario's hazards, ``Scenario.hazards``, marked), the
``lp`` robustness of each state with e_max drawn, and the CoM-to-border distance; below,
the time per key pose. For two plans the columns stand side by side. :func:`write_report`
writes the PNG and an HTML page around it (atomic).
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from scenarios.files import pyplot, save_figure_atomic, write_text_atomic

from ..measures import recomputed
from ..plan import Plan
from ..settings import scenario_e_max
from .palette import NOT_ROBUST_COLOR, ROBUST_COLOR, ROBUST_REGION_COLOR, css


def report_figure(plans: list[Plan], names: list[str], robot):
    """The report's matplotlib figure for one or two plans of ``robot`` (numbers recomputed)."""
    if not 1 <= len(plans) <= 2:
        raise ValueError(f"plans must hold one or two plans, got {len(plans)}")
    return _figure([recomputed(p, robot) for p in plans], names, set(robot.feet))


def _figure(plans: list[Plan], names: list[str], feet: set[str]):
    plt = pyplot()
    fig, axes = plt.subplots(4, len(plans), figsize=(7.5 * len(plans), 11), squeeze=False)
    for col, (plan, name) in enumerate(zip(plans, names, strict=True)):
        if not plan.states:
            raise ValueError(f"{name}: the plan has no states ({plan.status}: {plan.reason})")
        red = plan.scenario.hazards  # feet only: a hand on a steep rail is no hazard
        e_max = float(plan.settings.get("e_max", 0.0))
        idx = np.arange(len(plan.states))
        limbs = sorted({limb for s in plan.states for limb in s.contacts} | {s.moving for s in plan.states if s.moving})
        ax = axes[0, col]
        surfaces = sorted({c.surface for s in plan.states for c in s.contacts.values()})
        cmap = plt.get_cmap("tab20c")  # no pure red: red marks the hazards
        colour = {sf: cmap(k % 20) for k, sf in enumerate(surfaces)}
        for row, limb in enumerate(limbs):
            for i, s in enumerate(plan.states):
                c = s.contacts.get(limb)
                if c is None:
                    continue
                ax.barh(row, 1.0, left=i - 0.5, color=colour[c.surface], edgecolor="none")
                if c.surface in red and limb in feet:
                    ax.plot(i, row, "x", color=css(NOT_ROBUST_COLOR), ms=6, mew=2)
        ax.set(yticks=range(len(limbs)), yticklabels=limbs, xlim=(-0.5, len(idx) - 0.5), xlabel="state (from 0)")
        handles = [plt.Rectangle((0, 0), 1, 1, color=colour[sf]) for sf in surfaces]
        ax.legend(
            handles, surfaces, fontsize=6, ncol=1 + len(surfaces) // 8, loc="center left", bbox_to_anchor=(1.0, 0.5)
        )
        placed = [(s.moving, s.contacts.get(s.moving)) for s in plan.states if s.kind == "place"]
        n_red = sum(c is not None and c.surface in red and limb in feet for limb, c in placed)
        hazard = f" (x: a foot on a hazard, > {plan.scenario.hazard_deg:g} deg, {n_red} placed)" if red else ""
        ax.set_title(f"{name}: {plan.status}, {len(plan.states)} states; contacts{hazard}")
        rob = np.array([s.robustness for s in plan.states], dtype=float)
        ax = axes[1, col]
        ok = np.array([s.robust for s in plan.states])
        ax.plot(idx, rob, "-", color="#555555", lw=0.8)
        ax.plot(idx[ok], rob[ok], "o", color=css(ROBUST_COLOR), ms=4, label="robust")
        ax.plot(idx[~ok], rob[~ok], "o", color=css(NOT_ROBUST_COLOR), ms=4, label="not robust")
        ax.axhline(e_max, color=css(ROBUST_REGION_COLOR), ls="--", label=f"e_max {e_max:g} N")
        title = f"lp robustness: min {np.min(rob):.2f} N"
        suggested = scenario_e_max(plan.scenario)
        if suggested > 0 and suggested != e_max:  # the plan made below the scenario's bound
            ax.axhline(suggested, color=css(NOT_ROBUST_COLOR), ls=":", label=f"scenario's e_max {suggested:g} N")
            title += f"; {int(np.sum(rob < suggested))} states below the scenario's {suggested:g} N"
        ax.set(ylabel="robustness (N)", xlabel="state (from 0)", title=title)
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
        border = np.array([s.border_distance for s in plan.states], dtype=float)
        ax = axes[2, col]
        ax.plot(idx, 100 * border, "o-", ms=3, color="#1f77b4")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set(ylabel="CoM to border (cm)", xlabel="state (from 0)", title="CoM to the robust section's border")
        ax.grid(True, alpha=0.3)
        ax = axes[3, col]
        times = list(plan.stats.get("key_pose_seconds", []))
        ax.bar(range(len(times)), times, color="#7f7f7f")
        total = plan.stats.get("seconds")
        ax.set(
            xlabel="contact change, in search order (from 0)",
            ylabel="seconds",
            title=f"search time per contact change (plan {total:.1f} s)" if total else "search time per contact change",
        )
        ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def write_report(plans: list[Plan], names: list[str], out, robot) -> tuple[Path, Path]:
    """Write ``<out>.png`` and ``<out>.html`` (``out`` with or without its suffix); both paths.

    Every number shown is recomputed from the states' ``q`` for ``robot``
    (:func:`planner.measures.recomputed`), never read from the plan."""
    out = Path(out)
    base = out.with_suffix("") if out.suffix in (".html", ".png") else out
    if not 1 <= len(plans) <= 2:
        raise ValueError(f"plans must hold one or two plans, got {len(plans)}")
    plans = [recomputed(p, robot) for p in plans]
    png = save_figure_atomic(_figure(plans, names, set(robot.feet)), base.with_suffix(".png"))
    rows = "".join(
        f"<tr><td>{html.escape(n)}</td><td>{html.escape(p.status)}</td><td>{len(p.states)}</td>"
        f"<td>{min((s.robustness for s in p.states), default=float('nan')):.2f}</td>"
        f"<td>{sum(not s.robust for s in p.states)}</td>"
        f"<td>{html.escape(str(p.settings.get('method')))}</td><td>{p.settings.get('e_max')}</td></tr>"
        for p, n in zip(plans, names, strict=True)
    )
    page = (
        "<!doctype html><meta charset='utf-8'><title>plan report</title>"
        "<body style='font:14px sans-serif'><h2>Plan report</h2><table border=1 cellpadding=4>"
        "<tr><th>plan</th><th>status</th><th>states</th><th>min robustness (N)</th><th>states not robust</th>"
        f"<th>method</th><th>e_max (N)</th></tr>{rows}</table>"
        f"<p><img src='{html.escape(png.name)}' style='max-width:100%'></p></body>"
    )
    return png, write_text_atomic(base.with_suffix(".html"), page)
