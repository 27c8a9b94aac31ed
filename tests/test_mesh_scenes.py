"""Scenes from meshes and URDF environments, polygon surfaces, and their extraction.

The public hpp-environments scenes (``scenarios.SCENES``) are checked against geometry
read from their STL bytes here, independently of trimesh and of the extraction; every
polygon query against shapely; the triangle-box test against coal."""

import json
import struct
import subprocess
import sys
from pathlib import Path

import coal
import numpy as np
import pytest
import shapely
from shapely.ops import nearest_points

import planner
import scenarios
from planner.check import check_plan
from planner.world import World
from robots import load_humanoid
from scenarios import SCENES, Extraction, MeshRef, PolygonSurface, ScenarioError, geometry
from scenarios.importer import export_mesh, import_scene, support_height

URDF = SCENES / "urdf" / "multicontact"
ROOT = Path(__file__).resolve().parents[1]


def stl_triangles(path: Path) -> np.ndarray:
    """(t, 3, 3) triangles of a binary STL, read with struct (no mesh library)."""
    data = path.read_bytes()
    (n,) = struct.unpack_from("<I", data, 80)
    rows = np.frombuffer(
        data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count=n, offset=84
    )
    return rows["v"].astype(float)


def _faces_up(T: np.ndarray, z: float, tol: float = 1e-4) -> np.ndarray:
    """The triangles of ``T`` lying flat at height ``z``, facing up."""
    n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    flat = (n[:, 2] > 0) & np.all(np.abs(T[:, :, 2] - z) < tol, axis=1)
    return T[flat]


@pytest.fixture(scope="module")
def bauzil():
    return import_scene(URDF / "stair_bauzil.urdf", start="-0.3,0", goal="2.5,0")


# -- the paper's stairs, extracted ------------------------------------------------------------
def test_stair_bauzil_surfaces_match_its_mesh(bauzil):
    """Every upward face of the STL (read here with struct) is one extracted surface with
    the same extent to 1 mm; the rail's inclination is the STL's to 0.01 degree (26.85:
    the paper's nominal 27 degrees)."""
    T = stl_triangles(SCENES / "meshes" / "multicontact" / "stair_bauzil_reduced.stl")
    got = {s.label: s for s in bauzil.surfaces}
    assert len(got) == 7 and all(s.kind == "face" and s.mesh == "stair_bauzil" for s in got.values())
    for z, count in ((0.0, 1), (0.15, 1), (0.30, 1), (0.45, 1), (0.60, 2)):
        flat = _faces_up(T, z)
        ours = sorted((s for s in got.values() if abs(s.top_center[2] - z) < 1e-3), key=lambda s: s.top_center[0])
        assert len(ours) == count, (z, [s.label for s in ours])
        for s in ours:  # its corners are the corners of the STL's triangles there
            lo, hi = s.face_bounds()
            mine = flat[np.all((flat[:, :, 0] >= lo[0] - 1e-3) & (flat[:, :, 0] <= hi[0] + 1e-3), axis=1)]
            np.testing.assert_allclose(lo[:2], mine.reshape(-1, 3).min(axis=0)[:2], atol=1e-3)
            np.testing.assert_allclose(hi[:2], mine.reshape(-1, 3).max(axis=0)[:2], atol=1e-3)
    steps = sorted(
        (s for s in got.values() if 0.1 < s.top_center[2] < 0.65 and s.area < 1.0), key=lambda s: s.top_center[2]
    )
    assert [round(float(s.top_center[2]), 3) for s in steps] == [0.15, 0.3, 0.45, 0.6]
    assert [round(float(s.face_bounds()[0][0]), 3) for s in steps] == [0.3, 0.6, 0.9, 1.2]
    rail = [s for s in got.values() if 10 < s.inclination_deg < 40]
    assert len(rail) == 1
    n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    inclined = n[(n[:, 2] > 0) & (np.abs(n[:, 0]) > 1e-3)]
    expected = np.degrees(np.arctan2(np.abs(inclined[0, 0]), inclined[0, 2]))
    assert rail[0].inclination_deg == pytest.approx(expected, abs=0.01)
    assert rail[0].inclination_deg == pytest.approx(27.0, abs=0.2)


def test_start_and_goal_stand_on_the_support_under_them(bauzil):
    assert bauzil.start.position[2] == pytest.approx(0.0 + 0.9, abs=1e-5)
    assert bauzil.goal.position[2] == pytest.approx(0.6 + 0.9, abs=1e-5)
    assert support_height(bauzil.surfaces, 0.45, 0.0) == pytest.approx(0.15, abs=1e-6)
    assert support_height(bauzil.surfaces, 0.2, 0.0) is None  # the gap before the first step


