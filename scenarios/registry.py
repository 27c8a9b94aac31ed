"""The built-in scenarios by name (:data:`BUILTINS`) and :func:`load` (a name or a file)."""

from __future__ import annotations

import functools
from pathlib import Path

from .builtin import MESH_SCENES, landing_turn, mesh_scene, ramp, rubble, slope, stairs, stones, turn
from .crossings import CROSSINGS
from .errors import UnknownScenarioError
from .model import Scenario

#: name -> (builder, whether it takes a layout seed)
BUILTINS = {
    "rubble": (rubble, True),
    "stairs": (stairs, False),
    "stairs_left": (lambda: stairs(rail_side="left"), False),
    "stairs_down": (lambda: stairs(down=True), False),
    "slope": (slope, False),
    "ramp": (ramp, False),
    "stones": (stones, True),
    "turn": (turn, False),
    "landing_turn": (landing_turn, False),
    **{name: (functools.partial(mesh_scene, name), False) for name in MESH_SCENES},
    **CROSSINGS,
}


def load(name_or_path: str, seed: int | None = None) -> Scenario:
    """A built-in scenario by name (``seed``: the layout of the seeded ones), or a file by path."""
    if name_or_path in BUILTINS:
        build, seeded = BUILTINS[name_or_path]
        return build(0 if seed is None else seed) if seeded else build()
    path = Path(name_or_path)
    if path.suffix == ".json" or path.exists():
        return Scenario.load(path)
    raise UnknownScenarioError(
        f"unknown scenario {name_or_path!r}: not a built-in ({', '.join(BUILTINS)}) nor an existing file"
    )
