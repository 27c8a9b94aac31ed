"""The reachability-based multi-contact planner (Tonneau et al., ISRR 2015; Test 3 of the paper).

Stages, one module each: ``root_path`` (RRT under the reachability condition, key poses
with headings), ``limb_db`` (per-limb configuration databases), ``contacts`` (projection on
surfaces), ``ranking`` (candidate and move order, pure functions), ``moves`` (lift, place,
grasp, release, recentre), ``headings`` (yaw vectors, rotations, means),
``stance`` / ``stability`` (the pluggable equilibrium filter, one
cached stance per contact set), ``search`` (depth-first with budgets), ``sequence`` (the
stages together), ``plan`` (the plan file), ``check`` (independent validation).
"""

from .errors import PlanFileError
from .options import PlannerOptions
from .plan import Contact, Plan, State
from .sequence import plan

__all__ = ["Contact", "Plan", "PlanFileError", "PlannerOptions", "State", "plan"]
