"""Scenarios: built geometry matches the specification, files round-trip, errors are specific."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

import equilibrium as eq
import scenarios as sc
from scenarios.builtin import BLUE, GREEN, RED
from scenarios.model import rotation_rpy_deg

SOLE = np.array([[0.12, 0.07, 0.0], [-0.12, 0.07, 0.0], [-0.12, -0.07, 0.0], [0.12, -0.07, 0.0]])


@pytest.mark.parametrize("name", list(sc.BUILTINS))
def test_builtins_load(name):
    s = sc.load(name)
    assert s.surfaces and s.name == name
    assert s.start.position != s.goal.position


def test_rubble_inclinations_and_colours():
    s = sc.rubble(3)
    blocks = [b for b in s.surfaces if b.kind == "block"]
    assert len(blocks) == 10
    by_inc = {}
    for b in blocks:
        inc = round(b.inclination_deg, 6)
        by_inc.setdefault(inc, []).append(b.color)
    assert sorted(by_inc) == [0.0, 15.0, 20.0]
    assert sorted(len(v) for v in by_inc.values()) == [3, 3, 4]
    for col in range(5):  # every column keeps a block that is not red
        assert any(round(b.inclination_deg) < 20 for b in blocks if b.label.startswith(f"block_{col}_"))
    assert set(by_inc[0.0]) == {GREEN} and set(by_inc[15.0]) == {BLUE} and set(by_inc[20.0]) == {RED}
    xs = [b.top_center[0] for b in blocks]
    assert 2.0 <= max(xs) - min(xs) + 0.5 <= 3.0  # about 2-3 m of blocks to cross
    # measured from the built box: the top face normal is the box's third axis
    for b in blocks:
        corners = np.array([[0.25, 0.25, 0.15], [-0.25, 0.25, 0.15], [-0.25, -0.25, 0.15]]) @ b.rotation.T + b.center
        n = np.cross(corners[1] - corners[0], corners[2] - corners[1])
        n /= np.linalg.norm(n)
        assert np.degrees(np.arccos(n[2])) == pytest.approx(b.inclination_deg, abs=1e-9)


def test_rubble_is_seeded():
    a, b, c = sc.rubble(1), sc.rubble(1), sc.rubble(2)
    assert a.to_dict() == b.to_dict()
    assert a.to_dict() != c.to_dict()


def foot_on(surface, yaw):
    """Sole rectangle lying on the surface's top face at its centre, yawed by ``yaw`` about the normal."""
    R = surface.rotation
    Rf = R @ rotation_rpy_deg((0.0, 0.0, np.degrees(yaw)))
    pts = SOLE @ Rf.T + surface.top_center
    return eq.ContactSet(pts, np.tile(Rf[:, 2], (4, 1)), surface.mu, tangents=np.tile(Rf[:, 0], (4, 1)))


def test_rubble_parameters_make_20_degree_blocks_feasible_but_not_robust():
    s = sc.rubble(0)
    m, e_max = int(s.parameters["generators"]), s.parameters["e_max"]
    rob = {0: [], 15: [], 20: []}
    for b in s.surfaces:
        if b.kind != "block":
            continue
        for yaw in np.linspace(0, np.pi, 7):
            contacts = foot_on(b, yaw)
            com = b.top_center + [0, 0, 0.8]
            rob[round(b.inclination_deg)].append(eq.make_test("lp", contacts, mass=58.0, generators=m).robustness(com))
    assert min(rob[15]) > e_max and min(rob[0]) > e_max
    assert 0 < min(rob[20]) and max(rob[20]) < e_max


