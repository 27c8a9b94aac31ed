"""Small exact-enough 2-D convex geometry used by the region methods (metres)."""

from __future__ import annotations

import functools
import types

import numpy as np

from ._jit import jit

#: Vertices closer than this (m) are merged.
MERGE_TOLERANCE = 1e-10
#: The hull's collinearity slack, relative to the points' scale (max(1, |coordinate|) m).
HULL_SLACK = 1e-11
#: Edges shorter than this (m) are ignored by the distance tests (their direction is noise).
EDGE_TOLERANCE = 1e-7


def dedupe(vertices: np.ndarray, tol: float = MERGE_TOLERANCE) -> np.ndarray:
    """Drop consecutive (cyclic) vertices closer than ``tol``."""
    if len(vertices) <= 1:
        return vertices
    keep = [0]
    for i in range(1, len(vertices)):
        if np.linalg.norm(vertices[i] - vertices[keep[-1]]) > tol:
            keep.append(i)
    if len(keep) > 1 and np.linalg.norm(vertices[keep[-1]] - vertices[keep[0]]) <= tol:
        keep.pop()
    return vertices[keep]


def hull(points, tol):
    """Counter-clockwise convex hull of (k, 2) points.

    Andrew's monotone chain on the points snapped to a grid of ``HULL_SLACK`` times
    their scale (``max(1, max |coordinate|)``), with three-point tests that tolerate
    round-off: a turn smaller than the slack (relative to the chord) counts as
    collinear, and of collinear points the outermost are kept whatever order the
    sort put them in (points whose x differ by round-off only are sorted by that
    round-off, not along the line they lie on). Then, while one exists, a vertex within
    ``tol`` (m) of the segment joining its neighbours is dropped (merging
    near-duplicates and near-collinear vertices; the hull moves by at most ``tol``).
    """
    k = points.shape[0]
    if k == 0:
        return points[:0].copy()
    scale = 1.0
    for i in range(k):
        scale = max(scale, abs(points[i, 0]), abs(points[i, 1]))
    slack = HULL_SLACK * scale
    grid = 0.1 * slack
    points = np.floor(points / grid + 0.5) * grid
    # sort by x, then y (a stable sort on y, then on x)
    order = np.argsort(points[:, 1], kind="mergesort")
    order = order[np.argsort(points[order, 0], kind="mergesort")]
    hull = np.empty((2 * k + 1, 2))
    h = 0
    for rep in range(2):
        start = h
        for q in range(k):
            p = points[order[q] if rep == 0 else order[k - 1 - q]]
            skip = h > start and hull[h - 1, 0] == p[0] and hull[h - 1, 1] == p[1]
            while not skip and h >= start + 2:
                ux, uy = hull[h - 1, 0] - hull[h - 2, 0], hull[h - 1, 1] - hull[h - 2, 1]
                vx, vy = p[0] - hull[h - 2, 0], p[1] - hull[h - 2, 1]
                turn = ux * vy - uy * vx
                chord = np.sqrt(vx * vx + vy * vy)
                if turn > slack * chord:  # a left turn: keep the last point
                    break
                if turn >= -slack * chord and ux * vx + uy * vy > vx * vx + vy * vy:
                    skip = True  # collinear, the last point beyond p: p is the inner one
                    break
                h -= 1
            if not skip:
                hull[h, 0], hull[h, 1] = p[0], p[1]
                h += 1
        h -= 1  # the last point of each chain starts the other one
    h = max(h, 1)
    changed = True
    while changed and h >= 2:
        changed = False
        for i in range(h):
            a, c = (i - 1) % h, (i + 1) % h
            ux, uy = hull[c, 0] - hull[a, 0], hull[c, 1] - hull[a, 1]
            vx, vy = hull[i, 0] - hull[a, 0], hull[i, 1] - hull[a, 1]
            size = ux * ux + uy * uy
            t = min(max((ux * vx + uy * vy) / size, 0.0), 1.0) if size > 0.0 else 0.0
            dx, dy = vx - t * ux, vy - t * uy
            if dx * dx + dy * dy <= tol * tol or (
                size > 0.0 and abs(ux * vy - uy * vx) <= slack * np.sqrt(size) and 0.0 <= (ux * vx + uy * vy) <= size
            ):
                hull[i : h - 1] = hull[i + 1 : h].copy()
                h -= 1
                changed = True
                break
    return hull[:h].copy()


def convex_hull(points: np.ndarray, tol: float = MERGE_TOLERANCE) -> np.ndarray:
    """Counter-clockwise hull vertices (the compiled :func:`hull`), collinear points dropped.

    Degenerate inputs give 1 vertex (all points coincide) or 2 (all collinear).
    """
    pts = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 2))
    return compiled().hull(pts, float(tol))


