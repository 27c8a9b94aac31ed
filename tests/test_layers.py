"""The architecture's import rules, read from the code (tests/layers.py): equilibrium and
robots import nothing of ours, scenarios only the shared file layer, the planner all
three, the review and the command lines sit on top."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import layers  # noqa: E402


def test_no_import_breaks_the_layers():
    found = layers.edges()
    assert layers.violations(found) == []
    out = {a: {b for (x, b) in found if x == a} for a in layers.LAYERS}
    assert out["equilibrium"] == set() and out["robots"] == set() and out["file layer"] == set()
    assert out["scenarios"] == {"file layer"}
    assert out["planner"] >= {"equilibrium", "robots", "scenarios"}
    assert "review" not in {b for a, bs in out.items() if a not in ("CLIs",) for b in bs}


def test_the_reader_sees_lazy_and_relative_imports(tmp_path):
    """The analysis itself, on a made-up tree: a lazy import inside a function and a
    relative import both count, and a forbidden arrow is reported."""
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "__init__.py").write_text("from .arm import reach\n")
    (tmp_path / "robots" / "arm.py").write_text("def reach():\n    from planner.search import Search\n")
    for package in ("equilibrium", "scenarios", "planner"):
        (tmp_path / package).mkdir()
        (tmp_path / package / "__init__.py").write_text("")
    (tmp_path / "planner" / "search.py").write_text("from ..robots import arm\nimport equilibrium\n")
    found = layers.edges(tmp_path)
    assert found[("robots", "planner")] == 1 and found[("planner", "equilibrium")] == 1
    assert layers.violations(found) == ["robots -> planner (1 module(s))"]
    assert layers.layer("planner.view.scene") == "review" and layers.layer("scenarios.rules") == "file layer"
    assert layers.layer("robots.__main__") == "CLIs" and layers.layer("planner.cli.trial") == "CLIs"
    assert layers.layer("planner.cli") == layers.layer("planner.cli.common") == "CLIs"