@pytest.mark.slow
def test_the_planner_climbs_stair_bauzil_and_the_plan_checks(bauzil, tmp_path):
    """Non-robust, from the floor to the landing: the plan passes planner check, read back
    from its file (the mesh travels inside the plan)."""
    robot = load_humanoid()
    plan = planner.plan(bauzil, robot, e_max=0.0, seed=0)
    assert plan.success, plan.reason
    assert {c.surface for s in plan.states for c in s.contacts.values()} >= {f"stair_bauzil_{k}" for k in (1, 2, 3, 5)}
    path = plan.save(tmp_path / "plan.json")
    back = planner.Plan.load(path)
    assert back.scenario.meshes[0].file is None or "vertices" in json.loads(path.read_text())["scenario"]["meshes"][0]
    report = check_plan(back, robot)
    assert report.ok, report.problems


# -- the round trip -----------------------------------------------------------------------------
def test_rubble_exported_to_a_mesh_comes_back_with_the_same_surfaces(tmp_path):
    rubble = scenarios.load("rubble")
    path = export_mesh(rubble, tmp_path / "rubble.stl")
    start = ",".join(f"{v:g}" for v in rubble.start.position[:2])
    goal = ",".join(f"{v:g}" for v in rubble.goal.position[:2])
    back = import_scene(path, start=start, goal=goal, root_height=rubble.root_height)
    assert len(back.surfaces) == len(rubble.surfaces)
    for box in rubble.surfaces:
        twin = min(back.surfaces, key=lambda s: np.linalg.norm(s.top_center - box.top_center))
        assert np.linalg.norm(twin.top_center - box.top_center) < 1e-3
        assert abs(twin.inclination_deg - box.inclination_deg) < 0.01
        # the same corners, to 1 mm, in some order
        d = np.linalg.norm(np.asarray(twin.vertices)[:, None] - box.top_corners[None], axis=2)
        assert len(twin.vertices) == 4 and np.all(d.min(axis=1) < 1e-3)
    assert back.start.position == pytest.approx(rubble.start.position, abs=1e-3)


# -- extraction ------------------------------------------------------------------------------
def _l_shape():
    """An L-shaped floor sheet at 0.1 m (1 x 1 m minus a 0.5 x 0.5 m corner: four triangles
    sharing their corners) and a wall (a box) beside it."""
    import trimesh

    corners = [(0, 0), (1, 0), (1, 0.5), (0.5, 0.5), (0.5, 1), (0, 1)]
    floor_v = np.array([(x, y, 0.1) for x, y in corners])
    floor_f = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]])
    wall = trimesh.creation.box(extents=[0.05, 1.0, 1.0])
    wall.apply_translation([-0.3, 0.5, 0.5])
    V = np.vstack([floor_v, wall.vertices])
    F = np.vstack([floor_f, np.asarray(wall.faces) + len(floor_v)])
    return V, F, shapely.Polygon(corners)


def test_a_non_convex_region_is_cut_into_convex_pieces_that_cover_it():
    V, F, outline = _l_shape()
    mesh = MeshRef("l", V, F, mu=0.6)
    floor = [s for s in mesh.surfaces if abs(s.top_center[2] - 0.1) < 1e-9]
    assert len(floor) >= 2  # one convex piece cannot be an L
    pieces = [shapely.Polygon(np.asarray(s.vertices)[:, :2]) for s in floor]
    assert all(p.area == pytest.approx(p.convex_hull.area, rel=1e-9) for p in pieces)
    assert shapely.unary_union(pieces).symmetric_difference(outline).area < 1e-9
    assert sum(p.area for p in pieces) == pytest.approx(outline.area, rel=1e-9)  # no overlap
    assert not [s for s in mesh.surfaces if s.kind == "wall"]  # walls only when asked
    walls = MeshRef("l", V, F, mu=0.6, extraction=Extraction(walls=True)).surfaces
    sides = sorted(tuple(np.round(s.normal[:2]).astype(int)) for s in walls if s.kind == "wall")
    assert sides == [(-1, 0), (0, -1), (0, 1), (1, 0)]  # the box's four sides, its top a face


