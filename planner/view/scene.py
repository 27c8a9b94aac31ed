"""Posture review in meshcat: a plan (or two, compared) as an animated scene.

What is drawn (world frame, z up, metres; forces in newtons):

- the scenario's surfaces (boxes, polygon faces, meshes with their faces) in their
  colours (rubble: green / blue / red by inclination; stairs; handrail);
- the robot (its visual meshes, pinocchio placements) at every state, with
  ``frames_per_state`` interpolated frames between states (``pin.interpolate``);
- for the current state, what :func:`planner.view.overlay.state_overlay` computes:
  contact points (black), linearised friction cones (pyramids with the plan's generator
  count, height ``cone_height``), the planned contact forces with the largest robustness
  margin (arrows, ``force_scale`` m/N), the support sections of the plan's own method
  (``sv`` where that method builds none; robust: magenta, nominal: brown) just above the
  highest contact and at CoM height, the CoM (green when the state is robust, red
  otherwise) with its vertical projection onto the sections, and a yellow marker on the
  limb that moves next.

Each state's overlay is a group whose visibility is animated, so a static page (meshcat's
``static_html``) replays the whole plan without Python. Node layout:
``/plans/<tag>/{surfaces,robot,states/<i>}`` with tag ``a`` (and ``b`` for the compared
plan, shifted by ``compare_offset`` along y). The animation time of state ``i`` is
``i * frames_per_state / fps`` seconds (:func:`state_time`).
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass

import numpy as np

from scenarios.rules import Nullable, Number, check_fields

from ..measures import recomputed
from ..plan import Plan, State
from .overlay import state_overlay
from .palette import (
    CONE_COLOR,
    FORCE_COLOR,
    NEXT_LIMB_COLOR,
    NOMINAL_REGION_COLOR,
    POINT_COLOR,
    ROBUST_REGION_COLOR,
    verdict_color,
)

#: Camera presets: ``follow`` (beside and above the first robot, the scene moving with it),
#: ``top`` (straight above it, close, moving with it: the CoM against the sections), and
#: fixed views of the whole plan from the ``side`` (-y) and the ``front`` (+x).
CAMERAS = ("follow", "side", "front", "top")
#: Progress lines (INFO): what is being drawn. The command line shows them on stderr.
log = logging.getLogger(__name__)
#: The follow camera's distance factor (m, for a robot of ``REFERENCE_HEIGHT``).
FOLLOW_DISTANCE = 1.8
#: The top camera's height factor above the look-at point (m, same robot): above the head,
#: so that the perspective does not blow the head up over the sections.
TOP_DISTANCE = 2.0
#: The presets whose scene moves with the first robot.
FOLLOWING = ("follow", "top")


#: The robot height (m) the glyph sizes and the follow camera are given for (HRP-2's).
REFERENCE_HEIGHT = 1.54


@dataclass(frozen=True)
class ViewOptions:
    """Drawing and animation settings (sizes for a robot of ``REFERENCE_HEIGHT`` m, scaled).

    Attributes:
        fps: animation frame rate (frames per second), default 20.
        frames_per_state: animation frames from one state to the next (interpolated), 8.
        force_scale: arrow length per newton of contact force (m/N), 0.002.
        cone_height: height of the friction-cone pyramids (m), 0.08.
        point_size: half size of the contact-point markers (m), 0.02.
        force_radius: radius of the force arrows (m), 0.01.
        com_radius: radius of the CoM sphere (m), 0.045; it is drawn on top of the robot.
        compare_offset: shift along world y of the compared plan (m), 2.5.
        camera: one of :data:`CAMERAS`, default ``follow``.
        show_robot: draw the robot (False: only the overlays and the scenario), True.
        robot_scale: factor applied to the glyph sizes (points, cones, arrows and their
            length per newton, CoM) and to the follow and top cameras' distance; None
            (default): the robot's height over ``REFERENCE_HEIGHT``.
    """

    fps: int = 20
    frames_per_state: int = 8
    force_scale: float = 0.002
    cone_height: float = 0.08
    point_size: float = 0.02
    force_radius: float = 0.01
    com_radius: float = 0.045
    compare_offset: float = 2.5
    camera: str = "follow"
    robot_scale: float | None = None
    show_robot: bool = True

    def __post_init__(self) -> None:
        if self.camera not in CAMERAS:
            raise ValueError(f"camera must be one of {', '.join(CAMERAS)}, got {self.camera!r}")
        if not isinstance(self.show_robot, bool):
            raise TypeError(f"show_robot must be a bool, got {self.show_robot!r}")
        count, size = Number(lo=1, integer=True), Number(lo=0.0)
        rules = {"fps": count, "frames_per_state": count}
        rules |= dict.fromkeys(("force_scale", "cone_height", "point_size", "force_radius", "com_radius"), size)
        rules |= {"compare_offset": size, "robot_scale": Nullable(Number(lo=0, lo_open=True))}
        check_fields(self, rules, ValueError, "ViewOptions")

    def scale(self, robot) -> float:
        """The factor of the glyph sizes for ``robot`` (:attr:`robot_scale`)."""
        return self.robot_scale if self.robot_scale is not None else robot.height / REFERENCE_HEIGHT


def state_time(index: int, options: ViewOptions = ViewOptions()) -> float:
    """Animation time (s) at which state ``index`` is shown."""
    return index * options.frames_per_state / options.fps


def _meshcat():
    try:
        import meshcat
        import meshcat.geometry as g
        import meshcat.transformations as tf
        from meshcat.animation import Animation
    except ImportError as exc:  # pragma: no cover - meshcat is a dependency
        raise ImportError("the viewer needs meshcat: pip install meshcat") from exc
    return meshcat, g, tf, Animation


#: Extracted faces are drawn this far (m) above their mesh, so that they show over it.
FACE_LIFT = 0.002


def _rgb(color) -> int:
    """A (3,) RGB in [0, 1] as the 0xRRGGBB integer meshcat takes."""
    return int(255 * color[0]) << 16 | int(255 * color[1]) << 8 | int(255 * color[2])


def _triangles(g, triangles: np.ndarray):
    """A meshcat triangle mesh of ``triangles`` (t, 3, 3), world coordinates."""
    V = np.ascontiguousarray(np.asarray(triangles, float).reshape(-1, 3))
    return g.TriangularMeshGeometry(V, np.arange(len(V)).reshape(-1, 3))


def _material(g, color: int, opacity: float = 1.0, on_top: bool = False):
    """Lambert material; ``on_top``: drawn over everything (no depth test, in the
    transparent pass, which three.js renders after the opaque robot)."""
    if on_top:
        return g.MeshLambertMaterial(color=color, opacity=opacity, transparent=True, depthTest=False)
    return g.MeshLambertMaterial(color=color, opacity=opacity, transparent=opacity < 1.0)


def _align_y(direction: np.ndarray) -> np.ndarray:
    """Rotation taking the y axis (meshcat's cylinder axis) to ``direction``."""
    d = direction / np.linalg.norm(direction)
    y = np.array([0.0, 1.0, 0.0])
    v, c = np.cross(y, d), float(y @ d)
    if np.linalg.norm(v) < 1e-9:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + K + K @ K / (1 + c)


def _segment(
    g, node, a: np.ndarray, b: np.ndarray, radius: float, color: int, opacity: float = 1.0, on_top: bool = False
) -> None:
    """A cylinder from ``a`` to ``b`` (``on_top``: drawn over the robot)."""
    d = b - a
    length = float(np.linalg.norm(d))
    if length < 1e-6:
        return
    node.set_object(g.Cylinder(length, radius), _material(g, color, opacity, on_top))
    T = np.eye(4)
    T[:3, :3] = _align_y(d)
    T[:3, 3] = 0.5 * (a + b)
    node.set_transform(T)


def _polygon(g, node, xy: np.ndarray, z: float, color: int, opacity: float, on_top: bool = False) -> None:
    """A filled convex polygon at height ``z`` (a triangle fan, both faces; ``on_top``:
    drawn over the robot)."""
    if len(xy) < 3:
        return
    v = np.column_stack([xy, np.full(len(xy), z)])
    faces = [[0, i, i + 1] for i in range(1, len(xy) - 1)]
    faces += [[0, i + 1, i] for i in range(1, len(xy) - 1)]
    node.set_object(g.TriangularMeshGeometry(v, np.array(faces)), _material(g, color, opacity, on_top))


def _cones(g, node, apexes: np.ndarray, generators: np.ndarray, height: float, color: int) -> None:
    """One mesh of pyramids: apex ``apexes[i]``, edges along the unit ``generators[i]`` (m, 3),
    ``height`` along their mean (one object per state keeps the page fast), drawn over the
    robot (its soles would hide them)."""
    verts, faces = [], []
    for apex, gens in zip(apexes, generators, strict=True):
        axis = gens.mean(axis=0)
        axis /= np.linalg.norm(axis)
        base = apex + gens * (height / (gens @ axis))[:, None]
        k, m = sum(len(v) for v in verts), len(gens)
        verts.append(np.vstack([apex, base]))
        faces += [[k, k + 1 + j, k + 1 + (j + 1) % m] for j in range(m)]
    node.set_object(g.TriangularMeshGeometry(np.vstack(verts), np.array(faces)), _material(g, color, 0.4, True))


def _points(g, node, points: np.ndarray, size: float, color: int) -> None:
    """One mesh of small octahedra at ``points``, drawn over the robot."""
    d = size * np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    octa = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
    verts = np.vstack([p + d for p in points])
    faces = np.array([[6 * i + a for a in f] for i in range(len(points)) for f in octa])
    node.set_object(g.TriangularMeshGeometry(verts, faces), _material(g, color, 1.0, True))


class PlanScene:
    """One plan drawn under ``/plans/<tag>``; :meth:`animate` adds its frames."""

    def __init__(
        self, vis, plan: Plan, robot, tag: str, offset: np.ndarray, options: ViewOptions, name: str | None = None
    ) -> None:
        import pinocchio as pin
        from pinocchio.visualize import MeshcatVisualizer

        self.meshcat, self.g, self.tf, _ = _meshcat()
        self.vis, self.plan, self.robot, self.tag, self.options = vis, plan, robot, tag, options
        self.k = options.scale(robot)  # glyph sizes for this robot
        self.name = f"plan {tag}" if name is None else str(name)
        #: what each state shows (:class:`~planner.view.overlay.StateOverlay`), in order
        self.overlays = []
        self.root = vis[f"plans/{tag}"]
        self.offset = np.asarray(offset, dtype=float)
        self.root.set_transform(self.tf.translation_matrix(self.offset))
        self.scenario = plan.scenario
        self.generators = int(plan.settings.get("generators", 4))
        self.e_max = float(plan.settings.get("e_max", 0.0))
        self._draw_surfaces()
        self.viz = MeshcatVisualizer(robot.model, robot.collision_model, robot.visual_model)
        self.viz.initViewer(viewer=vis)
        self.viz.loadViewerModel(rootNodeName=f"plans/{tag}/robot")
        self.viz.displayCollisions(False)
        self.pin = pin
        self.data = robot.model.createData()
        self.gdata = pin.GeometryData(robot.visual_model)
        for i, state in enumerate(plan.states):
            self._draw_state(i, state)
        self.show_state(0)

    # -- static parts ------------------------------------------------------------------
    def _draw_surfaces(self) -> None:
        """Boxes as boxes; polygon surfaces as their face (and slab); meshes in their colour,
        their extracted faces drawn over them, lifted ``FACE_LIFT``, in their own colours."""
        from scenarios import Surface
        from scenarios.importer import prism_triangles

        g = self.g
        for s in self.scenario.surfaces:
            node = self.root["surfaces"][s.label]
            if isinstance(s, Surface):
                node.set_object(g.Box(list(s.size)), _material(g, _rgb(s.color)))
                node.set_transform(s.transform())
                continue
            T = prism_triangles(s) + (FACE_LIFT * s.normal if s.mesh is not None else 0.0)
            node.set_object(_triangles(g, T), _material(g, _rgb(s.color)))
        for m in self.scenario.meshes:
            self.root["meshes"][m.label].set_object(_triangles(g, m.triangles), _material(g, _rgb(m.color)))

    def _draw_state(self, i: int, state: State) -> None:
        g, node = self.g, self.root["states"][str(i)]
        node.set_property("visible", False)
        o = state_overlay(self.plan, i, self.robot.mass, name=self.name)
        self.overlays.append(o)
        if state.contacts:
            for name, poly, color, opacity in (
                ("nominal", o.nominal_section, NOMINAL_REGION_COLOR, 0.35),
                ("robust", o.robust_section, ROBUST_REGION_COLOR, 0.6),
            ):
                dz = 0.002 if name == "robust" else 0.0
                # above the highest contact and over the robot: the feet would hide them
                _polygon(g, node["region"][name]["ground"], poly, o.section_height + dz, color, opacity, True)
                _polygon(g, node["region"][name]["com"], poly, float(state.com[2]) + dz, color, opacity, True)
            _points(g, node["points"], o.points, self.k * self.options.point_size, POINT_COLOR)
            _cones(g, node["cones"], o.points, o.generators, self.k * self.options.cone_height, CONE_COLOR)
            for j, p in enumerate(o.points):
                if o.forces is not None and np.linalg.norm(o.forces[j]) > 1e-3:
                    tip = p + self.k * self.options.force_scale * o.forces[j]
                    r = self.k * self.options.force_radius
                    _segment(g, node["forces"][str(j)], p, tip, r, FORCE_COLOR, on_top=True)  # the soles hide them
        color = verdict_color(state.robust)
        node["com"].set_object(g.Sphere(self.k * self.options.com_radius), _material(g, color, 0.95, on_top=True))
        node["com"].set_transform(self.tf.translation_matrix(state.com))
        _segment(g, node["com_line"], state.com, o.com_on_section, 0.004, color)
        node["com_ground"].set_object(g.Sphere(0.6 * self.k * self.options.com_radius), _material(g, color))
        node["com_ground"].set_transform(self.tf.translation_matrix(o.com_on_section))
        if o.next_limb is not None and o.next_limb in self.robot.limbs:
            M = self.robot.frame_placement(o.next_limb, state.q)
            node["next_limb"].set_object(g.Sphere(0.06 * self.k), _material(g, NEXT_LIMB_COLOR, 0.5))
            node["next_limb"].set_transform(self.tf.translation_matrix(M.translation))

    # -- robot placements ----------------------------------------------------------------
    def placements(self, q: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """(viewer node, 4x4 transform) of every visual geometry at ``q`` (meshScale applied)."""
        pin, model, vmodel = self.pin, self.robot.model, self.robot.visual_model
        pin.forwardKinematics(model, self.data, q)
        pin.updateGeometryPlacements(model, self.data, vmodel, self.gdata)
        out = []
        for k, geom in enumerate(vmodel.geometryObjects):
            T = self.gdata.oMg[k].homogeneous @ np.diag([*geom.meshScale, 1.0])
            out.append((self.viz.getViewerNodeName(geom, pin.GeometryType.VISUAL), T))
        return out

    def show_state(self, i: int) -> None:
        """Pose the robot at state ``i`` and show only its overlay (live viewer)."""
        for name, T in self.placements(self.plan.states[i].q):
            self.vis[name].set_transform(T)
        for j in range(len(self.plan.states)):
            self.root["states"][str(j)].set_property("visible", j == i)

    def configuration(self, f: int) -> tuple[int, np.ndarray]:
        """State index and (interpolated) configuration at animation frame ``f``."""
        F, states = self.options.frames_per_state, self.plan.states
        i = min(f // F, len(states) - 1)
        t = (f - i * F) / F if i + 1 < len(states) else 0.0
        q = states[i].q if t == 0.0 else self.pin.interpolate(self.robot.model, states[i].q, states[i + 1].q, t)
        return i, q

    def animate(self, animation, n_frames: int, follow: bool = False) -> None:
        """Add this plan's frames (robot placements, overlay visibility) to ``animation``;
        with ``follow`` the whole scene moves so that this robot's root stays centred."""
        F, states = self.options.frames_per_state, self.plan.states
        for f in range(n_frames + 1):
            i, q = self.configuration(f)
            with animation.at_frame(self.vis, f) as frame:
                if follow:
                    frame["plans"].set_transform(self.tf.translation_matrix([-q[0], -q[1], -0.5]))
                for name, T in self.placements(q):
                    frame[name].set_transform(T)
                if f % F == 0 or f == n_frames:  # visibility keys at state boundaries
                    for j in range(len(states)):
                        frame[f"plans/{self.tag}/states/{j}"].set_property("visible", "boolean", j == i)


def build(vis, plans: list[Plan], robot, options: ViewOptions = ViewOptions(), names=None) -> list[PlanScene]:
    """Draw one or two plans (the second shifted along y) and set the animation.

    ``names``: a label per plan for the captions (default "plan a", "plan b")."""
    _, _, tf, Animation = _meshcat()
    if not 1 <= len(plans) <= 2:
        raise ValueError(f"plans must hold one or two plans, got {len(plans)}")
    vis.delete()
    vis["plans"].set_property("visible", False)  # a live page renders each message: hide until all arrived
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)
    scenes = []
    for k, plan in enumerate(plans):
        if not isinstance(plan, Plan):
            raise TypeError(f"plans[{k}] must be a planner.Plan, got {type(plan).__name__}")
        if not plan.states:
            raise ValueError(f"plans[{k}] has no states to show")
        plan = recomputed(plan, robot)  # the captions show numbers from q, never the stored ones
        log.info("drawing plan %d/%d (%d states) ...", k + 1, len(plans), len(plan.states))
        name = None if names is None else names[k]
        offset = np.array([0.0, k * options.compare_offset, 0.0])
        scenes.append(PlanScene(vis, plan, robot, "ab"[k], offset, options, name))
    n_frames = (max(len(p.states) for p in plans) - 1) * options.frames_per_state
    animation = Animation(default_framerate=options.fps)
    log.info("animating %d frames ...", n_frames + 1)
    for k, scene in enumerate(scenes):
        scene.animate(animation, n_frames, follow=k == 0 and options.camera in FOLLOWING)
    _camera(vis, tf, scenes[0], len(plans), options)
    vis.set_animation(animation, play=False)
    vis["plans"].set_property("visible", True)
    return scenes


def _camera(vis, tf, scene: PlanScene, n_plans: int, options: ViewOptions) -> None:
    """Place the orbit camera, which looks at the origin.

    ``follow`` and ``top``: the first robot's root is kept at the origin (the scene
    follows it, see :meth:`PlanScene.animate`); the camera stands to the side (-y) and
    above, or straight above. ``side`` and ``front`` centre the first plan's root path (and
    the compared plan beside it) and look from -y or +x, far enough to see the whole path.
    """
    roots = np.array([s.q[:3] for s in scene.plan.states])
    if options.camera in FOLLOWING:
        centre = np.array([roots[0, 0], roots[0, 1], 0.35 * scene.k])
        d = (FOLLOW_DISTANCE if options.camera == "follow" else TOP_DISTANCE) * scene.k
        d += 0.8 * (n_plans - 1) * options.compare_offset
    else:
        lo, hi = roots.min(axis=0), roots.max(axis=0)
        centre = np.array(
            [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]) + 0.5 * (n_plans - 1) * options.compare_offset, 0.5]
        )
        span = max(float(hi[0] - lo[0]), float(hi[1] - lo[1]) + (n_plans - 1) * options.compare_offset, 1.0)
        d = 0.55 * span + 1.0
    vis["plans"].set_transform(tf.translation_matrix(-centre))
    world = {  # camera position in the world (x forward, z up)
        "follow": (0.3 * d, -0.75 * d, 1.0 * d),
        "side": (0.0, -d, 0.45 * d),
        "front": (d, 0.0, 0.45 * d),
        "top": (0.0, -0.02 * d, 1.1 * d),
    }[options.camera]
    # camera node "rotated" is y-up: the world's (x, y, z) is (x, z, -y) there
    vis["/Cameras/default/rotated/<object>"].set_property("position", [world[0], world[2], -world[1]])
    if not options.show_robot:
        for k in range(n_plans):
            vis[f"plans/{'ab'[k]}/robot"].set_property("visible", False)


