"""``python -m scenarios list | show NAME | import FILE -o FILE | export NAME -o FILE [--mesh] | schema``."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from equilibrium.cli import Parser, at_least, check_output, non_negative_float, positive_float, run, safe_file_name
from scenarios.files import save_figure_atomic
from scenarios.model import HAND_POLICIES, PARAMETER_DEFAULTS

PROG = "python -m scenarios"


def top_view(scenario, path: Path) -> Path:
    """Write a top-view PNG of the surfaces, coloured as in the scenario (inclination)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    fig, ax = plt.subplots(figsize=(9, 5))
    for s in sorted(scenario.surfaces, key=lambda s: s.top_center[2]):
        ax.add_patch(Polygon(s.top_corners[:, :2], closed=True, facecolor=s.color, edgecolor="k", lw=0.6, alpha=0.9))
        if s.kind in ("block", "step", "landing", "handrail") or (s.kind == "face" and s.inclination_deg > 0.5):
            ax.annotate(
                f"{s.inclination_deg:.0f}°\nz={s.top_center[2]:.2f}",
                s.top_center[:2],
                ha="center",
                va="center",
                fontsize=6,
            )
    for pose, label in ((scenario.start, "start"), (scenario.goal, "goal")):
        ax.plot(*pose.position[:2], marker="*", ms=14, color="k")
        ax.annotate(label, pose.position[:2], textcoords="offset points", xytext=(6, 6))
    if any(s.kind in ("face", "wall") for s in scenario.surfaces):  # extracted: coloured by inclination
        from matplotlib.patches import Patch

        from .extract import inclination_color

        keys = [(f"{d} deg", inclination_color("face", d)) for d in (0, 10, 20, 30)] + [
            ("wall", inclination_color("wall", 90))
        ]
        ax.legend(handles=[Patch(color=c, label=t) for t, c in keys], fontsize=7, loc="upper right")
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{scenario.name}: {scenario.description}", fontsize=8)
    return save_figure_atomic(fig, path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    from .registry import BUILTINS, load

    parser = Parser(prog=PROG, description="built-in environments and scenario files (--debug: tracebacks)")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="the built-in scenarios")
    show = sub.add_parser("show", help="describe a scenario and write its top view")
    show.add_argument("name", help="built-in name or scenario file")
    show.add_argument("--seed", type=at_least(0), default=None, help="layout seed of seeded built-ins (default 0)")
    show.add_argument(
        "--out", type=Path, default=Path("out"), help="folder of the top view <name>_top.png (default out)"
    )
    export = sub.add_parser("export", help="write a scenario file")
    export.add_argument("name", help="built-in name or scenario file")
    export.add_argument(
        "--seed", type=at_least(0), default=None, help="layout seed of the seeded built-ins (default 0)"
    )
    export.add_argument(
        "-o",
        "--output",
        type=Path,
        required=True,
        help="scenario file to write (.json), or with --mesh a mesh (.stl, .obj)",
    )
    export.add_argument("--mesh", action="store_true", help="write every solid of the scenario as one mesh")
    imp = sub.add_parser("import", help="a scenario from a mesh or URDF environment (surfaces found automatically)")
    imp.add_argument("file", type=Path, help="an .urdf, .stl, .obj or .dae file (metres, z up)")
    imp.add_argument(
        "--start",
        default=None,
        help="start root x,y[,yaw] (m, m, deg; --start=-0.3,0 for a negative x; default: the lowest-x support)",
    )
    imp.add_argument("--goal", default=None, help="goal root x,y[,yaw] (m, m, deg; default: the highest-x support)")
    imp.add_argument("--mu", type=positive_float, default=0.5, help="friction of the surfaces (default 0.5)")
    imp.add_argument("--e-max", type=non_negative_float, default=None, help="suggested e_max, N (default none)")
    imp.add_argument("--scale", type=positive_float, default=1.0, help="factor on the file's coordinates (0.001: mm)")
    imp.add_argument("--walls", action="store_true", help="keep vertical faces as hand contacts")
    imp.add_argument(
        "--hand-policy", choices=HAND_POLICIES, default=None, help="suggested hand policy (default: the planner's)"
    )
    imp.add_argument(
        "--hazard-deg", type=non_negative_float, default=None, help="a foot on a face steeper than this is on a hazard"
    )
    imp.add_argument(
        "--root-height", type=positive_float, default=0.9, help="start and goal above their support, m (0.9)"
    )
    imp.add_argument("--margin", type=non_negative_float, default=None, help="shrink each surface by this, m (0)")
    imp.add_argument("--min-area", type=non_negative_float, default=None, help="drop smaller surfaces, m^2 (0.005)")
    imp.add_argument("--max-inclination", type=non_negative_float, default=None, help="steepest support face, deg (50)")
    imp.add_argument("-o", "--output", type=Path, required=True, help="scenario file to write (.json)")
    imp.add_argument("--picture", type=Path, default=None, help="top view of the surfaces (default <output>_top.png)")
    sub.add_parser("schema", help="print the JSON Schema of scenario files (for editors and validators)")
    args = parser.parse_args(argv)
    if args.command == "schema":
        import json

        from .model import SCENARIO_FORMAT

        print(json.dumps(SCENARIO_FORMAT.schema(), indent=1))
        return 0
    if args.command in ("export", "import"):
        check_output(args.output, "-o")
    if args.command == "import":
        return _import(args)
    if args.command == "show":
        check_output(args.out, "--out", directory=True)
    if args.command == "list":
        for name in BUILTINS:
            s = load(name)
            print(f"{name:18s} {len(s.surfaces):3d} surfaces  {s.description}")
        return 0
    scenario = load(args.name, seed=args.seed)
    if args.command == "export":
        if args.mesh:
            from .importer import export_mesh

            print(f"wrote {export_mesh(scenario, args.output)}")
        else:
            print(f"wrote {scenario.save(args.output)}")
        return 0
    print(f"{scenario.name}: {scenario.description}")
    print(f"start {scenario.start.position} yaw {scenario.start.yaw_deg} deg; goal {scenario.goal.position}")
    given = scenario.parameters
    shown = (f"{k} {given[k]!r}" if k in given else f"{k} {v!r} (default)" for k, v in PARAMETER_DEFAULTS.items())
    print("parameters: " + ", ".join(shown))
    for m in scenario.meshes:
        lo, hi = m.bounds()
        print(
            f"mesh {m.label}: {m.file or 'inline'}, {len(m.faces)} triangles, {len(m.surfaces)} surfaces, "
            f"x {lo[0]:.2f}..{hi[0]:.2f}, y {lo[1]:.2f}..{hi[1]:.2f}, z {lo[2]:.2f}..{hi[2]:.2f} m"
        )
    surface_table(scenario.surfaces)
    print(f"wrote {top_view(scenario, args.out / f'{safe_file_name(scenario.name)}_top.png')}")
    return 0


