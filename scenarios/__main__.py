"""``python -m scenarios list | show NAME [--seed S] [--out DIR] | export NAME -o FILE | schema``."""

from __future__ import annotations

from pathlib import Path

from equilibrium.cli import Parser, at_least, check_output, run, safe_file_name
from scenarios.files import save_figure_atomic
from scenarios.model import PARAMETER_DEFAULTS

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
        if s.kind in ("block", "step", "landing", "handrail"):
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
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{scenario.name}: {scenario.description}", fontsize=8)
    return save_figure_atomic(fig, path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    from .builtin import BUILTINS, load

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
    export.add_argument("-o", "--output", type=Path, required=True, help="scenario file to write (.json)")
    sub.add_parser("schema", help="print the JSON Schema of scenario files (for editors and validators)")
    args = parser.parse_args(argv)
    if args.command == "schema":
        import json

        from .model import SCENARIO_FORMAT

        print(json.dumps(SCENARIO_FORMAT.schema(), indent=1))
        return 0
    if args.command == "export":
        check_output(args.output, "-o")
    if args.command == "show":
        check_output(args.out, "--out", directory=True)
    if args.command == "list":
        for name in BUILTINS:
            s = load(name)
            print(f"{name:13s} {len(s.surfaces):3d} surfaces  {s.description}")
        return 0
    scenario = load(args.name, seed=args.seed)
    if args.command == "export":
        print(f"wrote {scenario.save(args.output)}")
        return 0
    print(f"{scenario.name}: {scenario.description}")
    print(f"start {scenario.start.position} yaw {scenario.start.yaw_deg} deg; goal {scenario.goal.position}")
    given = scenario.parameters
    shown = (f"{k} {given[k]!r}" if k in given else f"{k} {v!r} (default)" for k, v in PARAMETER_DEFAULTS.items())
    print("parameters: " + ", ".join(shown))
    print(f"{'label':13s} {'kind':9s} {'incl[deg]':>9s} {'top centre (m)':>24s} {'mu':>5s}")
    for s in scenario.surfaces:
        c = s.top_center
        print(f"{s.label:13s} {s.kind:9s} {s.inclination_deg:9.2f} ({c[0]:6.2f}, {c[1]:6.2f}, {c[2]:6.3f}) {s.mu:5.2f}")
    print(f"wrote {top_view(scenario, args.out / f'{safe_file_name(scenario.name)}_top.png')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
