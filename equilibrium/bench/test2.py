"""Test 2 (section VI-B): time to test 1-100 CoMs after a new contact configuration.

For 2 and 4 rectangular contacts (8 and 16 points), 4 and 8 generators, ``mu = 0.3``:
each random configuration is handed to every method from raw arrays (contact set and
test built inside the timed region), which then tests the first ``k`` of 100 random
CoMs drawn in a box slightly bigger than the contacts' xy bounding box. Our methods are
``lp pp ip ipr sv`` (contact set and test built, then the CoMs tested by one vectorised
``are_stable`` call, or one ``is_stable`` call per CoM with ``per_com``) and
``oneshot``, the lean path :func:`equilibrium.are_stable` (raw arrays to ``lp``'s
verdicts in one compiled call); the library's are DLP and PP (one call per
CoM, its API). Every timing is a single run on a fresh configuration (the library's
warm start then carries over between configurations, as in a planner), with the
garbage collector paused. Each method runs over all configurations before the next
one starts (its steady state, as when a planner uses one test); all methods see the
same configurations in the same process.

Configurations whose 8-generator section is empty are redrawn (a planner only tests
contact sets that can hold the robot; on empty sections every method is trivially fast).
Our contact sets use the library's tangents, so both sides test the same cones.
"""

from __future__ import annotations

import gc
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import ContactSet, are_stable, make_test
from ..files import save_figure_atomic, write_text_atomic
from .library import Library, library_tangents, load
from .progress import Progress
from .sampling import MASS, MU, Configuration, coms_around, feet

K_VALUES = (1, 2, 5, 10, 20, 50, 100)
TABLE_K = (1, 10, 100)
OURS = ("lp", "pp", "ip", "ipr", "sv", "oneshot")
#: The object path: a contact set and a test built, then ``are_stable`` (every method but the lean one).
OBJECT = ("lp", "pp", "ip", "ipr", "sv")
LIBRARY = ("DLP", "PP")
GROUPS = ((2, 4), (2, 8), (4, 4), (4, 8))
#: Contact tilts drawn in [0, MAX_TILT] (rad).
MAX_TILT = np.deg2rad(30.0)
#: Verdicts of CoMs whose library robustness is within this (N) of 0 are not compared.
AGREEMENT_MARGIN = 1e-3
#: The paper's Fig. 5 false-negative rates of 4 vs 8 generators (2 / 4 contacts).
PAPER_FALSE_NEGATIVES = {2: 19.0, 4: 14.0}


@dataclass(frozen=True)
class Test2Options:
    """``configs`` per number of contacts, ``seed``, ``per_com`` (one is_stable call per CoM)."""

    configs: int = 100
    seed: int = 0
    per_com: bool = False


def sample(rng: np.random.Generator, n_feet: int) -> Configuration:
    """A configuration whose 8-generator section is not empty (redrawn until then)."""
    for _ in range(1000):
        points, normals = feet(rng, n_feet, MAX_TILT)
        contacts = ContactSet(points, normals, MU, tangents=library_tangents(normals))
        if len(make_test("sv", contacts, mass=MASS, generators=8).support_polygon()):
            return Configuration(points, normals, MU, coms_around(rng, points, max(K_VALUES)))
    raise RuntimeError("could not draw a configuration with a non-empty section")  # pragma: no cover


def _timed(work):
    """``(seconds, work())``, one run with the garbage collector paused."""
    gc.disable()
    try:
        t0 = time.perf_counter()
        result = work()
        return time.perf_counter() - t0, result
    finally:
        gc.enable()


def _time_ours(method: str, cfg: Configuration, tangents: np.ndarray, m: int, k: int, per_com: bool):
    if method == "oneshot":
        elapsed, verdicts = _timed(
            lambda: are_stable(
                cfg.points, cfg.normals, cfg.mu, cfg.coms[:k], mass=MASS, generators=m, tangents=tangents
            )
        )
        return elapsed, None, verdicts

    def work():
        contacts = ContactSet(cfg.points, cfg.normals, cfg.mu, tangents=tangents)
        test = make_test(method, contacts, mass=MASS, generators=m)
        if per_com:
            return test, np.array([test.is_stable(c) for c in cfg.coms[:k]])
        return test, test.are_stable(cfg.coms[:k])

    elapsed, (test, verdicts) = _timed(work)
    return elapsed, test, verdicts


