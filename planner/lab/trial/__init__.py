"""``planner trial``: does a robust posture survive force-tracking errors? (MuJoCo)

The paper's robustness is a promise about control: if every contact force is tracked
within ``e_max`` (per point and per component of its contact frame, section V-B), the
robot keeps its balance and its contacts. This package tests the promise in a physics
simulator, state by state: the robot starts at rest at the state's posture among the
scenario's boxes, a controller holds the posture and realises the state's most robust
contact forces, bounded errors are injected at the contact points, and each trial ends
held, slipped, lifted or fell.

Stages, one module each: :mod:`.options` (the settings), :mod:`.model` (the URDF and the
scenario as a MuJoCo model), :mod:`.control` (planned forces, feed-forward, PD, wrench
loop), :mod:`.simulate` (one trial and its outcome), :mod:`.run` (the trials of a plan),
:mod:`.results` (the file and the table), :mod:`.figures` (the PNG), :mod:`.replay` (a
trial animated in meshcat) and :mod:`.cli` (the command). MuJoCo is imported at the edge
(``pip install 'robust-equilibrium[sim]'``).
"""

from __future__ import annotations

from .options import TrialOptions
from .run import PlanTrials, StateTrials, trial_plan
from .simulate import OUTCOMES, TrialOutcome

__all__ = ["OUTCOMES", "PlanTrials", "StateTrials", "TrialOptions", "TrialOutcome", "trial_plan"]
