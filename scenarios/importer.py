"""A scenario made from a mesh or URDF environment, and a scenario written out as a mesh.

:func:`import_scene` reads the file (:mod:`scenarios.meshes`), extracts its contact
surfaces (:mod:`scenarios.extract`) and places the start and goal root poses on the
support surface under them (their heights: the surface's, plus the scenario's
``root_height``). :func:`export_mesh` writes every solid of a scenario (boxes, the slabs
of polygon surfaces, meshes) as one triangle mesh, so that a built-in can go out to
another tool and come back in.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .errors import ScenarioError
from .extract import Extraction
from .files import write_atomic
from .meshes import load, resolve
from .model import DEFAULT_ROOT_HEIGHT, MeshRef, PolygonSurface, Pose, Scenario, Surface

#: Faces with a normal z below this are not "under" a pose (walls, the rail's sides).
SUPPORT_NORMAL_Z = 0.7


def support_height(surfaces, x: float, y: float) -> float | None:
    """Height (m) of the highest support face (normal z >= ``SUPPORT_NORMAL_Z``) whose
    vertical projection holds ``(x, y)``, or None."""
    best = None
    for s in surfaces:
        if s.normal[2] < SUPPORT_NORMAL_Z:
            continue
        # the point of the face's plane above (x, y), then whether the face holds it
        n, c = s.normal, s.top_center
        z = c[2] - (n[0] * (x - c[0]) + n[1] * (y - c[1])) / n[2]
        if s.contains((x, y, z), tol=1e-6):
            best = z if best is None else max(best, z)
    return best


def _pose(text: str | None, default_xy, what: str) -> tuple[float, float, float]:
    if text is None:
        return float(default_xy[0]), float(default_xy[1]), 0.0
    try:
        values = [float(v) for v in str(text).split(",")]
    except ValueError:
        values = []
    if len(values) not in (2, 3) or not all(np.isfinite(values)):
        raise ScenarioError(f"--{what}: expected x,y or x,y,yaw (m, m, degrees), got {text!r}")
    return values[0], values[1], values[2] if len(values) == 3 else 0.0


def import_scene(
    path: str | os.PathLike,
    *,
    start: str | None = None,
    goal: str | None = None,
    mu: float = 0.5,
    e_max: float | None = None,
    scale: float = 1.0,
    extraction: Extraction | None = None,
    name: str | None = None,
    reference: str | None = None,
    packages: dict | None = None,
    root_height: float = DEFAULT_ROOT_HEIGHT,
) -> Scenario:
    """The scenario of a mesh or URDF file (see the module text).

    ``start``/``goal``: ``"x,y[,yaw]"`` (m, m, degrees); by default the centroids of the
    support faces nearest the scene's two ends along x (a walk along +x). ``mu``: the
    surfaces' friction; ``e_max`` (N): the scenario's suggested bound (None: none);
    ``root_height`` (m): the poses' height above the support under them;
    ``scale``: a factor on the file's coordinates (0.001 for millimetres). ``reference``:
    how the scenario file names the mesh (default: the path given). Raises
    :class:`ScenarioError` for an unreadable or bad mesh, a scene without support faces,
    or a start or goal with no support surface under it."""
    path = Path(path)
    source = resolve(str(path), None, packages)
    V, F = load(source, packages)
    label = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in (name or path.stem)) or "scene"
    mesh = MeshRef(label, V, F, scale=scale, mu=mu, file=reference or str(path), extraction=extraction)
    supports = [s for s in mesh.surfaces if s.normal[2] >= SUPPORT_NORMAL_Z]
    if not supports:
        raise ScenarioError(
            f"{path}: no support surface found (no face inclined less than "
            f"{np.degrees(np.arccos(SUPPORT_NORMAL_Z)):.0f} degrees of at least "
            f"{mesh.extraction.min_area:g} m^2)"
        )
    ends = sorted(supports, key=lambda s: (float(s.top_center[0]), float(s.top_center[1])))
    poses = []
    for text, default, what in ((start, ends[0].top_center, "start"), (goal, ends[-1].top_center, "goal")):
        x, y, yaw = _pose(text, default, what)
        h = support_height(mesh.surfaces, x, y)
        if h is None:
            raise ScenarioError(f"--{what}: no support surface under ({x:g}, {y:g}) in {path}")
        poses.append(Pose((x, y, h + root_height), yaw))
    params: dict = {"root_height": float(root_height)}
    if e_max is not None:
        params["e_max"] = float(e_max)
    description = f"imported from {path.name}: {len(mesh.surfaces)} surfaces from {len(F)} triangles"
    return Scenario(label, mesh.surfaces, poses[0], poses[1], params, description, (mesh,))


def _box_triangles(s: Surface) -> np.ndarray:
    """(12, 3, 3) outward-wound triangles of a box surface's whole box."""
    import trimesh

    box = trimesh.creation.box(extents=s.size, transform=s.transform())
    return np.asarray(box.vertices)[np.asarray(box.faces)]


def prism_triangles(s: PolygonSurface) -> np.ndarray:
    """(t, 3, 3) outward-wound triangles of a polygon surface: its face, and its slab's
    bottom and sides when it has a thickness."""
    top = np.asarray(s.vertices)
    n = len(top)
    tris = [[top[0], top[k], top[k + 1]] for k in range(1, n - 1)]
    if s.thickness > 0:
        bottom = top - s.thickness * s.normal
        tris += [[bottom[0], bottom[k + 1], bottom[k]] for k in range(1, n - 1)]
        for i in range(n):
            j = (i + 1) % n
            tris += [[top[i], bottom[i], bottom[j]], [top[i], bottom[j], top[j]]]
    return np.array(tris)


def scene_triangles(scenario: Scenario) -> np.ndarray:
    """(t, 3, 3) world triangles of every solid of ``scenario`` (m), outward-facing: each
    box whole, each polygon surface's face (and its slab), each mesh."""
    parts = []
    for s in scenario.surfaces:
        if isinstance(s, Surface):
            parts.append(_box_triangles(s))
        elif s.mesh is None:
            parts.append(prism_triangles(s))
    parts += [m.triangles for m in scenario.meshes]
    return np.concatenate(parts, axis=0)


def export_mesh(scenario: Scenario, path: str | os.PathLike) -> Path:
    """Write the solids of ``scenario`` as one mesh file (.stl, .obj), atomically; each
    solid keeps its own vertices (touching blocks stay separate solids)."""
    import trimesh

    path = Path(path)
    if path.suffix.lower() not in (".stl", ".obj"):
        raise ScenarioError(f"{path}: a mesh is written as .stl or .obj")
    T = scene_triangles(scenario)
    mesh = trimesh.Trimesh(T.reshape(-1, 3), np.arange(3 * len(T)).reshape(-1, 3), process=False)
    data = mesh.export(file_type=path.suffix.lower()[1:])
    data = data.encode() if isinstance(data, str) else data
    return write_atomic(path, lambda tmp: Path(tmp).write_bytes(data))