def two_soles(a, b, offset=0.09):
    """Soles on blocks ``a`` and ``b`` (side by side when the same block), heading +x."""
    sets = []
    for block, dy in ((a, offset if a is b else 0.0), (b, -offset if a is b else 0.0)):
        R = block.rotation
        x = np.array([1.0, 0, 0]) - R[0, 2] * R[:, 2]
        x /= np.linalg.norm(x)
        Rf = np.column_stack([x, np.cross(R[:, 2], x), R[:, 2]])
        centre = block.top_center + Rf[:, 1] * dy
        sets.append((SOLE @ Rf.T + centre, Rf))
    pts = np.vstack([p for p, _ in sets])
    normals = np.vstack([np.tile(Rf[:, 2], (4, 1)) for _, Rf in sets])
    tangents = np.vstack([np.tile(Rf[:, 0], (4, 1)) for _, Rf in sets])
    return eq.ContactSet(pts, normals, 0.5, tangents=tangents)


def best_robustness(contacts, m, centre):
    test = eq.make_test("lp", contacts, mass=58.0, generators=m)
    grid = [centre + [dx, dy, 0.8] for dx in np.linspace(-0.4, 0.4, 17) for dy in np.linspace(-0.3, 0.3, 13)]
    return max(test.robustness(c) for c in grid)


def test_two_soles_on_15_degree_blocks_are_never_robust_one_flat_block_is():
    """The premise of ``robust_route_exists``, measured with the LP on built blocks: the
    best CoM of two soles both on 15-degree blocks (one block, or two neighbours) stays
    below e_max; a flat block under both soles exceeds it. (A 15-degree block beside a flat
    one is about e_max: 11.8-14.3 N with the soles at the blocks' centres, layout 7; a robust
    route through it exists but must be found.)"""
    s = sc.rubble(7)
    m, e_max = int(s.parameters["generators"]), s.parameters["e_max"]
    blocks = {b.label: b for b in s.surfaces if b.kind == "block"}
    blue = [b for b in blocks.values() if round(b.inclination_deg) == 15]
    green = [b for b in blocks.values() if round(b.inclination_deg) == 0]
    for a in blue:
        assert best_robustness(two_soles(a, a), m, a.top_center) < e_max
    pairs = [(a, b) for a in blue for b in blue if a is not b and abs(a.top_center[0] - b.top_center[0]) < 0.6]
    assert pairs
    for a, b in pairs:
        assert best_robustness(two_soles(a, b), m, (a.top_center + b.top_center) / 2) < e_max
    assert best_robustness(two_soles(green[0], green[0]), m, green[0].top_center) > e_max


@pytest.mark.parametrize("seed", range(12))
def test_every_rubble_layout_has_a_robust_route(seed):
    s = sc.rubble(seed)
    inc = np.zeros((5, 2))
    for b in s.surfaces:
        if b.kind == "block":
            i, j = map(int, b.label.split("_")[1:])
            inc[i, j] = b.inclination_deg
    assert (inc < 17.5).any(axis=1).all()
    flat = (inc < 7.5).any(axis=1)
    assert not np.any(~flat[:-1] & ~flat[1:])


def test_the_route_condition():
    from scenarios.builtin import robust_route_exists

    assert robust_route_exists([[0, 20], [15, 20], [0, 15]])
    assert not robust_route_exists([[0, 20], [15, 20], [15, 15], [0, 0]])  # two columns without flat
    assert not robust_route_exists([[20, 20], [0, 0]])  # a column of red only


def test_stairs_geometry():
    s = sc.stairs()
    steps = sorted((x for x in s.surfaces if x.kind == "step"), key=lambda x: x.top_center[0])
    assert [round(x.top_center[2], 9) for x in steps] == [0.15, 0.30, 0.45]
    assert all(x.size[0] == pytest.approx(0.30) and x.size[1] == pytest.approx(1.77) for x in steps)
    assert s.surface("landing").top_center[2] == pytest.approx(0.60)
    rail = s.surface("handrail")
    assert rail.inclination_deg == pytest.approx(27.0, abs=0.1)
    assert rail.size[1] == pytest.approx(0.05) and rail.size[2] == pytest.approx(0.05)
    axis = rail.rotation[:, 0]
    top_line = rail.top_center + np.outer([-0.5, 0.5], rail.size[0] * axis)
    np.testing.assert_allclose(top_line, [[0.40, -1.2, 0.815], [2.02, -1.2, 1.641]], atol=2e-3)


