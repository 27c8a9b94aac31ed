"""The trials' picture (matplotlib PNG): survival against the error level, plan by plan.

Left: the share of all trials of all states that held, with 95 % Wilson intervals
(solid), and the plan's survival, the minimum over its states (dashed), against the
error level (N); the scenario's e_max is marked. Right: each state's survival at the
level nearest e_max against the state's robustness (N), so a person sees whether the
simulator agrees with the test's margin.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from scenarios.files import pyplot, save_figure_atomic

from ..stats import wilson
from .run import PlanTrials

COLORS = ("tab:blue", "tab:red", "tab:green", "tab:purple")


def plot_survival(results: list[PlanTrials], path: str | os.PathLike, e_max: float | None = None) -> Path:
    """Write the survival picture of one or more plans' trials to ``path``."""
    plt = pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    e = e_max if e_max is not None else max((r.e_max for r in results), default=0.0)
    for r, color in zip(results, COLORS * 4, strict=False):
        levels = np.array(r.levels)
        held = [sum(o.held for s in r.states for o in s.outcomes[j]) for j in range(len(levels))]
        n = [sum(len(s.outcomes[j]) for s in r.states) for j in range(len(levels))]
        rate = np.array([wilson(k, m) for k, m in zip(held, n, strict=True)])
        label = f"{r.plan} (e_max {r.e_max:g} N)"
        ax.plot(levels, rate[:, 0], "o-", color=color, label=f"{label}: all trials")
        ax.fill_between(levels, rate[:, 1], rate[:, 2], color=color, alpha=0.2)
        ax.plot(levels, r.plan_survival(), "s--", color=color, label=f"{label}: weakest state")
        if r.states and e > 0:
            j = int(np.argmin(np.abs(levels - e)))
            rob = np.array([s.robustness for s in r.states])
            bx.scatter(rob, r.survival()[:, j], color=color, alpha=0.6, label=f"{r.plan} at {levels[j]:g} N")
    if e > 0:
        ax.axvline(e, color="0.4", lw=1, ls=":")
        ax.text(e, 0.02, " e_max", color="0.3")
        bx.axvline(e, color="0.4", lw=1, ls=":")
    ax.set(
        xlabel="contact-force error level (N, per point and component)",
        ylabel="share of trials held",
        ylim=(-0.03, 1.03),
    )
    ax.set_title("survival against force-tracking errors (MuJoCo)")
    ax.legend(fontsize=7, loc="lower left")
    bx.set(xlabel="state robustness (N)", ylabel="state survival", ylim=(-0.03, 1.03))
    bx.set_title("per state, at the level nearest e_max")
    if bx.collections:
        bx.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return save_figure_atomic(fig, path)
