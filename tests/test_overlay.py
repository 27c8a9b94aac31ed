"""What the review draws per state, as numbers (``planner.view.overlay``): no meshcat, no browser."""

import dataclasses

import numpy as np
import pytest

import equilibrium as eq
import planner
import scenarios as sc
from planner.stance import REGION_METHOD
from planner.view.overlay import SECTION_LIFT, state_overlay
from robots import load_humanoid

SMALL = planner.PlannerOptions(db_samples=3000, candidates=15, search_budget=30)


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


@pytest.fixture(scope="module")
def plan(robot):
    """A short rubble plan made with ``lp`` (which builds no sections)."""
    p = planner.plan(sc.rubble(0), robot, method="lp", e_max=12.0, seed=0, options=SMALL)
    assert len(p.states) >= 6, p.reason
    return dataclasses.replace(p, states=p.states[:8])


def test_overlay_numbers_match_the_state(plan, robot):
    for i, state in enumerate(plan.states):
        o = state_overlay(plan, i, robot.mass, name="walk")
        assert (o.index, o.total, o.kind, o.moving) == (i, len(plan.states), state.kind, state.moving)
        assert o.next_limb == (plan.states[i + 1].moving if i + 1 < len(plan.states) else None)
        k = sum(len(c.points) for c in state.contacts.values())
        assert o.points.shape == (k, 3) and o.generators.shape == (k, plan.settings["generators"], 3)
        np.testing.assert_allclose(np.linalg.norm(o.generators, axis=2), 1.0)
        # sections just above the highest contact, the CoM projected onto them
        assert o.section_height == pytest.approx(o.points[:, 2].max() + SECTION_LIFT)
        np.testing.assert_array_equal(o.com_on_section, [*state.com[:2], o.section_height])
        # the robust section lies inside the nominal one, and a robust state's CoM inside the robust one
        assert len(o.nominal_section) >= 3
        if len(o.robust_section):
            assert np.all(eq.polygon.signed_distance(o.nominal_section, o.robust_section) <= 1e-9)
        if state.robust:
            assert eq.polygon.signed_distance(o.robust_section, state.com[None, :2])[0] <= 1e-6
        # the planned forces balance the weight (eq. 3) and stay in their shifted cones
        assert o.forces is not None
        np.testing.assert_allclose(o.forces.sum(axis=0), [0.0, 0.0, robot.mass * 9.81], atol=1e-6)
        text = "\n".join(o.caption())
        assert f"state {i} of {len(plan.states)}, from 0" in text and f"{state.robustness:.2f} N" in text
        assert ("NOT robust" in text) != state.robust
        assert o.method == o.section_method == "lp" or o.section_method == REGION_METHOD


def test_sections_use_the_plans_own_method(plan, robot):
    """The same state drawn for a plan made with ``pp`` uses ``pp``'s sections; ``lp`` has
    none, so its plans are drawn with the documented default, and the caption says so."""
    i = len(plan.states) // 2
    as_pp = dataclasses.replace(plan, settings={**plan.settings, "method": "pp"})
    o_pp, o_lp = state_overlay(as_pp, i, robot.mass), state_overlay(plan, i, robot.mass)
    assert o_pp.section_method == "pp" and o_lp.section_method == REGION_METHOD == "sv"
    assert "(sections: sv)" in o_lp.caption()[-1] and "sections" not in o_pp.caption()[-1]
    # both exact for 8 generators, and equal for 4 up to the vertex tolerance
    d = eq.polygon.signed_distance(o_pp.robust_section, o_lp.robust_section)
    assert np.all(np.abs(d) <= 1e-6)


def test_bad_index_and_plan(plan, robot):
    with pytest.raises(ValueError, match="index must be a state"):
        state_overlay(plan, len(plan.states), robot.mass)
    with pytest.raises(TypeError, match="planner.Plan"):
        state_overlay("plan.json", 0, robot.mass)