def build_replay(
    vis, plan: Plan, index: int, trajectory: np.ndarray, robot, fps: int, options: ViewOptions = ViewOptions()
):
    """Draw state ``index`` of ``plan`` (its overlay: planned contacts, cones, forces,
    sections, CoM) and animate the robot along ``trajectory`` ((n, nq) pinocchio
    configurations, ``fps`` frames per second of simulated time): a simulated trial."""
    _, _, tf, Animation = _meshcat()
    if not 0 <= index < len(plan.states):
        raise ValueError(f"index must be a state of the plan (0..{len(plan.states) - 1}), got {index}")
    traj = np.asarray(trajectory, dtype=float)
    if traj.ndim != 2 or traj.shape[1] != robot.model.nq or len(traj) < 1:
        raise ValueError(f"trajectory must have shape (n >= 1, {robot.model.nq}), got {traj.shape}")
    one = dataclasses.replace(plan, states=(plan.states[index],))
    vis.delete()
    vis["plans"].set_property("visible", False)
    vis["/Grid"].set_property("visible", False)
    vis["/Axes"].set_property("visible", False)
    scene = PlanScene(vis, one, robot, "a", np.zeros(3), options)
    animation = Animation(default_framerate=fps)
    for f, q in enumerate(traj):
        with animation.at_frame(vis, f) as frame:
            for name, T in scene.placements(q):
                frame[name].set_transform(T)
    _camera(vis, tf, scene, 1, options)
    vis.set_animation(animation, play=False)
    vis["plans"].set_property("visible", True)
    return scene