def test_queries():
    s = sc.stairs()
    p, n = s.surface("step_2").closest_point([1.0, 0.0, 1.0])
    np.testing.assert_allclose(p, [1.0, 0.0, 0.30])
    np.testing.assert_allclose(n, [0, 0, 1])
    assert s.surface_at([1.0, 0.0, 0.3005]).label == "step_2"
    assert s.surface_at([1.0, 0.0, 0.35]) is None
    near = s.surfaces_near([0.9, 0.0, 0.35], 0.12)
    assert [x.label for x in near][:2] == ["step_2", "step_1"] or near[0].label == "step_2"
    assert all(x.normal[2] >= 0.4 for x in s.surfaces_near([0.9, 0.0, 0.35], 5.0, min_normal_z=0.4))
    assert "handrail" not in [x.label for x in s.surfaces_near([0.9, -1.2, 1.0], 1.0, min_normal_z=0.95)]


def test_round_trip_is_lossless(tmp_path):
    for s in (sc.rubble(5), sc.stairs()):
        p1 = s.save(tmp_path / f"{s.name}.json")
        back = sc.Scenario.load(p1)
        assert back.to_dict() == s.to_dict()
        p2 = back.save(tmp_path / f"{s.name}_2.json")
        assert p1.read_bytes() == p2.read_bytes()
        assert sc.load(str(p1)).to_dict() == s.to_dict()


def test_world_boxes_and_transforms():
    from planner.world import World

    s = sc.rubble(0)
    obs = World.of(s).obstacles
    assert [o.name for o in obs] == [x.label for x in s.surfaces]
    for o, x in zip(obs, s.surfaces, strict=True):
        assert np.allclose(2 * o.geometry.halfSide, x.size) and np.allclose(o.placement.homogeneous, x.transform())
    assert {x.color for x in s.surfaces} >= {GREEN, BLUE, RED}
    assert all(np.allclose(x.rotation @ x.rotation.T, np.eye(3)) for x in s.surfaces)


def good_doc():
    return sc.stairs().to_dict()


def write(tmp_path, doc, raw=None):
    p = tmp_path / "s.json"
    p.write_text(raw if raw is not None else json.dumps(doc))
    return p


@pytest.mark.parametrize(
    "mutate, match",
    [
        (lambda d: d["surfaces"][0].pop("mu"), r"surfaces\[0\]: missing field\(s\) \['mu'\]"),
        (
            lambda d: d["surfaces"][1].__setitem__("size", [0.3, -1.0, 0.1]),
            r"surfaces\[1\].size\[1\]: expected a number > 0",
        ),
        (lambda d: d["surfaces"][0].__setitem__("colour", [1, 0, 0]), r"surfaces\[0\]: unknown key\(s\) \['colour'\]"),
        (lambda d: d.__setitem__("extra", 1), r"top level: unknown key\(s\) \['extra'\]"),
        (
            lambda d: d["surfaces"][0].__setitem__("center", [0, float("nan"), 0]),
            r"surfaces\[0\].center\[1\]: expected a finite",
        ),
        (lambda d: d["surfaces"][2].__setitem__("mu", 0), r"surfaces\[2\].mu: expected a number > 0"),
        (
            lambda d: d["surfaces"][0].__setitem__("color", [1.5, 0, 0]),
            r"surfaces\[0\].color\[0\]: expected a number >= 0.0 and <= 1.0",
        ),
        (lambda d: d["surfaces"][0].__setitem__("kind", "lava"), r"surfaces\[0\].kind: expected one of"),
        (
            lambda d: d["surfaces"][0].__setitem__("rpy_deg", [0, 0]),
            r"surfaces\[0\].rpy_deg: expected a list of 3 numbers",
        ),
        (lambda d: d["surfaces"][1].__setitem__("label", d["surfaces"][0]["label"]), r"labels must be unique"),
        (lambda d: d.__setitem__("version", 2), r"version: expected 1"),
        (lambda d: d.__setitem__("format", "other"), r"format: expected"),
        (lambda d: d["start"].pop("position"), r"start: missing field"),
        (lambda d: d["parameters"].__setitem__("gravity", 9.8), r"parameters.gravity: unknown parameter"),
        (
            lambda d: d["parameters"].__setitem__("hand_min_normal_z", 1.5),
            r"parameters.hand_min_normal_z: expected a number >= -1.0 and <= 1.0",
        ),
        (lambda d: d["parameters"].__setitem__("hand_policy", "always"), r"parameters.hand_policy: expected one of"),
        (lambda d: d.__setitem__("surfaces", []), r"surfaces: expected at least one surface \(boxes in surfaces"),
        (lambda d: d["goal"].__setitem__("yaw_deg", "north"), r"goal.yaw_deg: expected a number"),
    ],
)
def test_malformed_files_give_specific_errors(tmp_path, mutate, match):
    doc = good_doc()
    mutate(doc)
    p = write(tmp_path, doc)
    with pytest.raises(sc.ScenarioError, match=match) as info:
        sc.Scenario.load(p)
    assert str(p) in str(info.value)


