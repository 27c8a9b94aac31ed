"""A one-line progress bar on stderr (no dependency)."""

from __future__ import annotations

import sys
import time


class Progress:
    """``with Progress(total, label) as bar: ... bar.step()``; redraws at most 5 times a second."""

    def __init__(self, total: int, label: str, stream=None) -> None:
        self.total, self.label, self.done = max(int(total), 1), label, 0
        self.stream = stream or sys.stderr
        self.start = self._last = time.monotonic()

    def __enter__(self) -> Progress:
        self._draw()
        return self

    def step(self, n: int = 1) -> None:
        self.done += n
        now = time.monotonic()
        if now - self._last > 0.2 or self.done >= self.total:
            self._last = now
            self._draw()

    def _draw(self) -> None:
        frac = min(self.done / self.total, 1.0)
        elapsed = time.monotonic() - self.start
        eta = elapsed / frac - elapsed if frac > 0 else float("nan")
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        self.stream.write(f"\r{self.label} [{bar}] {self.done}/{self.total}  {elapsed:5.0f} s, eta {eta:4.0f} s ")
        self.stream.flush()

    def __exit__(self, *exc) -> None:
        self._draw()
        self.stream.write("\n")
        self.stream.flush()
