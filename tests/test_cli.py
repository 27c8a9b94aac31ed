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
