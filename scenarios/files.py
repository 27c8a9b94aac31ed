"""File helpers shared by the scenarios and the planner: atomic writes, JSON reads.

Results, plans, scenarios and figures are written atomically: a file is written to a
temporary file in the same folder, made readable (0644), then renamed over the target,
so a reader never sees a half-written file. Documents are read
with an error that names the file and what is wrong with it (:func:`read_json`); their
fields are checked by :mod:`scenarios.rules`. (The equilibrium library keeps its own
copy of the three writers it uses, so that it depends on nothing else of ours.)
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def write_atomic(path: str | os.PathLike, write: Callable[[str], None]) -> Path:
    """Create ``path`` by calling ``write(temporary_path)``, then renaming it into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_json(path: str | os.PathLike, error: type[Exception]):
    """The JSON document in ``path``; ``error("<path>: ...")`` when it is missing, a folder,
    unreadable, not UTF-8, not JSON or nested too deeply."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a directory, expected a JSON file") from None
    except OSError as exc:
        raise error(f"{path}: cannot be read ({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise error(f"{path}: not a text (UTF-8) file, expected JSON") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise error(f"{path}: not valid JSON ({exc})") from None
    except RecursionError:
        raise error(f"{path}: JSON nested too deeply to be a plan or scenario") from None


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    return write_atomic(path, lambda tmp: Path(tmp).write_text(text))


def pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend (imported on first use: the
    figures are files, never windows; no display is needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure_atomic(fig, path: str | os.PathLike, dpi: int = 110) -> Path:
    """Save a matplotlib figure as PNG atomically and close it."""
    try:
        return write_atomic(path, lambda tmp: fig.savefig(tmp, format="png", dpi=dpi, bbox_inches="tight"))
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)
