"""Small exact geometry of contact faces, in numpy: convex polygons in 2-D and the
separating-axis tests of an oriented box against convex solids and triangles.

A face polygon is (v, 2) counter-clockwise vertices in its face frame (metres). Its
edges give half-planes ``A x <= b`` with unit outward normals ``A``. Everything here is
vectorised over query points and deterministic (no solver, no tolerance but the ones
named).
"""

from __future__ import annotations

import numpy as np


def face_frame(normal) -> np.ndarray:
    """The frame of a planar face with unit ``normal`` (3,): z the normal, x the world x axis
    projected on the face (the world y axis for a face facing along x), y = z x x."""
    n = np.asarray(normal, float)
    x = np.array([1.0, 0.0, 0.0]) - n[0] * n
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0.0, 1.0, 0.0]) - n[1] * n
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(n, x), n])


def halfplanes(poly: np.ndarray, edges: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Unit outward edge normals ``A`` (v, 2) and offsets ``b`` (v,) of the counter-clockwise
    convex polygon ``poly`` (v, 2): ``A x <= b`` inside (``edges``: its edge vectors, when
    the caller has them)."""
    if edges is None:
        edges = np.roll(poly, -1, axis=0) - poly
    normals = np.column_stack([edges[:, 1], -edges[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return normals, np.einsum("ij,ij->i", normals, poly)


def signed_area(poly: np.ndarray) -> float:
    """Signed area (m^2) of the polygon ``poly`` (v, 2): > 0 when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def centroid(poly: np.ndarray) -> np.ndarray:
    """Area centroid (2,) of the convex polygon ``poly`` (v, 2), m."""
    x, y = poly[:, 0], poly[:, 1]
    cross = x * np.roll(y, -1) - np.roll(x, -1) * y
    area = 0.5 * np.sum(cross)
    if abs(area) < 1e-15:
        return poly.mean(axis=0)
    cx = np.sum((x + np.roll(x, -1)) * cross) / (6 * area)
    cy = np.sum((y + np.roll(y, -1)) * cross) / (6 * area)
    return np.array([cx, cy])


def clip(poly: np.ndarray, a: np.ndarray, b: float) -> np.ndarray:
    """The part of the convex polygon ``poly`` (v, 2) with ``a . x <= b`` (Sutherland-Hodgman)."""
    if len(poly) == 0:
        return poly
    s = poly @ a - b
    out = []
    n = len(poly)
    for i in range(n):
        j = (i + 1) % n
        if s[i] <= 0:
            out.append(poly[i])
        if (s[i] < 0 < s[j]) or (s[j] < 0 < s[i]):
            t = s[i] / (s[i] - s[j])
            out.append(poly[i] + t * (poly[j] - poly[i]))
    return np.array(out).reshape(-1, 2)


def shrink(poly: np.ndarray, extent: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """The points where a rectangle of half extents ``extent`` (2,; along the frame's axes)
    centred there lies inside ``poly`` with ``margin`` (m) to spare: each edge moved
    inwards by the rectangle's support along its normal plus ``margin``. (0, 2) when empty."""
    A, b = halfplanes(poly)
    out = poly
    for a, off in zip(A, b - np.abs(A) @ np.asarray(extent, float) - margin, strict=True):
        out = clip(out, a, off)
        if len(out) == 0:
            break
    return out


def prepared(poly: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The edge vectors (v, 2) and the half-planes ``A``, ``b`` of :func:`halfplanes` of the
    polygon ``poly`` (v, 2): what :func:`outside` and :func:`closest` compute for each query,
    for a caller that asks many about one polygon."""
    edges = np.roll(poly, -1, axis=0) - poly
    return (edges, *halfplanes(poly, edges))


def outside(poly: np.ndarray, points: np.ndarray, planes: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """(n,) how far each of ``points`` (n, 2) lies beyond the edges of ``poly`` (m; <= 0 inside:
    minus its distance to the nearest edge line; ``planes``: its :func:`halfplanes`, when the
    caller has them)."""
    A, b = halfplanes(poly) if planes is None else planes
    return np.max(np.asarray(points, float) @ A.T - b, axis=1)


def closest(poly: np.ndarray, points: np.ndarray, prep: tuple | None = None) -> np.ndarray:
    """(n, 2) points of the convex polygon ``poly`` (v >= 1, 2) nearest ``points`` (n, 2)
    (``prep``: :func:`prepared` of ``poly``, when the caller keeps it)."""
    points = np.asarray(points, float)
    if len(poly) == 1:
        return np.repeat(poly, len(points), axis=0)
    d, A, b = prepared(poly) if prep is None else prep
    inside = outside(poly, points, planes=(A, b)) <= 0 if len(poly) >= 3 else np.zeros(len(points), dtype=bool)
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    rel = points[:, None, :] - poly[None]
    t = np.clip(np.einsum("nij,ij->ni", rel, d) / dd, 0.0, 1.0)
    gap = rel - t[..., None] * d[None]  # from each edge's nearest point to the query point
    k = np.argmin(np.einsum("nij,nij->ni", gap, gap), axis=1)
    rows = np.arange(len(points))
    out = poly[k] + t[rows, k, None] * d[k]
    out[inside] = points[inside]
    return out


def _cross2(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (h, 2) of ``points`` (n, 2) (Andrew's monotone chain),
    collinear points dropped."""
    pts = np.unique(np.asarray(points, float).reshape(-1, 2), axis=0)
    if len(pts) <= 2:
        return pts

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and _cross2(out[-1] - out[-2], p - out[-2]) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def _overlap(axes: np.ndarray, a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """True when point sets ``a`` (p, 3) and ``b`` (q, 3) overlap by more than ``tol`` along
    every unit axis of ``axes`` (k, 3)."""
    pa, pb = a @ axes.T, b @ axes.T
    return bool(np.all((pa.max(axis=0) - pb.min(axis=0) > tol) & (pb.max(axis=0) - pa.min(axis=0) > tol)))


def box_points(center, rotation, half) -> np.ndarray:
    """(8, 3) corners of the oriented box (``rotation`` columns: its axes; ``half`` extents)."""
    signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
    return (signs * np.asarray(half, float)) @ np.asarray(rotation, float).T + np.asarray(center, float)


def _axes(box_axes: np.ndarray, normals: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The separating axes of an oriented box and a convex solid: both sets of face normals
    and the cross products of their edge directions (degenerate ones dropped)."""
    cross = np.cross(box_axes[:, None, :], edges[None, :, :]).reshape(-1, 3)
    norms = np.linalg.norm(cross, axis=1)
    cross = cross[norms > 1e-9] / norms[norms > 1e-9, None]
    return np.vstack([box_axes, normals, cross])


def box_hits_prism(center, rotation, half, top: np.ndarray, normal: np.ndarray, depth: float, tol: float) -> bool:
    """True when the oriented box overlaps, by more than ``tol`` (m), the convex prism whose
    top is the planar convex polygon ``top`` (v, 3, world) and which extends ``depth`` (m)
    below it along ``-normal``."""
    R = np.asarray(rotation, float).T  # rows: the box's axes
    solid = np.vstack([top, top - depth * np.asarray(normal, float)])
    edges = np.roll(top, -1, axis=0) - top
    sides = np.cross(edges, normal)
    sides /= np.linalg.norm(sides, axis=1, keepdims=True)
    axes = _axes(R, np.vstack([normal, sides]), np.vstack([edges, normal]))
    return _overlap(axes, box_points(center, rotation, half), solid, tol)


def box_hits_triangles(center, rotation, half, triangles: np.ndarray, tol: float) -> np.ndarray:
    """(t,) bool: which ``triangles`` (t, 3, 3) the oriented box overlaps by more than
    ``tol`` (m) along all 13 separating axes (Akenine-Moller's box-triangle test)."""
    tri = np.asarray(triangles, float)
    if len(tri) == 0:
        return np.zeros(0, dtype=bool)
    R = np.asarray(rotation, float)
    h = np.asarray(half, float)
    local = (tri - np.asarray(center, float)) @ R  # box frame: the box is [-h, h]
    edges = np.roll(local, -1, axis=1) - local  # (t, 3 edges, 3)
    normal = np.cross(edges[:, 0], edges[:, 1])
    axes = [np.broadcast_to(np.eye(3)[i], (len(tri), 3)) for i in range(3)] + [normal]
    axes += [np.cross(np.eye(3)[i], edges[:, j]) for i in range(3) for j in range(3)]
    hit = np.ones(len(tri), dtype=bool)
    for a in axes:
        n = np.linalg.norm(a, axis=1)
        ok = n > 1e-12
        u = np.where(ok[:, None], a / np.where(ok, n, 1.0)[:, None], 0.0)
        p = np.einsum("tvk,tk->tv", local, u)
        r = np.abs(u) @ h
        separated = (p.min(axis=1) >= r - tol) | (p.max(axis=1) <= -r + tol)
        hit &= ~(separated & ok)
    return hit
