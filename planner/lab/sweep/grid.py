"""The grid of a sweep: scenarios x seeds x e_max values x friction values x methods.

Every cell is one plan, named by a key that holds all its settings, so that a finished
cell is found again by its key when the same (or an overlapping) sweep is run again.
A grid is validated when it is built: an unknown scenario or method, a negative
``e_max``, a friction coefficient <= 0 or an empty seed range is refused before any work.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path

from equilibrium._validate import seeds_of
from robots import DEFAULT_ROBOT

from ...errors import SweepError
from ...settings import DEFAULT_METHOD, scenario_e_max

#: The token that means "the scenario's own value" (its ``parameters.e_max``, its surfaces' mu).
OWN = "scenario"


@dataclass(frozen=True)
class Cell:
    """One plan of a sweep.

    Attributes:
        scenario: a built-in name, or the label of a scenario file (``<stem>-<hash>``).
        seed: the scenario's layout (seeded built-ins) and the planner's seed.
        e_max: robust force-error bound, N (0: the nominal, non-robust planner).
        mu: friction coefficient set on every surface, or None for the scenario's own.
        method: the equilibrium method (a registered name).
        document: the scenario file's JSON text, its meshes inline (None for a built-in),
            so that a worker on another machine needs no copy of any file.
        source: where the scenario came from (a built-in name or the file path given).
        trials: simulated trials per state and error level of the plan (MuJoCo,
            :mod:`planner.lab.trial`; 0: none). Part of the key when > 0.
        robot: the registered robot the cell plans for (``robots.robot_names()``; default
            ``robots.DEFAULT_ROBOT``). Part of the key when it is not the default.
    """

    scenario: str
    seed: int
    e_max: float
    mu: float | None
    method: str
    document: str | None = None
    source: str = ""
    trials: int = 0
    robot: str = DEFAULT_ROBOT

    @property
    def key(self) -> str:
        """A file-name-safe name that holds every setting of the cell."""
        mu = OWN if self.mu is None else f"{self.mu:g}"
        key = f"{self.scenario}_s{self.seed}_e{self.e_max:g}_mu{mu}_{self.method}"
        key = f"{key}_t{self.trials}" if self.trials else key
        return key if self.robot == DEFAULT_ROBOT else f"{key}_r{self.robot}"

    def settings(self) -> dict:
        """The cell's settings as table columns."""
        return {
            "key": self.key,
            "scenario": self.scenario,
            "source": self.source or self.scenario,
            "seed": self.seed,
            "e_max": self.e_max,
            "mu": OWN if self.mu is None else self.mu,
            "method": self.method,
            "trials": self.trials,
            "robot": self.robot,
        }

    def load_scenario(self):
        """The cell's scenario, with its friction set when ``mu`` is given."""
        import scenarios

        if self.document is None:
            scenario = scenarios.load(self.scenario, seed=self.seed)
        else:
            scenario = scenarios.from_dict(json.loads(self.document), source=self.source)
        return scenario if self.mu is None else scenario.with_friction(self.mu)


def parse_seeds(text: str) -> tuple[int, ...]:
    """Seeds from ``"0-99"``, ``"3"`` or ``"0-9,20,30-34"`` (ranges inclusive), in order, once each
    (:func:`equilibrium._validate.seeds_of`; a bad one is a :class:`SweepError`)."""
    try:
        return seeds_of(text)
    except ValueError as exc:
        raise SweepError(str(exc)) from None


def parse_values(text: str, option: str, positive: bool) -> tuple[float | str, ...]:
    """Comma-separated numbers (>= 0, or > 0 when ``positive``) or the token ``scenario``."""
    values: list[float | str] = []
    for part in str(text).split(","):
        part = part.strip()
        if part == OWN:
            value: float | str = OWN
        else:
            try:
                value = float(part)
            except ValueError:
                raise SweepError(f"{option}: expected numbers or {OWN!r}, got {part!r}") from None
            if not math.isfinite(value) or value < 0 or (positive and value == 0):
                raise SweepError(f"{option}: expected finite numbers {'>' if positive else '>='} 0, got {part}")
        if value not in values:
            values.append(value)
    if not values:
        raise SweepError(f"{option}: no values in {text!r}")
    return tuple(values)