def test_margin_and_minimum_area_and_labels_are_deterministic():
    V, F, _ = _l_shape()
    plain = MeshRef("l", V, F, mu=0.6).surfaces
    again = MeshRef("l", V, F, mu=0.6).surfaces
    assert [s.to_dict() for s in plain] == [s.to_dict() for s in again]
    shrunk = MeshRef("l", V, F, mu=0.6, extraction=Extraction(margin=0.05)).surfaces
    top = [s for s in shrunk if abs(s.top_center[2] - 0.1) < 1e-9]
    assert sum(s.area for s in top) < sum(s.area for s in plain if abs(s.top_center[2] - 0.1) < 1e-9) - 0.05
    assert not MeshRef("l", V, F, mu=0.6, extraction=Extraction(min_area=10.0)).surfaces


# -- polygon geometry against shapely and coal ------------------------------------------------
def _random_convex(rng, n=7, r=0.4):
    return geometry.convex_hull(rng.normal(size=(n, 2)) * r)


def test_polygon_queries_agree_with_shapely():
    rng = np.random.default_rng(3)
    shrunk = 0
    for _ in range(30):
        poly = _random_convex(rng)
        sp = shapely.Polygon(poly)
        pts = rng.uniform(-1, 1, size=(20, 2))
        near = geometry.closest(poly, pts)
        for p, q in zip(pts, near, strict=True):
            a, _ = nearest_points(sp, shapely.Point(p))
            assert np.linalg.norm(np.array(a.coords[0]) - q) < 1e-9
        inside = geometry.outside(poly, pts) <= 0
        assert np.array_equal(inside, [sp.covers(shapely.Point(p)) for p in pts])
        ext = rng.uniform(0.0, 0.1, size=2)
        inner = geometry.shrink(poly, ext, 0.01)
        shrunk += len(inner) >= 3
        # the shrunk polygon is the set of centres where the rectangle fits: it holds the
        # points that shapely's test says fit, and every corner of it fits
        for c in rng.uniform(-0.5, 0.5, size=(20, 2)):
            rect = shapely.box(c[0] - ext[0], c[1] - ext[1], c[0] + ext[0], c[1] + ext[1]).buffer(0.0105)
            if sp.covers(rect) and len(inner) >= 3:
                assert geometry.outside(inner, c[None])[0] <= 1e-9
        for c in inner:  # a rectangle of half extents ext around each corner of the shrunk polygon fits
            rect = shapely.box(c[0] - ext[0], c[1] - ext[1], c[0] + ext[0], c[1] + ext[1]).buffer(0.01 - 1e-9)
            assert sp.buffer(1e-9).covers(rect)
    assert shrunk >= 20  # most polygons keep a shrunk part: the check above is not empty


def test_the_box_triangle_test_agrees_with_coal():
    rng = np.random.default_rng(5)
    for _ in range(300):
        tri = rng.uniform(-0.5, 0.5, size=(1, 3, 3))
        centre = rng.uniform(-0.3, 0.3, size=3)
        R = scenarios.model.rotation_rpy_deg(rng.uniform(-180, 180, size=3))
        half = rng.uniform(0.02, 0.3, size=3)
        ours = bool(geometry.box_hits_triangles(centre, R, half, tri, 0.0)[0])
        model = coal.BVHModelOBBRSS()
        model.beginModel(1, 3)
        model.addVertices(tri[0])
        model.addTriangles(np.array([[0, 1, 2]]))
        model.endModel()
        box = coal.CollisionObject(coal.Box(*(2 * half)), coal.Transform3s(R, centre))
        theirs = coal.collide(box, coal.CollisionObject(model), coal.CollisionRequest(), coal.CollisionResult())
        assert ours == theirs


def test_a_polygon_surface_is_checked_when_it_is_made():
    ok = dict(label="p", kind="ground", mu=0.5, color=(0.5, 0.5, 0.5))
    square = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0))
    s = PolygonSurface(vertices=square, **ok)
    assert s.normal == pytest.approx([0, 0, 1]) and s.area == pytest.approx(1.0)
    assert PolygonSurface(vertices=square[::-1], **ok).normal == pytest.approx([0, 0, -1])
    with pytest.raises(ScenarioError, match="not on one plane"):
        PolygonSurface(vertices=((0, 0, 0), (1, 0, 0), (1, 1, 0.01), (0, 1, 0)), **ok)
    with pytest.raises(ScenarioError, match="not strictly convex"):
        PolygonSurface(vertices=((0, 0, 0), (1, 0, 0), (0.4, 0.4, 0), (1, 1, 0), (0, 1, 0)), **ok)
    with pytest.raises(ScenarioError, match="no area"):
        PolygonSurface(vertices=((0, 0, 0), (1, 0, 0), (2, 0, 0)), **ok)
    with pytest.raises(ScenarioError, match="at least 3"):
        PolygonSurface(vertices=((0, 0, 0), (1, 0, 0)), **ok)


