"""The benchmark commands (small runs) and the exact ground truth of Test 1."""

import argparse
import json
import subprocess
import sys

import numpy as np
import pytest

import equilibrium as eq
from equilibrium.bench import test1
from equilibrium.bench.sampling import MU, feet
from equilibrium.polygon import contains, convex_hull


def test_exact_region_of_flat_coplanar_feet_is_the_hull_of_the_points():
    foot = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])
    points = np.vstack([foot + [0.0, 0.15, 0.1], foot + [0.2, -0.15, 0.1]])
    normals = np.tile([0.0, 0.0, 1.0], (8, 1))
    grid, truth, _ = test1.exact_region(points, normals)
    hull = convex_hull(points[:, :2])
    inside = contains(hull, grid[:, :2], 1e-9)
    clear = np.abs(eq.polygon.signed_distance(hull, grid[:, :2])) > 1e-6  # grid points on the border aside
    assert truth.sum() > 100
    np.testing.assert_array_equal(truth[clear], inside[clear])


def test_exact_region_brackets_with_socp_on_tilted_feet():
    rng = np.random.default_rng(3)
    points, normals = feet(rng, 2, test1.MAX_TILT)
    grid, truth, decided = test1.exact_region(points, normals)
    socp = eq.make_test("socp", eq.ContactSet(points, normals, MU), mass=test1.MASS)
    sample = rng.choice(len(grid), size=60, replace=False)
    np.testing.assert_array_equal(truth[sample], socp.are_stable(grid[sample]))


