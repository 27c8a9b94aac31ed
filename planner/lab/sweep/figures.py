"""The sweep's pictures (matplotlib PNG): rates and times against e_max, margin distributions.

- ``curves.png``: one row per scenario; success rate, hazard use (the share of foot
  contacts on the scenario's hazards, ``Scenario.hazards``: the rubble's red blocks, and
  of plans with one) and median plan time against e_max, one line per (friction, method),
  with 95 % intervals (Wilson for the rates over plans, bootstrap over plans for the
  contact share and the median).
- ``margins.png``: one row per scenario; the distributions of the states' robustness (N)
  and CoM-border distance (m) in the successful plans, one histogram per e_max
  (e_max = 0 is the non-robust planner).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from scenarios.files import pyplot, save_figure_atomic


def _series_label(mu, method: str, several_mu: bool, several_methods: bool) -> str:
    parts = []
    if several_mu:
        parts.append(f"mu {mu}")
    if several_methods:
        parts.append(method)
    return ", ".join(parts)


def plot_curves(groups: dict[tuple, dict], path: Path) -> Path:
    """``groups``: (scenario, mu, method, e_max) -> summary (:func:`stats.summarise`)."""
    plt = pyplot()
    scenarios = list(dict.fromkeys(k[0] for k in groups))
    series = list(dict.fromkeys((k[1], k[2]) for k in groups))
    several_mu = len({s[0] for s in series}) > 1
    several_methods = len({s[1] for s in series}) > 1
    panels = (  # (fields drawn with their intervals, y label, y limits)
        ((("success_rate", ""),), "success rate", (0.0, 1.05)),
        (
            (("red_foot_contact_fraction", "foot contacts"), ("plans_using_red", "plans using one")),
            "on hazards, e.g. red blocks (successful plans)",
            (-0.02, 1.02),
        ),
        ((("plan_seconds_median", ""),), "median plan time [s]", None),
    )
    fig, axes = plt.subplots(len(scenarios), 3, figsize=(13, 3.3 * len(scenarios)), squeeze=False)
    for i, name in enumerate(scenarios):
        for mu, method in series:
            keys = sorted((k for k in groups if k[0] == name and (k[1], k[2]) == (mu, method)), key=lambda k: k[3])
            e = np.array([k[3] for k in keys])
            label = _series_label(mu, method, several_mu, several_methods)
            for j, (fields, _, _) in enumerate(panels):
                for field, what in fields:
                    y = np.array([groups[k][field] for k in keys], float)
                    ci = np.array([groups[k][field + "_ci"] for k in keys], float).reshape(-1, 2)
                    err = np.vstack([y - ci[:, 0], ci[:, 1] - y])
                    err = np.where(np.isfinite(err), np.maximum(err, 0.0), 0.0)
                    style = "--" if what == "plans using one" else "-"
                    text = ": ".join(x for x in (label, what) if x) or "plans"
                    axes[i, j].errorbar(e, y, yerr=err, marker="o", capsize=3, linestyle=style, label=text)
        for j, (_, ylabel, ylim) in enumerate(panels):
            ax = axes[i, j]
            ax.set_xlabel("e_max [N]")
            ax.set_ylabel(ylabel)
            ax.set_title(name)
            ax.grid(alpha=0.3)
            if ylim:
                ax.set_ylim(*ylim)
        axes[i, 0].legend(fontsize=8)
        axes[i, 1].legend(fontsize=8)
    fig.suptitle("sweep: 95 % intervals (Wilson for rates, bootstrap over plans for the others)")
    fig.tight_layout()
    return save_figure_atomic(fig, path, dpi=90)


def plot_margins(records_by_group: dict[tuple, list[dict]], path: Path) -> Path:
    """Histograms of robustness and CoM-border distance per scenario and e_max."""
    plt = pyplot()
    scenarios = list(dict.fromkeys(k[0] for k in records_by_group))
    fig, axes = plt.subplots(len(scenarios), 2, figsize=(11, 3.3 * len(scenarios)), squeeze=False)
    for i, name in enumerate(scenarios):
        e_values = sorted({k[3] for k in records_by_group if k[0] == name})
        colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(len(e_values), 1)))
        for colour, e in zip(colours, e_values, strict=True):
            ok = [
                r
                for k, rs in records_by_group.items()
                if k[0] == name and k[3] == e
                for r in rs
                if r["row"]["status"] == "success"
            ]
            label = "non-robust (e_max 0)" if e == 0 else f"robust, e_max {e:g} N"
            for j, field in enumerate(("robustness", "border_distance")):
                values = [v for r in ok for v in r["per_state"][field] if math.isfinite(v)]
                if values:
                    axes[i, j].hist(values, bins=30, alpha=0.5, color=colour, label=f"{label} ({len(ok)} plans)")
        for j, xlabel in enumerate(("robustness of the states [N]", "CoM distance to the support border [m]")):
            axes[i, j].set_xlabel(xlabel)
            axes[i, j].set_ylabel("states")
            axes[i, j].set_title(name)
            axes[i, j].legend(fontsize=8)
    fig.tight_layout()
    return save_figure_atomic(fig, path, dpi=90)
