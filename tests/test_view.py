"""The meshcat review: loopback-only server, static pages, and what a person would see in a
real (headless Chromium) browser."""

import dataclasses
import io
import socket
import urllib.request

import numpy as np
import pytest

import equilibrium as eq
import planner
import planner.__main__
import scenarios as sc
from planner import view
from planner.view import browser
from planner.view.meshcat_server import LocalServer
from robots import load_humanoid


def _listening(port: int) -> list[str]:
    """Local addresses of the LISTEN sockets on ``port`` (from /proc/net/tcp and tcp6)."""
    out = []
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = open(name).read().splitlines()[1:]
        except FileNotFoundError:
            continue
        for line in lines:
            fields = line.split()
            addr, port_hex = fields[1].rsplit(":", 1)
            if int(port_hex, 16) == port and fields[3] == "0A":  # 0A: LISTEN
                out.append(addr)
    return out


def test_server_listens_on_loopback_only_and_stops():
    with LocalServer() as server:
        web_port = int(server.web_url.split(":")[2].split("/")[0])
        zmq_port = int(server.zmq_url.rsplit(":", 1)[1])
        for port in (web_port, zmq_port):
            addrs = _listening(port)
            assert addrs, f"nothing listens on {port}"
            assert all(a == "0100007F" for a in addrs), f"port {port} listens on {addrs} (not only 127.0.0.1)"
        with socket.create_connection(("127.0.0.1", web_port), timeout=5):
            pass
        process = server.process
    assert process.poll() is not None, "the server outlived its session"
    assert not _listening(web_port)


def test_view_options_are_validated():
    with pytest.raises(ValueError, match="frames_per_state"):
        view.ViewOptions(frames_per_state=0)
    with pytest.raises(ValueError, match="force_scale"):
        view.ViewOptions(force_scale=-1.0)
    assert view.state_time(3, view.ViewOptions(fps=10, frames_per_state=5)) == 1.5
    with pytest.raises(ValueError, match="robot_scale: expected a number > 0"):
        view.ViewOptions(robot_scale=0.0)


def test_glyphs_are_scaled_to_the_robot():
    """Glyph sizes are given for a 1.54 m robot: the smaller G1 gets smaller ones."""
    from robots import load_humanoid, load_robot

    talos, g1 = load_humanoid(), load_robot("unitree-g1")
    o = view.ViewOptions()
    assert o.scale(talos) == pytest.approx(1.0, abs=0.01)  # HRP-2's height
    assert o.scale(g1) == pytest.approx(g1.height / 1.54) and 0.8 < o.scale(g1) < 0.9
    assert view.ViewOptions(robot_scale=2.0).scale(g1) == 2.0


@pytest.fixture(scope="module")
def robot():
    return load_humanoid()


@pytest.fixture(scope="module")
def plans(robot):
    """Robust and non-robust rubble plans of one seed, cut to their first 24 states."""
    out = []
    for e_max in (12.0, 0.0):
        p = planner.plan(sc.rubble(0), robot, method="sv", e_max=e_max, seed=0)
        assert p.success, p.reason
        out.append(dataclasses.replace(p, states=p.states[:24]))
    return out


def test_build_rejects_bad_input(robot, plans):
    with pytest.raises(ValueError, match="one or two"):
        view.build(None, plans * 2, robot)
    with pytest.raises(TypeError, match="planner.Plan"):
        with LocalServer() as server:
            view.build(server.visualizer(quiet=True), ["plan.json"], robot)


@pytest.fixture(scope="module")
def page(tmp_path_factory, robot, plans):
    path = tmp_path_factory.mktemp("review") / "review.html"
    view.write_page(plans[:1], robot, path)
    return path


def test_static_page_is_self_contained_and_animated(page):
    html = page.read_text()
    assert html.count("window.__handle(new Uint8Array(buffer))") > 100
    assert "http://" not in html.split("<script>", 2)[2][:2000]  # commands are inline data, no server
    assert page.stat().st_size > 1_000_000  # meshes and animation are embedded


