"""The structured battery: contact sets real robots stand on, every method against the reference.

Random tilts (``cases.py``) miss the geometry where round-off bites: identical normals at
different heights, tangents exactly along world axes, vertical walls, a knife edge, the
vertical exactly on a pyramid face. Each family below is built exactly and again with the
round-off forward kinematics leaves (normals tilted by 1e-10 to 1e-7 rad, tangents turned
by 1e-12 to 1e-6 rad), seeded. Every method is compared with the independent face-form
LP of ``reference.py`` in the documented shift model (the library's; equal to the
appendix's exact model for 4 and 8 generators):

- verdicts: a verdict that differs from the reference's is wrong when the reference
  margin (its robustness minus e_max, N) is farther than ``MARGIN`` from zero; ``qf``
  (sufficient) may only say "not stable" wrongly, ``socp`` (exact cones) only "stable";
- support polygons: each vertex nudged ``NUDGE`` outwards must be unstable and inwards
  stable (margins beyond ``POLYGON_MARGIN``; ``qf`` may be smaller, never larger);
  vertices on the bounding square are not nudged outwards (they are the clip).

Run by hand for the full table (docs/correctness.md)::

    .venv/bin/python tests/structured.py [--draws 4] [--seed 0] [--planner tests/data/planner_states.json]

The suite runs a quick size (``tests/test_structured.py``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from reference import shift_model_robustness, shift_model_stable  # noqa: E402

import equilibrium as eq  # noqa: E402

MASS = 58.0
#: Verdicts within this reference margin (N) of the boundary may go either way.
MARGIN = 0.5
#: Polygon vertices are nudged by this (m) along the ray from the polygon's centroid.
NUDGE = 1e-4
#: A nudged vertex is wrong only when its reference margin exceeds this (N) on the wrong side.
POLYGON_MARGIN = 1e-3
#: Parameter sets (generators, e_max N) of every stance outside the "cones" family.
PARAMETERS = ((4, 0.0), (8, 0.0), (4, 5.0), (8, 12.0))
#: Half-length and half-width (m) of a sole, half-side of a hand patch.
SOLE, HAND = (0.12, 0.07), 0.02
#: The name the batteries give :func:`equilibrium.are_stable` (not a registered method).
ONESHOT = "oneshot"
_BOX = eq.base.REGION_HALF_WIDTH * (1 - 1e-9)


@dataclass(frozen=True)
class Stance:
    """One contact set with its CoMs; ``t1`` are the first tangents (exact frames)."""

    family: str
    kind: str
    points: np.ndarray
    normals: np.ndarray
    t1: np.ndarray
    mu: float | np.ndarray = 0.5
    parameters: tuple[tuple[int, float], ...] = PARAMETERS
    coms: np.ndarray = field(default=None)

    def contacts(self) -> eq.ContactSet:
        return eq.ContactSet(self.points, self.normals, self.mu, tangents=self.t1)


# -- geometry, built exactly ---------------------------------------------------------------
def rot_z(quarter_turns: int = 0, angle: float | None = None) -> np.ndarray:
    """Rotation about z; multiples of 90 degrees are exact (0 and +-1 entries)."""
    if angle is None:
        c, s = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][quarter_turns % 4]
    else:
        c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def axis_angle(axis, angle: float) -> np.ndarray:
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def patch(centre, R: np.ndarray, half: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Four corners of a rectangle in the frame ``R`` (normal = R z, t1 = R x)."""
    a, b = half
    local = np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])
    pts = np.asarray(centre, float) + local @ R.T
    return pts, np.tile(R[:, 2], (4, 1)), np.tile(R[:, 0], (4, 1))


def stack(*patches) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return tuple(np.vstack([p[i] for p in patches]) for i in range(3))


def sole(centre, quarter_turns: int = 0, R: np.ndarray | None = None):
    return patch(centre, rot_z(quarter_turns) if R is None else R, SOLE)


def hand(centre, R: np.ndarray):
    return patch(centre, R, (HAND, HAND))


def surface_frame(normal_tilt_deg: float, azimuth_quarter: int) -> np.ndarray:
    """Frame of a surface tilted about a horizontal world axis (x for azimuth 0, y for 1)."""
    axis = [1.0, 0.0, 0.0] if azimuth_quarter % 2 == 0 else [0.0, 1.0, 0.0]
    return axis_angle(axis, np.deg2rad(normal_tilt_deg) * (1 if azimuth_quarter < 2 else -1))