def _time_library(lib: Library, algorithm: str, cfg: Configuration, k: int):
    return _timed(lambda: lib.run(algorithm, cfg.points, cfg.normals, cfg.mu, cfg.coms[:k]))


def run(options: Test2Options) -> dict:
    """Run Test 2; returns every figure's data (times in seconds, per configuration)."""
    hcd, why = load()
    libs = {m: Library(hcd, MASS, m) for m in (4, 8)} if hcd is not None else {}
    rng = np.random.default_rng(options.seed)
    lib_algs = LIBRARY if libs else ()
    methods = OURS + lib_algs
    times = {f"{n}/{m}": {meth: {k: [] for k in K_VALUES} for meth in methods} for n, m in GROUPS}
    lps = {f"{n}/{m}": {meth: {k: [] for k in K_VALUES} for meth in ("ip", "ipr")} for n, m in GROUPS}
    lp_time = {f"{n}/{m}": {meth: {k: [] for k in K_VALUES} for meth in ("ip", "ipr")} for n, m in GROUPS}
    verdicts = {f"{n}/{m}": {"lp": [], "oneshot": [], "DLP": [], "PP": [], "robustness": []} for n, m in GROUPS}
    warm = sample(np.random.default_rng(12345), 2)
    for m in (4, 8):  # compile / load every kernel and solver before timing
        for meth in OURS:
            _time_ours(meth, warm, library_tangents(warm.normals), m, 5, options.per_com)
        for alg in lib_algs:
            _time_library(libs[m], alg, warm, 5)
    configs = {n: [sample(rng, n) for _ in range(options.configs)] for n in (2, 4)}
    with Progress(len(GROUPS) * len(methods), "test2") as bar:
        for n, m in GROUPS:
            group = f"{n}/{m}"
            for meth in methods:  # one method at a time over all configurations: its steady state
                for k in K_VALUES:  # consecutive runs on different configurations (library warm start)
                    for cfg in configs[n]:
                        tangents = library_tangents(cfg.normals)
                        if meth in LIBRARY:
                            elapsed, v = _time_library(libs[m], meth, cfg, k)
                        else:
                            elapsed, test, v = _time_ours(meth, cfg, tangents, m, k, options.per_com)
                            if meth in ("ip", "ipr"):
                                lps[group][meth][k].append(test.lp_count)
                                lp_time[group][meth][k].append(test.lp_seconds)
                        times[group][meth][k].append(elapsed)
                        if k == max(K_VALUES) and meth in verdicts[group]:
                            verdicts[group][meth].append(v.astype(int).tolist())
                bar.step()
            if libs:
                verdicts[group]["robustness"] = [
                    libs[m].robustness(cfg.points, cfg.normals, cfg.mu, cfg.coms).tolist() for cfg in configs[n]
                ]
    return {
        "options": {"configs": options.configs, "seed": options.seed, "per_com": options.per_com},
        "library": "hpp-centroidal-dynamics" if libs else why,
        "k_values": list(K_VALUES),
        "times": {g: {meth: {str(k): v for k, v in d.items()} for meth, d in t.items()} for g, t in times.items()},
        "lp_counts": {g: {meth: {str(k): v for k, v in d.items()} for meth, d in t.items()} for g, t in lps.items()},
        "lp_seconds": {
            g: {meth: {str(k): v for k, v in d.items()} for meth, d in t.items()} for g, t in lp_time.items()
        },
        "verdicts": verdicts,
    }


