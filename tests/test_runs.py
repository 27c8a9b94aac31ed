"""Runs of many plans (``planner test3``, ``planner survey``): one bad job ends no run."""

from planner.survey import _row
from planner.test3 import plan_metrics, run_jobs


def test_a_worker_exception_becomes_a_crashed_row():
    jobs = [("turn", 0, "no_such_method", 0.0), ("turn", 0, "sv", 10.0)]
    (name, seed, e, doc, secs, checked), good = run_jobs(jobs, 1)
    assert (name, seed, e, checked) == ("turn", 0, 0.0, False)
    assert doc["status"] == "crashed" and "no_such_method" in doc["reason"] and doc["states"] == []
    assert good[3]["status"] == "success" and good[5] is True  # the next job ran, and checks
    metrics = plan_metrics(doc)  # the tables take the row like any failure
    assert metrics["success"] is False and metrics["states"] == 0
    row = _row([(name, seed, e, doc, secs, checked)], {"left_arm", "right_arm"})
    assert row["success"] == 0 and row["reasons"] and "no_such_method" in row["reasons"][0]