def wall_frame(normal) -> np.ndarray:
    """Frame of a vertical wall with the given horizontal inward normal (t1 = world z)."""
    n = np.asarray(normal, float)
    t1 = np.array([0.0, 0.0, 1.0])
    return np.column_stack([t1, np.cross(n, t1), n])


# -- the families ----------------------------------------------------------------------------
def stairs() -> list[Stance]:
    out = []
    for q in (0, 1):  # yaw exactly 0 and exactly 90 degrees
        d = rot_z(q)[:, 0]  # walking direction
        side = rot_z(q)[:, 1]
        two = stack(sole(0.0 * d + 0.1 * side, q), sole(0.3 * d - 0.1 * side + [0, 0, 0.15], q))
        three = stack(sole(0.1 * side, q), sole(0.3 * d - 0.1 * side + [0, 0, 0.15], q), sole(0.6 * d + [0, 0, 0.3], q))
        out += [
            Stance("stairs", f"two soles yaw {90 * q}", *two),
            Stance("stairs", f"three soles yaw {90 * q}", *three),
        ]
    return out


def coplanar() -> list[Stance]:
    return [
        Stance("coplanar", "side by side", *stack(sole([0, 0.12, 0]), sole([0, -0.12, 0]))),
        Stance("coplanar", "touching", *stack(sole([0, 0.07, 0]), sole([0, -0.07, 0]))),
        Stance("coplanar", "overlapping", *stack(sole([0, 0.03, 0]), sole([0.05, -0.03, 0]))),
        Stance("coplanar", "one foot", *sole([0.2, -0.1, 0.05])),
        Stance("coplanar", "one foot at 45 deg", *sole([0.2, -0.1, 0.05], R=rot_z(angle=np.pi / 4))),
    ]


def hands() -> list[Stance]:
    feet = stack(sole([0, 0.1, 0]), sole([0.3, -0.1, 0.15]))
    out = []
    for deg in (15.0, 27.0, 45.0):  # a handrail inclined along x, its top surface facing up
        R = surface_frame(-deg, 1)
        rail = hand([0.5, -0.45, 1.0], R)
        other = hand([0.2, 0.45, 0.9], R)
        out.append(Stance("hands", f"right hand on a {deg:g} deg rail", *stack(feet, rail)))
        out.append(Stance("hands", f"both hands on {deg:g} deg rails", *stack(feet, rail, other)))
    out.append(Stance("hands", "hand on a vertical wall", *stack(feet, hand([0.4, -0.5, 1.2], wall_frame([0, 1, 0])))))
    brace = stack(hand([-0.4, 0.0, 1.2], wall_frame([1, 0, 0])), hand([0.4, 0.0, 1.2], wall_frame([-1, 0, 0])))
    out.append(Stance("hands", "two hands bracing opposed walls", *brace))
    walls = stack(
        brace, sole([-0.45, 0.3, 0.6], R=wall_frame([1, 0, 0])), sole([0.45, -0.3, 0.6], R=wall_frame([-1, 0, 0]))
    )
    out.append(Stance("hands", "hands and feet on opposed walls", *walls))
    return out


def degenerate() -> list[Stance]:
    up = np.array([[0.0, 0.0, 1.0]])
    x = np.array([[1.0, 0.0, 0.0]])

    def flat(points):
        p = np.asarray(points, float)
        return p, np.repeat(up, len(p), 0), np.repeat(x, len(p), 0)

    corners = sole([0.1, 0.0, 0.0])[0]
    return [
        Stance("degenerate", "one point", *flat([[0.1, 0.2, 0.0]])),
        Stance("degenerate", "two points", *flat([[0.0, 0.0, 0.0], [0.2, 0.1, 0.0]])),
        Stance("degenerate", "knife edge", *flat([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.3, 0.0, 0.1]])),
        Stance("degenerate", "repeated points", *flat(np.repeat(corners, 2, axis=0))),
        Stance("degenerate", "1 mm patch", *patch([0.0, 0.0, 0.0], np.eye(3), (5e-4, 5e-4))),
        Stance("degenerate", "points 5 m apart", *flat([[0.0, 0.0, 0.0], [5.0, 0.0, 0.0], [2.5, 0.5, 0.0]])),
    ]


