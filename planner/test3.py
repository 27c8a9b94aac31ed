"""``planner test3``: the paper's Test 3, quantified over seeds (robust vs non-robust)."""

from __future__ import annotations

import json
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from pathlib import Path

import numpy as np

from equilibrium.files import save_figure_atomic, write_text_atomic

RED_DEG = 17.5  # blocks steeper than this are the red (20 degree) ones


def _run_one(job):
    """Plan one job ``(scenario name or file, seed, method, e_max)`` with the scenario's
    suggested options; the plan document, its planning time and whether it checks."""
    scenario_name, seed, method, e_max = job
    import scenarios
    from robots import load_humanoid

    from .check import check_plan
    from .options import suggested_options
    from .sequence import plan

    scenario = scenarios.load(scenario_name, seed=seed)
    robot = load_humanoid()
    t0 = time.perf_counter()
    p = plan(scenario, robot, method=method, e_max=e_max, seed=seed, options=suggested_options(scenario))
    secs = time.perf_counter() - t0
    checked = check_plan(p, robot).ok if p.success else False
    return scenario_name, seed, e_max, p.to_dict(), secs, checked


#: With every worker busy on a slow plan, a line says which every this many seconds.
HEARTBEAT_SECONDS = 30.0


def _crashed(job: tuple, exc: BaseException) -> tuple:
    """The result row of a job whose worker raised: a plan document with status "crashed"
    and the exception as its reason (no states), so that one bad job ends no run."""
    import scenarios

    name, seed, method, e_max = job
    doc = {
        "status": "crashed",
        "reason": f"{type(exc).__name__}: {exc}",
        "states": [],
        "scenario": scenarios.load(name, seed=seed).to_dict(),
        "settings": {"method": method, "e_max": float(e_max), "seed": int(seed)},
        "stats": {},
    }
    return name, seed, e_max, doc, 0.0, False


def run_jobs(jobs_list: list[tuple], jobs: int) -> list[tuple]:
    """Run :func:`_run_one` over ``jobs_list`` in ``jobs`` processes, a line per finished
    plan on stderr (and a heartbeat naming the slow ones); results in job order. A job
    whose worker raises becomes a "crashed" row with the exception as its reason."""
    t0 = time.perf_counter()
    results = [None] * len(jobs_list)
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        pending = {pool.submit(_run_one, job): k for k, job in enumerate(jobs_list)}
        done = 0
        while pending:
            finished, _ = wait(pending, timeout=HEARTBEAT_SECONDS, return_when=FIRST_COMPLETED)
            if not finished:  # a slow plan: say what is still running
                running = ", ".join(f"{jobs_list[k][0]} seed {jobs_list[k][1]}" for k in sorted(pending.values())[:4])
                print(
                    f"[{done}/{len(jobs_list)}] waiting for: {running} (running or queued; "
                    f"elapsed {time.perf_counter() - t0:.0f} s)",
                    file=sys.stderr,
                    flush=True,
                )
            for future in finished:
                k = pending.pop(future)
                try:
                    results[k] = future.result()
                except Exception as exc:  # noqa: BLE001 (a worker's failure is a row, not the end of the run)
                    results[k] = _crashed(jobs_list[k], exc)
                name, seed, e, doc, secs, _ = results[k]
                done += 1
                mode = "robust" if e > 0 else "nominal"
                print(
                    f"[{done}/{len(jobs_list)}] {name} seed {seed} {mode}: {doc['status']} ({len(doc['states'])} "
                    f"states, {secs:.1f} s, elapsed {time.perf_counter() - t0:.0f} s)",
                    file=sys.stderr,
                    flush=True,
                )
    return results


def limbs_by_kind() -> tuple[set[str], set[str]]:
    """(feet, hands): the robot's limb names by kind."""
    from robots import load_humanoid

    limbs = load_humanoid().limbs
    return {k for k, x in limbs.items() if x.kind == "foot"}, {k for k, x in limbs.items() if x.kind == "hand"}


