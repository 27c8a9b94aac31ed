"""Mesh files as triangles: STL, OBJ and DAE (through trimesh) and URDF environments.

A URDF environment (the hpp-environments scenes of hpp-rbprm) is read for its links'
collision geometry (visual geometry where a link has none): meshes with their ``scale``,
boxes, cylinders and spheres, placed by the fixed joints' origins. ``package://NAME/...``
resolves, in order, through the ``packages`` given (name -> folder), the folders of
``ROS_PACKAGE_PATH`` (a folder named NAME in one of them), the packages shipped here
(:data:`SHIPPED`: ``hpp_environments``) and the URDF's own ancestors (the first ancestor
folder that holds the rest of the path: a URDF inside its package).

Every mesh is checked (:func:`check_mesh`): at least one triangle, finite coordinates,
no degenerate (zero-area) triangle, no edge shared by more than two triangles, and a size
that is not millimetres read as metres. Errors are :class:`ScenarioError`, one line that
names the file.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from .errors import ScenarioError

#: Packages shipped with the project (package name -> folder): the hpp-environments scenes.
SHIPPED = {"hpp_environments": Path(__file__).parent / "data" / "hpp-environments"}
#: Mesh file types read through trimesh (DAE needs pycollada, installed with the project).
MESH_SUFFIXES = (".stl", ".obj", ".dae")
#: Vertices closer than this (m) are one vertex (STL repeats each corner per triangle).
MERGE_TOLERANCE = 1e-6
#: A triangle of less area than this (m^2) is degenerate.
DEGENERATE_AREA = 1e-12
#: A scene larger than this across (m) was probably written in millimetres.
MAX_EXTENT = 500.0


def resolve(ref: str, base: Path | None, packages: dict[str, str | os.PathLike] | None = None) -> Path:
    """The file a mesh or URDF reference names: ``package://NAME/rest``, an absolute path,
    or a path relative to ``base`` (the folder of the file that names it; the working
    folder when None). Raises :class:`ScenarioError` when it does not exist."""
    if ref.startswith("package://"):
        name, _, rest = ref[len("package://") :].partition("/")
        tried = []
        roots = [Path(packages[name])] if packages and name in packages else []
        roots += [Path(p) / name for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
        roots += [SHIPPED[name]] if name in SHIPPED else []
        for root in roots:
            tried.append(str(root))
            if (root / rest).is_file():
                return root / rest
        for folder in [base, *base.parents] if base is not None else []:
            if (folder / rest).is_file():
                return folder / rest
        raise ScenarioError(
            f"{ref}: package {name!r} not found (looked in {', '.join(tried) or 'no package folder'} and the "
            f"folders above {base}); set ROS_PACKAGE_PATH or put the file beside its URDF's package"
        )
    path = Path(ref)
    if not path.is_absolute() and base is not None:
        path = base / path
    if not path.is_file():
        raise ScenarioError(f"{ref}: no such mesh file ({path})")
    return path


def load(path: str | os.PathLike, packages: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n, 3) m, faces (m, 3) int) of a mesh or URDF file, vertices merged."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".urdf":
        V, F = _urdf(path, packages)
    elif suffix in MESH_SUFFIXES:
        V, F = _mesh_file(path)
    else:
        raise ScenarioError(f"{path}: unknown mesh type {suffix!r}; expected one of .urdf, {', '.join(MESH_SUFFIXES)}")
    return merge(V, F)


def _mesh_file(path: Path) -> tuple[np.ndarray, np.ndarray]:
    try:
        import trimesh
    except ImportError:  # pragma: no cover - a dependency of the project
        raise ScenarioError("reading meshes needs trimesh: pip install trimesh") from None
    try:
        loaded = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds on a broken file
        raise ScenarioError(f"{path}: not a readable mesh ({type(exc).__name__}: {exc})") from None
    V = np.asarray(getattr(loaded, "vertices", np.zeros((0, 3))), float).reshape(-1, 3)
    F = np.asarray(getattr(loaded, "faces", np.zeros((0, 3))), np.int64).reshape(-1, 3)
    if len(F) == 0:
        raise ScenarioError(f"{path}: the mesh has no triangles")
    return V, F


def merge(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices within ``MERGE_TOLERANCE`` made one (the first of each kept), faces renumbered."""
    V = np.asarray(vertices, float)
    key = np.round(V / MERGE_TOLERANCE).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)  # keep the vertices in the order they first appear
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return V[first[order]], rank[inverse.reshape(-1)][np.asarray(faces, np.int64)]