def surface_table(surfaces) -> None:
    """Print one row per surface (label, kind, inclination, area, top centre, friction) and
    the counts by kind."""
    print(f"{'label':18s} {'kind':9s} {'incl[deg]':>9s} {'area[m2]':>9s} {'top centre (m)':>24s} {'mu':>5s}")
    for s in surfaces:
        c = s.top_center
        print(
            f"{s.label:18s} {s.kind:9s} {s.inclination_deg:9.2f} {s.area:9.3f} "
            f"({c[0]:6.2f}, {c[1]:6.2f}, {c[2]:6.3f}) {s.mu:5.2f}"
        )
    kinds: dict[str, int] = {}
    for s in surfaces:
        kinds[s.kind] = kinds.get(s.kind, 0) + 1
    total = sum(s.area for s in surfaces)
    print(f"{len(surfaces)} surfaces ({', '.join(f'{n} {k}' for k, n in kinds.items())}), {total:.2f} m^2 in all")


def _import(args) -> int:
    import time

    from .extract import Extraction
    from .importer import import_scene

    given = {"margin": args.margin, "min_area": args.min_area, "max_inclination_deg": args.max_inclination}
    options = Extraction(walls=args.walls, **{k: v for k, v in given.items() if v is not None})
    out = args.output.resolve()
    try:
        reference = os.path.relpath(args.file.resolve(), out.parent)
    except ValueError:  # another drive
        reference = str(args.file.resolve())
    t0 = time.perf_counter()
    scenario = import_scene(
        args.file,
        start=args.start,
        goal=args.goal,
        mu=args.mu,
        e_max=args.e_max,
        scale=args.scale,
        extraction=options,
        reference=reference,
        root_height=args.root_height,
    )
    suggested = {"hand_policy": args.hand_policy, "hazard_deg": args.hazard_deg}
    if any(v is not None for v in suggested.values()):
        params = {**scenario.parameters, **{k: v for k, v in suggested.items() if v is not None}}
        scenario = dataclasses.replace(scenario, parameters=params)
    seconds = time.perf_counter() - t0
    picture = args.picture or args.output.with_name(f"{args.output.stem}_top.png")
    mesh = scenario.meshes[0]
    print(f"{args.file}: {len(mesh.faces)} triangles, {len(scenario.surfaces)} surfaces in {seconds:.2f} s")
    surface_table(scenario.surfaces)
    print(
        f"start {tuple(round(v, 3) for v in scenario.start.position)}, goal "
        f"{tuple(round(v, 3) for v in scenario.goal.position)} (on the support under them)"
    )
    print(f"wrote {scenario.save(args.output)}")
    print(f"wrote {top_view(scenario, picture)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