# -- summaries -------------------------------------------------------------------------
def summarise(result: dict) -> dict:
    """Means / medians per cell, speed ratios, LP counts, false negatives, agreement."""
    times, out = result["times"], {}
    ours = list(OURS)
    lib = [m for m in LIBRARY if m in next(iter(times.values()))]
    cells = {}
    for group, t in times.items():
        for k in map(str, result["k_values"]):
            med = {meth: float(np.median(t[meth][k])) for meth in t}
            mean = {meth: float(np.mean(t[meth][k])) for meth in t}
            cell = {"median": med, "mean": mean}
            best_ours = min(ours, key=lambda meth: med[meth])
            cell["fastest_ours"] = best_ours
            if lib:
                best_lib = min(lib, key=lambda meth: med[meth])
                ratio = np.array(t[best_lib][k]) / np.array(t[best_ours][k])
                cell["fastest_library"] = best_lib
                cell["ratio"] = float(np.median(ratio))
                # ratio against the library's fastest on each configuration
                per_cfg_lib = np.min([t[a][k] for a in lib], axis=0)
                cell["ratio_per_config_fastest"] = float(np.median(per_cfg_lib / np.array(t[best_ours][k])))
                cell["sv_ratio"] = float(np.median(np.array(t[best_lib][k]) / np.array(t["sv"][k])))
                # the two paths a user calls: the lean one and the object API's fastest method
                cell["ratio_lean"] = float(np.median(np.array(t[best_lib][k]) / np.array(t["oneshot"][k])))
                best_object = min(OBJECT, key=lambda meth: med[meth])
                cell["fastest_object"] = best_object
                cell["ratio_object"] = float(np.median(np.array(t[best_lib][k]) / np.array(t[best_object][k])))
            cells[f"{group}@{k}"] = cell
    out["cells"] = cells
    counts = {}
    for group, c in result["lp_counts"].items():
        for k in map(str, result["k_values"]):
            ip, ipr = float(np.mean(c["ip"][k])), float(np.mean(c["ipr"][k]))
            counts[f"{group}@{k}"] = {"ip": ip, "ipr": ipr, "ratio": ipr / ip if ip else float("nan")}
    out["lp_counts"] = counts
    if "lp_seconds" in result:  # IPR against IP: whole time and the time in their LPs (Fig. 5 claim)
        versus = {}
        for group, t in times.items():
            lp_t = result["lp_seconds"][group]
            for k in map(str, result["k_values"]):
                ip_t, ipr_t = np.array(t["ip"][k]), np.array(t["ipr"][k])
                ip_lp, ipr_lp = np.array(lp_t["ip"][k]), np.array(lp_t["ipr"][k])
                n_ip, n_ipr = (
                    np.array(result["lp_counts"][group]["ip"][k]),
                    np.array(result["lp_counts"][group]["ipr"][k]),
                )
                versus[f"{group}@{k}"] = {
                    "time_ratio": float(np.median(ipr_t / ip_t)),  # > 1: IPR slower
                    "lp_time_ratio": float(np.median(ipr_lp / ip_lp)),
                    "ip_lp_share": float(np.sum(ip_lp) / np.sum(ip_t)),
                    "ipr_lp_share": float(np.sum(ipr_lp) / np.sum(ipr_t)),
                    "ip_us_per_lp": float(1e6 * np.sum(ip_lp) / np.sum(n_ip)),
                    "ipr_us_per_lp": float(1e6 * np.sum(ipr_lp) / np.sum(n_ipr)),
                }
        out["ip_vs_ipr"] = versus
    fn = {}
    for n in (2, 4):
        v4 = np.array(result["verdicts"][f"{n}/4"]["lp"], dtype=bool)
        v8 = np.array(result["verdicts"][f"{n}/8"]["lp"], dtype=bool)
        fn[str(n)] = {
            "false_negative_pct": float(100.0 * np.sum(v8 & ~v4) / max(np.sum(v8), 1)),
            "stable_pct_8": float(100.0 * v8.mean()),
            "paper_pct": PAPER_FALSE_NEGATIVES[n],
        }
    out["false_negatives_4_vs_8"] = fn
    if lib:
        agree = {}
        for group, v in result["verdicts"].items():
            ours_v = np.array(v["lp"], dtype=int)
            dlp, pp = np.array(v["DLP"], dtype=int), np.array(v["PP"], dtype=int)
            rob = np.array(v["robustness"], dtype=float)
            clear = np.isfinite(rob) & (np.abs(rob) > AGREEMENT_MARGIN)
            agree[group] = {
                "compared": int(clear.sum()),
                "oneshot_vs_lp_mismatches": int(np.sum(np.array(v["oneshot"], dtype=int) != ours_v)),
                "lp_vs_DLP_mismatches": int(np.sum(clear & (dlp >= 0) & (ours_v != dlp))),
                "DLP_errors": int(np.sum(dlp < 0)),
                "PP_errors": int(np.sum(pp < 0)),
                "PP_false_positives": int(np.sum(clear & (pp == 1) & (ours_v == 0))),
                "PP_false_negatives": int(np.sum(clear & (pp == 0) & (ours_v == 1))),
            }
        out["agreement"] = agree
    return out


