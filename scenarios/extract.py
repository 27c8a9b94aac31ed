"""Contact surfaces found in a mesh, the way affordances are (hpp-affordance, SL1M).

1. Triangles are grouped into connected coplanar regions: two triangles that share an
   edge are in one region when their normals differ by less than
   ``normal_tolerance_deg`` and their planes by less than ``distance_tolerance`` (m).
2. A region is classed by the inclination of its (area-weighted) normal: a *support*
   (``kind "face"``, for feet and hands) up to ``max_inclination_deg``; a *wall*
   (``kind "wall"``, hands only) within ``wall_tolerance_deg`` of vertical, kept when
   ``walls`` is set; the others (overhangs, steep faces, undersides) are dropped.
3. A region that is not convex is cut into convex pieces: its triangles are merged, edge by
   edge in a fixed order, while the union stays convex (Hertel and Mehlhorn's greedy
   decomposition).
4. Each piece is shrunk by ``margin`` (m) and dropped below ``min_area`` (m^2).

The pieces lie on their region's plane; :class:`~scenarios.model.MeshRef` makes them
:class:`~scenarios.model.PolygonSurface` values (thickness 0: the mesh is the solid),
labelled ``<mesh>_<k>`` in the order of their centroids (x, then y, then z, to the
millimetre): the same mesh gives the same surfaces.
The 2-D polygon work is shapely's.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import geometry
from .errors import ScenarioError
from .rules import Boolean, Field, Number, Object, check_value

EXTRACTION_RULE = Object(
    {
        "normal_tolerance_deg": Field(
            Number(0.0, 45.0, description="coplanar: normals within this, degrees"), required=False, default=2.0
        ),
        "distance_tolerance": Field(
            Number(lo=0.0, description="coplanar: planes within this, m"), required=False, default=0.005
        ),
        "max_inclination_deg": Field(
            Number(0.0, 89.0, description="a support face is inclined at most this, degrees"),
            required=False,
            default=50.0,
        ),
        "walls": Field(Boolean(description="keep the vertical faces, for hands"), required=False, default=False),
        "wall_tolerance_deg": Field(
            Number(0.0, 45.0, description="a wall is within this of vertical, degrees"), required=False, default=10.0
        ),
        "margin": Field(Number(lo=0.0, description="pieces are shrunk by this, m"), required=False, default=0.0),
        "min_area": Field(
            Number(lo=0.0, description="pieces smaller than this are dropped, m^2"), required=False, default=0.005
        ),
    },
    description="how contact surfaces are extracted from a mesh",
)


@dataclass(frozen=True)
class Extraction:
    """How surfaces are extracted from a mesh (the fields of :data:`EXTRACTION_RULE`)."""

    normal_tolerance_deg: float = 2.0
    distance_tolerance: float = 0.005
    max_inclination_deg: float = 50.0
    walls: bool = False
    wall_tolerance_deg: float = 10.0
    margin: float = 0.0
    min_area: float = 0.005

    def __post_init__(self) -> None:
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for name, value in check_value(EXTRACTION_RULE, values, ScenarioError, "extraction").items():
            object.__setattr__(self, name, value)

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}


def _regions(
    T: np.ndarray, a: np.ndarray, b: np.ndarray, options: Extraction
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per triangle: its region (connected coplanar triangles, ``a[i]`` and ``b[i]`` the
    triangles sharing an edge, :func:`_neighbours`), unit normal and area."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    cross = np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    normal = cross / np.maximum(2 * area, 1e-300)[:, None]
    offset = np.einsum("ij,ij->i", normal, T[:, 0])
    cos_tol = np.cos(np.radians(options.normal_tolerance_deg))
    keep = (np.einsum("ij,ij->i", normal[a], normal[b]) >= cos_tol) & (
        np.abs(offset[a] - offset[b]) <= options.distance_tolerance
    )
    graph = coo_matrix((np.ones(int(keep.sum())), (a[keep], b[keep])), shape=(len(T), len(T)))
    _, labels = connected_components(graph, directed=False)
    return labels, normal, area


def _is_convex(poly) -> bool:
    hull = poly.convex_hull
    return poly.geom_type == "Polygon" and not poly.interiors and poly.area >= hull.area * (1 - 1e-9) - 1e-12


def _pieces(tris2d: np.ndarray, adjacency: list[tuple[int, int]]):
    """Convex pieces of the region made of the triangles ``tris2d`` (k, 3, 2), each as
    (shapely polygon, its triangles' indices): the whole region when it is convex, else the
    greedy merge of its triangles along ``adjacency`` (pairs of triangle indices sharing an
    edge), in order."""
    from shapely import Polygon, unary_union

    polys = [Polygon(t) for t in tris2d]
    whole = unary_union(polys)
    if _is_convex(whole):
        return [(whole, list(range(len(polys))))]
    parent = list(range(len(polys)))
    piece = dict(enumerate(polys))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    merged = True
    while merged:
        merged = False
        for i, j in adjacency:
            a, b = find(i), find(j)
            if a == b:
                continue
            union = unary_union([piece[a], piece[b]])
            if _is_convex(union):
                lo, hi = min(a, b), max(a, b)
                parent[hi] = lo
                piece[lo] = union
                del piece[hi]
                merged = True
    members: dict[int, list[int]] = {}
    for i in range(len(polys)):
        members.setdefault(find(i), []).append(i)
    return [(piece[k], members[k]) for k in sorted(piece)]


class Piece(NamedTuple):
    """One extracted surface: its corners ``vertices`` (v, 3; world, m, counter-clockwise
    about the outward normal), ``kind`` ("face" or "wall"), inclination (degrees), RGB and
    the mesh triangles it covers."""

    vertices: tuple
    kind: str
    inclination_deg: float
    color: tuple[float, float, float]
    #: the mesh's triangles (indices) the piece is made of
    triangles: tuple[int, ...] = ()


def extract(triangles: np.ndarray, faces: np.ndarray, options: Extraction) -> list[Piece]:
    """The contact surfaces of a mesh: ``triangles`` (m, 3, 3) world, m, with their vertex
    indices ``faces`` (m, 3) (shared indices: shared edges), in the order of their
    centroids (x, then y, then z, to the millimetre)."""
    from shapely import Polygon
    from shapely.geometry.polygon import orient

    T = np.asarray(triangles, float)
    F = np.asarray(faces, np.int64)
    a, b = _neighbours(F)  # computed once: the regions and each region's pieces use them
    regions, normal, area = _regions(T, a, b, options)
    max_cos = np.cos(np.radians(options.max_inclination_deg))
    wall = np.sin(np.radians(options.wall_tolerance_deg))
    out = []
    by_region: dict[int, list[tuple[int, int]]] = {}
    for i, j in sorted({(int(i), int(j)) for i, j in zip(a, b, strict=True)}):  # each region's pairs, in order
        if regions[i] == regions[j]:
            by_region.setdefault(int(regions[i]), []).append((i, j))
    for r in np.unique(regions):
        idx = np.flatnonzero(regions == r)
        A = float(area[idx].sum())
        if A < options.min_area:
            continue
        n = (normal[idx] * area[idx, None]).sum(axis=0)
        n /= np.linalg.norm(n)
        if n[2] >= max_cos - 1e-12:
            kind = "face"
        elif options.walls and abs(n[2]) <= wall:
            kind = "wall"
        else:
            continue
        R = geometry.face_frame(n)
        d = float(np.sum(area[idx] * np.einsum("ij,j->i", T[idx].mean(axis=1), n)) / A)
        local = {int(t): k for k, t in enumerate(idx)}
        adjacency = [(local[a], local[b]) for a, b in by_region.get(int(r), ())]
        tris2d = T[idx] @ R[:, :2]
        for piece, member in _pieces(tris2d, adjacency):
            if options.margin > 0:
                piece = piece.buffer(-options.margin, join_style="mitre")
            if piece.is_empty or piece.area < options.min_area or piece.geom_type != "Polygon":
                continue
            hull = orient(Polygon(piece.convex_hull.exterior), 1.0).simplify(1e-9)
            xy = np.asarray(hull.exterior.coords)[:-1]
            vertices = xy @ R[:, :2].T + d * n
            inclination = float(np.degrees(np.arccos(np.clip(n[2], -1.0, 1.0))))
            out.append((vertices, kind, inclination, tuple(int(idx[m]) for m in member)))
    out.sort(key=lambda t: tuple(np.round(t[0].mean(axis=0), 3)))
    return [Piece(tuple(map(tuple, v)), kind, inc, inclination_color(kind, inc), tri) for v, kind, inc, tri in out]


def _neighbours(F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(a, b): triangles sharing an edge, consecutive in index order along each edge (a fan
    of pairs where more than two meet)."""
    edges = np.sort(np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    face = np.tile(np.arange(len(F)), 3)
    order = np.lexsort((face, edges[:, 1], edges[:, 0]))
    e, f = edges[order], face[order]
    same = np.all(e[1:] == e[:-1], axis=1)
    return f[:-1][same], f[1:][same]


def inclination_color(kind: str, inclination_deg: float) -> tuple[float, float, float]:
    """RGB of an extracted surface: walls blue-grey; supports from green (flat) through a
    pale yellow (15 degrees) to red (30 degrees and more). The ramp keeps clear of the
    review's legend colours (``planner.view.palette``: its brown, gold and greens)."""
    if kind == "wall":
        return (0.55, 0.6, 0.75)
    stops = ((0.0, (0.3, 0.75, 0.3)), (15.0, (0.9, 0.8, 0.45)), (30.0, (0.9, 0.2, 0.2)))
    d = min(max(float(inclination_deg), 0.0), 30.0)
    for (a, ca), (b, cb) in zip(stops, stops[1:], strict=False):
        if d <= b:
            t = (d - a) / (b - a)
            return tuple(round(x + t * (y - x), 3) for x, y in zip(ca, cb, strict=True))
    return stops[-1][1]
