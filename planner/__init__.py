"""The reachability-based multi-contact planner (Tonneau et al., ISRR 2015; Test 3 of the paper).

Stages, one module each: ``root_path`` (RRT under the reachability condition),
``limb_db`` (per-limb configuration databases), ``contacts`` (projection on surfaces),
``stability`` (the pluggable equilibrium filter), ``sequence`` (key poses and contact
changes), ``plan`` (the plan file), ``check`` (independent validation).
"""

from .errors import PlanFileError
from .options import PlannerOptions
from .plan import Contact, Plan, State
from .sequence import plan

__all__ = ["Contact", "Plan", "PlanFileError", "PlannerOptions", "State", "plan"]
