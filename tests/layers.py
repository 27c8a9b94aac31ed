"""The layers of the code and its imports, read from the code (``ast``), as a check and a picture.

    .venv/bin/python tests/layers.py --out docs/imports.png

Every ``import`` and ``from ... import`` of our own packages counts, at module level or
inside a function (a lazy import is still a dependency). Modules are grouped in layers,
from the bottom up:

- ``equilibrium``: the equilibrium library (its benchmarks included);
- ``robots``: robot descriptions, models, IK, collisions;
- ``scenarios``: environments as data; ``file layer``: ``scenarios.files`` and
  ``scenarios.rules``, the shared file helpers (atomic writes, figures, JSON reads, the rules);
- the planner in three floors: ``core`` (the stages, the plan file, the check: every
  module of ``planner`` outside the two below), ``review`` (``planner.view``: scene,
  pages, report, live server, browser) and ``lab`` (``planner.lab``: sweeps, trials,
  presets, their statistics), so core < review < lab;
- ``CLIs``: every ``__main__`` module, ``cli`` module and module of a ``cli`` package
  (``planner/cli/``: one module per command), on top.

A layer imports only the layers below it (:data:`ALLOWED`). Besides, no import goes round
in a circle, between modules (:func:`module_cycles`) or between packages, a package
being a folder of modules (:func:`package_cycles`). ``tests/test_layers.py`` asserts all
three; this script prints the arrows with their counts and the circles, and draws them.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("equilibrium", "robots", "scenarios", "planner")
LAYERS = ("CLIs", "lab", "review", "core", "equilibrium", "robots", "scenarios", "file layer")
_BASE = {"equilibrium", "robots", "scenarios", "file layer"}
#: The arrows the architecture allows (layer -> layers it may import).
ALLOWED = {
    "equilibrium": set(),
    "robots": set(),
    "file layer": set(),
    "scenarios": {"file layer"},
    "core": _BASE,
    "review": {"core", *_BASE},
    "lab": {"review", "core", *_BASE},
    "CLIs": {"lab", "review", "core", *_BASE},
}


def layer(module: str) -> str:
    """The layer of a dotted module name of ours."""
    parts = module.split(".")
    if parts[-1] in ("__main__", "cli") or "cli" in parts[1:-1] or parts[1:] == ["cli"]:
        return "CLIs"
    if parts[0] == "scenarios" and len(parts) > 1 and parts[1] in ("files", "rules"):
        return "file layer"
    if parts[0] == "planner":
        return {"view": "review", "lab": "lab"}.get(parts[1] if len(parts) > 1 else "", "core")
    return parts[0]


def modules(root: Path = ROOT) -> dict[str, Path]:
    """Dotted name -> file of every module of our packages."""
    out = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            rel = path.relative_to(root).with_suffix("")
            parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
            out[".".join(parts)] = path
    return out


def imports(name: str, path: Path, mods: dict[str, Path]) -> set[str]:
    """Our modules that module ``name`` imports, at module level or inside a function
    (relative imports resolved). ``from pkg import mod`` is an import of ``pkg.mod``,
    ``from pkg import name`` of ``pkg``; the parent packages that Python runs first are not
    arrows of the code."""
    tree = ast.parse(path.read_text(), str(path))
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found: set[str | None] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {resolve(a.name, mods) for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            for a in node.names:
                sub = f"{target}.{a.name}"
                found.add(sub if sub in mods else resolve(target, mods))
    return {m for m in found if m is not None and m != name}


def resolve(target: str, mods: dict[str, Path]) -> str | None:
    """The module of ours that an imported dotted name is: itself, else its longest prefix
    that is one (``pkg.mod.name`` -> ``pkg.mod``); None for another project's name."""
    parts = target.split(".")
    for n in range(len(parts), 0, -1):
        if ".".join(parts[:n]) in mods:
            return ".".join(parts[:n])
    return None


def module_graph(root: Path = ROOT) -> dict[str, set[str]]:
    """Module -> the modules of ours it imports (lazy imports included)."""
    mods = modules(root)
    return {name: imports(name, path, mods) for name, path in mods.items()}


def package_of(module: str, mods: dict[str, Path]) -> str:
    """The folder (a dotted package) that holds ``module``; a ``__main__`` module is its own
    node (an entry point: nothing imports it, it may import anything above its folder)."""
    if module.endswith(".__main__"):
        return module
    return module if mods[module].name == "__init__.py" else module.rsplit(".", 1)[0]


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                out.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def module_cycles(root: Path = ROOT) -> list[list[str]]:
    """Circles of imports between modules (lazy ones included), each as its sorted modules."""
    return _cycles(module_graph(root))


def package_cycles(root: Path = ROOT) -> list[list[str]]:
    """Circles of imports between packages (folders), each as its sorted packages."""
    mods = modules(root)
    graph: dict[str, set[str]] = {}
    for a, targets in module_graph(root).items():
        pa = package_of(a, mods)
        graph.setdefault(pa, set()).update(package_of(b, mods) for b in targets if package_of(b, mods) != pa)
    return _cycles(graph)


