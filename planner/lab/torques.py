"""``python -m planner.lab.torques``: how many planned states exceed a joint-torque limit.

For each scene and seed, a plan at the scene's e_max (robust) with or without
``PlannerOptions.torque_limits``; then every state is tested with
:func:`planner.torque_limits.stance_torques` (the plan's e_max for its robust states, 0 for
the others): the share of states with no force distribution that keeps every joint within
its URDF effort limit for every admissible error, and the joints that bind most (the
torques of the most robust forces over the limit). Also the time of one torque-aware test
against the plain ``lp`` test of the same states (medians). Run by hand.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from multiprocessing import Pool

import numpy as np

#: states of each plan whose region with torques is timed
REGIONS = 5


def _plan(task) -> dict:
    import dataclasses

    import equilibrium as eq
    import planner
    from planner.check import check_plan
    from planner.settings import resolve, scenario_of
    from planner.stability import limb_error_scale
    from planner.stance import contact_set
    from planner.torque_limits import stance_region, stance_torques, worst_joint
    from robots import load_robot

    scene, seed, aware, robot_name = task
    robot = load_robot(robot_name)
    scenario = scenario_of(scene, seed)
    settings, options = resolve(scenario, seed=seed)
    options = dataclasses.replace(options, torque_limits=aware)
    plan = planner.plan(scenario, robot, seed=seed, options=options)
    m, e_max = int(plan.settings["generators"]), float(plan.settings["e_max"])
    scale = limb_error_scale(robot, settings.hand_error_factor)
    over, binding, t_torque, t_plain, t_region, t_section = 0, Counter(), [], [], [], []
    for i, s in enumerate(plan.states):
        if i < REGIONS:  # the region with torques against the friction-only section
            t0 = time.perf_counter()
            stance_region(robot, s.q, s.contacts, e_max if s.robust else 0.0, m, scale)
            t1 = time.perf_counter()
            cs = contact_set(s.contacts)
            eq.make_test("sv", cs, mass=robot.mass, generators=m, e_max=e_max if s.robust else 0.0).support_polygon()
            t_region.append(t1 - t0)
            t_section.append(time.perf_counter() - t1)
        e = e_max if s.robust else 0.0
        t0 = time.perf_counter()
        check = stance_torques(robot, s.q, s.contacts, e, m, scale)
        t1 = time.perf_counter()
        eq.make_test("lp", contact_set(s.contacts), mass=robot.mass, generators=m, e_max=e).is_stable(s.com)
        t2 = time.perf_counter()
        t_torque.append(t1 - t0)
        t_plain.append(t2 - t1)
        if not check.feasible:
            over += 1
            binding[worst_joint(robot, s.q, s.contacts, m)[0]] += 1
    checked = plan.success and check_plan(plan, robot).ok
    return {
        "scene": scene,
        "seed": seed,
        "aware": aware,
        "ok": checked,
        "states": len(plan.states),
        "over": over,
        "binding": binding,
        "t_torque": t_torque,
        "t_plain": t_plain,
        "t_region": t_region,
        "t_section": t_section,
        "seconds": plan.stats["seconds"],
    }


def main(argv=None) -> int:
    from equilibrium._validate import seeds_of

    parser = argparse.ArgumentParser(prog="python -m planner.lab.torques", description=__doc__.split("\n")[0])
    parser.add_argument("--scenes", default="rubble,stairs,slope", help="comma-separated built-ins or files")
    parser.add_argument("--seeds", default="0-9", help="seeds (default 0-9)")
    parser.add_argument("--modes", default="blind,aware", help="blind (today's filter), aware (torque_limits)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    parser.add_argument("--robot", default=None, help="a registered robot (default the default robot)")
    args = parser.parse_args(argv)
    modes = [m.strip() for m in args.modes.split(",")]
    if not set(modes) <= {"blind", "aware"}:
        parser.error(f"--modes: expected blind and/or aware, got {args.modes!r}")
    from robots import DEFAULT_ROBOT

    robot = args.robot or DEFAULT_ROBOT
    tasks = [(sc, s, m == "aware", robot) for sc in args.scenes.split(",") for m in modes for s in seeds_of(args.seeds)]
    with Pool(args.jobs) as pool:
        rows = pool.map(_plan, tasks, chunksize=1)
    print("| scene | filter | plans checked | states over a torque limit | joints binding most | plan time median |")
    print("|---|---|---|---|---|---|")
    for scene in args.scenes.split(","):
        for aware in [m == "aware" for m in modes]:
            g = [r for r in rows if r["scene"] == scene and r["aware"] == aware]
            over, states = sum(r["over"] for r in g), sum(r["states"] for r in g)
            joints = sum((r["binding"] for r in g), Counter()).most_common(3)
            names = ", ".join(f"{j} {n}" for j, n in joints) or "-"
            label, ok = "torque-aware" if aware else "torque-blind", sum(r["ok"] for r in g)
            median = np.median([r["seconds"] for r in g])
            share = f"{over}/{states} ({over / max(states, 1):.3f})"
            print(f"| {scene} | {label} | {ok}/{len(g)} | {share} | {names} | {median:.1f} s |")
    t_torque = np.concatenate([r["t_torque"] for r in rows])
    t_plain = np.concatenate([r["t_plain"] for r in rows])
    print(
        f"\ntime per test (medians over {len(t_torque)} states): torque-aware {np.median(t_torque) * 1e3:.2f} ms, "
        f"plain lp {np.median(t_plain) * 1e3:.3f} ms ({np.median(t_torque) / np.median(t_plain):.0f}x)"
    )
    t_region = np.concatenate([r["t_region"] for r in rows])
    t_section = np.concatenate([r["t_section"] for r in rows])
    print(
        f"support region with torques (first {REGIONS} states of each plan, {len(t_region)} in all): "
        f"{np.median(t_region) * 1e3:.1f} ms, the friction-only section (sv) {np.median(t_section) * 1e3:.2f} ms"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
