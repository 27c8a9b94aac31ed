"""``python -m planner trial PLAN.json``: the command's options and what it writes.

Writes into ``--out`` (default ``out/trial/<plan file stem>``): ``trials.json`` (every
outcome, :mod:`planner.lab.trial.results`), ``survival.png`` (:mod:`planner.lab.trial.figures`)
and, unless ``--replay none``, ``replay.html``: a failed trial (the earliest failure at
the lowest failing level of the first plan that has one, or ``--replay STATE:LEVEL:TRIAL``) animated
in meshcat. Prints the survival table.
"""

from __future__ import annotations

import sys
from pathlib import Path

from equilibrium.cli import at_least, check_output, positive_float

from ..errors import TrialError


def add_parser(sub) -> None:
    t = sub.add_parser("trial", help="simulate a plan's states in MuJoCo under bounded contact-force errors")
    t.add_argument("plan", type=Path, help="plan file (written by planner plan)")
    t.add_argument(
        "--states", default="all", help="'all' or state indices from 0 (the start), e.g. 0,5,-1 (default all)"
    )
    t.add_argument(
        "--errors",
        default=None,
        help="error levels, N, e.g. 0,6,12,18 (default: 0, e/2, e, 1.5e, the scenario's e_max)",
    )
    t.add_argument("--trials", type=at_least(1), default=50, help="trials per state and level (default 50)")
    t.add_argument("--seconds", type=positive_float, default=2.0, help="simulated seconds per trial (default 2)")
    t.add_argument("--seed", type=at_least(0), default=0, help="random seed of the error draws (default 0)")
    t.add_argument("--compare", type=Path, default=None, help="a second plan (e.g. the non-robust one), same levels")
    t.add_argument("--jobs", type=at_least(1), default=1, help="worker processes over states (default 1)")
    t.add_argument("--out", type=Path, default=None, help="output folder (default out/trial/<plan stem>)")
    t.add_argument(
        "--torque-limits",
        action="store_true",
        help="clamp every joint's torque to the URDF's effort limit (motors in MuJoCo actuators; default unlimited)",
    )
    t.add_argument(
        "--replay",
        default="auto",
        help="'auto' (a failed trial, first plan first), 'none', or STATE:LEVEL:TRIAL of the first plan",
    )


def _levels(text: str | None):
    if text is None:
        return None
    out = []
    for part in text.split(","):
        try:
            out.append(float(part))
        except ValueError:
            raise TrialError(f"--errors: expected comma-separated newtons like 0,6,12, got {part!r}") from None
    return out


def _replay_choice(text: str):
    if text in ("auto", "none"):
        return text
    parts = text.split(":")
    try:
        state, level, trial = int(parts[0]), float(parts[1]), int(parts[2])
    except (ValueError, IndexError):
        raise TrialError(f"--replay: expected auto, none or STATE:LEVEL:TRIAL (e.g. 12:18:3), got {text!r}") from None
    if len(parts) != 3 or state < 0 or level < 0 or trial < 0:
        raise TrialError(f"--replay: expected auto, none or STATE:LEVEL:TRIAL with values >= 0, got {text!r}")
    return state, level, trial


def first_failure(result) -> tuple[int, float, int] | None:
    """(state index, level, trial) of the earliest failure at the lowest level with one."""
    for j, level in enumerate(result.levels):
        failed = [(o.time, s.index, t) for s in result.states for t, o in enumerate(s.outcomes[j]) if not o.held]
        if failed:
            _, index, trial = min(failed)
            return index, level, trial
    return None


def run(args) -> int:
    from ..lab.trial import results as results_file
    from ..lab.trial.figures import plot_survival
    from ..lab.trial.model import mujoco
    from ..lab.trial.options import TrialOptions
    from ..lab.trial.replay import REPLAY_FPS, record_trial
    from ..lab.trial.run import default_levels, parse_states, trial_plan
    from ..plan import load_plans
    from ..view import write_replay

    mujoco()  # the install hint before any work
    replay = _replay_choice(args.replay)
    options = TrialOptions(seconds=args.seconds, torque_limits=args.torque_limits)
    out = check_output(args.out or Path("out") / "trial" / args.plan.stem, "--out", directory=True)
    paths = [p for p in (args.plan, args.compare) if p is not None]
    loaded, robot = load_plans(paths)
    plans = list(zip(paths, loaded, strict=True))
    levels = _levels(args.errors) or default_levels(plans[0][1])
    names = [p.stem for p, _ in plans]
    if len(set(names)) < len(names):
        names = [str(p) for p, _ in plans]
    results = []
    for (_, plan), name in zip(plans, names, strict=True):
        states = parse_states(args.states, len(plan.states))
        print(f"{name}: {len(states)} states x {len(levels)} levels x {args.trials} trials ...", file=sys.stderr)
        results.append(
            trial_plan(
                plan,
                name,
                states=states,
                levels=levels,
                trials=args.trials,
                seed=args.seed,
                options=options,
                jobs=args.jobs,
            )
        )
    path = results_file.save(results, out / "trials.json")
    results_file.load(path)  # read back with validation
    print(results_file.table(results))
    print(f"wrote {path}")
    print(f"wrote {plot_survival(results, out / 'survival.png')}")
    choice, which = None, 0
    if replay == "auto":
        for which, result in enumerate(results):  # noqa: B007 - the plan of the failure is used below
            choice = first_failure(result)
            if choice is not None:
                break
    elif replay != "none":
        choice = replay
    if choice is not None:
        index, level, trial = choice
        plan = plans[which][1]
        if not 0 <= index < len(plan.states) or not plan.states[index].contacts:
            raise TrialError(f"--replay: state {index} is not a state with contacts of {names[which]}")
        outcome, traj = record_trial(plan, index, level, trial, args.seed, options, robot)
        page = write_replay(plan, index, traj, robot, out / "replay.html", REPLAY_FPS)
        print(
            f"wrote {page}: {names[which]}, state {index}, error {level:g} N, trial {trial}: {outcome.outcome}"
            + (f" at {outcome.time:.2f} s ({outcome.limb or 'CoM'})" if outcome.time is not None else "")
        )
    elif replay == "auto":
        print("no trial failed: no replay written")
    return 0