@functools.lru_cache(maxsize=1)
def compiled() -> types.SimpleNamespace:
    """The compiled kernels of this module (the first call compiles or loads them)."""
    return jit(globals(), ("hull",))


def clip(vertices: np.ndarray, a: np.ndarray, b: float, tol: float = 1e-12) -> np.ndarray:
    """Convex polygon (ccw) intersected with the half-plane ``a . x <= b``."""
    if len(vertices) == 0:
        return vertices
    s = vertices @ a - b
    if np.all(s <= tol):
        return vertices
    if np.all(s > tol):
        return vertices[:0]
    out = []
    n = len(vertices)
    for i in range(n):
        j = (i + 1) % n
        si, sj = s[i], s[j]
        if si <= tol:
            out.append(vertices[i])
        if (si <= tol) != (sj <= tol):
            t = si / (si - sj)
            out.append(vertices[i] + t * (vertices[j] - vertices[i]))
    return dedupe(np.array(out))


def box(center: np.ndarray, half_width: float) -> np.ndarray:
    """Counter-clockwise square of the given half width around ``center``."""
    corners = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    return center[None, :] + half_width * corners


def from_halfplanes(A: np.ndarray, b: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Polygon ``{x : A x <= b}`` intersected with the convex polygon ``start``."""
    poly = start
    order = np.argsort(b - A @ start.mean(axis=0))  # tightest first: shrinks fast
    for i in order:
        poly = clip(poly, A[i], b[i])
        if len(poly) == 0:
            break
    return poly


def edge_halfplanes(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit outward normals ``A`` and offsets ``b`` of a ccw polygon's edges (``A x <= b``)."""
    e = np.roll(vertices, -1, axis=0) - vertices
    normals = np.stack([e[:, 1], -e[:, 0]], axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return normals, np.sum(normals * vertices, axis=1)


def _segment_distance(points: np.ndarray, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    d = q - p
    dd = float(d @ d)
    t = np.clip(((points - p) @ d) / dd, 0.0, 1.0) if dd > 0 else np.zeros(len(points))
    return np.linalg.norm(points - (p + t[:, None] * d), axis=1)


def signed_distance(vertices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance of each point to the convex set (> 0 outside); ``-inf``-free.

    Inside a full polygon the value is minus the distance to the nearest edge line
    (a lower bound of the depth). Degenerate sets (segment, point) give the plain
    distance, >= 0. An empty set gives +inf.
    """
    points = np.atleast_2d(points)
    vertices = dedupe(vertices, EDGE_TOLERANCE)
    n = len(vertices)
    if n == 0:
        return np.full(len(points), np.inf)
    if n == 1:
        return np.linalg.norm(points - vertices[0], axis=1)
    if n == 2:
        return _segment_distance(points, vertices[0], vertices[1])
    A, b = edge_halfplanes(vertices)
    s = points @ A.T - b
    worst = s.max(axis=1)
    outside = worst > 0
    if np.any(outside):
        d = np.min(
            np.stack([_segment_distance(points[outside], vertices[i], vertices[(i + 1) % n]) for i in range(n)]),
            axis=0,
        )
        worst = worst.copy()
        worst[outside] = d
    return worst


def centroid(vertices: np.ndarray) -> np.ndarray:
    """Area centroid of a ccw convex polygon (the vertex mean for a segment or a point).

    Unlike the vertex mean it does not depend on how densely the border is sampled.
    """
    if len(vertices) < 3:
        return vertices.mean(axis=0)
    x, y = vertices[:, 0], vertices[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    if abs(area) < 1e-15:
        return vertices.mean(axis=0)
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * area)


def contains(vertices: np.ndarray, points: np.ndarray, tol: float) -> np.ndarray:
    """Vectorised point-in-convex-set test with tolerance ``tol`` (m)."""
    return signed_distance(vertices, points) <= tol


def nearest_point(vertices: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The point of the convex set closest to ``p`` (``p`` itself when inside)."""
    n = len(vertices)
    if n == 1:
        return vertices[0].copy()
    if n >= 3 and signed_distance(vertices, p[None])[0] <= 0:
        return p.copy()
    best, best_d = None, np.inf
    for i in range(n if n >= 3 else 1):
        a, b = vertices[i], vertices[(i + 1) % n]
        d = b - a
        dd = float(d @ d)
        t = np.clip(((p - a) @ d) / dd, 0.0, 1.0) if dd > 0 else 0.0
        q = a + t * d
        dist = np.linalg.norm(p - q)
        if dist < best_d:
            best, best_d = q, dist
    return best