def test_hand_parameters_round_trip(tmp_path):
    doc = good_doc()
    doc["parameters"].update(hand_min_normal_z=-0.2, hand_policy="never")
    back = sc.Scenario.load(write(tmp_path, doc))
    assert back.parameters["hand_min_normal_z"] == -0.2 and back.parameters["hand_policy"] == "never"
    with pytest.raises(sc.ScenarioError, match="hand_min_normal_z"):
        sc.Scenario("x", back.surfaces, back.start, back.goal, {"hand_min_normal_z": -3.0})


def test_not_json_and_missing_file(tmp_path):
    with pytest.raises(sc.ScenarioError, match="not valid JSON"):
        sc.Scenario.load(write(tmp_path, None, raw="{surfaces: ["))
    with pytest.raises(sc.ScenarioError, match="no such file"):
        sc.Scenario.load(tmp_path / "missing.json")
    with pytest.raises(sc.UnknownScenarioError, match="rubble, stairs"):
        sc.load("volcano")


@pytest.mark.parametrize("name, ground", [("rubble", "ground_start"), ("stairs", "ground")])
def test_robot_stands_collision_free_at_start(name, ground):
    from planner.world import World
    from robots import CollisionChecker, load_humanoid

    s = sc.load(name)
    robot = load_humanoid()
    q = robot.q_ref.copy()
    q[:2] = s.start.position[:2]
    cc = CollisionChecker(robot, World.of(s).obstacles)
    assert cc.colliding_pairs(q, ignore=[("left_leg", ground), ("right_leg", ground)]) == []
    q[:2] = (1.0, -0.7) if name == "stairs" else (0.55, 0.0)  # feet sunk into a step / a block
    hits = cc.colliding_pairs(q, ignore=[("left_leg", ground), ("right_leg", ground)])
    assert any(b.startswith("env:step") or b.startswith("env:block") for _, b in hits)


