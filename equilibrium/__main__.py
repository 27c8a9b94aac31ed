"""Command line: ``python -m equilibrium demo [--out DIR] [--e-max N] [--generators M]`` and ``compile``."""

from __future__ import annotations

from pathlib import Path

from .cli import Parser, at_least, check_output, non_negative_float, run

PROG = "python -m equilibrium"


def main(argv: list[str] | None = None) -> int:
    parser = Parser(prog=PROG, description="Robust static-equilibrium tests (--debug: tracebacks)")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="every method on a built-in biped stance: verdict table and PNG")
    demo.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    demo.add_argument("--e-max", type=non_negative_float, default=10.0, help="robust force-error bound, N (default 10)")
    demo.add_argument(
        "--generators", type=at_least(3), default=4, help="generators per friction cone, >= 3 (default 4)"
    )
    sub.add_parser(
        "compile", help="compile (once per checkout) or load every numba kernel now, and say how long it took"
    )
    args = parser.parse_args(argv)
    if args.command == "compile":
        from .warmup import warm_up

        print(f"kernels ready ({warm_up():.1f} s)")
        return 0
    check_output(args.out, "--out", directory=True)
    if args.command == "demo":
        from .demo import run

        path = run(args.out, e_max=args.e_max, generators=args.generators)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
