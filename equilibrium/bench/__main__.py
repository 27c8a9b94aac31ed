"""``python -m equilibrium.bench test1|test2 [--configs N] [--seed S] [--out DIR] [--quick]``;
``test2 --seeds 0-2`` runs Test 2 once per seed (each in ``DIR/seed_S``) and reports the
spread of both paths' speed ratios over the seeds (``DIR/test2_seeds.md``)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from ..cli import SEEDS_HELP, Parser, at_least, check_output, run, seed_list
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
            p.add_argument(
                "--seeds",
                type=seed_list,
                default=None,
                help=SEEDS_HELP.format(default="none: --seed")
                + "; one run each, then the spread of the speed ratios over them",
            )
    args = parser.parse_args(argv)
    check_output(args.out, "--out", directory=True)
    reexec_with_library_path(argv)
    t0 = time.monotonic()
    if args.command == "test2":
        from . import test2

        configs = min(args.configs, 12) if args.quick else args.configs
        seeds = args.seeds or (args.seed,)
        summaries, paths = {}, []
        for seed in seeds:
            out = args.out if args.seeds is None else args.out / f"seed_{seed}"
            result = test2.run(test2.Test2Options(configs=configs, seed=seed, per_com=args.per_com))
            summaries[seed] = summary = test2.summarise(result)
            print(f"\n== seed {seed} ==" if args.seeds else "", test2.tables(result, summary), sep="\n")
            paths += test2.save(result, summary, out) + test2.figures(result, summary, out)
        if args.seeds is not None:
            if "agreement" not in summaries[seeds[0]]:
                print("\nno spread of the speed ratios: the library columns were skipped")
            else:
                spread = test2.spread(summaries)
                print("\n" + test2.spread_table(spread))
                paths += test2.save_spread(spread, args.out)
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
