"""The surface-sequence stage: which surface each foot lands on, and roughly where, before any posture.

A graph search (weighted A*) over stances of the feet. Footholds are the points of a grid
(at most ``FootstepOptions.spacing`` apart, edge to edge in each face's own frame) on
every foot surface (a planned sole is clamped whole onto its face), within ``corridor``
of the root path (the root path is a guide, not a
rail: lanes beside it and bridges off its axis are in). A foothold's heading is the root
path's, smoothed over ``turn_window`` along it, so that a corner is turned over several
steps. A step moves the feet alternately; a stance is admitted when

- its feet are between ``min_foot_gap`` and ``max_foot_distance`` apart (horizontally),
  within ``max_rise`` in height, headings within ``max_yaw_gap``, not crossed (each foot
  on its own side of the other: ``cross_margin``);
- the trunk is free of the world at its midpoint and over the foot that stays alone (the
  root path's reachability condition (i): a wall beside the body; not its hips' reach, which
  the footholds themselves bound);
- its contact set has a (robust) support section at the plan's e_max (the planner's own
  test, ``Stability.support_polygon``), and so does the foot that stays alone while the
  other swings. Where the feet alone have none, a hand on a surface its database reaches
  from the stance's root is tried (the stance then *needs a hand*).

Sections are computed only for stances the search pops (lazy evaluation), and cached.
Decisions count work (expansions), never seconds, and every tie is broken by insertion
order: the same seed gives the same footsteps on every machine.

The result is a list of :class:`Footstep` (limb, planned contact, whether a hand must
hold) that the whole-body stage realises; a :class:`NoFootsteps` says why none was found
(the farthest progress along the path, the stances that failed there).
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
import math
from dataclasses import dataclass

import numpy as np

import equilibrium as eq
from robots import LimbRole
from scenarios.rules import Number, check_fields

from .bounds import SurfaceBounds
from .contacts import on_surface, oriented_frame, patch_extent, project
from .headings import heading, mean_yaw, wrap_angle, yaw_rotation
from .plan import Contact
from .witness import turned

__all__ = ["FootstepOptions", "FootstepPlanner", "Footstep", "Footsteps", "NoFootsteps", "hold_key"]


@dataclass(frozen=True)
class FootstepOptions:
    """Settings of the surface-sequence stage.

    Attributes:
        spacing: foothold grid step on each face, m (0.10).
        corridor: footholds lie within this of the root path (horizontally), m (0.70).
        turn_window: a foothold's heading is the root path's chord over this arc length
            around its nearest point, m (0.6).
        max_rise: largest height difference between the two feet, m (0.25).
        min_width, max_width: the feet's offset across the stance's heading (each foot on
            its own side), m (0.18: side by side, closer, the knees of HRP-2-sized legs
            touch; 0.40) ...
        tandem_width, tandem_stride: ... or at least ``tandem_width`` across when they are at
            least ``tandem_stride`` apart along it (0.06, 0.20 m: nearly in line on a narrow
            bridge; in line, the knees of a step cross) ...
        inline_stride: ... or in line (not crossed) when at least this apart along, m (0.40).
        max_stride: their offset along the heading, m (0.45).
        reach_slack: a planned stance's feet may be this much farther apart than
            ``max_foot_distance``, m (0.03: the footholds are a grid; the whole-body stage
            realises a planned contact or a candidate within ``GUIDE_RADIUS`` of it, and that
            one keeps ``max_foot_distance``).
        max_yaw_gap: largest heading difference between the two feet, degrees (35).
        max_turn: a landing foot turns at most this from the staying foot, degrees (30).
        max_expansions: stances expanded before the stage gives up (4000): a count, so that
            the outcome is the same on every machine.
        path_weight: cost per m of a stance's midpoint off the root path, per step (0.5).
        hand_cost: cost of a step whose stance needs a hand (0.5).
        yaw_weight: cost per rad between a landing foot's heading and the guide's there (1.0).
        width_weight: cost per m between a stance's width (across its heading) and the
            robot's nominal one (3.0: lanes side by side rather than in line).
        greed: weight of the heuristic in A* (4.0): the root path's length left from the
            stance's nearest point (or the distance to the goal, if longer), in half strides,
            or the turns left to the goal's heading, in steps (ties:
            the deeper stance first).
    """

    spacing: float = 0.10
    corridor: float = 0.70
    turn_window: float = 0.6
    max_rise: float = 0.25
    min_width: float = 0.18
    max_width: float = 0.40
    tandem_width: float = 0.06
    tandem_stride: float = 0.20
    inline_stride: float = 0.40
    max_stride: float = 0.45
    reach_slack: float = 0.03
    max_yaw_gap: float = 35.0
    max_turn: float = 30.0
    max_expansions: int = 4000
    path_weight: float = 0.5
    hand_cost: float = 0.5
    yaw_weight: float = 1.0
    width_weight: float = 3.0
    greed: float = 4.0

    def __post_init__(self) -> None:
        positive, non_negative = Number(lo=0, lo_open=True), Number(lo=0)
        rules = dict.fromkeys(_POSITIVE, positive) | dict.fromkeys(_NON_NEGATIVE, non_negative)
        check_fields(self, rules | {"max_expansions": Number(lo=1, integer=True)}, ValueError, "footsteps")


#: The fields of :class:`FootstepOptions` that are numbers > 0, and >= 0.
_POSITIVE = (
    "spacing",
    "corridor",
    "turn_window",
    "max_rise",
    "min_width",
    "max_width",
    "tandem_stride",
    "inline_stride",
    "max_stride",
    "reach_slack",
    "max_yaw_gap",
    "max_turn",
    "greed",
)
_NON_NEGATIVE = ("path_weight", "hand_cost", "yaw_weight", "width_weight", "tandem_width")


@dataclass(frozen=True)
class Footstep:
    """One planned step: ``limb`` lands as ``contact`` (its patch on the surface, heading
    ``yaw`` rad); ``hold`` and ``stay``: the footholds of the landing and of the staying foot, as
    :func:`hold_key` gives them (:attr:`ban` is what a replan bans when the step cannot be
    realised)."""

    limb: str
    contact: Contact
    yaw: float
    hold: tuple | None
    stay: tuple | None
    #: where a hand holds when the step needs one: ``(hand limb, its planned Contact)``, the
    #: place the stage found that gives the single support (else the stance) a section
    grasp: tuple | None = None

    @property
    def hand(self) -> bool:
        """The stance (or the single support before it) needs a hand (at :attr:`grasp`)."""
        return self.grasp is not None

    @property
    def ban(self) -> tuple:
        """``(limb, hold, the staying foot's surface)``: the step as a replan bans it (the
        staying foot as realised may lie a few cm from where it was planned)."""
        return (self.limb, self.hold, None if self.stay is None else self.stay[0])


def hold_key(surface_label: str, position: np.ndarray) -> tuple:
    """A foothold's identity across replans: its surface and its position on a 1 cm grid."""
    return (surface_label, *np.round(np.asarray(position, float) / HOLD_GRID).astype(int).tolist())