def write_replay(plan: Plan, index: int, trajectory: np.ndarray, robot, path, fps: int):
    """Write the replay page of a simulated trial (:func:`build_replay`; ``trajectory`` at
    ``fps`` frames per second) to ``path`` atomically; the path."""
    from scenarios.files import write_text_atomic

    html = drawn_page(lambda vis: build_replay(vis, plan, index, trajectory, robot, fps))
    return write_text_atomic(path, html)


# -- pages and the live session ----------------------------------------------------------------
def static_page(plans: list[Plan], robot, options: ViewOptions = ViewOptions(), names=None) -> str:
    """A self-contained HTML page of the plans (meshcat static page with its animation),
    with the caption of the state on screen and a legend (:mod:`planner.view.page`),
    instrumented for :mod:`planner.view.browser`; drawn through a short-lived loopback server."""
    from .page import with_caption

    scenes: list[PlanScene] = []
    page = drawn_page(lambda vis: scenes.extend(build(vis, plans, robot, options, names)))
    return with_caption(page, scenes, options.fps, options.frames_per_state)


def drawn_page(draw) -> str:
    """The static meshcat page of what ``draw(vis)`` draws (instrumented for
    :mod:`planner.view.browser`), through a short-lived loopback server."""
    from .browser import instrument
    from .meshcat_server import LocalServer

    with LocalServer() as server:
        vis = server.visualizer(quiet=True)
        draw(vis)
        html = vis.static_html()
    return instrument(html)[0]


