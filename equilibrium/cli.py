"""What every command line of the project shares: one-line errors, exit codes, output checks.

- A user mistake (a bad option, file, method or output path) prints one line,
  ``<prog>: error: <what>``, on stderr and exits 2; ``--debug`` (anywhere on the command
  line) shows the traceback instead.
- Ctrl-C prints ``<prog>: interrupted`` and exits 130; files are written atomically, so
  none is left half-written.
- Output paths are checked before the work starts (:func:`check_output`).
- A reader that goes away (``| head``) ends the command quietly: no message, exit 141
  (128 + SIGPIPE, what a shell reports for a command stopped by a closed pipe).

Bugs are not user mistakes: any other exception keeps its traceback (exit 1).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from ._validate import seeds_of
from .errors import UsageError

#: Exceptions that mean "the input was wrong": ValueError covers the packages' own
#: errors (ScenarioError, PlanFileError, UnknownMethodError, UsageError), OSError the
#: files (missing, a directory, no permission).
USER_ERRORS = (ValueError, OSError)


class Parser(argparse.ArgumentParser):
    """``argparse`` whose errors are one line (no usage block) and exit 2."""

    def error(self, message: str):  # argparse calls this on a usage mistake
        self.exit(2, f"{self.prog}: error: {message}\n")


def at_least(minimum: int) -> Callable[[str], int]:
    """An argparse type: an integer ``>= minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {value}")
        return value

    parse.__name__ = f"integer >= {minimum}"
    return parse


#: The help of every ``--seeds`` option (``{default}``: its default).
SEEDS_HELP = "seeds: N (that seed), A-B (inclusive) or a list such as 0,3,7-9 (default {default})"


def seed_list(text: str) -> tuple[int, ...]:
    """An argparse type: :func:`equilibrium._validate.seeds_of`."""
    try:
        return seeds_of(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _finite_float(text: str, strict: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not ((0.0 < value if strict else 0.0 <= value) and value < float("inf")):
        raise argparse.ArgumentTypeError(f"expected a finite number {'>' if strict else '>='} 0, got {text}")
    return value


def non_negative_float(text: str) -> float:
    """An argparse type: a finite number ``>= 0``."""
    return _finite_float(text, strict=False)


def positive_float(text: str) -> float:
    """An argparse type: a finite number ``> 0``."""
    return _finite_float(text, strict=True)


def check_output(path: str | os.PathLike, option: str, directory: bool = False) -> Path:
    """Make sure ``path`` (a file, or a folder when ``directory``) can be written, before any work.

    Creates the missing parent folders and writes then removes a probe file there;
    raises :class:`UsageError` naming ``option`` otherwise.
    """
    path = Path(path)
    folder = path if directory else path.parent
    if not directory and path.is_dir():
        raise UsageError(f"{option} {path}: is a directory, expected a file name")
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"{option} {path}: {folder} is not a directory")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".probe-"):
            pass
    except OSError as exc:
        raise UsageError(f"{option} {path}: cannot write there ({exc.strerror or exc})") from None
    return path


def safe_file_name(name: str) -> str:
    """``name`` as one file-name component: no folders, no leading dots (``../../x`` -> ``x``)."""
    text = "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in str(name)).lstrip("._")
    return text or "unnamed"


def run(main: Callable[[list[str]], int], argv: Sequence[str] | None, prog: str) -> int:
    """Run ``main(argv)`` with the error policy of the module docstring; the exit code."""
    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    args = [a for a in args if a != "--debug"]
    try:
        try:
            return main(args)
        finally:  # --help and short outputs sit in the buffer until here: a closed pipe shows now
            sys.stdout.flush()
    except BrokenPipeError:
        return _closed_pipe()
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr, flush=True)
        return 130
    except SystemError as exc:  # Ctrl-C inside a compiled kernel surfaces as this
        if not _interrupted(exc):
            raise
        print(f"{prog}: interrupted", file=sys.stderr, flush=True)
        return 130
    except USER_ERRORS as exc:
        if debug:
            raise
        text = " ".join(str(exc).split()) or type(exc).__name__
        print(f"{prog}: error: {text} (--debug for the traceback)", file=sys.stderr, flush=True)
        return 2


#: exit code of a command whose reader closed the pipe (128 + SIGPIPE)
CLOSED_PIPE = 141


def _closed_pipe() -> int:
    """Point stdout at /dev/null, so that the interpreter's last flush does not raise again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # stdout is not a file (a test's StringIO)
        pass
    return CLOSED_PIPE


def _interrupted(exc: BaseException) -> bool:
    """True when ``exc`` was caused by a KeyboardInterrupt (numba wraps it in a SystemError)."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False