def plan_metrics(doc: dict) -> dict:
    """Figures of one plan document (as written by ``Plan.to_dict``)."""
    import scenarios

    feet_limbs, hand_limbs = limbs_by_kind()
    scenario = scenarios.from_dict(doc["scenario"])
    states = doc["states"]
    place = [s for s in states if s["kind"] == "place"]
    feet = [s["contacts"][s["moving"]]["surface"] for s in place if s["moving"] in feet_limbs]
    red = [f for f in feet if scenario.surface(f).inclination_deg > RED_DEG]
    hand = [any(k in hand_limbs for k in s["contacts"]) for s in states]
    single = [s for s in states if sum(k in feet_limbs for k in s["contacts"]) == 1]
    single_hand = [any(k in hand_limbs for k in s["contacts"]) for s in single]
    rob = [float(s["robustness"]) for s in states]
    border = [float(s["border_distance"]) for s in states]
    stats = doc["stats"]
    return {
        "success": doc["status"] == "success",
        "reason": doc["reason"],
        "states": len(states),
        "contact_changes": len(place),
        "foot_contacts": len(feet),
        "red_foot_contacts": len(red),
        "uses_red": bool(red),
        "hand_state_fraction": float(np.mean(hand)) if hand else 0.0,
        "single_support_states": len(single),
        "single_support_hand_states": int(sum(single_hand)),
        "non_robust_states": sum(not s["robust"] for s in states),
        "robustness": rob,
        "border_distance": border,
        "key_pose_seconds": stats.get("key_pose_seconds", []),
        "timers": stats.get("timers", {}),
        "equilibrium_tests": stats.get("equilibrium_tests", 0),
        "key_poses": stats.get("counts", {}).get("key_poses", 0),
        "seconds": stats.get("seconds", 0.0),
    }


def _q(values, p):
    finite = [v for v in values if np.isfinite(v)]
    return float(np.percentile(finite, p)) if finite else float("nan")


def summarise(runs: list[dict]) -> dict:
    """Aggregate the metrics of several plans (one scenario, one mode)."""
    rob = [v for r in runs for v in r["robustness"]]
    border = [v for r in runs for v in r["border_distance"]]
    kps = [v for r in runs for v in r["key_pose_seconds"]]
    feet = sum(r["foot_contacts"] for r in runs)
    timers = {}
    n_kp = max(sum(r["key_poses"] for r in runs), 1)
    for r in runs:
        for k, v in r["timers"].items():
            timers[k] = timers.get(k, 0.0) + v
    return {
        "plans": len(runs),
        "success_rate": float(np.mean([r["success"] for r in runs])),
        "states_median": float(np.median([r["states"] for r in runs])),
        "contact_changes_median": float(np.median([r["contact_changes"] for r in runs])),
        "red_foot_contact_fraction": sum(r["red_foot_contacts"] for r in runs) / max(feet, 1),
        "plans_using_red": float(np.mean([r["uses_red"] for r in runs])),
        "hand_state_fraction": float(np.mean([r["hand_state_fraction"] for r in runs])),
        "single_support_hand_fraction": sum(r["single_support_hand_states"] for r in runs)
        / max(sum(r["single_support_states"] for r in runs), 1),
        "non_robust_states": sum(r["non_robust_states"] for r in runs),
        "robustness_min": _q(rob, 0),
        "robustness_p10": _q(rob, 10),
        "robustness_median": _q(rob, 50),
        "border_min": _q(border, 0),
        "border_median": _q(border, 50),
        "key_pose_seconds_median": _q(kps, 50),
        "key_pose_seconds_p95": _q(kps, 95),
        "plan_seconds_median": float(np.median([r["seconds"] for r in runs])),
        "stage_seconds_per_key_pose": {k: v / n_kp for k, v in sorted(timers.items())},
        "equilibrium_tests_per_key_pose": sum(r["equilibrium_tests"] for r in runs) / n_kp,
    }


ROWS = [
    ("success rate", "success_rate", "{:.2f}"),
    ("states (median)", "states_median", "{:.0f}"),
    ("contact changes (median)", "contact_changes_median", "{:.0f}"),
    ("foot contacts on red blocks", "red_foot_contact_fraction", "{:.3f}"),
    ("plans using a red block", "plans_using_red", "{:.2f}"),
    ("states with a hand contact", "hand_state_fraction", "{:.3f}"),
    ("single supports with a hand", "single_support_hand_fraction", "{:.3f}"),
    ("states below e_max (all plans)", "non_robust_states", "{:.0f}"),
    ("robustness min [N]", "robustness_min", "{:.2f}"),
    ("robustness p10 [N]", "robustness_p10", "{:.2f}"),
    ("robustness median [N]", "robustness_median", "{:.2f}"),
    ("CoM-border distance min [m]", "border_min", "{:.4f}"),
    ("CoM-border distance median [m]", "border_median", "{:.4f}"),
    ("time per key pose median [s]", "key_pose_seconds_median", "{:.3f}"),
    ("time per key pose p95 [s]", "key_pose_seconds_p95", "{:.3f}"),
    ("plan time median [s]", "plan_seconds_median", "{:.1f}"),
    ("equilibrium tests per key pose", "equilibrium_tests_per_key_pose", "{:.1f}"),
]


