"""The posture review: a plan's states with what makes them robust, in meshcat and as numbers.

- :mod:`planner.view.overlay`: what to draw for one state (points, cones, forces,
  sections, CoM, caption), numbers only, no meshcat;
- :mod:`planner.view.scene`: the meshcat scene of one or two plans, animated; the static
  page and the live session; the replay page of a simulated trial;
- :mod:`planner.view.page`, :mod:`planner.view.panel`, :mod:`planner.view.report`: the
  caption and legend, the 2-D panel of a state, the plan report;
- :mod:`planner.view.meshcat_server`, :mod:`planner.view.browser`: the live server and the
  headless-browser capture.
"""

from .overlay import StateOverlay, state_overlay
from .scene import (
    CAMERAS,
    PlanScene,
    ViewOptions,
    build,
    build_replay,
    drawn_page,
    serve,
    state_time,
    static_page,
    write_page,
    write_replay,
)

__all__ = [
    "CAMERAS",
    "PlanScene",
    "StateOverlay",
    "ViewOptions",
    "build",
    "build_replay",
    "drawn_page",
    "serve",
    "state_overlay",
    "state_time",
    "static_page",
    "write_page",
    "write_replay",
]