@dataclass(frozen=True)
class Footsteps:
    """The footsteps from the start stance to the goal, and the stage's work."""

    steps: tuple[Footstep, ...]
    expansions: int
    sections: int


@dataclass(frozen=True)
class NoFootsteps:
    """No footstep sequence: ``exhausted`` (every admitted stance was expanded: none reaches
    the goal) or the expansion budget ran out; ``progress`` (m of ``length`` along the root
    path) is the farthest midpoint of an admitted stance; ``blocked`` counts why stances
    were refused (reason -> count)."""

    exhausted: bool
    progress: float
    length: float
    expansions: int
    blocked: dict


#: Distinct hand places tried per hand where the feet alone have no section.
HAND_TRIES = 10
#: Hand places tried are one per cell of this size (m) on their face.
PLACE_CELL = 0.15
#: A hand's frame z axis holds a surface with its normal within arccos of this (60 degrees).
HAND_ALIGNMENT = 0.5
#: A hand face within this of a standing root's height, and horizontally of a foot's
#: face, may hold with that foot (m): the arm's reach, generously.
HAND_REACH = 0.75
#: ... and its top at least this above the foot's face (m)
HAND_MIN_RISE = 0.4
#: The roots from which hand places are looked for are snapped to this grid (m).
ROOT_GRID = 0.05
#: The headings of planned feet are multiples of this, degrees (the start's excepted).
YAW_GRID = 5.0
#: A step moves its foot at least this far (m).
NULL_STEP = 0.05
#: A foot never lands more than this (m) behind where it was, along the guide.
BACK = 0.05
#: A planned foot's volume: its patch this much wider (m) ...
FOOT_MARGIN = 0.0
#: ... up to this above its face (m: the sole and the ankle)
FOOT_HEIGHT = 0.05
#: The vectorised pre-filter of landings is this much looser than the exact conditions (m).
SLACK = 0.05
#: At the goal both feet face the goal's heading to within this (rad: 15 degrees).
GOAL_YAW = np.deg2rad(15.0)


#: Fresh hand places a single support may grasp at, each a branch of the search ...
HAND_BRANCHES = 3
#: ... the k-th (best first) at this extra cost (a step costs 1)
HAND_RANK_COST = 0.25
#: A witnessed hand place is also tried turned this far either way about its normal (rad).
WITNESS_TURN = math.radians(30.0)
#: A single support that needs a hand tries witnesses at this many of its places, at most
#: (ranked as :meth:`FootstepPlanner._hand_options` ranks them: each costs whole-body IKs)
WITNESS_TRIES = 6
#: The bins along the heading (m) that :meth:`FootstepPlanner._hand_options` spreads its witnessed places over.
WITNESS_BIN = 0.15
#: The crouched root of :meth:`FootstepPlanner._roots`, a fraction of the root height.
CROUCH = 0.72
#: A stance whose legs collided rules out those as narrow, to this (m), with a heading gap as
#: large, to this (rad: 5 degrees): :meth:`FootstepPlanner.learn_clash`.
CLASH_WIDTH = 0.01
CLASH_TURN = math.radians(5.0)

#: The cost of giving up a hand's place while it must hold (no stance without it on the way,
#: and no other hand to take over): the realisation cannot make that, except by a way of its
#: own, so the search first looks for a place that serves on, or other footholds
BREAK_COST = 12.0


#: The second row of footholds from a face's edge is this far inside the first (m).
EDGE_ROW = 0.04
#: A face narrower than this (m) and more than twice as long is a beam: where the guide runs
#: along it (within 45 degrees), its footholds are headed along it (a tread is crossed).
NARROW = 0.5
#: Stances whose footholds are the same and whose headings agree to this (degrees) are one
#: node of the search (its closed set).
YAW_BUCKET = 15.0


#: the grid of :func:`hold_key`, m
HOLD_GRID = 0.01


def _cell(xy) -> tuple[int, ...]:
    """The cell of a root position ``xy`` (m) on the ``ROOT_GRID``: what the hand caches key on."""
    return tuple(np.round(np.asarray(xy) / ROOT_GRID).astype(int).tolist())


def _place_id(place) -> tuple | None:
    """A hand place ``(hand, Contact)`` as a node of the search tells it: the hand and
    :func:`hold_key` of the contact (None: no hand held)."""
    return None if place is None else (place[0], hold_key(place[1].surface, place[1].position))


def _key(state: tuple, mover: int) -> tuple:
    """The closed-set key of a stance: footholds, headings to ``YAW_BUCKET``, the next mover."""
    return (*(f[0] for f in state), *(round(np.degrees(f[1]) / YAW_BUCKET) for f in state), mover)


