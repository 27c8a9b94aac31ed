"""A pytest plugin: tests that open Chromium carry ``@pytest.mark.browser``, and skip without it.

- Without Chromium or Playwright, every test marked ``browser`` is skipped, with the reason
  (and the install hint) in pytest's summary; ``REQUIRE_BROWSER=1`` (``.ci/run``) turns
  that skip off, so a missing browser fails there instead.
- A test that opens a browser (``planner.view.browser.Browser``, which every screenshot and
  browser test goes through) without the mark fails, naming the mark: the mark cannot be
  forgotten, or put on a helper instead of the test.

Loaded by ``conftest.py``; ``tests/test_browser_guard.py`` checks both rules on planted tests.
"""

from __future__ import annotations

import os
import shutil

import pytest

MARK = "browser"
#: set by .ci/run: the browser tests must run there, never skip
REQUIRE_BROWSER = os.environ.get("REQUIRE_BROWSER") == "1"


def browser_available() -> tuple[bool, str]:
    """Whether Chromium and Playwright are here, and if not, why (with the install hint)."""
    from planner.view import browser

    exe = browser.chromium_path()
    if exe is None or shutil.which(exe) is None:
        return False, f"no Chromium ({browser.INSTALL_HINT})"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return False, f"no Playwright ({browser.INSTALL_HINT})"
    return True, ""


def pytest_configure(config) -> None:
    why = "opens headless Chromium (skipped without it, unless REQUIRE_BROWSER=1)"
    config.addinivalue_line("markers", f"{MARK}: {why}")


def pytest_collection_modifyitems(config, items) -> None:
    marked = [item for item in items if item.get_closest_marker(MARK)]
    if not marked or REQUIRE_BROWSER:
        return
    available, why = browser_available()
    if not available:
        skip = pytest.mark.skip(reason=f"browser test: {why}")
        for item in marked:
            item.add_marker(skip)


@pytest.fixture(autouse=True)
def _browser_needs_the_mark(request, monkeypatch):
    """Fail a test that opens a browser without ``@pytest.mark.browser``."""
    if request.node.get_closest_marker(MARK) is None:
        from planner.view import browser

        def refuse(self):
            pytest.fail(f"{request.node.nodeid} opens a browser: mark it @pytest.mark.{MARK}", pytrace=False)

        monkeypatch.setattr(browser.Browser, "__enter__", refuse)
    yield
