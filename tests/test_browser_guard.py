"""The browser rules of ``browser_guard.py``, on planted tests run by a child pytest."""

import os
import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parent
ARGS = ("-rs", "-q", "test_planted.py")

PLANTED = """
import pytest
from planner.view import browser


def test_unmarked_opens_a_browser():
    with browser.Browser():
        pass


@pytest.mark.browser
def test_marked():
    with browser.Browser():
        pass
"""


def _pytest(tmp_path: Path, **env) -> subprocess.CompletedProcess:
    (tmp_path / "test_planted.py").write_text(PLANTED)
    environ = {**os.environ, "PYTHONPATH": str(TESTS), **env}
    environ.pop("REQUIRE_BROWSER", None)
    environ.update(env)
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "browser_guard", "-p", "no:cacheprovider", *ARGS],
        cwd=tmp_path,
        env=environ,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_a_browser_test_without_the_mark_fails_and_a_marked_one_skips_without_chromium(tmp_path):
    out = _pytest(tmp_path, CHROMIUM=str(tmp_path / "no-such-chromium"))
    text = out.stdout + out.stderr
    assert out.returncode == 1, text
    assert "1 failed, 1 skipped" in text, text
    assert "test_unmarked_opens_a_browser opens a browser: mark it @pytest.mark.browser" in text
    assert "SKIPPED" in text and "browser test: no Chromium (apt-get install" in text


def test_require_browser_turns_the_skip_into_a_failure(tmp_path):
    out = _pytest(tmp_path, CHROMIUM=str(tmp_path / "no-such-chromium"), REQUIRE_BROWSER="1")
    text = out.stdout + out.stderr
    assert "2 failed" in text, text
    assert "no Chromium found for the screenshot" in text