def _png(data: bytes) -> np.ndarray:
    import matplotlib.image

    return matplotlib.image.imread(io.BytesIO(data), format="png")[:, :, :3]


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that differ noticeably between two pictures."""
    return float(np.mean(np.abs(a - b).max(axis=2) > 0.1))


def _near(img: np.ndarray, rgb) -> int:
    return int(np.sum(np.abs(img - np.asarray(rgb)).max(axis=2) < 0.12))


def _section_area(plan, i: int) -> float:
    from planner.stance import contact_set

    st = plan.states[i]
    test = eq.make_test("sv", contact_set(st.contacts), mass=58.045, generators=8, e_max=plan.settings["e_max"])
    xy = test.support_polygon()
    if len(xy) < 3:
        return 0.0
    return 0.5 * abs(float(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1))))


@pytest.mark.slow
@pytest.mark.browser
def test_what_a_person_sees(page, plans):
    with browser.Browser() as b:
        tab = b.open(page)
        # the state from 10 on with the largest robust section (a single support's is hidden under its sole)
        state = max(range(10, len(plans[0].states)), key=lambda i: _section_area(plans[0], i))
        b.seek(tab, view.state_time(state))
        shot = _png(b.capture(tab))
        # the rubble blocks, in their colours (green 0 deg, blue 15 deg, red 20 deg)
        scenario = plans[0].scenario
        colours = {tuple(round(c, 2) for c in s.color) for s in scenario.surfaces if s.kind == "block"}
        assert len(colours) == 3
        for rgb in colours:
            assert _near(shot, rgb) > 300, f"block colour {rgb} not on the picture"
        # the robot is drawn: hiding it changes a good part of the picture
        b.set_visible(tab, "/plans/a/robot", False)
        assert _changed(shot, _png(b.capture(tab))) > 0.005  # about 1.5 % of the pixels here
        b.set_visible(tab, "/plans/a/robot", True)
        # the force arrows and the support regions of the state are drawn (the robot hidden:
        # at the default camera its legs cover most of them)
        b.set_visible(tab, "/plans/a/robot", False)
        bare = _png(b.capture(tab))
        for part in ("forces", "region"):
            b.set_visible(tab, f"/plans/a/states/{state}/{part}", False)
            assert _changed(bare, _png(b.capture(tab))) > 1e-4, part
            b.set_visible(tab, f"/plans/a/states/{state}/{part}", True)
        b.set_visible(tab, "/plans/a/robot", True)
        # seeking the animation to another state gives another picture
        b.seek(tab, view.state_time(20))
        assert _changed(shot, _png(b.capture(tab))) > 0.01
        # the caption names the state on screen, its kind, moving limb, contacts and robustness
        # against e_max, and follows the animation; the legend lists every colour
        assert tab.locator("#review-loading").count() == 0  # the loading note left once the scene was drawn
        legend = tab.inner_text("#review-legend")
        for what in ("contact points", "friction cones", "forces", "robust support section", "nominal", "moves next"):
            assert what in legend
        plan, seen = plans[0], set()
        for i in (0, 7, len(plans[0].states) - 1):
            b.seek(tab, view.state_time(i))
            text = tab.inner_text("#review-caption")
            s = plan.states[i]
            assert tab.get_attribute("#review-caption", "data-state") == str(i)
            assert f"state {i} of {len(plan.states)}, from 0 ({s.kind}" in text
            assert f"robustness {s.robustness:.2f} N against e_max 12 N" in text
            assert all(f"{limb} on {c.surface}" in text for limb, c in s.contacts.items())
            seen.add(text)
        assert len(seen) == 3
        assert tab.locator("#review-caption svg.review-panel polygon").count() == 2  # both sections, to scale


@pytest.mark.slow
@pytest.mark.browser
def test_camera_presets_and_a_hidden_robot_give_other_pictures(tmp_path, plans, robot):
    """Two presets, two pictures; ``show_robot=False`` hides the robot (showing it changes the picture)."""
    short = dataclasses.replace(plans[0], states=plans[0].states[:6], stats={})
    shots = {}
    with browser.Browser() as b:
        for camera, show in (("follow", True), ("top", False)):
            options = view.ViewOptions(camera=camera, show_robot=show)
            tab = b.open(view.write_page([short], robot, tmp_path / f"{camera}.html", options))
            b.seek(tab, view.state_time(3))
            shots[camera] = _png(b.capture(tab))
        b.set_visible(tab, "/plans/a/robot", True)  # the top page's robot, hidden by the option
        shown = _png(b.capture(tab))
    assert _changed(shots["follow"], shots["top"]) > 0.05
    assert _changed(shots["top"], shown) > 0.005


def test_view_options_are_checked():
    with pytest.raises(ValueError, match="camera must be one of follow, side, front, top"):
        view.ViewOptions(camera="drone")
    with pytest.raises(TypeError, match="show_robot"):
        view.ViewOptions(show_robot="no")
    with pytest.raises(ValueError, match="point_size"):
        view.ViewOptions(point_size=-1.0)


def test_caption_text_is_escaped_and_needs_a_page():
    from types import SimpleNamespace

    from planner.view.page import with_caption

    overlay = SimpleNamespace(
        caption=lambda: ["<script>alert(1)</script>: state 1 / 1", "x & y"], robust=True, points=np.zeros((0, 3))
    )
    scene = SimpleNamespace(name="<b>a</b>", overlays=[overlay])
    out = with_caption("<html><body>meshcat</body></html>", [scene], 20, 8)
    assert "<script>alert(1)</script>" not in out and "&lt;script&gt;alert(1)&lt;/script&gt;" in out
    assert "x &amp; y" in out and "&lt;b&gt;a&lt;/b&gt;" in out
    with pytest.raises(ValueError, match="</body>"):
        with_caption("no page", [scene], 20, 8)


@pytest.mark.slow
@pytest.mark.browser
def test_png_command_and_compare_page(tmp_path, plans, robot):
    a, b = tmp_path / "robust.json", tmp_path / "nominal.json"
    plans[0].save(a)
    plans[1].save(b)
    png = tmp_path / "shot.png"
    assert planner.__main__.main(["view", str(a), "--compare", str(b), "--png", str(png), "--state", "5"]) == 0
    img = _png(png.read_bytes())
    assert img.shape[0] >= 600 and img.std() > 0.05  # a real picture, not a blank page


def test_live_session_serves_on_loopback_and_stops(robot, plans):
    import contextlib

    out, seen = io.StringIO(), {}
    with contextlib.redirect_stdout(out):  # wait() stands for the user's Ctrl-C

        def wait():
            seen["listening"] = _listening(_port(out))
            with urllib.request.urlopen(f"http://127.0.0.1:{_port(out)}/") as r:
                seen["page"] = r.read().decode()

        url = view.serve(plans[:1], robot, wait=wait)
    assert url.startswith("http://127.0.0.1:")
    assert seen["listening"] and all(a == "0100007F" for a in seen["listening"])
    page = seen["page"]  # the captioned page: caption, legend, and a loading note until drawn
    assert 'id="review-caption"' in page and 'id="review-legend"' in page and 'id="review-loading"' in page
    assert page.index('id="review-loading"') < page.index("window.__handle(") < page.index('id="review-caption"')
    assert not _listening(_port(out))  # stopped


def _port(out) -> int:
    line = next(x for x in out.getvalue().splitlines() if x.startswith("meshcat viewer: "))
    return int(line.split("http://127.0.0.1:")[1].split("/")[0])


def test_the_review_draws_recomputed_numbers_not_the_stored_ones(robot, plans):
    """A plan whose stored robustness is a lie: the scene (captions, panel) holds the truth."""
    from planner.measures import recompute

    liar = dataclasses.replace(
        plans[0], states=tuple(dataclasses.replace(s, robustness=50.0, border_distance=0.5) for s in plans[0].states)
    )
    with LocalServer() as server:
        (scene,) = view.build(server.visualizer(quiet=True), [liar], robot)
    truth = recompute(liar, robot)
    assert [s.robustness for s in scene.plan.states] == [m.robustness for m in truth]
    assert all(s.robustness != 50.0 for s in scene.plan.states)


@pytest.mark.slow
@pytest.mark.browser
def test_a_mesh_scene_is_drawn_with_its_faces(tmp_path, robot):
    """The paper's stairs from their mesh: the extracted faces show in their colours over the
    mesh (the floor's green, the rail's red), and hiding the mesh's own node changes the
    picture (the risers and the rail's sides are the mesh's)."""
    scene = sc.load("stair_bauzil")
    plan = planner.plan(scene, robot, e_max=0.0, seed=0)
    short = dataclasses.replace(plan, states=plan.states[:3], stats={})
    options = view.ViewOptions(camera="side", show_robot=False)
    with browser.Browser() as b:
        tab = b.open(view.write_page([short], robot, tmp_path / "mesh.html", options))
        b.seek(tab, view.state_time(1))
        shot = _png(b.capture(tab))
        floor = next(s for s in scene.surfaces if s.area > 9.0)
        rail = next(s for s in scene.surfaces if s.inclination_deg > 10)
        for s in (floor, rail):
            assert _near(shot, tuple(round(c, 2) for c in s.color)) > 200, (s.label, s.color)
        b.set_visible(tab, "/plans/a/meshes", False)
        assert _changed(shot, _png(b.capture(tab))) > 0.002