def friction() -> list[Stance]:
    out = []
    base = stack(sole([0, 0.1, 0]), sole([0.3, -0.1, 0.15]))
    for mu in (0.05, 0.3, 1.0, 2.0, 1e6):
        out.append(Stance("friction", f"steps mu={mu:g}", *base, mu=mu))
    for mu in (0.3, 1.0):
        for m in (4, 8):
            for where in ("generator", "face"):
                # tilt both soles so that the vertical lies exactly on a generator / face of the
                # pyramid: generator j at angle pi/4 + 2 pi j/m (from t2 towards t1), face between
                angle = np.pi / 4 + (np.pi / m if where == "face" else 0.0)
                slope = np.arctan(mu * (np.cos(np.pi / m) if where == "face" else 1.0))
                axis = -np.cos(angle) * np.array([1.0, 0, 0]) + np.sin(angle) * np.array([0, 1.0, 0])
                R = axis_angle(axis, -slope)
                st = stack(sole([0, 0.12, 0], R=R), sole([0.1, -0.12, 0.05], R=R))
                params = tuple((m, e) for e in (0.0, 5.0, 20.0))
                out.append(Stance("friction", f"vertical on a {where} m={m} mu={mu:g}", *st, mu=mu, parameters=params))
    return out


def cones() -> list[Stance]:
    params = tuple((m, e) for m in (3, 4, 5, 6, 8, 16) for e in (0.0, 2.0, 5.0, 10.0, 20.0))
    feet = stack(sole([0, 0.1, 0]), sole([0.3, -0.1, 0.15]))
    rail = hand([0.5, -0.45, 1.0], surface_frame(-27.0, 1))
    return [
        Stance("cones", "steps", *feet, parameters=params),
        Stance("cones", "steps and rail", *stack(feet, rail), parameters=params),
    ]


FAMILIES = {
    "stairs": stairs,
    "coplanar": coplanar,
    "hands": hands,
    "degenerate": degenerate,
    "friction": friction,
    "cones": cones,
}


# -- round-off and CoMs --------------------------------------------------------------------------
def roundoff(stance: Stance, rng: np.random.Generator) -> Stance:
    """The stance as forward kinematics gives it: each contact's frame turned by round-off.

    One draw per contact patch (4 points, or 1 point when isolated): normals tilted by
    10^U(-10, -7) rad about a random horizontal axis, tangents turned about the normal
    by 10^U(-12, -6) rad.
    """
    n, t1 = stance.normals.copy(), stance.t1.copy()
    tilt = 10.0 ** rng.uniform(-10, -7)
    turn = 10.0 ** rng.uniform(-12, -6)
    for start in range(0, len(n), 4):
        sl = slice(start, start + 4)
        axis = np.cross(n[start], rng.normal(size=3))
        R = axis_angle(n[start], turn * rng.choice([-1, 1])) @ axis_angle(axis, tilt)
        n[sl], t1[sl] = n[sl] @ R.T, t1[sl] @ R.T
    kind = f"{stance.kind} dn={tilt:.0e} dt={turn:.0e}"
    return Stance(stance.family + "+roundoff", kind, stance.points, n, t1, stance.mu, stance.parameters)


def with_coms(stance: Stance, rng: np.random.Generator, n: int = 8) -> Stance:
    """CoMs around the contacts: uniform in their xy box grown by 0.25 m, two near their
    centroid, one 30 m away."""
    lo, hi = stance.points[:, :2].min(0) - 0.25, stance.points[:, :2].max(0) + 0.25
    xy = np.vstack(
        [
            rng.uniform(lo, hi, size=(n - 3, 2)),
            stance.points[:, :2].mean(0) + rng.uniform(-0.02, 0.02, size=(2, 2)),
            stance.points[:, :2].mean(0) + 30.0 * rng.normal(size=(1, 2)) / np.sqrt(2),
        ]
    )
    coms = np.column_stack([xy, np.full(len(xy), stance.points[:, 2].max() + 0.8)])
    return Stance(
        stance.family, stance.kind, stance.points, stance.normals, stance.t1, stance.mu, stance.parameters, coms
    )


#: The "cones" family's parameters in the suite's quick size (every m, every e_max once).
QUICK_CONES = ((3, 5.0), (4, 20.0), (5, 2.0), (6, 10.0), (8, 0.0), (16, 20.0))


def stances(seed: int = 0, draws: int = 1, quick: bool = False) -> list[Stance]:
    """Every family exactly, plus ``draws`` round-off variants of each stance, with CoMs.

    ``quick`` (the suite's size) keeps six of the "cones" family's 30 parameter sets.
    """
    rng = np.random.default_rng(seed)
    out = []
    for build in FAMILIES.values():
        for stance in build():
            if quick and stance.family == "cones":
                stance = Stance(
                    stance.family, stance.kind, stance.points, stance.normals, stance.t1, stance.mu, QUICK_CONES
                )
            out.append(with_coms(stance, rng))
            out += [with_coms(roundoff(stance, rng), rng) for _ in range(draws)]
    return out