def tables(result: dict, summary: dict) -> str:
    """The printed report (milliseconds)."""
    lines = []
    methods = list(next(iter(result["times"].values())).keys())
    for group in result["times"]:
        n, m = group.split("/")
        lines.append(f"\nFig. 5, {n} contacts, {m} generators: mean / median time (ms) for new contacts + k CoM tests")
        lines.append(f"{'method':>8} " + " ".join(f"{'k=' + str(k):>17}" for k in TABLE_K))
        for meth in methods:
            row = [summary["cells"][f"{group}@{k}"] for k in TABLE_K]
            lines.append(
                f"{meth:>8} " + " ".join(f"{c['mean'][meth] * 1e3:8.3f} /{c['median'][meth] * 1e3:7.3f}" for c in row)
            )
    if "agreement" in summary:
        lines.append(
            "\nSpeed ratio: library's fastest / our fastest (median over configurations of per-configuration ratios)"
        )
        lines.append(f"{'group':>8} " + " ".join(f"{'k=' + str(k):>26}" for k in TABLE_K))
        for group in result["times"]:
            cells = [summary["cells"][f"{group}@{k}"] for k in TABLE_K]
            lines.append(
                f"{group:>8} "
                + " ".join(
                    f"{c['ratio']:6.1f}x ({c['fastest_library']:>3} / {c['fastest_ours']:>3}, sv {c['sv_ratio']:5.1f}x)"
                    for c in cells
                )
            )
    lines.append("\nFig. 6: mean number of LPs solved by IP and IPR, and IPR / IP (paper: 1.5-1.6)")
    lines.append(f"{'group':>8} " + " ".join(f"{'k=' + str(k):>22}" for k in TABLE_K))
    for group in result["times"]:
        cells = [summary["lp_counts"][f"{group}@{k}"] for k in TABLE_K]
        lines.append(f"{group:>8} " + " ".join(f"{c['ip']:6.1f} {c['ipr']:6.1f} {c['ratio']:6.2f}x" for c in cells))
    if "ip_vs_ipr" in summary:
        lines.append(
            "\nIPR vs IP (paper, Fig. 5: IPR faster from about k = 8, up to 3x): median per-configuration ratio "
            "IPR / IP of the whole time and of the time in LPs, and microseconds per LP (IP | IPR)"
        )
        lines.append(f"{'group':>8} " + " ".join(f"{'k=' + str(k):>30}" for k in TABLE_K))
        for group in result["times"]:
            cells = [summary["ip_vs_ipr"][f"{group}@{k}"] for k in TABLE_K]
            lines.append(
                f"{group:>8} "
                + " ".join(
                    f"{c['time_ratio']:5.2f}x {c['lp_time_ratio']:5.2f}x "
                    f"{c['ip_us_per_lp']:6.1f} | {c['ipr_us_per_lp']:5.1f}"
                    for c in cells
                )
            )
    lines.append("\nFalse negatives of 4 vs 8 generators (% of the CoMs stable with 8)")
    for n, f in summary["false_negatives_4_vs_8"].items():
        lines.append(
            f"  {n} contacts: {f['false_negative_pct']:5.1f} %   "
            f"(paper {f['paper_pct']:.0f} %; {f['stable_pct_8']:.0f} % of CoMs stable)"
        )
    if "agreement" in summary:
        lines.append(f"\nAgreement with the library on every CoM of k = 100 (|robustness| > {AGREEMENT_MARGIN} N)")
        for group, a in summary["agreement"].items():
            lines.append(
                f"  {group}: {a['compared']} compared, lp vs DLP mismatches {a['lp_vs_DLP_mismatches']}, "
                f"oneshot vs lp {a['oneshot_vs_lp_mismatches']}, "
                f"library PP false positives {a['PP_false_positives']} / false negatives {a['PP_false_negatives']}, "
                f"errors DLP {a['DLP_errors']} PP {a['PP_errors']}"
            )
    else:
        lines.append(f"\nLibrary columns skipped: {result['library']}")
    return "\n".join(lines)


