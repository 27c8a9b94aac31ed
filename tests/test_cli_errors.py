"""Command-line mistakes: one line on stderr naming the problem, exit 2, no traceback, no file.

And Ctrl-C: one line, exit 130, no partial file.
"""

import json
import signal
import subprocess
import sys
import time

import pytest
from conftest import default_sigint


def cli(*args, cwd=None, timeout=300):
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def one_line_error(out, *words):
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2, out.stderr
    assert len(lines) == 1, out.stderr
    assert "Traceback" not in out.stderr and "error:" in lines[0]
    for w in words:
        assert w in lines[0], lines[0]


@pytest.fixture(scope="module")
def bad_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    (d / "binary.json").write_bytes(bytes(range(256)))
    (d / "folder").mkdir()
    (d / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    (d / "broken.json").write_text("{not json")
    return d


@pytest.mark.parametrize(
    "args, words",
    [
        (["planner", "plan", "{d}/missing.json"], ["no such file"]),
        (["planner", "plan", "{d}/binary.json"], ["not a text"]),
        (["planner", "plan", "{d}/folder"], ["is a directory"]),
        (["planner", "plan", "{d}/deep.json"], ["nested too deeply"]),
        (["planner", "plan", "{d}/broken.json"], ["not valid JSON"]),
        (["planner", "plan", "rubble", "--seed", "-1"], ["--seed", ">= 0"]),
        (["planner", "plan", "rubble", "--method", "nope"], ["unknown method", "sv"]),
        (["planner", "plan", "rubble", "--e-max", "-3"], ["--e-max"]),
        (["planner", "plan", "rubble", "-o", "{d}/folder"], ["-o", "is a directory"]),
        (["planner", "plan", "rubble", "-o", "{d}/binary.json/x.json"], ["-o", "not a directory"]),
        (["planner", "check", "{d}/binary.json"], ["not a text"]),
        (["planner", "check", "{d}/deep.json"], ["nested too deeply"]),
        (["planner", "view", "{d}/missing.json"], ["no such file"]),
        (["planner", "view", "{d}/missing.json", "--png", "{d}/folder"], ["--png", "is a directory"]),
        (["planner", "test3", "--seeds", "3-1"], ["--seeds", "empty"]),
        (["planner", "test3", "--seeds", "-2"], ["--seeds", "expected integers"]),
        (["equilibrium", "demo", "--generators", "2"], ["--generators", ">= 3"]),
        (["scenarios", "show", "nope"], ["unknown scenario"]),
        (["equilibrium.bench", "test1", "--configs", "0"], ["--configs"]),
    ],
)
def test_mistake_gives_one_line_and_exit_2(bad_files, tmp_path, args, words):
    out = cli(*[a.format(d=bad_files) for a in args], cwd=tmp_path)
    one_line_error(out, *words)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_debug_keeps_the_traceback(bad_files):
    out = cli("planner", "plan", str(bad_files / "binary.json"), "--debug")
    assert out.returncode != 0 and "Traceback" in out.stderr


def test_a_scenario_name_never_leaves_the_output_folder(tmp_path):
    doc = json.loads(
        cli("scenarios", "export", "stairs", "-o", str(tmp_path / "s.json")).stdout
        and (tmp_path / "s.json").read_text()
    )
    doc["name"] = "../../escaped"
    doc["goal"]["position"][2] += 10.0  # fails fast: no surface at the goal's height
    (tmp_path / "s.json").write_text(json.dumps(doc))
    work = tmp_path / "work" / "deeper"
    work.mkdir(parents=True)
    out = cli("planner", "plan", str(tmp_path / "s.json"), cwd=work)
    assert out.returncode == 1, out.stderr  # a failure result, not a crash
    assert (work / "out" / "escaped_plan.json").exists()
    assert not (tmp_path / "escaped_plan.json").exists() and not (tmp_path / "work" / "escaped_plan.json").exists()


@pytest.mark.slow
def test_a_plan_without_states_is_written_checked_and_refused_by_view(tmp_path):
    doc = json.loads(
        (cli("scenarios", "export", "rubble", "-o", str(tmp_path / "s.json")), (tmp_path / "s.json").read_text())[1]
    )
    doc["goal"]["position"] = [40.0, 0.0, 0.9265]  # nothing under the goal
    (tmp_path / "s.json").write_text(json.dumps(doc))
    out = cli("planner", "plan", str(tmp_path / "s.json"), "-o", str(tmp_path / "p.json"))
    assert out.returncode == 1 and "no support surface under it" in out.stdout, out.stderr
    check = cli("planner", "check", str(tmp_path / "p.json"))
    assert check.returncode == 1 and "plan status is 'failure'" in check.stdout
    one_line_error(cli("planner", "view", str(tmp_path / "p.json"), "--png", str(tmp_path / "x.png")), "no states")


def test_ctrl_c_exits_130_with_one_line_and_no_file(tmp_path):
    target = tmp_path / "plan.json"
    proc = subprocess.Popen(
        [sys.executable, "-m", "planner", "plan", "rubble", "-o", str(target)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=default_sigint,
    )
    deadline = time.monotonic() + 120
    line = ""
    while time.monotonic() < deadline:  # wait until the search runs
        line = proc.stderr.readline()
        if line.startswith("key pose") or not line:
            break
    proc.send_signal(signal.SIGINT)
    rest = proc.communicate(timeout=120)[1]
    assert proc.returncode == 130, rest
    assert rest.strip().splitlines()[-1] == "python -m planner: interrupted"
    assert "Traceback" not in rest
    assert not target.exists() and not list(tmp_path.glob(".*.tmp"))
