"""Small exact-enough 2-D convex geometry of support sections (metres, world xy).

Public (``equilibrium.polygon``): what the region methods build on and what the planner
and the viewer use on their sections: :func:`convex_hull`, :func:`signed_distance`,
:func:`contains`, :func:`nearest_point`, :func:`centroid`, :func:`clip`,
:func:`from_halfplanes`, :func:`edge_halfplanes`, :func:`box`, :func:`dedupe`. Polygons are
(v, 2) counter-clockwise vertex arrays; (0, 2) is empty, 1 vertex a point, 2 a segment.
"""

from __future__ import annotations

import functools
import types

import numpy as np

from ._jit import jit

__all__ = [
    "box",
    "centroid",
    "clip",
    "contains",
    "convex_hull",
    "dedupe",
    "edge_halfplanes",
    "from_halfplanes",
    "nearest_point",
    "signed_distance",
]

#: Vertices closer than this (m) are merged.
MERGE_TOLERANCE = 1e-10
#: The hull's collinearity slack, relative to the points' scale (max(1, |coordinate|) m).
HULL_SLACK = 1e-10
#: Edges shorter than this (m) are ignored by the distance tests (their direction is noise).
EDGE_TOLERANCE = 1e-7


def merged(vertices, tol):
    """Kernel: ``vertices`` (v, 2) without the consecutive (cyclic) ones closer than ``tol``.

    A vertex is kept when it is farther than ``tol`` from the last one kept; the last one
    kept is dropped when it is within ``tol`` of the first.
    """
    nv = vertices.shape[0]
    keep = np.empty(nv, np.int64)
    k = 0
    for i in range(nv):
        if k > 0:
            dx, dy = vertices[i, 0] - vertices[keep[k - 1], 0], vertices[i, 1] - vertices[keep[k - 1], 1]
            if np.sqrt(dx * dx + dy * dy) <= tol:
                continue
        keep[k] = i
        k += 1
    if k > 1:
        dx, dy = vertices[keep[k - 1], 0] - vertices[keep[0], 0], vertices[keep[k - 1], 1] - vertices[keep[0], 1]
        if np.sqrt(dx * dx + dy * dy) <= tol:
            k -= 1
    out = np.empty((k, 2))
    for i in range(k):
        out[i, 0], out[i, 1] = vertices[keep[i], 0], vertices[keep[i], 1]
    return out


def dedupe(vertices: np.ndarray, tol: float = MERGE_TOLERANCE) -> np.ndarray:
    """Drop consecutive (cyclic) vertices closer than ``tol`` (:func:`merged`)."""
    if len(vertices) <= 1:
        return vertices
    return compiled().merged(_polygon(vertices), float(tol))


