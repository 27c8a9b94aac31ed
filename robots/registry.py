"""The robots the planner knows, by name; each is built once per process.

Built in: ``hrp2-like-talos`` (the default, :mod:`robots.talos`), ``unitree-g1``
(:mod:`robots.g1`) and the quadruped ``hyq`` (:mod:`robots.hyq`). :func:`register_robot` adds a
user's :class:`RobotDescription`.
"""

from __future__ import annotations

import functools

from .description import RobotDescription
from .errors import RobotError, UnknownRobotError
from .robot import Robot

#: The robot of the paper's experiments (HRP-2-like), used when none is named.
DEFAULT_ROBOT = "hrp2-like-talos"
_DESCRIPTIONS: dict[str, RobotDescription] = {}


def _builtins() -> dict[str, RobotDescription]:
    if not _DESCRIPTIONS:
        from . import g1, hyq, talos

        for d in (talos.DESCRIPTION, g1.DESCRIPTION, hyq.DESCRIPTION):
            _DESCRIPTIONS[d.name] = d
    return _DESCRIPTIONS


def robot_names() -> tuple[str, ...]:
    """The registered robot names, sorted."""
    return tuple(sorted(_builtins()))


def describe(name: str) -> RobotDescription:
    """The registered description called ``name`` (:class:`UnknownRobotError` lists them)."""
    if not isinstance(name, str):
        raise TypeError(f"robot name must be a string, got {type(name).__name__}")
    try:
        return _builtins()[name]
    except KeyError:
        raise UnknownRobotError(f"unknown robot {name!r}; available: {', '.join(robot_names())}") from None


def register_robot(description: RobotDescription) -> None:
    """Make ``description`` loadable by its name (a name is registered once)."""
    if not isinstance(description, RobotDescription):
        raise TypeError(f"description must be a robots.RobotDescription, got {type(description).__name__}")
    if description.name in _builtins():
        raise RobotError(f"robot {description.name!r} is already registered")
    _DESCRIPTIONS[description.name] = description


@functools.cache
def _load(name: str) -> Robot:
    return Robot(describe(name))


def load_robot(name: str = DEFAULT_ROBOT) -> Robot:
    """The robot called ``name``, built on first use and cached (about 0.7 s for Talos)."""
    describe(name)  # unknown names fail here, uncached
    return _load(name)


def load_humanoid() -> Robot:
    """The default robot, the HRP-2-like humanoid (:data:`DEFAULT_ROBOT`)."""
    return load_robot(DEFAULT_ROBOT)
