"""The settings of a plan, resolved once: the scenario's suggestions against the user's choices.

A scenario may suggest ``e_max`` (N), ``generators``, ``hand_policy`` and
``hand_min_normal_z`` in its ``parameters``. :func:`resolve` is the one place where those
meet what the user chose (arguments of :func:`planner.plan`, options of ``python -m
planner plan``, a sweep's grid): a choice of the user wins, then the scenario's suggestion,
then the default below. The library's ``plan()``, the command line, the sweep, the trials
and the review all read the result, and the plan file stores it (``settings``), so
``plan(scenario, robot)`` and ``python -m planner plan NAME`` make the same plan.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from scenarios.model import PARAMETER_DEFAULTS

from .options import PlannerOptions
from .stance import REGION_METHOD

#: The equilibrium method of the planner's filter when none is chosen: the exact section's.
DEFAULT_METHOD = REGION_METHOD
#: Force-error bound when neither the user nor the scenario gives one, N (non-robust).
DEFAULT_E_MAX = float(PARAMETER_DEFAULTS["e_max"])
#: Cone generators when the scenario suggests none (eq. 6 of the paper).
DEFAULT_GENERATORS = int(PARAMETER_DEFAULTS["generators"])
#: The option fields a scenario may suggest.
SUGGESTED_OPTIONS = ("hand_policy", "hand_min_normal_z")


@dataclass(frozen=True)
class Settings:
    """What a plan is made with (stored in the plan file's ``settings``).

    Attributes:
        method: registered equilibrium method of the filter (default :data:`DEFAULT_METHOD`).
        e_max: force-error bound per contact point, N (user, else scenario, else 0).
        generators: friction-cone generators (scenario, else 4).
        seed: seed of every random draw of the planner.
        hand_policy: when the hands make contacts (user, else scenario, else "needed").
        hand_min_normal_z: a surface takes a hand when its normal has z >= this.
        accept_non_robust: whether a state below e_max may be accepted (default False).
        hand_error_factor: a hand point's error box as a fraction of e_max (default 1: the
            paper's model; :attr:`PlannerOptions.hand_error_factor`).
        torque_limits: whether the filter also bounds the joint torques (default False).
        origin: where each of ``e_max``, ``generators``, ``hand_policy`` and
            ``hand_min_normal_z`` came from: ``"user"``, ``"scenario"`` or ``"default"``.
    """

    method: str
    e_max: float
    generators: int
    seed: int
    hand_policy: str
    hand_min_normal_z: float
    accept_non_robust: bool
    hand_error_factor: float = 1.0
    torque_limits: bool = False
    origin: tuple[tuple[str, str], ...] = ()

    def as_dict(self) -> dict:
        """The plan file's ``settings`` object."""
        out = dataclasses.asdict(self)
        del out["origin"]
        if out["hand_error_factor"] == 1.0:  # the paper's model: files as before the option
            del out["hand_error_factor"]
        if not out["torque_limits"]:
            del out["torque_limits"]
        return out

    def describe(self) -> str:
        """One line for people: each value, and where it came from when not the user."""
        where = dict(self.origin)

        def tag(name: str) -> str:
            return f" ({where[name]})" if where.get(name, "user") != "user" else ""

        robust = f"e_max {self.e_max:g} N{tag('e_max')}" if self.e_max > 0 else f"e_max 0 N{tag('e_max')}, not robust"
        return (
            f"method {self.method}, {robust}, {self.generators} generators{tag('generators')}, seed {self.seed}, "
            f"hands {self.hand_policy}{tag('hand_policy')} on normals z >= {self.hand_min_normal_z:g}"
            f"{tag('hand_min_normal_z')}, {'non-robust fallback allowed' if self.accept_non_robust else 'strict'}"
            + (f", hand errors x{self.hand_error_factor:g}" if self.hand_error_factor != 1.0 else "")
            + (", joint torques within their limits" if self.torque_limits else "")
        )


def resolve(
    scenario,
    *,
    method: str | None = None,
    e_max: float | None = None,
    seed: int = 0,
    options: PlannerOptions | None = None,
    **overrides,
) -> tuple[Settings, PlannerOptions]:
    """The settings and planner options of a plan of ``scenario``.

    ``method`` None: :data:`DEFAULT_METHOD`. ``e_max`` None: the scenario's ``e_max``, else
    :data:`DEFAULT_E_MAX`. ``options`` None: the default :class:`PlannerOptions` with the
    scenario's suggested ``hand_policy`` and ``hand_min_normal_z``; given, it is the user's
    whole choice of options (the scenario suggests nothing over it). ``overrides`` (option
    field -> value) are the user's choices of single options, over both.
    """
    known = {f.name for f in dataclasses.fields(PlannerOptions)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ValueError(f"unknown option(s) {unknown}; PlannerOptions has {', '.join(sorted(known))}")
    params = scenario.parameters
    origin = {}
    if e_max is None:
        e_max, origin["e_max"] = (params["e_max"], "scenario") if "e_max" in params else (DEFAULT_E_MAX, "default")
    else:
        origin["e_max"] = "user"
    if "generators" in params:
        generators, origin["generators"] = int(params["generators"]), "scenario"
    else:
        generators, origin["generators"] = DEFAULT_GENERATORS, "default"
    if options is None:
        suggested = {name: params[name] for name in SUGGESTED_OPTIONS if name in params}
        origin.update(dict.fromkeys(suggested, "scenario"))
        options = dataclasses.replace(PlannerOptions(), **suggested)
        base = "default"
    elif not isinstance(options, PlannerOptions):
        raise TypeError(f"options must be a PlannerOptions, got {type(options).__name__}")
    else:
        base = "user"
    for name in SUGGESTED_OPTIONS:
        origin.setdefault(name, base)
    origin.update(dict.fromkeys((k for k in overrides if k in SUGGESTED_OPTIONS), "user"))
    options = dataclasses.replace(options, **overrides)
    settings = Settings(
        method=DEFAULT_METHOD if method is None else method,
        e_max=float(e_max),
        generators=generators,
        seed=int(seed),
        hand_policy=options.hand_policy,
        hand_min_normal_z=float(options.hand_min_normal_z),
        accept_non_robust=options.accept_non_robust,
        hand_error_factor=float(options.hand_error_factor),
        torque_limits=options.torque_limits,
        origin=tuple(sorted(origin.items())),
    )
    return settings, options


def scenario_of(scenario, seed: int):
    """``scenario`` itself, or the one a name or path gives: a built-in by name, its layout
    drawn with the plan's ``seed`` (the seeded built-ins: rubble, stones), or a scenario
    file. The command line and :func:`planner.plan` load by this one rule, so
    ``plan("rubble", robot, seed=1)`` is ``python -m planner plan rubble --seed 1``."""
    import os

    import scenarios

    if isinstance(scenario, (str, os.PathLike)):
        return scenarios.load(os.fspath(scenario), seed=seed)
    if not isinstance(scenario, scenarios.Scenario):
        raise TypeError(f"scenario must be a scenarios.Scenario, a built-in name or a file path, got {scenario!r}")
    return scenario


def scenario_e_max(scenario) -> float:
    """The scenario's own force-error bound (N): its suggestion, else :data:`DEFAULT_E_MAX`."""
    return float(scenario.parameters.get("e_max", DEFAULT_E_MAX))
