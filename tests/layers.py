"""The package layers and their imports, read from the code (``ast``), as a check and a picture.

    .venv/bin/python tests/layers.py --out docs/imports.png

Every ``import`` and ``from ... import`` of our own packages counts, at module level or
inside a function (a lazy import is still a dependency). Modules are grouped in layers:

- ``equilibrium``: the equilibrium library (its benchmarks included);
- ``robots``: robot descriptions, models, IK, collisions;
- ``scenarios``: environments as data; ``file layer``: ``scenarios.files`` and
  ``scenarios.rules``, the shared file helpers (atomic writes, JSON reads, the rules);
- ``planner``: the multi-contact planner, its sweeps and trials;
- ``review``: the viewer (``planner.view``: scene, pages, report, live server, browser);
- ``CLIs``: every ``__main__`` module, ``cli`` module and module of a ``cli`` package
  (``planner/cli/``: one module per command).

``tests/test_layers.py`` asserts the allowed arrows (:data:`ALLOWED`); this script prints
the arrows with their counts and draws them.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("equilibrium", "robots", "scenarios", "planner")
LAYERS = ("CLIs", "review", "planner", "equilibrium", "robots", "scenarios", "file layer")
#: The arrows the architecture allows (layer -> layers it may import).
ALLOWED = {
    "equilibrium": set(),
    "robots": set(),
    "file layer": set(),
    "scenarios": {"file layer"},
    "planner": {"equilibrium", "robots", "scenarios", "file layer"},
    "review": {"planner", "equilibrium", "robots", "scenarios", "file layer"},
    "CLIs": {"review", "planner", "equilibrium", "robots", "scenarios", "file layer"},
}


def layer(module: str) -> str:
    """The layer of a dotted module name of ours."""
    parts = module.split(".")
    if parts[-1] in ("__main__", "cli") or "cli" in parts[1:-1] or parts[1:] == ["cli"]:
        return "CLIs"
    if parts[0] == "scenarios" and len(parts) > 1 and parts[1] in ("files", "rules"):
        return "file layer"
    if parts[0] == "planner" and len(parts) > 1 and parts[1] == "view":
        return "review"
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


def imports(name: str, path: Path) -> list[str]:
    """Our modules imported by module ``name`` (relative imports resolved)."""
    tree = ast.parse(path.read_text(), str(path))
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            found += [target] + [f"{target}.{a.name}" for a in node.names]
    return [m for m in found if m.split(".")[0] in PACKAGES]


def edges(root: Path = ROOT) -> Counter:
    """(from layer, to layer) -> number of importing modules, between different layers."""
    mods = modules(root)
    out: Counter = Counter()
    for name, path in mods.items():
        src = layer(name)
        targets = {layer(m) for m in imports(name, path) if m in mods or m.rsplit(".", 1)[0] in mods}
        for dst in targets - {src}:
            out[(src, dst)] += 1
    return out


def violations(found: Counter) -> list[str]:
    """The arrows that :data:`ALLOWED` does not allow, with the modules that make them."""
    return [f"{a} -> {b} ({n} module(s))" for (a, b), n in sorted(found.items()) if b not in ALLOWED[a]]


_POSITIONS = {
    "CLIs": (0.5, 0.95),
    "review": (0.5, 0.74),
    "planner": (0.5, 0.50),
    "equilibrium": (0.11, 0.22),
    "robots": (0.5, 0.22),
    "scenarios": (0.89, 0.22),
    "file layer": (0.89, 0.52),
}
_LABELS = {
    "review": "review\nplanner.view",
    "planner": "planner\nsearch, plans, sweeps, trials",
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
        rad = 0.0 if xa == xb else (0.12 if xb < xa else -0.12)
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
            0.5 * (xa + xb) + (0.03 if xa == xb else 0.0),
            0.5 * (ya + yb),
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
    if args.out is not None:
        print(f"wrote {draw(found, args.out)}")
    return 1 if violations(found) else 0


if __name__ == "__main__":
    raise SystemExit(main())