def write_page(plans: list[Plan], robot, path, options: ViewOptions = ViewOptions(), names=None):
    """Write :func:`static_page` to ``path`` atomically; the path."""
    from scenarios.files import write_text_atomic

    return write_text_atomic(path, static_page(plans, robot, options, names))


def serve(plans: list[Plan], robot, options: ViewOptions = ViewOptions(), wait=None, names=None) -> str:
    """Live review: the captioned page of :func:`static_page` (caption, legend, a "loading"
    note until the scene is complete) served on 127.0.0.1 only; prints its URL, keeps it
    until ``wait()`` returns (default: until Ctrl-C), then stops. Returns the URL."""
    import http.server
    import threading
    import time

    body = static_page(plans, robot, options, names).encode()

    class Page(http.server.BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # noqa: N802 - the http.server hook's name
            if self.path.split("?")[0] not in ("/", "/index.html"):
                self.send_error(404)
                return
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args) -> None:  # quiet: the URL line is the interface
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Page)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/"
    print(f"meshcat viewer: {url}  (animation controls top right; Ctrl-C to stop)", flush=True)
    try:
        if wait is None:
            while True:
                time.sleep(3600)
        else:
            wait()
    except KeyboardInterrupt:
        pass
    finally:
        server.shutdown()
        server.server_close()
    return url