def edges(root: Path = ROOT) -> Counter:
    """(from layer, to layer) -> number of importing modules, between different layers."""
    out: Counter = Counter()
    for name, targets in module_graph(root).items():
        src = layer(name)
        for dst in {layer(m) for m in targets} - {src}:
            out[(src, dst)] += 1
    return out


def violations(found: Counter) -> list[str]:
    """The arrows that :data:`ALLOWED` does not allow, with the modules that make them."""
    return [f"{a} -> {b} ({n} module(s))" for (a, b), n in sorted(found.items()) if b not in ALLOWED[a]]


_POSITIONS = {
    "CLIs": (0.5, 0.97),
    "lab": (0.5, 0.83),
    "review": (0.14, 0.62),
    "core": (0.5, 0.5),
    "equilibrium": (0.11, 0.22),
    "robots": (0.5, 0.22),
    "scenarios": (0.89, 0.22),
    "file layer": (0.89, 0.62),
}
#: Arrows bent around a box in their way (matplotlib's arc3 ``rad``).
_BENDS = {("lab", "robots"): 0.3, ("review", "file layer"): -0.25}
_LABELS = {
    "lab": "lab: planner.lab\nsweeps, trials, presets (Test 3, survey), statistics",
    "review": "review: planner.view\nscene, pages, report, live server",
    "core": "planner core\nstages, plan file, check, settings",
    "equilibrium": "equilibrium\nLP PP IP IPR QF SOCP SV",
    "robots": "robots\ndescriptions, models, IK",
    "scenarios": "scenarios\nsurfaces, built-ins",
    "file layer": "file layer\nscenarios.files, .rules",
}


def draw(found: Counter, path: Path) -> Path:
    """A picture of the layers and the arrows between them (number: importing modules).

    The command lines (top bar) may import every layer; their counts are written in the
    bar instead of six more arrows."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sys.path.insert(0, str(ROOT))
    from scenarios.files import save_figure_atomic

    fig, ax = plt.subplots(figsize=(9, 7))
    ax.set_axis_off()
    ax.set_xlim(-0.08, 1.08)
    ax.set_ylim(0.1, 1.02)
    cli = ", ".join(
        f"{b} {n}" for (a, b), n in sorted(found.items(), key=lambda t: LAYERS.index(t[0][1])) if a == "CLIs"
    )
    labels = {**_LABELS, "CLIs": f"CLIs (every __main__ and cli module) import: {cli}"}
    boxes = {}
    for name, (x, y) in _POSITIONS.items():
        fc = "#f4f4f4" if name == "CLIs" else "#eef3fb"
        bbox = {"boxstyle": "round,pad=0.5", "fc": fc, "ec": "#3a5a8c"}
        boxes[name] = ax.text(x, y, labels[name], ha="center", va="center", fontsize=9, bbox=bbox)
    for (a, b), n in sorted(found.items()):
        if a == "CLIs" and b in ALLOWED[a]:
            continue
        bad = b not in ALLOWED[a]
        (xa, ya), (xb, yb) = _POSITIONS[a], _POSITIONS[b]
        rad = _BENDS.get((a, b), 0.0 if xa == xb else (0.12 if xb < xa else -0.12))
        ax.annotate(
            "",
            xy=(xb, yb),
            xytext=(xa, ya),
            arrowprops={
                "arrowstyle": "-|>",
                "color": "#c0392b" if bad else "#555555",
                "lw": 0.8 + 0.2 * min(n, 10),
                "patchA": boxes[a].get_bbox_patch(),
                "patchB": boxes[b].get_bbox_patch(),
                "shrinkA": 3,
                "shrinkB": 3,
                "connectionstyle": f"arc3,rad={rad}",
            },
        )
        ax.text(
            # the count at the middle of the arc (a quadratic curve through its control point)
            0.5 * (xa + xb) + 0.5 * rad * (yb - ya) + (0.03 if rad == 0 else 0.0),
            0.5 * (ya + yb) - 0.5 * rad * (xb - xa),
            str(n),
            fontsize=8,
            ha="center",
            va="center",
            bbox={"boxstyle": "circle,pad=0.2", "fc": "white", "ec": "none"},
        )
    ax.set_title("Package imports read from the code (tests/layers.py); number: importing modules", fontsize=10)
    return save_figure_atomic(fig, path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None, help="write the picture here (PNG)")
    args = parser.parse_args(argv)
    found = edges()
    for (a, b), n in sorted(found.items()):
        print(f"{a:12s} -> {b:12s} {n:3d} module(s){'  NOT ALLOWED' if b not in ALLOWED[a] else ''}")
    circles = [("modules", c) for c in module_cycles()] + [("packages", c) for c in package_cycles()]
    for what, circle in circles:
        print(f"circle of {what}: {' -> '.join(circle)}")
    if args.out is not None:
        print(f"wrote {draw(found, args.out)}")
    return 1 if violations(found) or circles else 0


if __name__ == "__main__":
    raise SystemExit(main())