def _scenario_entry(name: str) -> tuple[str, str | None, object]:
    """(label, document text or None, the scenario at seed 0) of a built-in name or a file."""
    import scenarios

    if name in scenarios.BUILTINS:
        return name, None, scenarios.load(name, seed=0)
    path = Path(name)
    if not path.is_file():
        raise SweepError(f"unknown scenario {name!r}: not a built-in ({', '.join(scenarios.BUILTINS)}) nor a file")
    text = path.read_bytes().decode("utf-8", errors="replace")
    scenario = scenarios.Scenario.load(path)  # its errors name the file and the field
    if scenario.meshes:  # the cell carries the triangles: a worker elsewhere has no mesh file
        text = json.dumps(scenario.to_dict(embed=True))  # (and a changed mesh is another cell)
    digest = hashlib.sha1(text.encode()).hexdigest()[:8]
    label = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in path.stem) or "scenario"
    return f"{label}-{digest}", text, scenario


def make_grid(
    scenario_names: list[str] | tuple[str, ...],
    seeds: tuple[int, ...],
    e_max: tuple[float | str, ...] = (OWN,),
    mu: tuple[float | str, ...] = (OWN,),
    methods: tuple[str, ...] = (DEFAULT_METHOD,),
    trials: int = 0,
    robots: tuple[str, ...] = (DEFAULT_ROBOT,),
) -> tuple[Cell, ...]:
    """Every cell of the grid, in order: robot, scenario, method, mu, e_max, then seed.

    ``e_max`` values of ``"scenario"`` take the scenario's ``parameters.e_max`` (0 when it
    has none), ``mu`` values of ``"scenario"`` keep its surfaces' friction. Raises
    :class:`SweepError` (one line) for an unknown scenario, method or robot (``robots``:
    registered names), a bad value or an empty seed list, or ``trials`` (simulated trials
    per state and error level, 0: none) that is not an integer >= 0; a cell that two values
    name twice (``0`` and a scenario whose own e_max is 0) appears once.
    """
    import equilibrium as eq

    if not scenario_names:
        raise SweepError("no scenarios: name built-ins or scenario files")
    if not seeds:
        raise SweepError("--seeds: empty seed list")
    bad = [s for s in seeds if isinstance(s, bool) or not isinstance(s, int) or s < 0]
    if bad:
        raise SweepError(f"--seeds: expected integers >= 0, got {bad}")
    for option, values, positive in (("--e-max", e_max, False), ("--mu", mu, True)):
        if not values:
            raise SweepError(f"{option}: no values")
        for v in values:
            if v == OWN:
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise SweepError(f"{option}: expected finite numbers >= 0 or {OWN!r}, got {v!r}")
            if positive and v == 0:
                raise SweepError(f"{option}: expected numbers > 0, got {v!r}")
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 0:
        raise SweepError(f"--trials: expected an integer >= 0, got {trials!r}")
    if trials:
        from ..trial.model import mujoco

        try:
            mujoco()
        except ValueError as exc:
            raise SweepError(f"--trials: {exc}") from None
    from robots import robot_names

    if isinstance(robots, str) or not robots:
        raise SweepError(f"--robot: expected a tuple of robot names, got {robots!r}")
    unknown_robots = [r for r in robots if r not in robot_names()]
    if unknown_robots:
        raise SweepError(f"--robot: unknown robot {unknown_robots[0]!r}; available: {', '.join(robot_names())}")
    unknown = [m for m in methods if m not in eq.available_methods()]
    if unknown or not methods:
        raise SweepError(f"--methods: unknown method(s) {unknown}; available: {', '.join(eq.available_methods())}")
    cells: list[Cell] = []
    seen: set[str] = set()
    entries = [_scenario_entry(name) + (name,) for name in dict.fromkeys(scenario_names)]
    for robot in dict.fromkeys(robots):
        for label, document, scenario, name in entries:
            own_e = scenario_e_max(scenario)
            for method in methods:
                for m in mu:
                    for e in e_max:
                        for seed in seeds:
                            cell = Cell(
                                label,
                                int(seed),
                                own_e if e == OWN else float(e),
                                None if m == OWN else float(m),
                                method,
                                document,
                                name,
                                trials,
                                robot,
                            )
                            if cell.key not in seen:
                                seen.add(cell.key)
                                cells.append(cell)
    return tuple(cells)