def test_boxes_overlap_agrees_with_point_sampling():
    """The separating-axis test against an independent method: points sampled in one box
    that fall in the other prove an overlap; structured cases (touching faces, nested,
    edge against edge at 45 degrees) are decided exactly."""
    from scenarios.model import boxes_overlap, rotation_rpy_deg

    rng = np.random.default_rng(7)
    eye = np.eye(3)
    # structured: faces touching (not overlapping), nested, a hair apart, edge-edge crossing
    assert not boxes_overlap([0, 0, 0], eye, [1, 1, 1], [2, 0, 0], eye, [1, 1, 1])
    assert boxes_overlap([0, 0, 0], eye, [1, 1, 1], [1.999, 0, 0], eye, [1, 1, 1])
    assert boxes_overlap([0, 0, 0], eye, [1, 1, 1], [0.1, 0.2, 0.0], eye, [0.1, 0.1, 0.1])
    assert not boxes_overlap([0, 0, 0], eye, [1, 1, 1], [2.001, 0, 0], eye, [1, 1, 1])
    R45 = rotation_rpy_deg([45.0, 0.0, 0.0])  # an edge along x, pointing down at the box
    gap = 1.0 + np.sqrt(2.0)
    assert not boxes_overlap([0, 0, 0], eye, [1, 1, 1], [0, 0, gap + 1e-6], R45, [1, 1, 1])
    assert boxes_overlap([0, 0, 0], eye, [1, 1, 1], [0, 0, gap - 1e-3], R45, [1, 1, 1])
    R = rotation_rpy_deg([45.0, 45.0, 0.0])  # edge-edge: only a cross-product axis separates
    agree = 0
    for _ in range(300):
        c1, c2 = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
        R1, R2 = rotation_rpy_deg(rng.uniform(-180, 180, 3)), rng.choice([R, rotation_rpy_deg(rng.uniform(-90, 90, 3))])
        h1, h2 = rng.uniform(0.05, 0.6, 3), rng.uniform(0.05, 0.6, 3)
        pts = c1 + (rng.uniform(-1, 1, (4000, 3)) * h1) @ R1.T
        inside = np.all(np.abs((pts - c2) @ R2) < h2, axis=1).any()
        sat = boxes_overlap(c1, R1, h1, c2, R2, h2)
        assert sat or not inside  # a sampled point inside both proves the overlap
        if inside == sat:
            agree += 1
    assert agree >= 290  # sampling misses only thin overlaps


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda s: dataclasses.replace(s, mu=0.0), r"surface '.*': mu: expected a number > 0"),
        (lambda s: dataclasses.replace(s, size=(0.3, -1.0, 0.1)), r"size\[1\]: expected a number > 0"),
        (lambda s: dataclasses.replace(s, color=(1.5, 0.0, 0.0)), r"color\[0\]: expected a number >= 0.0 and <= 1.0"),
        (lambda s: dataclasses.replace(s, kind="lava"), r"kind: expected one of"),
        (lambda s: dataclasses.replace(s, rpy_deg=(0.0, 0.0)), r"rpy_deg: expected a list of 3 numbers"),
    ],
)
def test_values_built_in_code_follow_the_file_rules(build, match):
    """One set of rules: a Surface built in code is refused with the file's message."""
    with pytest.raises(sc.ScenarioError, match=match):
        build(sc.stairs().surfaces[0])


def test_a_scenario_built_in_code_is_checked_like_a_file():
    s = sc.stairs()
    with pytest.raises(sc.ScenarioError, match=r"parameters.gravity: unknown parameter"):
        dataclasses.replace(s, parameters={"gravity": 9.8})
    with pytest.raises(sc.ScenarioError, match=r"labels must be unique"):
        dataclasses.replace(s, surfaces=(s.surfaces[0], s.surfaces[0]))
    with pytest.raises(sc.ScenarioError, match=r"parameters.generators: expected an integer >= 3"):
        dataclasses.replace(s, parameters={"generators": 2})
    with pytest.raises(sc.ScenarioError, match=r"pose: position\[2\]: expected a finite number"):
        sc.Pose((0.0, 0.0, float("inf")))