def planner_stances(path: Path) -> list[Stance]:
    """The planner's own tests (``planner plan --dump-tests``): contact sets, CoMs, settings."""
    data = json.loads(Path(path).read_text())
    out = []
    for row in data["tests"]:
        params = ((int(row["generators"]), float(row["e_max"])),)
        out.append(
            Stance(
                "planner",
                row["scenario"],
                np.array(row["points"]),
                np.array(row["normals"]),
                np.array(row["tangents"]),
                np.array(row["mu"]),
                params,
                np.array(row["coms"]),
            )
        )
    return out


# -- the comparison ----------------------------------------------------------------------------
@dataclass
class Tally:
    verdicts: int = 0
    wrong: int = 0
    near: int = 0
    vertices: int = 0
    wrong_vertices: int = 0
    errors: int = 0
    examples: list = field(default_factory=list)


class Reference:
    """The reference's verdicts and margins of one stance, cached per (m, e_max, point).

    Points are rounded to 1e-8 m first, so that the nudged vertices of methods whose
    polygons agree are decided once. Where HiGHS cannot settle the LP (it happens on
    boundary cases whose forces all lie on cone edges), the verdict is None and the
    margin 0: the point counts as a boundary case.
    """

    def __init__(self, stance: Stance, mass: float = MASS) -> None:
        c = stance.contacts()
        self.args = (c.points, c.normals, c.t1, c.t2, c.mu, mass)
        self.cache: dict = {}

    @staticmethod
    def _key(com: np.ndarray) -> tuple:
        return tuple(np.round(np.asarray(com, float), 8))

    def stable(self, m: int, e: float, com: np.ndarray) -> bool | None:
        key = ("v", m, e, self._key(com))
        if key not in self.cache:
            try:
                self.cache[key] = shift_model_stable(*self.args, m, e, np.array(key[3]))
            except RuntimeError:
                self.cache[key] = None
        return self.cache[key]

    def margin(self, m: int, e: float, com: np.ndarray) -> float:
        key = ("r", m, self._key(com))
        if key not in self.cache:
            try:
                self.cache[key] = shift_model_robustness(*self.args, m, np.array(key[2]))
            except RuntimeError:
                self.cache[key] = e  # undecidable by the reference: a boundary case
        return self.cache[key] - e


def compare(stance: Stance, methods: tuple[str, ...], polygons: bool, tallies: dict) -> None:
    compare_with(stance, Reference(stance), methods, polygons, tallies)


def compare_with(stance: Stance, ref: Reference, methods: tuple[str, ...], polygons: bool, tallies: dict) -> None:
    """Add ``stance``'s verdicts and polygon checks for ``methods`` to ``tallies``."""
    contacts = stance.contacts()
    for m, e in stance.parameters:
        decided = [ref.stable(m, e, c) for c in stance.coms]
        known = np.array([d is not None for d in decided])
        expected = np.array([bool(d) for d in decided])
        for method in methods:
            t = tallies.setdefault((stance.family, method), Tally())
            try:
                if method == ONESHOT:  # the lean path: raw arrays to lp's verdicts
                    test = None
                    got = eq.are_stable(
                        stance.points,
                        stance.normals,
                        stance.mu,
                        stance.coms,
                        mass=MASS,
                        generators=m,
                        e_max=e,
                        tangents=stance.t1,
                    )
                else:
                    test = eq.make_test(method, contacts, mass=MASS, generators=m, e_max=e)
                    got = test.are_stable(stance.coms)
            except eq.NotQuasiFlatError:
                continue
            except Exception as exc:  # an exception instead of an answer is a failure
                t.errors += 1
                t.examples.append((stance.kind, m, e, f"{type(exc).__name__}: {exc}"))
                continue
            t.verdicts += len(got)
            differ = got != expected
            if method == "qf":
                differ = got & ~expected
            elif method == "socp":
                differ = ~got & expected
            t.near += int(np.count_nonzero(differ & ~known))
            differ &= known
            for j in np.flatnonzero(differ):
                margin = ref.margin(m, e, stance.coms[j])
                if abs(margin) > MARGIN:
                    t.wrong += 1
                    t.examples.append(
                        (
                            stance.kind,
                            m,
                            e,
                            f"com {stance.coms[j].round(4).tolist()}: {bool(got[j])} at margin {margin:.3g} N",
                        )
                    )
                else:
                    t.near += 1
            if polygons and method in eq.available_methods(supports="support_polygon"):
                check_polygon(stance, method, test, m, e, ref, t)


