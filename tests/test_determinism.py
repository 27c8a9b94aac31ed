"""Same seed, same plan: ``planner plan`` in three fresh processes gives the same file.

Only the wall-clock fields (``stats.seconds``, ``stats.timers``, ``stats.key_pose_seconds``)
may differ; every decision, configuration and measure must be bitwise identical. (Before
the IK's QP answers were polished, proxsuite returned different last bits for identical
inputs in different processes, and plans branched on them.)
"""

import json
import subprocess
import sys

import pytest

TIMING = ("seconds", "timers", "key_pose_seconds")


def _plan(tmp_path, scenario, extra, i):
    out = tmp_path / f"{scenario}_{i}.json"
    cmd = [sys.executable, "-m", "planner", "plan", scenario, "--seed", "0", *extra, "-o", str(out)]
    return out, subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize(
    "scenario, robust",
    [
        ("rubble", True),
        pytest.param("rubble", False, marks=pytest.mark.slow),
        pytest.param("stairs", True, marks=pytest.mark.slow),
        pytest.param("stairs", False, marks=pytest.mark.slow),
    ],
    ids=["robust-rubble", "nominal-rubble", "robust-stairs", "nominal-stairs"],
)
def test_three_fresh_processes_give_the_same_plan(tmp_path, scenario, robust):
    extra = [] if robust else ["--e-max", "0"]
    runs = [_plan(tmp_path, scenario, extra, i) for i in range(3)]
    plans = []
    for out, proc in runs:
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err[-2000:]
        plan = json.loads(out.read_text())
        for key in TIMING:
            plan["stats"].pop(key, None)
        plans.append(plan)
    assert plans[0]["states"], "an empty plan proves nothing"
    for other in plans[1:]:
        assert other == plans[0]
