"""Find the robot descriptions installed by the ``example-robot-data`` wheel (offline).

The PyPI wheel puts URDF/SRDF/meshes under ``<site-packages>/cmeel.prefix/share/
example-robot-data/robots`` and ships no Python loader. The folder is located through
the installed distribution's file list, then through every ``sys.path`` entry; the
environment variable ``EXAMPLE_ROBOT_DATA_SHARE`` (the ``share`` folder) overrides both.
"""

from __future__ import annotations

import functools
import os
import sys
from importlib import metadata
from pathlib import Path

_SUBDIR = Path("example-robot-data") / "robots"


def _candidates():
    env = os.environ.get("EXAMPLE_ROBOT_DATA_SHARE")
    if env:
        yield Path(env)
    try:
        dist = metadata.distribution("example-robot-data")
        yield Path(dist.locate_file("cmeel.prefix/share"))
    except metadata.PackageNotFoundError:
        pass
    for entry in sys.path:
        yield Path(entry) / "cmeel.prefix" / "share"


@functools.cache
def share_dir() -> Path:
    """The ``share`` folder that holds ``example-robot-data/robots`` (a package dir for URDFs)."""
    tried = []
    for cand in _candidates():
        if (cand / _SUBDIR).is_dir():
            return cand.resolve()
        tried.append(str(cand))
    raise FileNotFoundError(
        "example-robot-data robot files not found; install them with `pip install example-robot-data` "
        f"or set EXAMPLE_ROBOT_DATA_SHARE (looked in: {', '.join(tried[:6])}, ...)"
    )


def robot_file(*parts: str) -> Path:
    """Path of a file under ``example-robot-data/robots``; FileNotFoundError if missing."""
    path = share_dir() / _SUBDIR / Path(*parts)
    if not path.is_file():
        raise FileNotFoundError(f"robot file not found: {path}")
    return path
