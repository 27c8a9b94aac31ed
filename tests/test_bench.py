"""The benchmark commands (small runs) and the exact ground truth of Test 1."""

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
