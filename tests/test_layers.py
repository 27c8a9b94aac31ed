"""The architecture's import rules, read from the code (tests/layers.py): equilibrium and
robots import nothing of ours, scenarios only the shared file layer, the planner in three
floors (core < review < lab) on all three, the command lines on top; and no import goes
round in a circle, between modules or between packages (folders)."""

import shutil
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
    assert out["core"] >= {"equilibrium", "robots", "scenarios"}
    assert out["review"] >= {"core"} and out["lab"] >= {"core"}
    # nothing below the command lines imports them; nothing below the lab imports it
    assert all("CLIs" not in bs for a, bs in out.items() if a != "CLIs")
    assert all("lab" not in out[a] for a in ("core", "review"))
    assert "review" not in out["core"]


def test_no_import_goes_round_in_a_circle():
    assert layers.module_cycles() == []
    assert layers.package_cycles() == []


def test_the_layers_of_modules():
    layer = layers.layer
    assert layer("planner.view.scene") == "review" and layer("scenarios.rules") == "file layer"
    assert layer("planner.lab.sweep.cell") == layer("planner.lab.presets.test3") == layer("planner.lab") == "lab"
    assert layer("planner.moves") == layer("planner") == "core"
    assert layer("robots.__main__") == "CLIs" and layer("planner.cli.trial") == "CLIs"
    assert layer("planner.cli") == layer("planner.cli.common") == "CLIs"


def test_the_reader_sees_lazy_and_relative_imports(tmp_path):
    """The analysis itself, on a made-up tree: a lazy import inside a function and a
    relative import both count, a forbidden arrow is reported, and so are circles."""
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "__init__.py").write_text("from .arm import reach\n")
    (tmp_path / "robots" / "arm.py").write_text("def reach():\n    from planner.search import Search\n")
    for package in ("equilibrium", "scenarios", "planner"):
        (tmp_path / package).mkdir()
        (tmp_path / package / "__init__.py").write_text("")
    (tmp_path / "planner" / "search.py").write_text("from ..robots import arm\nimport equilibrium\n")
    found = layers.edges(tmp_path)
    assert found[("robots", "core")] == 1 and found[("core", "equilibrium")] == 1
    assert layers.violations(found) == ["robots -> core (1 module(s))"]
    # robots.arm -> planner.search -> robots.arm: one circle of modules and of packages
    assert layers.module_cycles(tmp_path) == [["planner.search", "robots.arm"]]
    assert layers.package_cycles(tmp_path) == [["planner", "robots"]]
    # "from pkg import mod" is an import of the module, not of the package's face
    (tmp_path / "equilibrium" / "__init__.py").write_text("from . import sv\n")
    (tmp_path / "equilibrium" / "sv.py").write_text("from . import region\n")
    (tmp_path / "equilibrium" / "region.py").write_text("X = 1\n")
    assert layers.module_graph(tmp_path)["equilibrium.sv"] == {"equilibrium.region"}
    assert layers.module_graph(tmp_path)["equilibrium"] == {"equilibrium.sv"}


def _copy_of_the_tree(tmp_path: Path) -> Path:
    for package in layers.PACKAGES:
        shutil.copytree(layers.ROOT / package, tmp_path / package, ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def _plant(root: Path, module: str, line: str) -> None:
    path = root / (module.replace(".", "/") + ".py")
    path.write_text(path.read_text() + f"\n\ndef _planted():\n    {line}\n")


def test_a_planted_wrong_way_import_fails_the_test(tmp_path):
    """The real tree, copied, with one lazy import planted the wrong way each time: the
    review taking the lab, the core taking the review, the library taking the planner,
    a circle inside the lab and a circle inside the library: each is caught."""
    root = _copy_of_the_tree(tmp_path)
    assert layers.violations(layers.edges(root)) == [] and layers.module_cycles(root) == []
    _plant(root, "planner.view.report", "from ..lab.sweep import run_sweep")
    assert layers.violations(layers.edges(root)) == ["review -> lab (1 module(s))"]
    _plant(root, "planner.moves", "from .view import write_replay")
    assert "core -> review (1 module(s))" in layers.violations(layers.edges(root))
    _plant(root, "equilibrium.region", "import planner")
    assert "equilibrium -> core (1 module(s))" in layers.violations(layers.edges(root))

    root = _copy_of_the_tree(tmp_path / "second")
    _plant(root, "planner.lab.trial.options", "from ..sweep.grid import OWN")  # trial -> sweep -> trial
    assert layers.violations(layers.edges(root)) == []  # one floor: only the circle tells
    assert ["planner.lab.sweep", "planner.lab.trial"] in layers.package_cycles(root)
    assert any("planner.lab.trial.options" in c for c in layers.module_cycles(root))
    _plant(root, "equilibrium.region", "from .base import BaseTest")  # base -> region -> base
    assert any({"equilibrium.base", "equilibrium.region"} <= set(c) for c in layers.module_cycles(root))