def nudged(poly: np.ndarray) -> list[tuple[np.ndarray, str]]:
    """(point, "in" / "out") pairs: each vertex moved ``NUDGE`` along the ray from the centroid."""
    g = poly.mean(axis=0)
    out = []
    if len(poly) == 1:
        for d in ((1, 0), (0, 1), (-1, 0), (0, -1)):
            out.append((poly[0] + NUDGE * np.array(d, float), "out"))
        return out
    if len(poly) == 2:
        along = (poly[1] - poly[0]) / np.linalg.norm(poly[1] - poly[0])
        normal = np.array([-along[1], along[0]])
        for v, s in ((poly[1], 1.0), (poly[0], -1.0)):
            out += [(v + NUDGE * s * along, "out"), (v + NUDGE * normal, "out"), (v - NUDGE * normal, "out")]
        return out
    for v in poly:
        d = v - g
        d /= np.linalg.norm(d)
        out.append((v - NUDGE * d, "in"))
        out.append((v + NUDGE * d, "out"))
    return out


def check_polygon(stance: Stance, method: str, test, m: int, e: float, ref: Reference, t: Tally) -> None:
    try:
        poly = test.support_polygon()
    except Exception as exc:
        t.errors += 1
        t.examples.append((stance.kind, m, e, f"support_polygon: {type(exc).__name__}: {exc}"))
        return
    origin = test.problem.origin[:2]
    z = stance.points[:, 2].max() + 0.8
    for point, side in nudged(poly) if len(poly) else []:
        on_box = np.max(np.abs(point - origin)) >= _BOX - 2 * NUDGE
        if side == "out" and on_box:
            continue
        com = np.array([point[0], point[1], z])
        t.vertices += 1
        stable = ref.stable(m, e, com)
        if stable is None:
            continue
        if side == "in" and not stable and ref.margin(m, e, com) < -POLYGON_MARGIN:
            bad = "vertex nudged in is unstable"
        elif side == "out" and stable and method != "qf" and ref.margin(m, e, com) > POLYGON_MARGIN:
            bad = "vertex nudged out is stable"
        else:
            continue
        t.wrong_vertices += 1
        t.examples.append((stance.kind, m, e, f"{bad}: {point.round(5).tolist()} ({len(poly)} vertices)"))
    if len(poly) == 0 and method != "qf":  # empty (qf, sufficient, may be): the reference must reject
        centroid = np.append(stance.points[:, :2].mean(0), z)
        for com in [centroid, *([] if stance.coms is None else stance.coms[:3])]:
            t.vertices += 1
            if ref.stable(m, e, com) and ref.margin(m, e, com) > POLYGON_MARGIN:
                t.wrong_vertices += 1
                t.examples.append((stance.kind, m, e, f"empty polygon but {com.round(4).tolist()} is stable"))


def run(
    stance_list: list[Stance], methods: tuple[str, ...] | None = None, polygons: bool = True, progress=None
) -> dict:
    methods = methods or (*eq.available_methods(), ONESHOT)
    tallies: dict = {}
    for i, stance in enumerate(stance_list):
        compare(stance, methods, polygons, tallies)
        if progress:
            progress(i + 1, len(stance_list))
    return tallies


def table(tallies: dict) -> str:
    families = sorted({f for f, _ in tallies})
    methods = sorted({m for _, m in tallies})
    lines = [
        "| family | method | verdicts | wrong (> 0.5 N) | within 0.5 N | polygon points | wrong points | exceptions |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for f in families:
        for m in methods:
            t = tallies.get((f, m))
            if t is None:
                continue
            lines.append(
                f"| {f} | {m} | {t.verdicts} | {t.wrong} | {t.near} | {t.vertices} | {t.wrong_vertices} | {t.errors} |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--draws", type=int, default=4, help="round-off variants of each stance (default 4)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--planner",
        type=Path,
        action="append",
        default=[],
        help="also replay a dump of the planner's tests (repeatable)",
    )
    parser.add_argument("--methods", default=None, help="comma-separated methods (default: all)")
    args = parser.parse_args()
    st = stances(args.seed, args.draws)
    for path in args.planner:
        st += planner_stances(path)
    methods = tuple(args.methods.split(",")) if args.methods else None
    t0 = time.perf_counter()

    def progress(i, n):
        if i % 10 == 0 or i == n:
            print(f"  {i}/{n} stances, {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)

    tallies = run(st, methods, progress=progress)
    print(table(tallies))
    bad = [(k, t) for k, t in tallies.items() if t.wrong or t.wrong_vertices or t.errors]
    for (family, method), t in bad:
        for ex in t.examples[:5]:
            print(f"{family} {method}: {ex}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