def table(name: str, summary: dict, e_max: float) -> str:
    lines = [
        f"== {name}: non-robust (e_max = 0) vs robust (e_max = {e_max:g} N) ==",
        f"{'':34s} {'non-robust':>12s} {'robust':>12s}",
    ]
    for label, key, fmt in ROWS:
        lines.append(
            f"{label:34s} {fmt.format(summary['nominal'][key]):>12s} {fmt.format(summary['robust'][key]):>12s}"
        )
    stages = sorted(
        set(summary["nominal"]["stage_seconds_per_key_pose"]) | set(summary["robust"]["stage_seconds_per_key_pose"])
    )
    for st in stages:
        a = summary["nominal"]["stage_seconds_per_key_pose"].get(st, 0.0)
        b = summary["robust"]["stage_seconds_per_key_pose"].get(st, 0.0)
        lines.append(f"{'  time per key pose: ' + st + ' [s]':34s} {a:12.4f} {b:12.4f}")
    return "\n".join(lines)


def _plot(out: Path, name: str, runs: dict) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for mode, colour in (("nominal", "tab:orange"), ("robust", "tab:blue")):
        rob = [v for r in runs[mode] for v in r["robustness"] if np.isfinite(v)]
        bor = [v for r in runs[mode] for v in r["border_distance"] if np.isfinite(v)]
        label = "non-robust" if mode == "nominal" else "robust"
        axes[0].hist(rob, bins=30, alpha=0.6, color=colour, label=label)
        axes[1].hist(bor, bins=30, alpha=0.6, color=colour, label=label)
    axes[0].set_xlabel("robustness of the states (lp) [N]")
    axes[1].set_xlabel("CoM distance to the support border [m]")
    for ax in axes:
        ax.set_ylabel("states")
        ax.legend()
    fig.suptitle(f"Test 3, {name}")
    return save_figure_atomic(fig, out / f"test3_{name}.png", dpi=100)


#: The scenarios of Test 3: the paper's two, and the one feet alone cannot cross.
TEST3_SCENARIOS = ("rubble", "stairs", "slope")


def run_test3(seeds: int, method: str, out: Path, jobs: int = 2, scenario_names=TEST3_SCENARIOS) -> dict:
    """Plan every scenario over ``seeds`` seeds, robust and not; print tables, write PNG/JSON."""
    import scenarios

    out.mkdir(parents=True, exist_ok=True)
    e_of = {name: float(scenarios.load(name).parameters.get("e_max", 10.0)) for name in scenario_names}
    jobs_list = [(name, seed, method, e) for name in scenario_names for seed in range(seeds) for e in (0.0, e_of[name])]
    results = {name: {"nominal": [], "robust": []} for name in scenario_names}
    outcomes = run_jobs(jobs_list, jobs)
    for (name, _, _, e), outcome in zip(jobs_list, outcomes, strict=True):  # in job order: the same tables
        results[name]["robust" if e > 0 else "nominal"].append(plan_metrics(outcome[3]))
    report = {"method": method, "seeds": seeds, "scenarios": {}}
    for name in scenario_names:
        summary = {mode: summarise(results[name][mode]) for mode in ("nominal", "robust")}
        report["scenarios"][name] = {
            "e_max": e_of[name],
            "summary": summary,
            "plans": {
                m: [
                    {k: v for k, v in r.items() if k not in ("robustness", "border_distance", "key_pose_seconds")}
                    for r in results[name][m]
                ]
                for m in ("nominal", "robust")
            },
        }
        print(table(name, summary, e_of[name]))
        print(f"wrote {_plot(out, name, results[name])}")
    path = write_text_atomic(out / "test3.json", json.dumps(report, indent=1, default=float))
    print(f"wrote {path}")
    return report