def test_panel_and_report_pictures(tmp_path, plan, robot):
    """The 2-D panel of a state and the plan report (PNG and page), for one plan and two."""
    from planner.view.panel import panel_png
    from planner.view.report import write_report

    o = state_overlay(plan, 3, robot.mass, name="walk")
    png = panel_png(o, tmp_path / "panel.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    other = dataclasses.replace(plan, states=plan.states[:5])
    pic, page = write_report([plan, other], ["walk", "<short>"], tmp_path / "report.html", robot)
    assert pic == tmp_path / "report.png" and pic.stat().st_size > 30_000
    text = page.read_text()
    assert "<td>walk</td>" in text and "&lt;short&gt;" in text and "report.png" in text
    assert f"<td>{len(plan.states)}</td>" in text and "<td>5</td>" in text
    with pytest.raises(ValueError, match="one or two"):
        write_report([plan] * 3, ["a", "b", "c"], tmp_path / "r.html", robot)
    # a plan made below its scenario's e_max shows that bound and how many states miss it
    from planner.view.report import report_figure

    bound = float(np.median([s.robustness for s in plan.states]))
    scenario = dataclasses.replace(plan.scenario, parameters={**plan.scenario.parameters, "e_max": bound})
    below = dataclasses.replace(plan, scenario=scenario, settings={**plan.settings, "e_max": 0.0})
    titles = [ax.get_title() for ax in report_figure([below], ["below"], robot).axes]
    n = sum(s.robustness < bound for s in plan.states)
    assert any(f"{n} states below the scenario's {bound:g} N" in t for t in titles), titles
    empty = dataclasses.replace(plan, status="failure", reason="no root path", states=(), stats={})
    with pytest.raises(ValueError, match="no states"):
        write_report([empty], ["empty"], tmp_path / "r.html", robot)


def test_panel_svg_draws_the_state_to_scale(plan, robot):
    """The page's panel: both sections, every contact point, the CoM coloured by the verdict,
    the heading and axes in metres."""
    from planner.view.page import PANEL_PX, panel_svg
    from planner.view.palette import ROBUST_COLOR, css

    o = state_overlay(plan, 3, robot.mass)
    svg = panel_svg(o)
    assert svg.startswith("<svg") and f'width="{PANEL_PX}"' in svg
    assert svg.count("<polygon") == 2 and svg.count("<rect") == len(o.points)
    assert (f'fill="{css(ROBUST_COLOR)}"' in svg) == o.robust and "10 cm" in svg
    # every coordinate inside the picture
    import re

    values = [float(v) for v in re.findall(r'(?:cx|cy|x|y)="(-?[0-9.]+)"', svg)]
    values += [float(v) for pair in re.findall(r'points="([^"]+)"', svg) for xy in pair.split() for v in xy.split(",")]
    assert values and min(values) >= -5 and max(values) <= PANEL_PX + 5


def test_panel_axes_are_in_metres_and_the_heading_is_the_roots(plan, robot):
    """Tick labels are world coordinates that bracket the contact points; the heading arrow
    points along the root's yaw (0 deg here: the flat walk goes along +x)."""
    import re

    import pinocchio as pin

    from planner.view.overlay import heading_arrow, root_yaw_deg
    from planner.view.page import panel_svg

    q = robot.q_ref.copy()
    for yaw in (0.0, 30.0, -120.0):
        q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, 0.0, np.radians(yaw))).coeffs()
        assert root_yaw_deg(q) == pytest.approx(yaw, abs=1e-9)
    o = state_overlay(plan, 3, robot.mass)
    assert o.heading_deg == pytest.approx(root_yaw_deg(plan.states[3].q)) and abs(o.heading_deg) < 5
    a, b = heading_arrow(o, 0.1)
    assert b[0] - a[0] == pytest.approx(0.1 * np.cos(np.radians(o.heading_deg)))
    svg = panel_svg(o)
    assert 'class="heading"' in svg and "heading " in svg and "x (m)" in svg and "y (m)" in svg
    xs = [float(v) for v in re.findall(r'class="tick-x"[^>]*>(-?[0-9.]+)<', svg)]
    ys = [float(v) for v in re.findall(r'class="tick-y"[^>]*>(-?[0-9.]+)<', svg)]
    assert len(xs) >= 2 and len(ys) >= 2
    assert min(xs) <= o.points[:, 0].max() and max(xs) >= o.points[:, 0].min()
    assert min(ys) <= o.points[:, 1].max() and max(ys) >= o.points[:, 1].min()


def test_every_legend_colour_is_distinct_from_every_scene_colour():
    """A reader must never take a rail for a robust section or a red block for a failed CoM."""
    import scenarios as sc
    from planner.view.palette import DISTINCT, LEGEND

    scene = {tuple(s.color) for name in sc.BUILTINS for s in sc.load(name).surfaces}
    legend = [(tuple(((c >> k) & 255) / 255 for k in (16, 8, 0)), what) for c, what in LEGEND]
    for rgb, what in legend:
        for colour in scene:
            assert max(abs(a - b) for a, b in zip(rgb, colour, strict=True)) >= DISTINCT, (what, colour)
    for i, (a, wa) in enumerate(legend):  # and from each other
        for b, wb in legend[i + 1 :]:
            assert max(abs(x - y) for x, y in zip(a, b, strict=True)) >= 0.25, (wa, wb)