def hull(points, tol):
    """Counter-clockwise convex hull of (k, 2) points (compiled kernel).

    Gift wrapping on the points snapped to a grid of a tenth of ``HULL_SLACK`` times their
    scale (``max(1, max |coordinate|)``): from the lowest-leftmost point, the next vertex is
    the point no other lies to the right of by more than the slack; of points collinear
    within the slack, the farthest. Unlike a sort-based chain, this never depends on the
    order of points whose coordinates differ by round-off only (a sort by x put the
    points of a near-vertical edge in a round-off order, and the chain dropped a real
    vertex 5 cm out). Then, while one exists, a vertex within ``tol`` (m) of the segment
    joining its neighbours is dropped (near-duplicates, near-collinear vertices: the hull
    moves by at most ``tol``); ``tol = 0`` keeps every vertex the wrapping found.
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
    start = 0
    for i in range(1, k):
        if points[i, 0] < points[start, 0] or (points[i, 0] == points[start, 0] and points[i, 1] < points[start, 1]):
            start = i
    out = np.empty((k, 2))
    used = np.zeros(k, np.bool_)
    h = 0
    cur = start
    for _ in range(k):
        out[h, 0], out[h, 1] = points[cur, 0], points[cur, 1]
        used[cur] = True
        h += 1
        cand = -1
        for j in range(k):
            dx, dy = points[j, 0] - points[cur, 0], points[j, 1] - points[cur, 1]
            dj = np.sqrt(dx * dx + dy * dy)
            if dj <= slack:  # the current point itself, or one within the slack of it
                continue
            if cand < 0:
                cand = j
                continue
            cx, cy = points[cand, 0] - points[cur, 0], points[cand, 1] - points[cur, 1]
            dc = np.sqrt(cx * cx + cy * cy)
            turn = cx * dy - cy * dx  # < 0: j is to the right of cur -> cand
            if turn < -slack * max(dc, dj) or (turn <= slack * max(dc, dj) and dj > dc):
                cand = j
        if cand < 0 or cand == start or used[cand]:
            break
        cur = cand
    changed = True
    while changed and h >= 2:
        changed = False
        for i in range(h):
            a, c = (i - 1) % h, (i + 1) % h
            ux, uy = out[c, 0] - out[a, 0], out[c, 1] - out[a, 1]
            vx, vy = out[i, 0] - out[a, 0], out[i, 1] - out[a, 1]
            size = ux * ux + uy * uy
            t = min(max((ux * vx + uy * vy) / size, 0.0), 1.0) if size > 0.0 else 0.0
            dx, dy = vx - t * ux, vy - t * uy
            if dx * dx + dy * dy <= max(tol, slack) ** 2 and h > 2 or (h == 2 and dx * dx + dy * dy <= tol * tol):
                out[i : h - 1] = out[i + 1 : h].copy()
                h -= 1
                changed = True
                break
    return out[:h].copy()


def convex_hull(points: np.ndarray, tol: float = MERGE_TOLERANCE) -> np.ndarray:
    """Counter-clockwise hull vertices (the compiled :func:`hull`), collinear points dropped.

    Degenerate inputs give 1 vertex (all points coincide) or 2 (all collinear).
    """
    pts = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 2))
    return compiled().hull(pts, float(tol))


@functools.lru_cache(maxsize=1)
def compiled() -> types.SimpleNamespace:
    """The compiled kernels of this module (the first call compiles or loads them)."""
    return jit(globals(), ("hull", "merged", "distances", "cut"))


def cut(vertices, A, b, order, tol, merge):
    """Kernel: the convex polygon ``vertices`` (ccw) cut by ``A[i] . x <= b[i]``, ``i`` in ``order``.

    Sutherland-Hodgman, one half-plane at a time: vertices with ``a . x - b <= tol``
    stay, each edge that crosses the line adds its crossing point, then consecutive
    (cyclic) vertices closer than ``merge`` are merged. Empty (0, 2) once a half-plane
    leaves nothing.
    """
    poly = vertices.copy()
    for q in range(order.shape[0]):
        i = order[q]
        nv = poly.shape[0]
        if nv == 0:
            break
        s = np.empty(nv)
        inside = 0
        for v in range(nv):
            s[v] = A[i, 0] * poly[v, 0] + A[i, 1] * poly[v, 1] - b[i]
            if s[v] <= tol:
                inside += 1
        if inside == nv:
            continue
        if inside == 0:
            return poly[:0].copy()
        out = np.empty((2 * nv, 2))
        m = 0
        for v in range(nv):
            w = (v + 1) % nv
            if s[v] <= tol:
                out[m, 0], out[m, 1] = poly[v, 0], poly[v, 1]
                m += 1
            if (s[v] <= tol) != (s[w] <= tol):
                t = s[v] / (s[v] - s[w])
                out[m, 0] = poly[v, 0] + t * (poly[w, 0] - poly[v, 0])
                out[m, 1] = poly[v, 1] + t * (poly[w, 1] - poly[v, 1])
                m += 1
        poly = merged(out[:m], merge)  # near-coincident consecutive vertices merged
    return poly


def _polygon(vertices) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(vertices, dtype=float).reshape(-1, 2))


def clip(vertices: np.ndarray, a: np.ndarray, b: float, tol: float = 1e-12) -> np.ndarray:
    """Convex polygon (ccw) intersected with the half-plane ``a . x <= b`` (:func:`cut`)."""
    A = np.asarray(a, dtype=float).reshape(1, 2)
    return compiled().cut(_polygon(vertices), A, np.array([float(b)]), np.zeros(1, np.int64), tol, MERGE_TOLERANCE)


def box(center: np.ndarray, half_width: float) -> np.ndarray:
    """Counter-clockwise square of the given half width around ``center``."""
    corners = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    return center[None, :] + half_width * corners


def from_halfplanes(A: np.ndarray, b: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Polygon ``{x : A x <= b}`` intersected with the convex polygon ``start`` (:func:`cut`)."""
    start = _polygon(start)
    A = np.ascontiguousarray(A, dtype=float).reshape(-1, 2)
    b = np.ascontiguousarray(b, dtype=float).reshape(-1)
    order = np.argsort(b - A @ start.mean(axis=0), kind="stable")  # tightest first: shrinks fast
    return compiled().cut(start, A, b, order, 1e-12, MERGE_TOLERANCE)


