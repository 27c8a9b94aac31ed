import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

pytest_plugins = ["browser_guard"]


def default_sigint() -> None:
    """``preexec_fn`` of a child that must react to Ctrl-C: a shell that started the suite
    in the background (``cmd &`` without job control) leaves SIGINT ignored, children
    inherit that, and Python keeps an ignored SIGINT ignored."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