def spread(summaries: dict[int, dict]) -> dict:
    """The speed ratios of several seeds' summaries (seed -> :func:`summarise`), per cell
    (``group@k``) and path (``lean``: :func:`equilibrium.are_stable`; ``object``: the
    fastest of ``OBJECT``): their ``min``, ``median`` and ``max`` over the seeds, and the
    ratio of each seed. ``ValueError`` when a summary has no library columns."""
    if not summaries:
        raise ValueError("summaries must hold at least one seed's summary")
    out: dict = {"seeds": sorted(summaries), "cells": {}}
    first = summaries[min(summaries)]["cells"]
    for cell in first:
        row = {}
        for path, key in (("lean", "ratio_lean"), ("object", "ratio_object")):
            try:
                values = [summaries[seed]["cells"][cell][key] for seed in out["seeds"]]
            except KeyError:
                raise ValueError(f"summaries: cell {cell!r} has no {key!r} (no library columns?)") from None
            row[path] = {
                "min": float(np.min(values)),
                "median": float(np.median(values)),
                "max": float(np.max(values)),
                "per_seed": dict(zip(out["seeds"], map(float, values), strict=True)),
            }
        out["cells"][cell] = row
    return out


def spread_table(sp: dict) -> str:
    """:func:`spread` as Markdown: per group and k, min / median / max of both paths' ratios."""
    seeds = ", ".join(map(str, sp["seeds"]))
    lines = [
        f"Speed ratio, library's fastest / ours (median over configurations), over seeds {seeds}: min / median / max",
        "",
        "| group | k | lean path (`are_stable`) | object path (fastest of " + ", ".join(OBJECT) + ") |",
        "|---|---|---|---|",
    ]
    for cell, row in sp["cells"].items():
        group, k = cell.split("@")
        if int(k) not in TABLE_K:
            continue
        lean, obj = row["lean"], row["object"]
        lines.append(
            f"| {group.replace('/', ' / ')} | {k} | {lean['min']:.1f} / {lean['median']:.1f} / {lean['max']:.1f}x "
            f"| {obj['min']:.1f} / {obj['median']:.1f} / {obj['max']:.1f}x |"
        )
    return "\n".join(lines) + "\n"


def save_spread(sp: dict, out: Path) -> list[Path]:
    """``test2_seeds.json`` and ``test2_seeds.md`` (atomic)."""
    return [
        write_text_atomic(out / "test2_seeds.json", json.dumps(sp, indent=1)),
        write_text_atomic(out / "test2_seeds.md", spread_table(sp)),
    ]