def check_mesh(vertices: np.ndarray, faces: np.ndarray, what: str) -> None:
    """Raise :class:`ScenarioError` (naming ``what``) for a mesh a scene cannot be made of."""
    V, F = np.asarray(vertices, float), np.asarray(faces)
    if len(F) == 0:
        raise ScenarioError(f"{what}: the mesh has no triangles")
    if not np.all(np.isfinite(V)):
        raise ScenarioError(f"{what}: vertex coordinates that are not finite numbers")
    if F.min() < 0 or F.max() >= len(V):
        raise ScenarioError(f"{what}: faces name vertices that do not exist (indices 0..{len(V) - 1})")
    T = V[F]
    area = 0.5 * np.linalg.norm(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]), axis=1)
    bad = np.flatnonzero(area < DEGENERATE_AREA)
    if len(bad):
        raise ScenarioError(
            f"{what}: {len(bad)} degenerate triangle(s) (zero area: repeated or collinear corners), "
            f"the first is triangle {int(bad[0])}; remove them from the mesh"
        )
    folds = _folds(T, F)
    if folds:
        raise ScenarioError(
            f"{what}: non-manifold: {folds} edge(s) where 3 or more triangles of one plane meet "
            "(duplicated or overlapping faces); remove the copies"
        )
    extent = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    if extent > MAX_EXTENT:
        raise ScenarioError(
            f"{what}: the scene is {extent:.0f} m across: is it in millimetres? set its scale to 0.001 "
            "(python -m scenarios import --scale 0.001)"
        )


def _folds(T: np.ndarray, F: np.ndarray) -> int:
    """Edges shared by more than two triangles that lie on one plane (duplicated or
    overlapping faces). Solids that touch along an edge (blocks side by side) share it
    between triangles of different planes, or two of each plane: those are fine."""
    edges = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    face = np.tile(np.arange(len(F)), 3)
    _, inverse, counts = np.unique(edges, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    crowded = np.flatnonzero(counts[inverse] > 2)
    if len(crowded) == 0:
        return 0
    n = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    plane = np.column_stack([np.round(n * 1e4), np.round(np.einsum("ij,ij->i", n, T[:, 0]) * 1e4)])
    keys = np.column_stack([inverse[crowded], plane[face[crowded]]])
    _, kinv, per = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    return int(len(np.unique(keys[per[kinv.reshape(-1)] > 2][:, 0])))


# -- URDF ------------------------------------------------------------------------------------
def _origin(element) -> np.ndarray:
    """The 4x4 transform of a URDF ``<origin xyz rpy>`` (identity when absent)."""
    T = np.eye(4)
    if element is None:
        return T
    xyz = [float(v) for v in element.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in element.get("rpy", "0 0 0").split()]
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF: fixed-axis roll, pitch, yaw
    T[:3, 3] = xyz
    return T


def _shape(geometry, urdf: Path, packages) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    mesh = geometry.find("mesh")
    if mesh is not None:
        V, F = _mesh_file(resolve(mesh.get("filename", ""), urdf.parent, packages))
        scale = [float(v) for v in mesh.get("scale", "1 1 1").split()]
        return V * np.asarray(scale if len(scale) == 3 else scale * 3), F
    box = geometry.find("box")
    if box is not None:
        m = trimesh.creation.box(extents=[float(v) for v in box.get("size", "").split()])
    elif geometry.find("cylinder") is not None:
        c = geometry.find("cylinder")
        m = trimesh.creation.cylinder(radius=float(c.get("radius")), height=float(c.get("length")), sections=32)
    elif geometry.find("sphere") is not None:
        m = trimesh.creation.icosphere(subdivisions=2, radius=float(geometry.find("sphere").get("radius")))
    else:
        raise ScenarioError(f"{urdf}: a geometry that is not a mesh, box, cylinder or sphere")
    return np.asarray(m.vertices, float), np.asarray(m.faces, np.int64)


def _urdf(path: Path, packages) -> tuple[np.ndarray, np.ndarray]:
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ScenarioError(f"{path}: not a readable URDF ({exc})") from None
    links = {link.get("name"): link for link in root.findall("link")}
    if not links:
        raise ScenarioError(f"{path}: a URDF without links")
    parent_of, placement = {}, {}
    for joint in root.findall("joint"):
        if joint.get("type") != "fixed":
            raise ScenarioError(f"{path}: joint {joint.get('name')!r} is {joint.get('type')}: an environment is fixed")
        child, parent = joint.find("child").get("link"), joint.find("parent").get("link")
        parent_of[child], placement[child] = parent, _origin(joint.find("origin"))

    def world(name: str, depth: int = 0) -> np.ndarray:
        if depth > len(links):
            raise ScenarioError(f"{path}: the joints form a loop")
        if name not in parent_of:
            return np.eye(4)
        return world(parent_of[name], depth + 1) @ placement[name]

    Vs, Fs, n = [], [], 0
    for name, link in links.items():
        shapes = link.findall("collision") or link.findall("visual")
        for shape in shapes:
            geometry = shape.find("geometry")
            if geometry is None:
                continue
            V, F = _shape(geometry, path, packages)
            T = world(name) @ _origin(shape.find("origin"))
            Vs.append(V @ T[:3, :3].T + T[:3, 3])
            Fs.append(F + n)
            n += len(V)
    if not Fs:
        raise ScenarioError(f"{path}: no collision or visual geometry in its links")
    return np.vstack(Vs), np.vstack(Fs)


def describe_size(vertices: np.ndarray) -> str:
    """'a x b x c m' of the vertices' bounding box."""
    ext = np.asarray(vertices).max(axis=0) - np.asarray(vertices).min(axis=0)
    return " x ".join(f"{v:.3g}" for v in ext) + " m"
