"""The review's colours, one definition for the meshcat scene, the page, the panel and the report.

Integers ``0xRRGGBB`` (meshcat's form); :func:`css` gives ``"#rrggbb"`` for HTML, SVG and
matplotlib.
"""

from __future__ import annotations

POINT_COLOR = 0x000000
CONE_COLOR = 0x17BECF
FORCE_COLOR = 0x000080  # navy: the rubble's blue blocks are 0x3366E6
ROBUST_REGION_COLOR = 0xFF00FF  # magenta: the rails are orange
NOMINAL_REGION_COLOR = 0x8C564B  # brown: grey is the ground's colour
ROBUST_COLOR = 0x006400  # dark green: the 0-degree blocks are green
NOT_ROBUST_COLOR = 0x800000  # maroon: the 20-degree blocks are red
NEXT_LIMB_COLOR = 0xFFD700
#: Every legend colour differs from every scene colour by at least this in one channel
#: (0..1; ``tests/test_overlay.py`` checks it against the built-ins' surfaces).
DISTINCT = 0.3

#: (colour, what it marks) of the legend, in the order shown.
LEGEND = (
    (POINT_COLOR, "contact points"),
    (CONE_COLOR, "friction cones (linearised)"),
    (FORCE_COLOR, "planned contact forces (most robust)"),
    (ROBUST_REGION_COLOR, "robust support section (e_max)"),
    (NOMINAL_REGION_COLOR, "nominal support section"),
    (ROBUST_COLOR, "CoM, robust state (and its vertical)"),
    (NOT_ROBUST_COLOR, "CoM, state not robust"),
    (NEXT_LIMB_COLOR, "the limb that moves next"),
)


def css(color: int) -> str:
    """``0xRRGGBB`` as ``"#rrggbb"``."""
    return f"#{color:06x}"


def verdict_color(robust: bool) -> int:
    """The colour of a state's CoM and verdict: green when robust, red otherwise."""
    return ROBUST_COLOR if robust else NOT_ROBUST_COLOR
