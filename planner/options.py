"""Planner settings (frozen; units in the field docs)."""

from __future__ import annotations

from dataclasses import dataclass, field

from scenarios.model import HAND_POLICIES, PARAMETER_DEFAULTS
from scenarios.rules import Number, check_fields

from .footsteps import FootstepOptions
from .ranking import RankingWeights

#: The contact searches (``PlannerOptions.search``, ``planner plan --search``): "staged"
#: chooses the footholds first (:mod:`planner.footsteps`), realises them with the
#: whole-body moves, restarts around a step it cannot realise and falls back to "dfs",
#: today's depth-first search along the root path's key poses.
SEARCHES = ("staged", "dfs")


@dataclass(frozen=True)
class PlannerOptions:
    """Settings of :func:`planner.plan`.

    Attributes:
        step_length: distance between key poses along the root path, m (default 0.15).
        rrt_iterations: maximum RRT iterations for the root path (default 2000).
        rrt_step: RRT extension step, m (default 0.25).
        shortcut_tries: random shortcut attempts on the root path (default 100).
        min_normal_z: a surface supports contacts when its normal has z >= this (0.4, the
            original planner's value).
        hand_min_normal_z: the same for the hands (0.4; 0 or less lets them push on
            vertical faces, walls or the sides of a block; a scenario may suggest it).
        db_samples: limb configurations sampled per limb for the candidate database
            (default 10000, as in the original).
        contact_distance: a database sample is a candidate when its effector is within
            this of a surface, m (default 0.10).
        candidates: candidates tried (IK, collision, equilibrium) per contact search (default 25).
        hand_candidates: the same for a hand (default 10: a hand's contact is optional or
            one of many along a rail).
        lift_height: how far a foot is lifted from its surface in the "lift" state, m (0.05).
        hand_lift_height: the same for a hand, m (0.10: the fingertips reach 6-7 cm below
            the hand's contact frame).
        max_key_pose_attempts: contact changes tried at the final pose to reach the goal (6).
        goal_tolerance: the plan succeeds when both feet are within this of the goal's xy, m (0.35).
        max_foot_distance: largest horizontal distance between two feet contacts, m (0.45).
        search_budget: contact changes explored (depth-first with backtracking) before the
            search gives up (default 300).
        work_budget: IK solves the contact search may spend before it gives up and
            reports why (default 3000: about 20-45 s here, by scenario). The first pass (the
            ranking's lead foot) gets half of it. A count, not seconds: the same seed gives
            the same plan on every machine, however fast or loaded.
        time_budget: a wall-clock guard, seconds of contact search (default 90). On a
            machine as fast as the one of docs/planner.md the work budget ends a search first;
            a search the guard ends is the one result that depends on the machine, and its
            reason says so.
        limbs: the limbs the planner may move (ties keep this order); None (default): every
            limb of the robot, in its description's order (:meth:`limbs_of`).
        hand_policy: when the hands make contacts: "never"; "needed" (default: a free hand
            grasps only when no foot can step at a key pose. Under the paper's per-point
            error model each added contact point must carry at least e_max kappa, so a hand
            lowers the robustness of a stance (stairs, 4 generators: both soles 17.4 N,
            both soles and the hand 8.4 N); it is worth its cost only where the feet alone
            have no stance); or "reachable" (a free hand grasps whenever a surface is in
            reach and the stance passes, as the original planner maintains contacts).
            A held hand is regrasped forward when it falls behind, released as a last resort.
        hand_error_factor: a hand contact's force-error bound as a fraction of the paper's
            per-point one (default 1: the paper's model). Each hand point's error box is
            ``e_max hand_error_factor``: the hand's resultant error, up to ``p e_max
            hand_error_factor`` for its ``p`` points, shared evenly by them (the split
            per-contact model of :mod:`equilibrium.error_bounds`); a force-controlled hand
            tracked better than a foot has a factor below 1. Feet keep ``e_max``.
        torque_limits: a posture passes only when some force distribution in the (robust)
            cones also keeps every actuated joint within its URDF effort limit, for every
            admissible force error (:mod:`planner.torque_limits`; default False: the
            paper's test, blind to the motors).
        accept_non_robust: when no placement passes the test at e_max, accept the most
            robust nominally stable one (default False: strict, a robust plan has only
            states that pass at e_max; a plan that used it says so in its reason).
        min_replace_distance: a limb is never placed again within this of where it was
            lifted from on the same surface, m (0.02: no null moves).
        max_turn_deg: largest change of heading between consecutive key poses, degrees (15);
            sharper turns of the root path get key poses that turn in place.
        weights: :class:`~planner.ranking.RankingWeights` of the candidate and limb order.
        search: the contact search, one of :data:`SEARCHES` (default "staged").
        footsteps: :class:`~planner.footsteps.FootstepOptions` of the staged search's first stage.
        restarts: the staged search plans the footsteps again, each time without a step the
            whole-body stage could not realise, until this many replans in a row kept no
            more states than the best before (default 4; at most ``MAX_REPLANS`` in all).
        staged_work_budget: IK solves the staged search may spend (default 800); the
            depth-first search it falls back to then gets its own ``work_budget``.
        bounds: before any search, bound the robustness of the stances across each cut of
            the root path and fail at once where none reaches e_max (default True; False:
            the search alone, e.g. to measure it).
    """

    step_length: float = 0.15
    rrt_iterations: int = 2000
    rrt_step: float = 0.25
    shortcut_tries: int = 100
    min_normal_z: float = 0.4
    hand_min_normal_z: float = PARAMETER_DEFAULTS["hand_min_normal_z"]
    db_samples: int = 10000
    contact_distance: float = 0.10
    candidates: int = 25
    hand_candidates: int = 10
    lift_height: float = 0.05
    hand_lift_height: float = 0.10
    max_key_pose_attempts: int = 6
    goal_tolerance: float = 0.35
    max_foot_distance: float = 0.45
    search_budget: int = 300
    work_budget: int = 3000
    time_budget: float = 90.0
    limbs: tuple[str, ...] | None = None
    hand_policy: str = PARAMETER_DEFAULTS["hand_policy"]
    accept_non_robust: bool = False
    hand_error_factor: float = 1.0
    torque_limits: bool = False
    min_replace_distance: float = 0.02
    max_turn_deg: float = 15.0
    weights: RankingWeights = field(default_factory=RankingWeights)
    search: str = "staged"
    footsteps: FootstepOptions = field(default_factory=FootstepOptions)
    restarts: int = 4
    staged_work_budget: int = 800
    bounds: bool = True

    def __post_init__(self) -> None:
        positive, count, normal_z = Number(lo=0, lo_open=True), Number(lo=1, integer=True), Number(-1.0, 1.0)
        rules = dict.fromkeys(_LENGTHS, positive) | dict.fromkeys(_COUNTS, count)
        check_fields(
            self, rules | dict.fromkeys(("min_normal_z", "hand_min_normal_z"), normal_z), ValueError, "options"
        )
        if self.limbs is not None and (
            not isinstance(self.limbs, tuple) or not self.limbs or len(set(self.limbs)) != len(self.limbs)
        ):
            raise ValueError(f"limbs must be None or a non-empty tuple of distinct names, got {self.limbs!r}")
        if self.hand_policy not in HAND_POLICIES:
            raise ValueError(f"hand_policy must be one of {', '.join(HAND_POLICIES)}, got {self.hand_policy!r}")
        if not isinstance(self.bounds, bool):
            raise TypeError(f"bounds must be a bool, got {self.bounds!r}")
        if (
            isinstance(self.hand_error_factor, bool)
            or not isinstance(self.hand_error_factor, (int, float))
            or not 0.0 <= self.hand_error_factor < float("inf")
        ):
            raise ValueError(f"hand_error_factor must be a finite number >= 0, got {self.hand_error_factor!r}")
        if not isinstance(self.torque_limits, bool):
            raise TypeError(f"torque_limits must be a bool, got {self.torque_limits!r}")
        if not isinstance(self.accept_non_robust, bool):
            raise TypeError(f"accept_non_robust must be a bool, got {self.accept_non_robust!r}")
        if not isinstance(self.weights, RankingWeights):
            raise TypeError(f"weights must be a RankingWeights, got {type(self.weights).__name__}")
        if self.search not in SEARCHES:
            raise ValueError(f"search must be one of {', '.join(SEARCHES)}, got {self.search!r}")
        if not isinstance(self.footsteps, FootstepOptions):
            raise TypeError(f"footsteps must be a FootstepOptions, got {type(self.footsteps).__name__}")
        if isinstance(self.restarts, bool) or not isinstance(self.restarts, int) or self.restarts < 0:
            raise ValueError(f"restarts must be an integer >= 0, got {self.restarts!r}")
        if self.max_turn_deg > 90:
            raise ValueError(f"max_turn_deg must be in (0, 90] degrees, got {self.max_turn_deg!r}")

    def limbs_of(self, robot) -> tuple[str, ...]:
        """The limbs planned for ``robot``: ``limbs``, or every limb of the robot."""
        return tuple(robot.limbs) if self.limbs is None else self.limbs


#: The option fields that are positive numbers (m, s or degrees) and counts (>= 1).
_LENGTHS = (
    "step_length",
    "rrt_step",
    "contact_distance",
    "lift_height",
    "hand_lift_height",
    "goal_tolerance",
    "max_foot_distance",
    "time_budget",
    "min_replace_distance",
    "max_turn_deg",
)
_COUNTS = (
    "rrt_iterations",
    "shortcut_tries",
    "db_samples",
    "candidates",
    "hand_candidates",
    "max_key_pose_attempts",
    "search_budget",
    "work_budget",
    "staged_work_budget",
)
