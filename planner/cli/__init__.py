"""The planner's command line, one module per command (``python -m planner COMMAND``).

The only package that ties the planner's core, the review (``planner.view``) and the
applications (sweep, trials, the Test 3 and survey presets) together. Each command module
has ``add_parser(sub)`` and ``run(args) -> exit code``; :func:`main` builds the parser,
checks what every command shares (the method, the output paths, the seeds, which it
parses into ``args.seeds``) before any work, and runs the command. Errors raise;
:func:`equilibrium.cli.run` turns them into one line and an exit code.
"""

from __future__ import annotations

import importlib

from equilibrium.cli import Parser, check_output

from .common import show_progress

PROG = "python -m planner"
#: The commands, in the order of ``--help``; each is the module ``planner.cli.<name>``.
COMMANDS = ("plan", "check", "view", "report", "sweep", "test3", "survey", "trial")


def main(argv: list[str] | None = None) -> int:
    """The command line (errors raise; :func:`equilibrium.cli.run` turns them into exit codes)."""
    parser = Parser(prog=PROG, description="reachability-based contact planner (--debug: tracebacks)")
    sub = parser.add_subparsers(dest="command", required=True)
    modules = {name: importlib.import_module(f"{__name__}.{name}") for name in COMMANDS}
    for module in modules.values():
        module.add_parser(sub)
    args = parser.parse_args(argv)
    show_progress()
    if getattr(args, "method", None) is not None:
        import equilibrium as eq

        if args.method not in eq.available_methods():
            parser.error(
                f"argument --method: unknown method {args.method!r}; available: {', '.join(eq.available_methods())}"
            )
    for option, attr in (("-o", "output"), ("--dump-tests", "dump_tests"), ("--html", "html"), ("--png", "png")):
        if getattr(args, attr, None) is not None:
            check_output(getattr(args, attr), option)
    if args.command in ("test3", "survey", "sweep"):
        from ..lab.sweep.grid import parse_seeds

        args.seeds = parse_seeds(args.seeds)  # parsed once; a bad --seeds is refused before any folder is made
        check_output(args.out, "--out", directory=True)
    return modules[args.command].run(args)