def test_schema_command_describes_every_field():
    """``python -m scenarios schema``: JSON Schema whose fields are the format's (checked
    against the dataclasses and the parameter table, not against the rules)."""
    out = subprocess.run([sys.executable, "-m", "scenarios", "schema"], capture_output=True, text=True, check=True)
    schema = json.loads(out.stdout)
    assert schema["$schema"].startswith("https://json-schema.org/")
    top = schema["properties"]
    assert top["format"] == {"const": "robust-equilibrium-scenario"} and top["version"] == {"const": 1}
    assert set(schema["required"]) == {"format", "version", "name", "start", "goal"}
    polygon = top["polygons"]["items"]
    assert set(polygon["required"]) == {f.name for f in dataclasses.fields(sc.PolygonSurface)} - {"thickness", "mesh"}
    assert set(polygon["properties"]) == set(polygon["required"]) | {"thickness"}
    mesh = top["meshes"]["items"]
    assert set(mesh["properties"]) == {f.name for f in dataclasses.fields(sc.MeshRef)}
    assert set(mesh["required"]) == {"label", "mu"}
    assert set(mesh["properties"]["extraction"]["properties"]) == set(sc.Extraction().to_dict())
    surface = top["surfaces"]["items"]
    assert set(surface["required"]) == {f.name for f in dataclasses.fields(sc.Surface)}
    assert surface["additionalProperties"] is False
    assert surface["properties"]["kind"]["enum"] == list(sc.model.KINDS)
    assert surface["properties"]["mu"]["exclusiveMinimum"] == 0
    assert set(top["parameters"]["properties"]) == set(sc.model.PARAMETERS)
    # every built-in document satisfies the schema's required fields and enums
    for name in sc.BUILTINS:
        doc = sc.load(name).to_dict()
        assert set(schema["required"]) <= doc.keys() <= set(top)
        assert all(s["kind"] in surface["properties"]["kind"]["enum"] for s in doc["surfaces"])


def test_a_misspelt_key_is_named_with_a_suggestion_even_when_a_required_one_is_missing(tmp_path):
    doc = sc.rubble(0).to_dict()
    doc["surfaces"][0]["centre"] = doc["surfaces"][0].pop("center")
    (tmp_path / "centre.json").write_text(json.dumps(doc))
    with pytest.raises(sc.ScenarioError, match=r"missing field\(s\) \['center'\]; unknown key\(s\) \['centre'\] "):
        sc.Scenario.load(tmp_path / "centre.json")
    with pytest.raises(sc.ScenarioError, match=r"\(did you mean 'center'\?\)"):
        sc.Scenario.load(tmp_path / "centre.json")
    doc = sc.rubble(0).to_dict()
    doc["parameters"]["e-max"] = doc["parameters"].pop("e_max")
    (tmp_path / "emax.json").write_text(json.dumps(doc))
    with pytest.raises(sc.ScenarioError, match=r"parameters.e-max: unknown parameter \(did you mean 'e_max'\?\)"):
        sc.Scenario.load(tmp_path / "emax.json")
    doc["parameters"]["gravity"] = 9.81  # nothing close: no suggestion
    doc["parameters"]["e_max"] = doc["parameters"].pop("e-max")
    (tmp_path / "gravity.json").write_text(json.dumps(doc))
    with pytest.raises(sc.ScenarioError) as err:
        sc.Scenario.load(tmp_path / "gravity.json")
    assert "unknown parameter" in str(err.value) and "did you mean" not in str(err.value)


def test_the_defaults_of_a_scenario_are_visible(tmp_path, capsys):
    """``scenarios show`` prints each parameter, given or default; the schema states the defaults."""
    import scenarios.__main__ as cli
    from scenarios.model import PARAMETER_DEFAULTS

    bare = dataclasses.replace(sc.rubble(0), parameters={"generators": 8})
    path = bare.save(tmp_path / "bare.json")
    assert cli.main(["show", str(path), "--out", str(tmp_path)]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("parameters: "))
    assert "generators 8," in line and "e_max 0.0 (default)" in line and "root_height 0.9 (default)" in line
    assert cli.main(["schema"]) == 0
    schema = capsys.readouterr().out
    for key, value in PARAMETER_DEFAULTS.items():
        assert f"; default {value!r}" in schema, key


def test_a_start_at_the_wrong_root_height_says_which_parameter_fixes_it():
    """A file with the robot's root height (0.9265 m) in its start and no root_height: the
    file default (0.9 m) floats the soles 2.65 cm; the message gives the value that fits."""
    import planner
    from planner.errors import StartError
    from robots import load_humanoid

    params = {k: v for k, v in sc.rubble(0).parameters.items() if k != "root_height"}
    s = dataclasses.replace(sc.rubble(0), parameters=params)
    fix = r"above it by 0\.026 m\).*root_height parameter\): set root_height to 0\.9265 m"
    with pytest.raises(StartError, match=fix):
        planner.plan(s, load_humanoid(), seed=0)
