"""The bounding square of the region methods (pp, ip, ipr, qf, sv): its size and tolerance.

Every region method builds the (robust) support section within the square of half width
:data:`REGION_HALF_WIDTH` around the contacts' centroid (an unbounded section is clipped
to it); a CoM outside the square is decided by the exact LP
(:func:`equilibrium.certified.decide`). Metres, relative to the centroid
(``EquilibriumProblem.origin``).
"""

from __future__ import annotations

import numpy as np

#: Region methods decide CoMs within this half width (m) of the contacts' centroid;
#: farther CoMs (and unbounded regions beyond it) are decided by the exact ``lp`` test.
REGION_HALF_WIDTH = 100.0
#: Geometric tolerance (m) of the 2-D region tests: a CoM within this of the region
#: boundary may get either verdict.
REGION_TOLERANCE = 1e-9


def outside_region_box(rel_xy: np.ndarray) -> np.ndarray:
    """(n,) bool: the relative CoMs ``rel_xy`` (n, 2) beyond ``REGION_HALF_WIDTH`` (decided
    by the exact LP)."""
    return np.any(np.abs(rel_xy) > REGION_HALF_WIDTH, axis=1)