# -- polygons through the planner ---------------------------------------------------------------
def polygon_walk() -> scenarios.Scenario:
    """A walk over hand-written polygon surfaces: a hexagonal start pad, a pentagon, a
    quadrilateral goal pad, all slabs 5 cm thick."""
    hexagon = [(0.6 * np.cos(a), 0.6 * np.sin(a), 0.0) for a in np.radians(np.arange(0, 360, 60))]
    pentagon = [(1.05 + 0.45 * np.cos(a), 0.45 * np.sin(a), 0.05) for a in np.radians(np.arange(18, 378, 72))]
    goal = [(1.55, -0.6, 0.05), (2.6, -0.6, 0.05), (2.6, 0.6, 0.05), (1.55, 0.6, 0.05)]
    polys = [
        {"label": name, "kind": "ground", "vertices": [list(v) for v in vs], "mu": 0.6, "color": [0.6, 0.7, 0.6]}
        for name, vs in (("pad", hexagon), ("pentagon", pentagon), ("goal_pad", goal))
    ]
    doc = {
        "format": "robust-equilibrium-scenario",
        "version": 1,
        "name": "polygon_walk",
        "start": {"position": [0.0, 0.0, 0.9]},
        "goal": {"position": [2.1, 0.0, 0.95]},
        "parameters": {"root_height": 0.9},
        "polygons": polys,
    }
    return scenarios.from_dict(doc)


def test_polygon_surfaces_plan_and_check():
    robot = load_humanoid()
    scenario = polygon_walk()
    world = World.of(scenario)
    assert [o.name for o in world.obstacles] == ["pad", "pentagon", "goal_pad"]
    plan = planner.plan(scenario, robot, method="sv", e_max=0.0, seed=1)
    assert plan.success, plan.reason
    assert "pentagon" in {c.surface for s in plan.states for c in s.contacts.values()}
    assert check_plan(plan, robot).ok
    doc = scenario.to_dict()
    assert "polygons" in doc and doc["surfaces"] == [] and scenarios.from_dict(doc).to_dict() == doc


# -- files, sweeps and bad input --------------------------------------------------------------------
def test_a_sweep_cell_carries_the_mesh(tmp_path):
    from planner.lab.sweep import make_grid

    path = import_scene(URDF / "stair_bauzil.urdf", reference=str(URDF / "stair_bauzil.urdf")).save(tmp_path / "s.json")
    (cell,) = make_grid([str(path)], (0,), e_max=(0.0,))
    doc = json.loads(cell.document)
    assert "file" not in doc["meshes"][0] and len(doc["meshes"][0]["faces"]) == 74
    path.unlink()
    assert [s.label for s in cell.load_scenario().surfaces] == [f"stair_bauzil_{k}" for k in range(7)]


FLOOR = [[[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 0, 0], [1, 1, 0], [0, 1, 0]]]


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "scenarios", *args], capture_output=True, text=True, cwd=cwd or ROOT, timeout=120
    )


def _write_stl(path: Path, triangles: np.ndarray) -> Path:
    import trimesh

    T = np.asarray(triangles, float)
    trimesh.Trimesh(T.reshape(-1, 3), np.arange(3 * len(T)).reshape(-1, 3), process=False).export(path)
    return path


@pytest.mark.parametrize(
    "make, args, words",
    [
        (lambda d: d / "nowhere.stl", [], ["no such mesh file", "nowhere.stl"]),
        (
            lambda d: (
                (d / "pkg.urdf").write_text(
                    '<robot name="x"><link name="a"><collision><geometry>'
                    '<mesh filename="package://nobody/m.stl"/></geometry></collision></link></robot>'
                )
                and d / "pkg.urdf"
            ),
            [],
            ["package 'nobody' not found", "ROS_PACKAGE_PATH"],
        ),
        (lambda d: (d / "empty.obj").write_text("# nothing\n") and d / "empty.obj", [], ["no triangles"]),
        (
            lambda d: _write_stl(
                d / "flat.stl", [[[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 0], [1, 0, 0], [0, 1, 0]]]
            ),
            [],
            ["degenerate triangle", "triangle 0"],
        ),
        (
            lambda d: _write_stl(d / "mm.stl", 1000 * np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]] * 1)),
            [],
            ["in millimetres", "--scale 0.001"],
        ),
        (lambda d: _write_stl(d / "twice.stl", FLOOR + FLOOR[:1]), [], ["non-manifold", "duplicated"]),
        (
            lambda d: _write_stl(d / "floor.stl", FLOOR),
            ["--start", "5,5"],
            ["--start: no support surface under (5, 5)"],
        ),
    ],
)
def test_bad_input_is_one_line_and_nothing_is_written(tmp_path, make, args, words):
    source = make(tmp_path)
    out = tmp_path / "out" / "scene.json"
    result = cli("import", str(source), *args, "-o", str(out))
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert all(w in lines[0] for w in words), lines[0]
    assert not out.exists() and not (tmp_path / "out" / "scene_top.png").exists()