def edge_halfplanes(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit outward normals ``A`` and offsets ``b`` of a ccw polygon's edges (``A x <= b``)."""
    e = np.roll(vertices, -1, axis=0) - vertices
    normals = np.stack([e[:, 1], -e[:, 0]], axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return normals, np.sum(normals * vertices, axis=1)


def distances(vertices, points, edge_tol):
    """Kernel of :func:`signed_distance` on (v, 2) ``vertices`` and (n, 2) ``points``.

    Consecutive (cyclic) vertices closer than ``edge_tol`` are merged first (as
    :func:`dedupe`).
    """
    V = merged(vertices, edge_tol)
    m = V.shape[0]
    out = np.empty(points.shape[0])
    if m == 0:
        out[:] = np.inf
        return out
    edges = m if m >= 3 else m - 1  # a segment: its one edge; a point: none
    A = np.empty((m, 2))
    b = np.empty(m)
    for i in range(m if m >= 3 else 0):  # the edge lines of a full polygon
        j = (i + 1) % m
        ex, ey = V[j, 0] - V[i, 0], V[j, 1] - V[i, 1]
        size = np.sqrt(ex * ex + ey * ey)
        A[i, 0], A[i, 1] = ey / size, -ex / size
        b[i] = A[i, 0] * V[i, 0] + A[i, 1] * V[i, 1]
    for q in range(points.shape[0]):
        px, py = points[q, 0], points[q, 1]
        worst = -np.inf
        if m >= 3:
            for i in range(m):
                worst = max(worst, A[i, 0] * px + A[i, 1] * py - b[i])
            if worst <= 0.0:
                out[q] = worst
                continue
        if m == 1:
            out[q] = np.sqrt((px - V[0, 0]) ** 2 + (py - V[0, 1]) ** 2)
            continue
        best = np.inf
        for i in range(edges):
            j = (i + 1) % m
            dx, dy = V[j, 0] - V[i, 0], V[j, 1] - V[i, 1]
            dd = dx * dx + dy * dy
            t = 0.0
            if dd > 0.0:
                t = min(max(((px - V[i, 0]) * dx + (py - V[i, 1]) * dy) / dd, 0.0), 1.0)
            best = min(best, np.sqrt((px - V[i, 0] - t * dx) ** 2 + (py - V[i, 1] - t * dy) ** 2))
        out[q] = best
    return out


def signed_distance(vertices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance (m) of each point to the convex set (> 0 outside); ``-inf``-free.

    Inside a full polygon the value is minus the distance to the nearest edge line
    (a lower bound of the depth). Degenerate sets (segment, point) give the plain
    distance, >= 0. An empty set gives +inf. Edges shorter than ``EDGE_TOLERANCE`` are
    merged first. Compiled (:func:`distances`).
    """
    xy = np.atleast_2d(np.asarray(points, dtype=float))[..., :2]
    return compiled().distances(_polygon(vertices), _polygon(xy), float(EDGE_TOLERANCE))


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
