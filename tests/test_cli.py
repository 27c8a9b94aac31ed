"""The documented commands run and print what they promise."""

import subprocess
import sys

import pytest


def run(*args, cwd=None):
    out = subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, cwd=cwd, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_equilibrium_demo(tmp_path):
    out = run("equilibrium", "demo", "--out", str(tmp_path))
    assert "socp" in out and "ipr" in out
    assert (tmp_path / "support_regions.png").stat().st_size > 10_000


def test_equilibrium_compile_loads_every_kernel():
    out = run("equilibrium", "compile")
    assert out.startswith("kernels ready (") and out.rstrip().endswith(" s)")


def test_robots_info():
    out = run("robots", "info")
    assert "mass 58.0" in out and "height 1.53" in out or "height 1.54" in out
    for limb in ("left_leg", "right_leg", "left_arm", "right_arm"):
        assert limb in out


def test_scenarios_list_and_show(tmp_path):
    assert "rubble" in run("scenarios", "list") and "stairs" in run("scenarios", "list")
    out = run("scenarios", "show", "rubble", "--seed", "2", "--out", str(tmp_path))
    assert "block_4_1" in out
    assert (tmp_path / "rubble_top.png").stat().st_size > 10_000
    run("scenarios", "export", "stairs", "-o", str(tmp_path / "stairs.json"))
    assert "handrail" in run("scenarios", "show", str(tmp_path / "stairs.json"), "--out", str(tmp_path))


# every command line of the project, with an output that a reader may cut short
PIPED = [
    ("scenarios", "list"),
    ("scenarios", "show", "rubble"),
    ("scenarios", "schema"),
    ("robots", "list"),
    ("robots", "info"),
    ("equilibrium", "--help"),
    ("planner", "--help"),
    ("planner", "plan", "--help"),
    ("equilibrium.bench", "--help"),
]


@pytest.mark.parametrize("args", PIPED, ids=["-".join(a) for a in PIPED])
def test_a_closed_pipe_ends_the_command_quietly(args, tmp_path):
    """``cmd | head`` where head has gone before the command writes: no message, exit 141
    (128 + SIGPIPE) or 0, never a traceback or 'error: [Errno 32] Broken pipe'."""
    import os

    read, write = os.pipe()
    os.close(read)  # the reader is gone before the command starts: every write fails
    try:
        out = subprocess.run(
            [sys.executable, "-m", *args], stdout=write, stderr=subprocess.PIPE, text=True, cwd=tmp_path, timeout=300
        )
    finally:
        os.close(write)
    assert out.returncode in (0, 141), (out.returncode, out.stderr)
    assert out.stderr == "", out.stderr


def _parsers():
    """The argument parser of every command line, captured as it parses (``main([])``)."""
    import argparse
    import importlib

    from equilibrium.cli import Parser

    class Captured(Exception):
        pass

    out = {}
    original = Parser.parse_args

    def capture(self, args=None, namespace=None):
        out[self.prog] = self
        raise Captured

    Parser.parse_args = capture
    try:
        for module in ("equilibrium", "planner", "scenarios", "robots", "equilibrium.bench"):
            with pytest.raises(Captured):
                importlib.import_module(f"{module}.__main__").main([])
    finally:
        Parser.parse_args = original

    def walk(parser, where):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    yield from walk(sub, f"{where} {name}")
            elif not isinstance(action, argparse._HelpAction):
                yield where, action

    return [x for prog, parser in out.items() for x in walk(parser, prog)]


def test_every_argument_and_option_has_help():
    actions = _parsers()
    assert len(actions) > 60  # every command's options were reached
    missing = [(where, a.option_strings or a.dest) for where, a in actions if not a.help]
    assert not missing, missing


def test_seeds_have_one_syntax_and_output_defaults_are_documented():
    actions = _parsers()
    seeds = [(where, a.help) for where, a in actions if "--seeds" in a.option_strings]
    assert len(seeds) == 4 and all("N (that seed), A-B (inclusive)" in h for _, h in seeds), seeds
    outs = [(where, a.help, a.required) for where, a in actions if {"--out", "-o", "--output"} & set(a.option_strings)]
    assert len(outs) >= 10 and all("default" in h or required for _, h, required in outs), outs


def test_the_options_say_that_states_count_from_0():
    helps = {tuple(a.option_strings): a.help for _, a in _parsers() if a.option_strings}
    assert "from 0 (the start)" in helps[("--state",)]
    assert "from 0 (the start)" in helps[("--states",)]