@pytest.mark.slow
def test_the_import_command_writes_a_scenario_a_table_and_a_picture(tmp_path):
    out = tmp_path / "bauzil.json"
    result = cli("import", str(URDF / "stair_bauzil.urdf"), "--start=-0.3,0", "--goal", "2.5,0", "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert "7 surfaces (7 face)" in result.stdout and "stair_bauzil_4" in result.stdout
    assert (tmp_path / "bauzil_top.png").stat().st_size > 10_000
    shown = cli("show", str(out), "--out", str(tmp_path))
    assert shown.returncode == 0 and "mesh stair_bauzil" in shown.stdout and "74 triangles" in shown.stdout
    mesh = tmp_path / "bauzil.stl"
    assert cli("export", str(out), "--mesh", "-o", str(mesh)).returncode == 0
    assert len(stl_triangles(mesh)) == 74


def test_mujoco_stands_a_body_on_the_floor_between_two_steps():
    """MuJoCo collides a mesh by its convex hull: a box dropped between two steps of one
    mesh rests on the hull's top given the mesh whole, on the real floor given our terrain."""
    mj = pytest.importorskip("mujoco")
    import trimesh

    from planner.lab.trial.model import add_terrain

    a = trimesh.creation.box(extents=[0.5, 1, 0.3])
    a.apply_translation([-0.5, 0, 0.15])
    b = trimesh.creation.box(extents=[0.5, 1, 0.3])
    b.apply_translation([0.5, 0, 0.15])
    floor = trimesh.creation.box(extents=[2, 1, 0.1])
    floor.apply_translation([0, 0, -0.05])
    m = trimesh.util.concatenate([a, b, floor])
    mesh = MeshRef("pit", np.asarray(m.vertices), np.asarray(m.faces), mu=0.8)
    scene = scenarios.Scenario(
        "pit", mesh.surfaces, scenarios.Pose((0, 0, 0.9)), scenarios.Pose((0, 0, 0.9)), meshes=(mesh,)
    )

    def rest_height(whole: bool) -> float:
        spec = mj.MjSpec()
        if whole:
            asset = spec.add_mesh()
            asset.name = "whole"
            asset.uservert = m.vertices.reshape(-1).tolist()
            asset.userface = m.faces.reshape(-1).tolist()
            g = spec.worldbody.add_geom()
            g.type, g.meshname, g.contype, g.conaffinity = mj.mjtGeom.mjGEOM_MESH, "whole", 0, 1
        else:
            add_terrain(spec, scene)
        body = spec.worldbody.add_body()
        body.pos = [0, 0, 0.5]
        body.add_freejoint()
        g = body.add_geom()
        g.type, g.size, g.mass, g.contype, g.conaffinity = mj.mjtGeom.mjGEOM_BOX, [0.05, 0.05, 0.05], 1.0, 1, 0
        model = spec.compile()
        data = mj.MjData(model)
        for _ in range(1000):
            mj.mj_step(model, data)
        return float(data.qpos[2])

    assert rest_height(whole=False) == pytest.approx(0.05, abs=2e-3)  # on the floor
    assert rest_height(whole=True) == pytest.approx(0.35, abs=2e-3)  # on the hull: why we split it


def test_the_mesh_built_ins_load_save_and_load_back(tmp_path):
    """The three public scenes are built-ins; a saved one names its URDF by package://,
    which resolves to the shipped copy wherever the file goes."""
    for name, count in (("stair_bauzil", 7), ("rubbles_stairs_1", 37), ("ground_with_bridge", 3)):
        scene = scenarios.load(name)
        assert len(scene.surfaces) == count and scene.meshes[0].file.startswith("package://hpp_environments/")
        path = scene.save(tmp_path / f"{name}.json")
        back = scenarios.Scenario.load(path)
        assert [s.to_dict() for s in back.surfaces] == [s.to_dict() for s in scene.surfaces]
        assert back.start == scene.start and back.parameters == scene.parameters
    bridge = scenarios.load("ground_with_bridge")
    strip = min(bridge.surfaces, key=lambda s: s.area)
    lo, hi = strip.face_bounds()
    assert lo[1] > 0.8 and hi[1] > 3.4 and hi[0] - lo[0] < 0.5  # the bridge is off the straight line y = 0
