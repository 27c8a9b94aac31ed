"""Ranking, as pure functions: which limb moves first, which contact candidates come first.

No IK, no equilibrium here: scores from positions, so that the order is cheap, testable
on its own and reproducible. Every order has an explicit tie-break (candidates: the
database index; limbs: the order of ``PlannerOptions.limbs``), never the sort's whim.
Frames: world, z up; a key pose is a root position and a heading ``yaw`` (rad, about z);
"ahead" and "lateral" are coordinates along the heading and to its left.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from robots import LimbRole
from scenarios.model import HAND_POLICIES

from .headings import heading

__all__ = ["Move", "RankingWeights", "candidate_order", "candidate_scores", "move_order"]


@dataclass(frozen=True)
class RankingWeights:
    """Weights of the candidate score (higher is better; a score is a sum of penalties).

    Attributes:
        ahead: preferred position of a new foot contact ahead of the key pose, m (0.10).
        hand_ahead: the same for a hand, m (0.25: a hand far ahead on a rail is regrasped
            less often).
        ahead_weight: penalty per m of distance from the preferred ahead position (2.0).
        lateral_weight: penalty per m of distance from the limb's nominal lateral offset (1.0).
        surface_weight: penalty per m between the database sample and its surface (3.0).
        forward_step: a limb re-placed less than this ahead of where it was, m (0.05) ...
        backward_penalty: ... loses this much (10.0: forward steps first).
        narrow_depth: a surface shallower than this along the heading is a narrow tread, m
            (0.36, a foot and a half) ...
        narrow_weight: ... where a foot loses this much per half-depth off the tread's
            middle (0.3: a foot at the riser puts the knee into the next step).
        reach_slack: slack on ``max_foot_distance`` of the pre-filter on unprojected
            database positions, m (0.10).
        min_foot_gap: a foot never lands closer than this (horizontally, centre to centre)
            to another foot, m (0.15: the soles are 0.14 m wide; closer, the legs collide).
        cross_margin: a foot never lands beyond another foot on that foot's side: its
            offset from it, towards its own side (the sign of its nominal lateral offset),
            is at least this, m (0.0: tandem allowed, crossed legs not).
        turn: a key pose whose heading differs from the held feet's by more than this,
            rad (0.05), is a turn: the foot on the side of the turn moves first.
        behind: a held foot whose contact is less than this ahead of the key pose moves
            first, m (0.05).
        hand_behind: a held hand less than this ahead of the key pose is regrasped, m (0.10).
        hand_reach: so is a held hand farther than this from the key pose's root, m (0.65:
            the arm near full stretch, e.g. the path turning away from a rail).
    """

    ahead: float = 0.10
    hand_ahead: float = 0.25
    ahead_weight: float = 2.0
    lateral_weight: float = 1.0
    surface_weight: float = 3.0
    forward_step: float = 0.05
    backward_penalty: float = 10.0
    narrow_depth: float = 0.36
    narrow_weight: float = 0.3
    reach_slack: float = 0.10
    min_foot_gap: float = 0.15
    cross_margin: float = 0.0
    turn: float = 0.05
    behind: float = 0.05
    hand_behind: float = 0.10
    hand_reach: float = 0.65


def candidate_scores(
    positions: np.ndarray,
    distances: np.ndarray,
    surfaces: Sequence,
    pose: np.ndarray,
    yaw: float,
    *,
    foot: bool,
    lateral: float,
    old_position: np.ndarray | None,
    must_advance: bool = False,
    feet: Sequence[np.ndarray],
    max_foot_distance: float | np.ndarray,
    weights: RankingWeights,
    feet_lateral: Sequence[float] | None = None,
    nominal_ahead: float = 0.0,
    feet_ahead: Sequence[float] | None = None,
) -> np.ndarray:
    """Scores (n,) of contact candidates of one limb at the key pose ``(pose, yaw)``.

    Args:
        positions: (n, 3) candidate effector positions, m. distances: (n,) to their surface, m.
        surfaces: the candidates' surfaces (``top_center``, ``depth_along``).
        foot: whether the limb is a foot. lateral: its nominal lateral offset, m.
        old_position: where the limb was before (a re-placement), or None (a new contact).
        must_advance: the limb moved last: a candidate less than ``weights.forward_step`` -
            ``weights.reach_slack`` ahead of ``old_position`` is excluded (-inf; the exact
            test, on the projected target, comes after).
        feet: positions of the other feet in contact (a foot may not land farther than
            ``max_foot_distance`` + ``weights.reach_slack`` from any of them: -inf).
        max_foot_distance: m, one for all of ``feet`` or one per foot.
        feet_lateral: the nominal lateral offsets of ``feet`` (m): the crossing rule holds
            against the feet on the other side (all of them when None).
        nominal_ahead: the limb's offset ahead of the key pose (m, 0 for a biped's feet),
            added to the preferred ahead position.
        feet_ahead: the nominal offsets ahead of ``feet`` (m; with ``feet_lateral``): a foot
            landing beyond a foot of its own side that stands ahead of it at the reference
            posture, or behind one that stands behind it, loses ``weights.backward_penalty``
            (a quadruped's hind foot behind its front foot first); feet as far ahead as the
            limb (all of a biped's: 0), or None, take no part in the rule.
    """
    w = weights
    h, side = heading(yaw)
    rel = positions - pose
    ahead, lat = rel @ h, rel @ side
    pref = w.ahead if foot else w.hand_ahead
    score = -w.ahead_weight * np.abs(ahead - (pref + nominal_ahead)) - w.lateral_weight * np.abs(lat - lateral)
    score -= w.surface_weight * distances
    if old_position is not None:
        forward = (positions - old_position) @ h
        score[forward < w.forward_step] -= w.backward_penalty
        if must_advance:
            score[forward < w.forward_step - w.reach_slack] = -np.inf
    if foot and len(positions):
        unique = {id(s): s for s in surfaces}  # each surface's geometry once, not per candidate
        geometry = {}
        for key, s in unique.items():
            geometry[key] = (s.top_center, s.depth_along(h))
        centres = np.array([geometry[id(s)][0] for s in surfaces]).reshape(-1, 3)
        depth = np.array([geometry[id(s)][1] for s in surfaces])
        narrow = depth < w.narrow_depth
        off = np.abs((positions[narrow] - centres[narrow]) @ h)
        score[narrow] -= w.narrow_weight * off / (depth[narrow] / 2)
        if len(feet):
            gaps = np.array([np.linalg.norm((positions - f)[:, :2], axis=1) for f in feet])
            limit = np.broadcast_to(np.asarray(max_foot_distance, float), (len(feet),))[:, None]
            score[np.any(gaps > limit + w.reach_slack, axis=0)] = -np.inf
            score[gaps.min(axis=0) < w.min_foot_gap] = -np.inf
            across = [
                f for i, f in enumerate(feet) if feet_lateral is None or np.sign(feet_lateral[i]) != np.sign(lateral)
            ]
            if lateral != 0 and across:  # no crossed legs: stay on this foot's side of the others
                own = np.sign(lateral) * side
                beyond = np.min([(positions - f) @ own for f in across], axis=0) < w.cross_margin
                score[beyond] = -np.inf
            if feet_ahead is not None and feet_lateral is not None:  # front and hind in order, first
                for i, f in enumerate(feet):
                    order = np.sign(nominal_ahead - feet_ahead[i])
                    if np.sign(feet_lateral[i]) == np.sign(lateral) and order != 0:
                        score[(positions - f) @ h * order < w.cross_margin] -= w.backward_penalty
    return score


def candidate_order(scores: np.ndarray) -> list[int]:
    """Indices of the finite scores, best first; ties by index (the database order)."""
    scores = np.asarray(scores, float)
    order = np.lexsort((np.arange(len(scores)), -scores))
    return [int(j) for j in order if np.isfinite(scores[j])]


@dataclass(frozen=True)
class Move:
    """One way to change the contacts at a key pose.

    Attributes:
        limb: the limb. kind: "step" (a held limb is lifted and placed again: a foot step
            or a hand's regrasp), "grasp" (a free hand makes a contact) or "release"
            (a held hand lets go).
    """

    limb: str
    kind: str


def move_order(
    limbs: Sequence[str],
    kinds: dict[str, str],
    held: dict[str, np.ndarray],
    pose: np.ndarray,
    yaw: float,
    *,
    last: str | None,
    hand_policy: str,
    weights: RankingWeights,
    feet_yaw: float | None = None,
    nominal_ahead: dict[str, float] | None = None,
) -> list[Move]:
    """The moves to try at a key pose, in order.

    Held hands that fell behind the key pose or out of its reach first: regrasped forward,
    else released (a hand held far behind keeps the feet from moving); then held feet that are behind (most
    behind first), then the other held feet and hands; the limb that moved last goes
    after the other held ones (it rarely needs to move twice). Free hands grasp first
    under the "reachable" policy, after every step under "needed", never under "never".
    The other held hands are released as the last resort (an arm may be what keeps a
    foot from moving).

    Args:
        limbs: the limbs the planner may move (ties keep this order). kinds: limb -> its
            ``robots.LimbRole``. held: limb -> contact position (m) of the limbs in contact.
        feet_yaw: the key pose's heading minus the held feet's mean heading, rad (None:
            not known): beyond ``weights.turn``, the foot on the side of the turn first.
        nominal_ahead: limb -> its offset ahead of the key pose, m (None: 0 for every limb):
            a foot is behind when it lags behind that offset.
    """
    if hand_policy not in HAND_POLICIES:
        raise ValueError(f"hand_policy must be one of {HAND_POLICIES}, got {hand_policy!r}")
    h, left = heading(yaw)
    rank = {x: i for i, x in enumerate(limbs)}
    offset = nominal_ahead or {}
    ahead = {x: float((held[x] - pose) @ h) - offset.get(x, 0.0) for x in limbs if x in held}
    by_ahead = sorted(ahead, key=lambda x: (ahead[x], rank[x]))
    feet_behind = [x for x in by_ahead if kinds[x] == LimbRole.FOOT and ahead[x] < weights.behind]
    if feet_yaw is not None and abs(feet_yaw) > weights.turn and len(feet_behind) > 1:
        # turning: the foot on the side of the turn first (it opens, the other closes)
        side = {x: float((held[x] - pose) @ left) * np.sign(feet_yaw) for x in feet_behind}
        feet_behind.sort(key=lambda x: (-side[x], rank[x]))
    hands_behind = [
        x
        for x in by_ahead
        if kinds[x] == LimbRole.HAND
        and (ahead[x] < weights.hand_behind or np.linalg.norm(held[x] - pose) > weights.hand_reach)
    ]
    others = [x for x in by_ahead if kinds[x] == LimbRole.FOOT and x not in feet_behind]
    others += [x for x in by_ahead if kinds[x] == LimbRole.HAND and x not in hands_behind]
    steps = feet_behind + others
    if last in steps:
        steps.remove(last)
        steps.append(last)
    # a hand left behind is regrasped forward, else let go, before anything else
    moves = [Move(x, k) for x in hands_behind for k in ("step", "release")]
    moves += [Move(x, "step") for x in steps]
    free_hands = [x for x in limbs if x not in held and kinds[x] == LimbRole.HAND]
    grasps = [Move(x, "grasp") for x in free_hands]
    releases = [Move(x, "release") for x in by_ahead if kinds[x] == LimbRole.HAND and x not in hands_behind]
    if hand_policy == "never":  # held hands (a start with a hand) may only let go
        return [m for m in moves if kinds[m.limb] == LimbRole.FOOT or m.kind == "release"] + releases
    return (grasps + moves if hand_policy == "reachable" else moves + grasps) + releases