class Guide:
    """The root path as a polyline: arc length and distance of points, smoothed headings."""

    def __init__(self, points: np.ndarray, window: float, end_yaw: float | None = None) -> None:
        self.end_yaw = end_yaw
        self.p = np.asarray(points, float)[:, :2]
        seg = np.diff(self.p, axis=0)
        self.len = np.linalg.norm(seg, axis=1)
        keep = self.len > 1e-9
        self.p = np.vstack([self.p[:1], self.p[1:][keep]])
        seg, self.len = seg[keep], self.len[keep]
        self.cum = np.concatenate([[0.0], np.cumsum(self.len)])
        self.total = float(self.cum[-1])
        self.window = window

    def locate(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Arc length (n,) of the nearest path point and distance (n,) to it, for xy (n, 2)."""
        xy = np.atleast_2d(xy)
        a, d = self.p[:-1], np.diff(self.p, axis=0)
        t = np.clip(((xy[:, None, :] - a) * d).sum(-1) / np.maximum(self.len**2, 1e-18), 0.0, 1.0)
        near = a + t[..., None] * d
        dist = np.linalg.norm(xy[:, None, :] - near, axis=-1)
        i = np.argmin(dist, axis=1)
        rows = np.arange(len(xy))
        return self.cum[i] + t[rows, i] * self.len[i], dist[rows, i]

    def at(self, s: float) -> np.ndarray:
        s = float(np.clip(s, 0.0, self.total))
        i = min(int(np.searchsorted(self.cum, s, side="right")) - 1, len(self.len) - 1)
        t = (s - self.cum[i]) / self.len[i]
        return self.p[i] + t * (self.p[i + 1] - self.p[i])

    def yaw(self, s: float) -> float:
        """The heading (rad) at arc length ``s``: the chord over ``window`` around it; the
        goal's heading (``end_yaw``) within half a window of the end."""
        h = self.window / 2
        if self.end_yaw is not None and s >= self.total - h:
            return self.end_yaw
        lo, hi = max(0.0, s - h), min(self.total, s + h)
        d = self.at(hi) - self.at(lo)
        return float(np.arctan2(d[1], d[0]))


@dataclass(frozen=True)
class _Hold:
    """A foothold: surface, position (3,), heading (rad), arc length along the guide."""

    surface: object
    position: np.ndarray
    yaw: float
    s: float


def footholds(surfaces, guide: Guide, spacing: float, corridor: float, extent) -> list[_Hold]:
    """Points of every surface's face, evenly spread from one edge to the other (the patch
    of half extents ``extent(surface, yaw)`` (2,) inside them, at the guide's heading over
    the face's centre), at most ``spacing`` m apart (in the face's own frame), within
    ``corridor`` of the guide (a planned contact is clamped whole onto the face)."""
    out = []
    for surface in surfaces:
        R, c = surface.rotation, surface.top_center
        s_c, _ = guide.locate(c[None, :2])
        margin = extent(surface, guide.yaw(float(s_c[0])))
        corners = (surface.top_corners - c) @ R[:, :2]
        lo, hi = corners.min(axis=0) + margin, corners.max(axis=0) - margin
        axes = []
        for a, b in zip(lo, hi, strict=True):
            if a > b:
                axes.append(np.array([(a + b) / 2]))
            else:  # from edge to edge (with the margin): a narrow face keeps both sides, and a
                # row just inside each edge (an edge row may be blocked by a neighbour's rim)
                n = int(np.ceil((b - a) / spacing - 1e-9)) + 1
                inner = [a + EDGE_ROW, b - EDGE_ROW] if b - a > 2 * EDGE_ROW + 1e-9 and n > 2 else []
                axes.append(np.unique(np.concatenate([np.linspace(a, b, n), inner])))
        grid = np.array([(x, y) for x in axes[0] for y in axes[1]])
        pts = c + grid @ R[:, :2].T
        inside = np.array([surface.contains(p, tol=1e-6) for p in pts], dtype=bool)
        pts = pts[inside]
        if not len(pts):
            continue
        s, d = guide.locate(pts[:, :2])
        span = hi - lo + 2 * margin  # the face's extents along its own axes
        along = None
        if span.min() < NARROW and span.max() > 2 * span.min():  # a beam: walked along its length
            axis = R[:, int(np.argmax(span))]
            along = float(np.arctan2(axis[1], axis[0]))
        for p, si in zip(pts[d <= corridor], s[d <= corridor], strict=True):
            yaw = guide.yaw(float(si))
            if along is not None:  # the beam's direction nearest the guide's, if the guide runs along it
                beam = min((along, wrap_angle(along + np.pi)), key=lambda a: abs(wrap_angle(a - yaw)))
                if abs(wrap_angle(beam - yaw)) <= np.pi / 4:
                    yaw = beam
            out.append(_Hold(surface, p, yaw, float(si)))
    return out


class FootstepPlanner:
    """The surface-sequence search of one plan: its footholds along the root path and its
    caches (contacts, clearances, sections, bounds), kept across replans (:meth:`plan`)."""

    def __init__(self, robot, scenario, stability, validity, dbs, options, supports, path_points):
        self.robot, self.scenario, self.stability, self.validity = robot, scenario, stability, validity
        #: :class:`~planner.witness.Witnesses`: a support that needs a hand keeps only places
        #: with a witness posture (None: the database's reach test alone; :meth:`use_witnesses`)
        self.witnesses = None
        self.dbs, self.opt, self.supports = dbs, options, supports
        self.fs: FootstepOptions = options.footsteps
        self.feet = tuple(x for x in options.limbs_of(robot) if robot.limbs[x].kind == LimbRole.FOOT)
        self.hands = tuple(x for x in options.limbs_of(robot) if robot.limbs[x].kind == LimbRole.HAND)
        if options.hand_policy == "never":
            self.hands = ()
        self.side = {x: np.sign(robot.nominal_lateral[x]) for x in self.feet}
        self.nominal_width = abs(robot.nominal_lateral[self.feet[0]] - robot.nominal_lateral[self.feet[-1]])
        self.goal_yaw = float(np.deg2rad(scenario.goal.yaw_deg))
        self.guide = Guide(path_points, self.fs.turn_window, self.goal_yaw)

        def extent(surface, yaw: float) -> np.ndarray:
            frame = oriented_frame(surface.normal, yaw)
            return np.max([patch_extent(robot, x, surface, frame) for x in self.feet], axis=0)

        holds = footholds(supports[LimbRole.FOOT], self.guide, self.fs.spacing, self.fs.corridor, extent)
        self._contact: dict = {}
        self._ok: dict = {}
        # a foothold whose patch (at the guide's heading) another surface covers is dropped
        self.holds = holds
        free = [i for i, h in enumerate(holds) if any(self.clear(x, (i, h.yaw)) for x in self.feet)]
        self.holds = [holds[i] for i in free]
        self._contact.clear()
        self._ok.clear()
        self.xy = np.array([h.position[:2] for h in self.holds]).reshape(-1, 2)
        self._starts: set = set()  # the footholds of every start stance planned from
        # (a hand's error factor: the smallest of the hands', so that the bound stays a bound)
        hand_factor = min((stability.limb_scale or {}).values(), default=1.0)
        self.bounds = SurfaceBounds(robot, stability.generators, hand_factor)
        #: (across m, heading gap rad) of planned stances whose legs collided (:meth:`learn_clash`)
        self.clashes: list[tuple[float, float]] = []
        #: landings may also turn half as far as the guide asks (:meth:`plan`: set when a
        #: search without found no footsteps)
        self.half_turns = False
        self.sections = 0
        self.blocked: dict = {}
        #: the expanded stance farthest along the guide, and its next mover
        self.frontier = None

    def _lift_key(self, lift) -> tuple | None:
        """The hand caches' key of the foot ``lift`` = (limb, Contact) that leaves a stance:
        only witnesses depend on it (None without them, or without a lift)."""
        if self.witnesses is None or lift is None:
            return None
        return (lift[0], hold_key(lift[1].surface, lift[1].position))

    def use_witnesses(self, witnesses) -> None:
        """From now on a support that needs a hand keeps only places with a witness posture
        (:class:`~planner.witness.Witnesses`); the hands' cached answers are dropped."""
        self.witnesses = witnesses
        for k in [k for k in self._ok if k[0] in ("hand", "with", "other", "hand_places")]:
            del self._ok[k]

    # -- facts of footholds and stances (cached) -------------------------------------------------
    def contact(self, limb: str, foot: tuple[int, float]) -> Contact:
        """The patch of ``limb`` on foothold ``foot`` = (index, heading rad)."""
        key = (limb, foot)
        if key not in self._contact:
            h = self.holds[foot[0]]
            self._contact[key] = project(self.robot, limb, h.surface, h.position, foot[1])[1]
        return self._contact[key]

    def key(self, limb: str, foot: tuple[int, float]) -> tuple:
        """The :func:`hold_key` of ``limb``'s patch on ``foot`` (footholds whose patches are
        clamped to one place on a small face share it)."""
        c = self.contact(limb, foot)
        return hold_key(c.surface, c.position)

    def clear(self, limb: str, foot: tuple[int, float]) -> bool:
        """Whether ``limb``'s patch on ``foot`` lies whole on its face (a face smaller than
        the sole cannot hold it) and the foot's volume (its patch, ``FOOT_MARGIN`` wider,
        from 1 mm to ``FOOT_HEIGHT`` above the face) is clear of the scenario's other solids
        (a neighbouring block's edge, a step's riser)."""
        key = ("clear", limb, foot)
        if key not in self._ok:
            c = self.contact(limb, foot)
            if not on_surface(c, self.holds[foot[0]].surface):
                self._ok[key] = False
                return False
            R = c.rotation
            half = np.abs((c.points - c.position) @ R).max(axis=0) + FOOT_MARGIN
            half[2] = (FOOT_HEIGHT - 1e-3) / 2
            centre = c.position + R @ np.array([0.0, 0.0, (FOOT_HEIGHT + 1e-3) / 2])
            self._ok[key] = not self.scenario.boxes_overlapping(centre, R, half, exclude=(c.surface,))
        return self._ok[key]

    def trunk_clear(self, key: tuple, xy: np.ndarray, yaw: float) -> bool:
        """Whether the trunk is clear of the world with the root over ``xy`` at heading
        ``yaw`` (:meth:`RootValidity.valid`), cached under ``key``: a foothold (the root over
        the foot a single support leaves, heading as the foot) or a stance (over its
        midpoint: a stance is reached with either foot to move next)."""
        key = ("trunk", key)
        if key not in self._ok:
            # the trunk alone: the stance's own footholds bound the legs, where the root
            # path's hip test (the root at its height over the face under the midpoint, a
            # tilted block's high side) refuses stances the legs reach (rubble: hips 0.901-
            # 0.909 m from the faces against a 0.9 m reach, 1184 refusals on seed 15)
            self._ok[key] = self.validity.valid(xy, yaw, hips=False)
        return self._ok[key]

    def _refuse(self, reason: str) -> None:
        self.blocked[reason] = self.blocked.get(reason, 0) + 1

    def surfaces_can(self, land, stay) -> bool:
        """Whether a foot may land on surface ``land`` beside a foot on ``stay``: the
        robustness bound (:func:`~planner.bounds.robustness_bound`, over every placement
        and CoM) of a sole alone on ``land`` (it holds alone when the other foot moves next)
        and of both soles on the two reaches the plan's e_max (> 0), or admits an
        equilibrium (e_max 0); with one of the hand faces within reach above them
        (:meth:`_hand_faces`) when there are any. Cached per pair of labels."""
        key = ("can", land.label, stay.label)
        if key not in self._ok:
            hands = [None, *self._hand_faces(land)]
            single = max(self.bounds.of([land], h) for h in hands)
            pair = max(self.bounds.of([land, stay], h) for h in hands)
            e = self.stability.e_max
            self._ok[key] = bool(min(single, pair) >= e) if e > 0 else bool(min(single, pair) > -np.inf)
            if not self._ok[key]:
                self._refuse("surfaces_bound")
        return self._ok[key]

    def _hand_faces(self, foot_surface) -> list:
        """The hand surfaces a hand may reach from a root standing over ``foot_surface``:
        within ``HAND_REACH`` of the root's height (the robot's root height above the face)
        and horizontally within ``HAND_REACH`` of the face."""
        if not self.hands:
            return []
        key = ("hand_faces", foot_surface.label)
        if key not in self._ok:
            lo, hi = foot_surface.face_bounds()
            z = hi[2] + self.robot.root_height
            out = []
            for h in self.supports[LimbRole.HAND]:
                if h.label == foot_surface.label:
                    continue
                hlo, hhi = h.face_bounds()
                gap = np.maximum(np.maximum(lo[:2] - hhi[:2], hlo[:2] - hi[:2]), 0.0)
                low = max(z - HAND_REACH, hi[2] + HAND_MIN_RISE)  # not down among the feet's faces
                if np.hypot(*gap) <= HAND_REACH and hlo[2] <= z + HAND_REACH and hhi[2] >= low:
                    out.append(h)
            self._ok[key] = out
        return self._ok[key]

    def holds_up(
        self, key: tuple, contacts: dict, root_xy, yaw: float, grasp_from=None, lift=None
    ) -> bool | tuple | None:
        """True: ``contacts`` have a (robust) section; a tuple of ``(hand, Contact)`` places
        (at least one): only with one of those hands there, reachable from a root at
        ``root_xy`` (:meth:`_hand_options`) and, when given, from one at ``grasp_from``
        (where the hand grasps: the stance before a single support), best first; None:
        neither (cached under ``key``). ``lift``: (limb, Contact) of the foot that leaves
        ``contacts``'s stance (a single support's witnesses lift it)."""
        bare = ("section", key)
        if bare not in self._ok:
            self.sections += 1
            self._ok[bare] = len(self.stability.support_polygon(contacts)) > 0
        if self._ok[bare]:
            return True
        cell = None if grasp_from is None else _cell(grasp_from)
        hand = ("hand", key, cell, self._lift_key(lift))
        if hand not in self._ok:
            self._ok[hand] = self._hand_options(contacts, root_xy, yaw, grasp_from, lift=lift) or None
        return self._ok[hand]

    def _holds_with(self, key: tuple, contacts: dict, place: tuple, root_xy, yaw: float, lift=None) -> bool:
        """Whether the hand place ``place`` = (hand, Contact), held already, gives ``contacts``
        a (robust) section and its hand's database still reaches it (:meth:`_reaches`, the
        root over the section's point nearest the feet); cached under ``key``, the place and
        the cell of ``root_xy``; with :attr:`witnesses`, a witness of the support at the place's
        whole placement (``lift``: the foot that leaves, raised)."""
        hand, c = place
        cell = _cell(root_xy)
        turn = None if self.witnesses is None else tuple(np.round(c.rotation[:, 0], 3).tolist())
        k = ("with", key, hand, hold_key(c.surface, c.position), cell, turn, self._lift_key(lift))
        if k not in self._ok:
            z = np.mean([x.position[2] for x in contacts.values()]) + self.robot.root_height
            ok = self._reaches(hand, c, root_xy, yaw, z, aligned=False)
            if ok:
                self.sections += 1
                poly = self.stability.support_polygon({**contacts, hand: c})
                ok = bool(len(poly)) and self._reaches(hand, c, self._com_over(poly, contacts), yaw, z)
            if ok and self.witnesses is not None:
                ok = self.witnesses.support({**contacts, hand: c}, lift) is not None
            self._ok[k] = ok
        return self._ok[k]

    @staticmethod
    def _com_over(poly: np.ndarray, contacts: dict) -> np.ndarray:
        """The point of the section ``poly`` nearest over the feet ``contacts`` (their mean):
        where the CoM, and over it the root, goes the least far (m, world xy)."""
        feet = np.mean([c.position[:2] for c in contacts.values()], axis=0)
        return eq.polygon.nearest_point(poly, feet)

    def _other_hand(self, key: tuple, contacts: dict, root_xy, yaw: float, busy: str, grasp_from=None, lift=None):
        """:meth:`_hand_options` with the hands other than ``busy`` (the one that holds now and
        cannot let go): the place another hand takes over at, or None; cached under ``key``."""
        cell = None if grasp_from is None else _cell(grasp_from)
        k = ("other", key, busy, cell, self._lift_key(lift))
        if k not in self._ok:
            options = self._hand_options(contacts, root_xy, yaw, grasp_from, exclude=busy, lift=lift)
            self._ok[k] = options[0] if options else None
        return self._ok[k]

    def _hand_options(self, contacts: dict, root_xy, yaw: float, grasp_from=None, exclude=None, lift=None) -> tuple:
        """Hands on a surface its database reaches from the root at ``root_xy`` (heading
        ``yaw``) that give ``contacts`` a (robust) section: ``(hand, its Contact)`` places, or
        () (at most ``HAND_TRIES`` distinct places per hand, nearest their surface first: the
        places of :meth:`_hand_places` from ``grasp_from`` when given, those the hand's
        database also reaches from ``root_xy``). Without ``grasp_from``, the first such place.

        With ``grasp_from`` (a single support: ``contacts`` is the foot left alone), every
        place that holds it, the one whose section lies nearest that foot first (the CoM's
        shift from over the sole, m, to 1 mm; ties: the order above): the farther the section, the
        farther the trunk leans off the sole with the hand held, and the lift's IK fails
        (a hand high on a wall beside a rolled walkway: its section 0.10-0.24 m off the sole,
        the arm at its joint limits; low on the wall, 0.0-0.03 m). ``exclude``: a hand not
        tried. With :attr:`witnesses` and ``lift`` (the foot that leaves the stance), a place
        is kept only at turns about its normal with witnesses (:meth:`_witnessed`)."""
        if not self.hands:
            return ()
        z = np.mean([c.position[2] for c in contacts.values()]) + self.robot.root_height
        places = self._hand_places(root_xy if grasp_from is None else grasp_from, yaw, z)
        sole = np.mean([c.position[:2] for c in contacts.values()], axis=0)
        found = []
        for hand, planned in places:
            if hand == exclude:
                continue
            if grasp_from is not None and not self._reaches(hand, planned, root_xy, yaw, z, aligned=False):
                continue  # (cheap, before the section: its position out of reach from over the sole)
            self.sections += 1
            poly = self.stability.support_polygon({**contacts, hand: planned})
            if not len(poly):
                continue
            if grasp_from is None:
                return ((hand, planned),)
            if not self._reaches(hand, planned, self._com_over(poly, contacts), yaw, z):
                continue
            shift = round(max(float(eq.polygon.signed_distance(poly, sole[None])[0]), 0.0), 3)
            found.append((shift, len(found), (hand, planned)))
        ranked = [place for _, _, place in sorted(found, key=lambda x: x[:2])]
        if self.witnesses is None or lift is None:
            return tuple(ranked)
        # witnesses at ``WITNESS_TRIES`` places, each at the turns they hold it: the best of
        # each ``WITNESS_BIN`` along the heading first (a place that serves this single
        # support best, beside its sole, may serve no later one: the hand cannot move while
        # the stances on a rolled walkway need it, and the next sole is ahead), then the rest
        ahead, _ = heading(yaw)
        bins = [int(math.floor((p.position[:2] - sole) @ ahead[:2] / WITNESS_BIN)) for _, p in ranked]
        first = [i for i, b in enumerate(bins) if b not in bins[:i]]
        order = first + [i for i in range(len(ranked)) if i not in first]
        out = []
        for i in order[:WITNESS_TRIES]:
            hand, planned = ranked[i]
            out += [(hand, c) for c in self._witnessed(hand, planned, contacts, lift, 1)]
            if len(out) >= HAND_BRANCHES:
                break
        return tuple(out)

    def _witnessed(self, hand: str, planned: Contact, alone: dict, lift: tuple, limit: int = 3) -> list[Contact]:
        """The placements of ``hand`` at ``planned``'s position that serve a single support on
        ``alone`` (the foot ``lift`` raised) and its grasp (the stance: ``alone`` and ``lift``'s
        foot down, the hand placed), each with a witness posture: the turn about the normal
        the single support's IK finds when left free, and that turn +-``WITNESS_TURN`` (a
        held hand keeps its turn through the next single supports, which may need another);
        at most ``limit`` of them, in that order."""
        w = self.witnesses
        q = w.support({**alone, hand: planned}, lift, free_turn=hand)
        c0 = None if q is None else w.hand_contact(hand, q, planned.surface)
        if c0 is None:
            return []
        surface = self.scenario.surface(planned.surface)
        stance = {**alone, lift[0]: lift[1]}
        out = []
        for angle in (0.0, WITNESS_TURN, -WITNESS_TURN):
            c = c0 if angle == 0.0 else turned(self.robot, hand, c0, angle)
            if angle and (not on_surface(c, surface) or w.support({**alone, hand: c}, lift) is None):
                continue
            if w.support({**stance, hand: c}) is not None:
                out.append(c)
                if len(out) >= limit:
                    break
        return out

    def _reaches(self, hand: str, contact, root_xy, yaw: float, z: float, aligned: bool = True) -> bool:
        """Whether a sample of ``hand``'s database lies within ``contact_distance`` of the
        ``contact``'s position with its frame's z axis within ``arccos(HAND_ALIGNMENT)`` of
        the contact's normal, the root over ``root_xy`` (the root path's height there, else
        ``z``) heading ``yaw``. The normal matters: a hand that reaches a wall's point with
        its palm turned away does not hold it (a hand beside a walkway, 0.3 m behind the
        CoM: within 5 cm in position from both, aligned only from the root over the CoM).
        ``aligned`` False: the position alone (a cheap first test)."""
        R = yaw_rotation(yaw)
        db = self.dbs[hand]
        for root in self._roots(self.validity.root_or(np.asarray(root_xy, float), z)):
            local, normal = (np.asarray(contact.position, float) - root) @ R, contact.normal @ R
            gap = db.position - local
            near = np.einsum("ij,ij->i", gap, gap) <= self.opt.contact_distance**2
            hit = np.any(near) if not aligned else np.any(db.rotation[near, :, 2] @ normal >= HAND_ALIGNMENT)
            if hit:
                return True
        return False

    def _roots(self, root: np.ndarray) -> list[np.ndarray]:
        """The roots a hand's database is placed at over one point: ``root``, and with
        :attr:`witnesses` also crouched as their postures are (at ``CROUCH`` of the robot's
        root height above the feet: a hand low on a wall, which the trunk leans least for)."""
        if self.witnesses is None:
            return [root]
        low = root.copy()
        low[2] -= (1.0 - CROUCH) * self.robot.root_height
        return [root, low]

    def _hand_places(self, root_xy: np.ndarray, yaw: float, z: float) -> list:
        """The hands' places tried from a root over ``root_xy`` (at the root path's height
        there, else ``z``), heading ``yaw``: per hand, its database's samples near a hand
        surface, one per ``PLACE_CELL`` of their face, nearest their surface first (to the
        cm), then the lowest, at most ``HAND_TRIES``.
        The root is snapped to a ``ROOT_GRID`` m and ``YAW_GRID`` degree grid, and the
        places cached per cell (stances a few cm apart try the same places)."""
        grid = np.deg2rad(YAW_GRID)
        cell_xy = np.round(np.asarray(root_xy, float) / ROOT_GRID).astype(int)
        key = ("hand_places", *cell_xy.tolist(), int(np.round(yaw / grid)), int(np.round(z / ROOT_GRID)))
        if key in self._ok:
            return self._ok[key]
        xy, yaw = cell_xy * ROOT_GRID, float(np.round(yaw / grid) * grid)
        root = self.validity.root_or(xy, np.round(z / ROOT_GRID) * ROOT_GRID)
        R = yaw_rotation(yaw)
        out = []
        for hand in self.hands:
            position, distance, surfaces = [], [], []
            for r in self._roots(root):
                cands = self.dbs[hand].query(
                    R, r, self.supports[LimbRole.HAND], self.opt.contact_distance, HAND_ALIGNMENT
                )
                position.append(np.asarray(cands.position, float).reshape(-1, 3))
                distance.append(np.asarray(cands.distance, float).reshape(-1))
                surfaces += list(cands.surface)
            seen = set()
            # on its surface to the cm first, then the lowest: a hand's push acts at its
            # height, and the lower it is the less the trunk leans to balance its moment
            # (a wall beside a rolled walkway: 0-1 cm off the sole at 0.6-0.7 m, 5-10 cm at 1.0-1.1 m)
            position = np.vstack(position)
            near = np.round(np.concatenate(distance) / 0.01)
            for j in np.lexsort((np.arange(len(near)), np.round(position[:, 2] / 0.01), near)).tolist():
                surface = surfaces[j]
                # the cell of the sample's foot on the face's plane (samples a few cm off a wall share it)
                on_plane = position[j] - ((position[j] - surface.top_center) @ surface.normal) * surface.normal
                cell = (surface.label, *np.floor(on_plane / PLACE_CELL).astype(int).tolist())
                if cell in seen:
                    continue
                seen.add(cell)
                out.append((hand, project(self.robot, hand, surface, position[j], yaw)[1]))
                if len(seen) >= HAND_TRIES:
                    break
        self._ok[key] = out
        return out

    def _offsets(self, dx: float, dy: float, m: float, la: str) -> tuple[float, float]:
        """``la``'s foot ``(dx, dy)`` from the other: its offset across heading ``m`` towards
        ``la``'s own side, and along it (unsigned), m."""
        cm, sm = math.cos(m), math.sin(m)
        return (-dx * sm + dy * cm) * self.side[la], abs(dx * cm + dy * sm)

    def _across(self, a: tuple, b: tuple, la: str) -> float:
        """The offset of foothold ``a`` (``la``'s) from ``b`` towards ``la``'s side, m."""
        pa, pb = self.holds[a[0]].position, self.holds[b[0]].position
        return self._offsets(float(pa[0] - pb[0]), float(pa[1] - pb[1]), mean_yaw((a[1], b[1])), la)[0]

    def _shape(self, pa, yaw_a: float, pb, yaw_b: float, la: str) -> tuple[float, float, float, float, float]:
        """A stance's shape, ``la`` at ``pa`` heading ``yaw_a`` and the other foot at ``pb``
        heading ``yaw_b``: (horizontal distance, rise, heading gap rad, ``la``'s offset across
        the mean heading towards its own side, offset along it), m."""
        dx, dy, dz = float(pa[0] - pb[0]), float(pa[1] - pb[1]), float(pa[2] - pb[2])
        across, along = self._offsets(dx, dy, mean_yaw((yaw_a, yaw_b)), la)
        return math.hypot(dx, dy), dz, abs(wrap_angle(yaw_a - yaw_b)), across, along

    def learn_clash(self, limb: str, landing: Contact, yaw: float, stay: Contact, stay_yaw: float) -> None:
        """A planned stance whose legs collided when it was made (``limb`` landing as
        ``landing``, heading ``yaw``; the other foot as ``stay``): from now on, no stance at
        least as narrow (within ``CLASH_WIDTH``) with a heading gap at least as large (within
        ``CLASH_TURN``) is planned. The collision meshes of the thighs decide, not a width
        fixed per robot: a stance 0.08-0.10 m across and 0.39-0.40 m along on a 0.30 m bridge
        put Talos's thighs into each other, one 0.14 m across did not."""
        _, _, gap, across, _ = self._shape(landing.position, yaw, stay.position, stay_yaw, limb)
        self.clashes.append((across, gap))

    def _clashes(self, across: float, gap: float) -> bool:
        """Whether a stance of this shape is one :meth:`learn_clash` refuses."""
        return any(across <= a + CLASH_WIDTH and gap >= g - CLASH_TURN for a, g in self.clashes)

    def pair_ok(self, a: tuple, b: tuple, la: str, lb: str) -> bool:
        """The cheap conditions of a stance with ``la`` on foothold ``a``, ``lb`` on ``b``
        (their patches as planned: clamped onto their faces)."""
        pa, pb = self.contact(la, a).position, self.contact(lb, b).position
        dist, dz, gap, across, along = self._shape(pa, a[1], pb, b[1], la)
        w = self.opt.weights
        if not w.min_foot_gap <= dist <= self.opt.max_foot_distance + self.fs.reach_slack:
            return False
        if abs(dz) > self.fs.max_rise:
            return False
        if gap > math.radians(self.fs.max_yaw_gap):
            return False
        if across > self.fs.max_width or along > self.fs.max_stride or across < w.cross_margin:
            return False
        if self.clashes and self._clashes(across, gap):
            return False
        if along >= self.fs.inline_stride:  # far enough apart along: in line, the knees clear
            return True
        return across >= self.fs.min_width or (across >= self.fs.tandem_width and along >= self.fs.tandem_stride)

    def _landings(self, b: tuple, side: float, old: int, start_ids: set) -> list[tuple[int, float]]:
        """(foothold, heading) where a foot of ``side`` (+1 left) may land beside ``b``: the
        stance conditions of :meth:`pair_ok` on the footholds' own positions (a patch is
        clamped onto its face by a few cm: ``SLACK``), vectorised; ``old`` (where the foot
        was) and the start's footholds excluded."""
        fs, w = self.fs, self.opt.weights
        pb = self.holds[b[0]].position
        d = self.pos - pb
        dist = np.hypot(d[:, 0], d[:, 1])
        turn = np.deg2rad(fs.max_turn)
        grid = np.deg2rad(YAW_GRID)
        dyaw = np.clip((self.hold_yaw - b[1] + np.pi) % (2 * np.pi) - np.pi, -turn, turn)
        yaw = np.round((b[1] + dyaw) / grid) * grid
        mean = b[1] + 0.5 * ((yaw - b[1] + np.pi) % (2 * np.pi) - np.pi)
        ahead = np.column_stack([np.cos(mean), np.sin(mean)])
        along = np.abs(np.einsum("ij,ij->i", d[:, :2], ahead))
        across = (-d[:, 0] * ahead[:, 1] + d[:, 1] * ahead[:, 0]) * side
        ok = (dist <= self.opt.max_foot_distance + SLACK) & (dist >= w.min_foot_gap - SLACK)
        ok &= np.abs(d[:, 2]) <= fs.max_rise + SLACK
        ok &= (across <= fs.max_width + SLACK) & (along <= fs.max_stride + SLACK)
        ok &= across >= min(fs.min_width, fs.tandem_width, w.cross_margin) - SLACK
        # no step back along the guide: the foot lands no farther back than it was, and
        # not far behind the staying foot (turning in place keeps its arc length)
        ok &= (self.hold_s >= self.hold_s[old] - BACK) & (self.hold_s >= self.hold_s[b[0]] - fs.max_stride / 2)
        ok &= np.hypot(*(self.pos[:, :2] - self.pos[old, :2]).T) >= NULL_STEP  # a step moves the foot
        ok[[old, b[0], *start_ids]] = False
        out = [(int(i), float(yaw[i])) for i in np.flatnonzero(ok)]
        if self.clashes or self.half_turns:  # (legs collided, or no footsteps without): half as far
            half = np.round((b[1] + dyaw / 2) / grid) * grid
            out += [(int(i), float(half[i])) for i in np.flatnonzero(ok & (half != yaw))]
        return out

    # -- the search ----------------------------------------------------------------------------------
    def plan(self, start: dict[str, Contact], at_goal, banned=()) -> Footsteps | NoFootsteps:
        """The footsteps from the ``start`` contacts to the goal (``at_goal(contacts)``), or
        why none was found; ``banned``: the :attr:`Footstep.ban` of steps the whole-body stage
        could not realise. Where none is found, the search runs once more with every landing
        also turned half as far (:attr:`half_turns`, kept for the replans): a turn the guide
        asks for within a step's 30 degrees can leave only stances that cross or are too
        narrow (the lanes bridge after the turn back, seeds 12 and 18: 4000 stances expanded
        and no footsteps, then 3037 and footsteps to the goal). The expansions of both count."""
        found = self._search(start, at_goal, banned)
        if isinstance(found, Footsteps) or self.half_turns:
            return found
        self.half_turns = True
        again = self._search(start, at_goal, banned)
        return dataclasses.replace(again, expansions=again.expansions + found.expansions)

    def _search(self, start: dict[str, Contact], at_goal, banned) -> Footsteps | NoFootsteps:
        """The A* over stances of :meth:`plan`."""
        feet = self.feet
        if len(feet) != 2 or not len(self.holds):
            return NoFootsteps(True, 0.0, self.guide.total, 0, {"not a biped, or no foothold": 1})
        self.banned = set(banned)
        self.blocked, self.frontier, sections0 = {}, None, self.sections
        # the start's footholds: the contacts themselves, as extra holds
        state0 = []
        for limb in feet:
            c = start[limb]
            s, _ = self.guide.locate(c.position[None, :2])
            surface = next(x for x in self.supports[LimbRole.FOOT] if x.label == c.surface)
            yaw = float(np.arctan2(c.rotation[1, 0], c.rotation[0, 0]))
            self.holds.append(_Hold(surface, c.position, yaw, float(s[0])))
            foot = (len(self.holds) - 1, yaw)
            self._contact[(limb, foot)] = c
            state0.append(foot)
        self._starts |= {f[0] for f in state0}
        start_ids = self._starts
        self.pos = np.array([h.position for h in self.holds])
        self.xy = self.pos[:, :2]
        self.hold_yaw = np.array([h.yaw for h in self.holds])
        self.hold_s = np.array([h.s for h in self.holds])
        goal = np.asarray(self.scenario.goal.position, float)[:2]
        stride = self.opt.max_foot_distance / 2
        turn = 2 * np.deg2rad(self.fs.max_turn)  # heading gained per step, at best (rad)
        counter = itertools.count()
        open_: list = []
        for mover in (0, 1):
            heapq.heappush(open_, (0.0, -0.0, next(counter), tuple(state0), mover, None, None, None))
        parents: dict = {}
        self.parents = parents
        closed = set()
        best_s, expansions = 0.0, 0
        while open_:
            if expansions >= self.fs.max_expansions:
                return NoFootsteps(False, best_s, self.guide.total, expansions, dict(self.blocked))
            _, neg_g, _, state, mover, parent, grasp, hold = heapq.heappop(open_)
            g = -neg_g
            plain = _key(state, mover)
            # a stance that needs a hand is one node per place held (the search may branch on
            # where a hand grasps); one that holds without is one node
            node = (*plain, _place_id(hold))
            if plain in closed or node in closed:
                continue
            contacts = {feet[0]: self.contact(feet[0], state[0]), feet[1]: self.contact(feet[1], state[1])}
            mid = 0.5 * (self.xy[state[0][0]] + self.xy[state[1][0]])
            yaw = mean_yaw([state[0][1], state[1][1]])
            penalty = 0.0  # a hand place given up while it must hold (``BREAK_COST``)
            if parent is not None:  # the start stance is given; a new one must be clear and hold
                moved = 1 - mover  # the foot that moved last (``mover`` moves next)
                if not self.clear(feet[moved], state[moved]):
                    self._refuse("patch_blocked")
                    continue
                if not self.trunk_clear(state, mid, yaw):
                    self._refuse("trunk_blocked")
                    continue
                held = self.holds_up(state, contacts, mid, yaw)
                if held is None:
                    self._refuse("stance_no_section")
                    continue
                if held is not True:  # the stance needs a hand: the one held, else the other hand's
                    # place, else any (the realisation finds its own way, or fails and bans the step)
                    if hold is None:
                        hold = held[0]
                    elif not self._holds_with(state, contacts, hold, mid, yaw):
                        other = self._other_hand(state, contacts, mid, yaw, hold[0])
                        if other is None and self.witnesses is not None:
                            self._refuse("hand_cannot_stay")  # (witnessed: a break is a plan that fails)
                            continue
                        hold, penalty = (held[0], BREAK_COST) if other is None else (other, 0.0)
                    if grasp is None:  # (its swing did not need one)
                        grasp = hold
            lets_go = parent is None or held is True  # the stance holds without a hand: a hand may move
            if lets_go:
                node = plain
            stay = 1 - mover  # the foot that stays while ``mover`` swings
            alone = {feet[stay]: contacts[feet[stay]]}
            if not self.trunk_clear(state[stay], self.xy[state[stay][0]], state[stay][1]):
                self._refuse("trunk_blocked_over_foot")
                continue
            single, over = (feet[stay], state[stay]), self.xy[state[stay][0]]
            lift = (feet[mover], contacts[feet[mover]])  # (the foot that leaves the stance)
            held1 = self.holds_up(single, alone, over, state[stay][1], mid, lift)
            if held1 is None:
                self._refuse("single_no_section")
                continue
            # the places a hand may hold the single support at: the one held, where it still
            # does (or, where the stance needs it: the realisation releases a hand only where
            # it is not needed, the other hand's, taking over), else the best ``HAND_BRANCHES``
            # fresh ones, each a branch of the search
            places = (None,) if held1 is True else held1[:HAND_BRANCHES]
            if held1 is not True and hold is not None:
                if self._holds_with(single, alone, hold, over, state[stay][1], lift):
                    places = (hold,)
                elif not lets_go:
                    other = self._other_hand(single, alone, over, state[stay][1], hold[0], mid, lift)
                    if other is not None:
                        places = (other,)
                    elif self.witnesses is not None:
                        self._refuse("hand_cannot_stay")
                        continue
                    else:
                        penalty += BREAK_COST
            closed.add(node)
            parents[node] = (parent, grasp, state, mover)
            expansions += 1
            s_mid = float(self.guide.locate(mid[None])[0][0])
            if s_mid > best_s:
                best_s, self.frontier = s_mid, (state, mover)
            facing = all(abs(wrap_angle(f[1] - self.goal_yaw)) <= GOAL_YAW for f in state)
            if parent is not None and facing and at_goal(contacts):
                return self._result(parents, node, expansions, self.sections - sections0)
            # successors: ``mover`` lands within reach of the staying foot (a vectorised
            # pre-filter on the footholds, then the exact conditions on the planned patches)
            b = state[stay]
            landings = []
            for i, yaw_i in self._landings(b, self.side[feet[mover]], state[mover][0], start_ids):
                if not self.surfaces_can(self.holds[i].surface, self.holds[b[0]].surface):
                    continue
                a = (i, yaw_i)
                if not self.pair_ok(a, b, feet[mover], feet[stay]):
                    continue
                if (
                    self.banned
                    and (feet[mover], self.key(feet[mover], a), self.holds[b[0]].surface.label) in self.banned
                ):
                    continue
                new = (a, b) if mover == 0 else (b, a)
                if _key(new, stay) not in closed:
                    landings.append((a, new))
            if not landings:
                continue
            # each place a branch: its rank's cost, the place, the hand held after the step
            # (none where nothing needs one: a hand is free to move)
            branches = [
                (HAND_RANK_COST * rank, place, place if place is not None else None if lets_go else hold)
                for rank, place in enumerate(places)
            ]
            mids = 0.5 * (self.xy[[a[0] for a, _ in landings]] + self.xy[b[0]])
            alongs, offs = self.guide.locate(mids)
            for (a, new), new_mid, along, off in zip(landings, mids, alongs.tolist(), offs.tolist(), strict=True):
                i, yaw_i = a
                step_cost = (
                    1.0
                    + penalty
                    + self.fs.path_weight * off
                    + self.fs.width_weight * abs(self._across(a, b, feet[mover]) - self.nominal_width)
                    + self.fs.yaw_weight * abs(wrap_angle(yaw_i - self.holds[i].yaw))
                    + (self.fs.hand_cost if held1 is not True else 0.0)
                )
                turns = max(abs(wrap_angle(f[1] - self.goal_yaw)) for f in new) / turn
                rest = max(self.guide.total - along, math.hypot(*(new_mid - goal)))
                h = max(rest / stride, turns)
                for rank_cost, place, then_hold in branches:
                    g2 = g + step_cost + rank_cost
                    heapq.heappush(
                        open_,
                        (  # keys to 1e-9: round-off never orders stances of equal cost
                            round(g2 + self.fs.greed * h, 9),
                            -round(g2, 9),
                            next(counter),
                            new,
                            stay,
                            node,
                            place,
                            then_hold,
                        ),
                    )
        return NoFootsteps(True, best_s, self.guide.total, expansions, dict(self.blocked))

    def _result(self, parents, node, expansions, sections) -> Footsteps:
        chain = []
        while node is not None:
            chain.append(parents[node])
            node = parents[node][0]
        chain.reverse()
        steps = []
        for prev, cur in itertools.pairwise(chain):
            (_, _, _, mover0), (_, grasp, state1, _) = prev, cur
            limb = self.feet[mover0]
            foot, stay = state1[mover0], state1[1 - mover0]
            hold, kept = self.key(limb, foot), self.key(self.feet[1 - mover0], stay)
            steps.append(Footstep(limb, self.contact(limb, foot), foot[1], hold, kept, grasp))
        return Footsteps(tuple(steps), expansions, sections)
