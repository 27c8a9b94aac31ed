"""Static review pages rendered to PNG in headless Chromium (Playwright), at the edge.

Works with Debian's ``chromium`` (``/usr/bin/chromium``) driven by Playwright from PyPI
through ``executable_path`` (never ``playwright install``): WebGL runs on SwiftShader.
The page is meshcat's static HTML with one addition: every drawing command increments
``window.__handled`` so we wait until all of them ran (meshes arrive asynchronously)
before taking a picture.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from pathlib import Path

from scenarios.files import write_atomic

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
)
INSTALL_HINT = "apt-get install -y chromium && pip install playwright"
_HOOK = "viewer.handle_command_bytearray(new Uint8Array(buffer))"
#: What :func:`instrument` puts in place of each drawing command (counted by the page).
HANDLED = "window.__handle(new Uint8Array(buffer))"
_VIEWER = 'var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));'


def chromium_path() -> str | None:
    """The Chromium executable (``$CHROMIUM`` or ``chromium`` on PATH), or None."""
    return os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")


def instrument(html: str) -> tuple[str, int]:
    """meshcat static HTML with a counter of executed drawing commands, and their number."""
    n = html.count(_HOOK)
    if _VIEWER not in html:
        raise ValueError("html is not a meshcat static page (no viewer construction found)")
    counter = (
        _VIEWER + "\nwindow.__handled = 0;"
        " window.__handle = (b) => { viewer.handle_command_bytearray(b); window.__handled++; };"
    )
    return html.replace(_VIEWER, counter, 1).replace(_HOOK, HANDLED), n


def _render(page) -> None:
    """Wait two animation frames, so the page has drawn its last change."""
    page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


class Browser:
    """``with Browser() as b: b.screenshot(page, png, time=...)``; one Chromium for many pictures."""

    def __init__(self, width: int = 1280, height: int = 800, timeout: float = 60.0) -> None:
        self.width, self.height, self.timeout = width, height, timeout

    def __enter__(self) -> Browser:
        exe = chromium_path()
        if exe is None or shutil.which(exe) is None:
            where = "" if exe is None else f" ({exe} is not an executable)"
            raise RuntimeError(f"no Chromium found for the screenshot{where}; install it: {INSTALL_HINT}")
        try:
            from playwright.sync_api import sync_playwright
        except ImportError as exc:
            raise RuntimeError(f"the screenshot needs Playwright ({exc}); install it: {INSTALL_HINT}") from None
        self._profile = tempfile.mkdtemp(prefix="review-chromium-")
        self._pw = sync_playwright().start()
        self._context = self._pw.chromium.launch_persistent_context(
            self._profile,
            executable_path=exe,
            headless=True,
            args=list(CHROMIUM_FLAGS),
            viewport={"width": self.width, "height": self.height},
        )
        return self

    def open(self, page_file: Path):
        """Load an instrumented page and wait until every drawing command ran; the page."""
        text = Path(page_file).read_text()
        expected = text.count(HANDLED)
        page = self._context.new_page()
        page.goto(Path(page_file).resolve().as_uri())
        page.wait_for_function(
            f"window.__handled !== undefined && window.__handled >= {expected}", timeout=self.timeout * 1e3
        )
        return page

    @staticmethod
    def seek(page, seconds: float) -> None:
        """Move the page's animation to ``seconds`` and let it render."""
        # actions only move once activated: play, pause at once, then seek
        page.evaluate(
            "viewer.animator.play(); viewer.animator.pause();"
            f" viewer.animator.seek({float(seconds)}); viewer.set_dirty();"
        )
        _render(page)

    @staticmethod
    def set_visible(page, path: str, visible: bool) -> None:
        """Show or hide a scene node (meshcat path, e.g. ``/plans/a/robot``)."""
        cmd = {"type": "set_property", "path": "/meshcat" + path, "property": "visible", "value": bool(visible)}
        page.evaluate(f"viewer.handle_command({json.dumps(cmd)}); viewer.set_dirty();")
        _render(page)

    @staticmethod
    def capture(page) -> bytes:
        return page.screenshot(type="png")

    def __exit__(self, *exc) -> None:
        try:
            self._context.close()
            self._pw.stop()
        finally:
            shutil.rmtree(self._profile, ignore_errors=True)


def screenshot(page_file: Path, png: Path, seconds: float = 0.0) -> tuple[Path, dict]:
    """Render an instrumented static page at animation time ``seconds`` to ``png`` (atomic).

    Returns the path and timings (s): browser start, page load, capture.
    """
    t0 = time.perf_counter()
    with Browser() as browser:
        t1 = time.perf_counter()
        page = browser.open(page_file)
        t2 = time.perf_counter()
        browser.seek(page, seconds)
        data = browser.capture(page)
        t3 = time.perf_counter()
    path = write_atomic(png, lambda tmp: Path(tmp).write_bytes(data))
    return path, {"browser_start": t1 - t0, "page_load": t2 - t1, "capture": t3 - t2}
