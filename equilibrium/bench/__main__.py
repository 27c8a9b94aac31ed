"""``python -m equilibrium.bench test1|test2 [--configs N] [--seed S] [--out DIR] [--quick]``."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from ..cli import Parser, at_least, check_output, run
from .library import reexec_with_library_path

PROG = "python -m equilibrium.bench"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = Parser(prog=PROG, description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    for name, what, configs in (
        ("test1", "Table I and Fig. 4: quasi-flat biped configurations on a 1 cm CoM grid", 1000),
        ("test2", "Fig. 5 and Fig. 6: new contacts + 1-100 CoM tests, against hpp-centroidal-dynamics", 100),
    ):
        p = sub.add_parser(name, help=what, description=what)
        p.add_argument(
            "--configs",
            type=at_least(1),
            default=configs,
            help=f"random configurations (default {configs}" + (" per number of contacts)" if name == "test2" else ")"),
        )
        p.add_argument("--seed", type=at_least(0), default=0, help="random seed (default 0)")
        p.add_argument(
            "--out", type=Path, default=Path("out/bench"), help="folder for JSON/CSV/PNG (default out/bench)"
        )
        p.add_argument("--quick", action="store_true", help="a small run (about a minute)")
        if name == "test2":
            p.add_argument("--per-com", action="store_true", help="time our methods with one is_stable call per CoM")
    args = parser.parse_args(argv)
    check_output(args.out, "--out", directory=True)
    reexec_with_library_path(argv)
    t0 = time.monotonic()
    if args.command == "test2":
        from . import test2

        configs = min(args.configs, 12) if args.quick else args.configs
        result = test2.run(test2.Test2Options(configs=configs, seed=args.seed, per_com=args.per_com))
        summary = test2.summarise(result)
        print(test2.tables(result, summary))
        paths = test2.save(result, summary, args.out) + test2.figures(result, summary, args.out)
    else:
        from . import test1

        configs = min(args.configs, 20) if args.quick else args.configs
        result = test1.run(test1.Test1Options(configs=configs, seed=args.seed))
        print(test1.table(result))
        paths = test1.save(result, args.out) + test1.figures(result, args.out)
    print(f"\nwrote {', '.join(str(p) for p in paths)}  ({time.monotonic() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(run(main, None, PROG))