def figures(result: dict, summary: dict, out: Path) -> list[Path]:
    """Fig. 5 (time vs k) and Fig. 6 (LPs of IP / IPR vs k) as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ks = result["k_values"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    for ax, group in zip(axes.ravel(), result["times"], strict=True):
        for meth, t in result["times"][group].items():
            style = "--" if meth in LIBRARY else "-"
            label = f"library {meth}" if meth in LIBRARY else meth
            ax.plot(ks, [1e3 * np.mean(t[str(k)]) for k in ks], style, marker="o", ms=3, label=label)
        n, m = group.split("/")
        ax.set(
            title=f"{n} contacts, {m} generators",
            xscale="log",
            yscale="log",
            xlabel="CoMs tested k",
            ylabel="mean time (ms)",
        )
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Test 2 (Fig. 5): new contact configuration + k CoM tests")
    paths = [save_figure_atomic(fig, out / "test2_fig5.png")]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, n in zip(axes, (2, 4), strict=True):
        for m in (4, 8):
            c = [summary["lp_counts"][f"{n}/{m}@{k}"] for k in ks]
            ax.plot(ks, [x["ip"] for x in c], "-o", ms=3, label=f"IP, {m} gen.")
            ax.plot(ks, [x["ipr"] for x in c], "--o", ms=3, label=f"IPR, {m} gen.")
        ax.set(title=f"{n} contacts ({4 * n} points)", xscale="log", xlabel="CoMs tested k", ylabel="mean LPs solved")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Test 2 (Fig. 6): LPs solved by IP and IPR")
    paths.append(save_figure_atomic(fig, out / "test2_fig6.png"))
    if "ip_vs_ipr" in summary:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for ax, what, title in (
            (axes[0], "time_ratio", "whole test (new contacts + k CoMs)"),
            (axes[1], "lp_time_ratio", "time in LPs only"),
        ):
            for group in result["times"]:
                ax.plot(ks, [summary["ip_vs_ipr"][f"{group}@{k}"][what] for k in ks], "-o", ms=3, label=group)
            ax.axhline(1.0, color="k", lw=0.8)
            ax.axhline(1.0 / 3.0, color="tab:red", lw=0.8, ls=":", label="paper: IPR up to 3x faster")
            ax.axvline(8, color="tab:red", lw=0.8, ls="--", label="paper: IPR faster from k = 8")
            ax.set(title=title, xscale="log", yscale="log", xlabel="CoMs tested k", ylabel="IPR / IP (median)")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=8, title="contacts / generators")
        fig.suptitle("IPR against IP, both on the compiled simplex (< 1: IPR faster)")
        paths.append(save_figure_atomic(fig, out / "test2_ip_ipr.png"))
    return paths


def markdown(result: dict, summary: dict) -> str:
    """The tables of docs/benchmarks.md (medians in ms, speed ratios, IPR vs IP, Fig. 6) as Markdown."""
    cells, groups = summary["cells"], list(result["times"])
    methods = list(next(iter(result["times"].values())).keys())
    names = {"DLP": "library DLP", "PP": "library PP"}
    out = ["| group (contacts / generators) | k | " + " | ".join(names.get(m, m) for m in methods) + " |"]
    out.append("|---|---|" + "---|" * len(methods))
    for group in groups:
        for k in TABLE_K:
            med = cells[f"{group}@{k}"]["median"]
            ours = {m: med[m] for m in OURS if m in med}
            best = min(ours, key=ours.get)
            row = [f"**{_ms(med[m])}**" if m == best else _ms(med[m]) for m in methods]
            out.append(f"| {group.replace('/', ' / ')} | {k} | " + " | ".join(row) + " |")
    if "agreement" in summary:

        def ratio(g: str, k: int) -> str:
            c = cells[f"{g}@{k}"]
            return f"{c['ratio']:.1f}x ({c['fastest_library']} / {c['fastest_ours']})"

        out += _group_table(groups, ratio)
    if "ip_vs_ipr" in summary:

        def versus(g: str, k: int) -> str:
            c = summary["ip_vs_ipr"][f"{g}@{k}"]
            return (
                f"{c['time_ratio']:.2f}x / {c['lp_time_ratio']:.2f}x "
                f"({c['ip_us_per_lp']:.0f} / {c['ipr_us_per_lp']:.0f} µs per LP)"
            )

        out += _group_table(groups, versus)

    def counts(g: str, k: int) -> str:
        c = summary["lp_counts"][f"{g}@{k}"]
        return f"{c['ip']:.1f} / {c['ipr']:.1f} ({c['ratio']:.2f}x)"

    out += _group_table(groups, counts)
    return "\n".join(out) + "\n"


def _group_table(groups, cell) -> list[str]:
    """A blank line, then a Markdown table: a row per group, a column per k of ``TABLE_K``,
    ``cell(group, k)`` in each."""
    out = ["", "| group | " + " | ".join(f"k = {k}" for k in TABLE_K) + " |", "|---|" + "---|" * len(TABLE_K)]
    for g in groups:
        out.append(f"| {g.replace('/', ' / ')} | " + " | ".join(cell(g, k) for k in TABLE_K) + " |")
    return out


def _ms(seconds: float) -> str:
    ms = 1e3 * seconds
    return f"{ms:.3f}" if ms < 1 else f"{ms:.3g}" if ms < 100 else f"{ms:.0f}"


def save(result: dict, summary: dict, out: Path) -> list[Path]:
    """JSON of every figure and configuration time, CSV of Fig. 5, the tables of docs/benchmarks.md (atomic)."""
    payload = {"result": result, "summary": summary}
    paths = [write_text_atomic(out / "test2.json", json.dumps(payload, indent=1))]
    rows = ["group,method,k,mean_ms,median_ms"]
    for group, t in result["times"].items():
        for meth, d in t.items():
            for k, v in d.items():
                rows.append(f"{group},{meth},{k},{1e3 * np.mean(v):.6f},{1e3 * np.median(v):.6f}")
    paths.append(write_text_atomic(out / "test2_fig5.csv", "\n".join(rows) + "\n"))
    paths.append(write_text_atomic(out / "test2.md", markdown(result, summary)))
    return paths