def _run(tmp_path, *args):
    out = subprocess.run(
        [sys.executable, "-m", "equilibrium.bench", *args, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout


def test_test1_command_writes_table_json_and_figure(tmp_path):
    stdout = _run(tmp_path, "test1", "--configs", "3", "--seed", "4")
    assert "Table I" in stdout and "PP8" in stdout
    data = json.loads((tmp_path / "test1.json").read_text())
    s = data["summary"]
    assert (tmp_path / "test1_fig4.png").stat().st_size > 10_000
    for label in ("QF", "PP4", "PP8", "IPR8", "SV8"):
        assert 0.0 <= s[label]["mean_fn_pct"] <= s[label]["max_fn_pct"] <= 100.0
        assert s[label]["false_positive_points"] <= 3  # every method is conservative (grid points on borders aside)
    assert abs(s["SV8"]["mean_fn_pct"] - s["PP8"]["mean_fn_pct"]) < 0.2  # both exact for 8 generators


@pytest.mark.slow
def test_test2_command_writes_tables_json_csv_and_figures(tmp_path):
    stdout = _run(tmp_path, "test2", "--configs", "1", "--seed", "2")
    assert "Fig. 5" in stdout and "Fig. 6" in stdout
    data = json.loads((tmp_path / "test2.json").read_text())
    times = data["result"]["times"]
    assert set(times) == {"2/4", "2/8", "4/4", "4/8"}
    for group in times.values():
        for method in ("lp", "pp", "ip", "ipr", "sv", "oneshot"):
            assert all(len(v) == 1 and v[0] > 0 for v in group[method].values())
    counts = data["summary"]["lp_counts"]
    assert all(c["ipr"] >= 1 and c["ip"] >= 1 for c in counts.values())
    assert (tmp_path / "test2_fig5.csv").read_text().startswith("group,method,k,mean_ms,median_ms")
    assert (tmp_path / "test2_fig5.png").exists() and (tmp_path / "test2_fig6.png").exists()
    assert (tmp_path / "test2_ip_ipr.png").exists()
    tables = (tmp_path / "test2.md").read_text()
    assert tables.count("| 2 / 4 |") == 5 + ("agreement" in data["summary"])  # 3 k rows, then one per table
    for cell in data["summary"]["ip_vs_ipr"].values():  # IPR against IP, both on the compiled simplex
        assert cell["time_ratio"] > 0 and cell["lp_time_ratio"] > 0 and 0 < cell["ip_lp_share"] <= 1
    lp_seconds = data["result"]["lp_seconds"]
    assert all(v[0] > 0 for g in lp_seconds.values() for m in g.values() for v in m.values())
    if "agreement" in data["summary"]:  # the library is installed (the bench extra)
        assert all(a["lp_vs_DLP_mismatches"] == 0 for a in data["summary"]["agreement"].values())
        assert all(a["oneshot_vs_lp_mismatches"] == 0 for a in data["summary"]["agreement"].values())


def _fake_result(scale: dict, configs: int = 3) -> dict:
    """A Test 2 result whose times are known: method ``meth`` takes ``scale[meth]`` ms on
    every configuration and k, times (1, 2, 3, ...) per configuration (so the per-configuration
    ratios are exact), its verdicts all stable."""
    from equilibrium.bench import test2

    k_values = list(test2.K_VALUES)
    per_cfg = np.arange(1, configs + 1, dtype=float)
    times = {
        f"{n}/{m}": {meth: {str(k): list(1e-3 * s * per_cfg) for k in k_values} for meth, s in scale.items()}
        for n, m in test2.GROUPS
    }
    ones = [[1] * 100 for _ in range(configs)]
    verdicts = {
        f"{n}/{m}": {"lp": ones, "oneshot": ones, "DLP": ones, "PP": ones, "robustness": [[5.0] * 100] * configs}
        for n, m in test2.GROUPS
    }
    lps = {g: {meth: {str(k): [3] * configs for k in k_values} for meth in ("ip", "ipr")} for g in times}
    return {"k_values": k_values, "times": times, "lp_counts": lps, "verdicts": verdicts}


def test_the_speed_ratios_of_both_paths_are_computed_from_the_times():
    """By construction: the library's fastest (PP, 2 ms) over the lean path (0.25 ms) is 8x,
    over the object path's fastest (sv, 0.5 ms) 4x, in every cell; across seeds, min /
    median / max of the per-seed ratios."""
    from equilibrium.bench import test2

    base = {"lp": 0.8, "pp": 0.6, "ip": 3.0, "ipr": 2.0, "sv": 0.5, "oneshot": 0.25, "DLP": 2.5, "PP": 2.0}
    summary = test2.summarise(_fake_result(base))
    for cell in summary["cells"].values():
        assert cell["fastest_library"] == "PP" and cell["fastest_object"] == "sv" and cell["fastest_ours"] == "oneshot"
        assert cell["ratio_lean"] == pytest.approx(8.0) and cell["ratio_object"] == pytest.approx(4.0)
        assert cell["ratio"] == pytest.approx(8.0)  # the fastest of ours is the lean path here
    ours = set(test2.OURS)
    slower = {m: v * (2.0 if m in ours else 1.0) for m, v in base.items()}  # another seed: ours half as fast
    faster = {m: v * (0.8 if m in ours else 1.0) for m, v in base.items()}
    sp = test2.spread({0: summary, 1: test2.summarise(_fake_result(slower)), 2: test2.summarise(_fake_result(faster))})
    assert sp["seeds"] == [0, 1, 2]
    for row in sp["cells"].values():
        assert (row["lean"]["min"], row["lean"]["median"], row["lean"]["max"]) == pytest.approx((4.0, 8.0, 10.0))
        assert (row["object"]["min"], row["object"]["median"], row["object"]["max"]) == pytest.approx((2.0, 4.0, 5.0))
        assert row["lean"]["per_seed"] == pytest.approx({0: 8.0, 1: 4.0, 2: 10.0})
    table = test2.spread_table(sp)
    assert "| 2 / 4 | 1 | 4.0 / 8.0 / 10.0x | 2.0 / 4.0 / 5.0x |" in table
    with pytest.raises(ValueError, match="at least one seed"):
        test2.spread({})
    no_library = {m: v for m, v in base.items() if m not in ("DLP", "PP")}
    with pytest.raises(ValueError, match="no library columns"):
        test2.spread({0: test2.summarise(_fake_result(no_library))})


def test_the_bench_takes_a_list_of_seeds_and_refuses_a_bad_one():
    from equilibrium.cli import seed_list

    assert seed_list("0,1,2") == seed_list("0-2") == (0, 1, 2)  # the planner's seed syntax
    assert seed_list("5,0-1,1") == (5, 0, 1)
    for bad in ("0,,1", "a", "3-1", "-1", ""):
        with pytest.raises(argparse.ArgumentTypeError):
            seed_list(bad)
