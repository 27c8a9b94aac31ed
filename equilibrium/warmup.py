"""Load every compiled kernel now (compiling them first in a fresh checkout).

numba compiles a kernel at its first call (about 35 s for all of them on 2 cores, once per
machine; the machine code is then cached) and a new process loads the cache at the first
call (about half a second). :func:`warm_up` makes those first calls on a small stance,
so that a program can pay for them where it chooses (the planner does it before it starts
its clock per stage; ``python -m equilibrium compile`` does it right after installing).
"""

from __future__ import annotations

import time

import numpy as np

from . import polygon
from .contacts import ContactSet
from .oneshot import are_stable
from .registry import make_test

_FOOT = np.array([[0.1, 0.05, 0.0], [0.1, -0.05, 0.0], [-0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]])


def warm_up() -> float:
    """Call every compiled kernel once; returns the seconds it took."""

    t0 = time.perf_counter()
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    com = np.array([[0.0, 0.0, 0.9], [0.3, 0.0, 0.9]])
    contacts = ContactSet(_FOOT, normals, 0.5)
    are_stable(_FOOT, normals, 0.5, com, mass=50.0)
    lp = make_test("lp", contacts, mass=50.0, e_max=5.0)
    lp.are_stable(com)
    lp.robustness(com[0])
    for method in ("sv", "ip", "ipr"):
        test = make_test(method, contacts, mass=50.0, e_max=5.0)
        test.are_stable(com)
        poly = test.support_polygon()
    polygon.signed_distance(poly, com[:, :2])
    polygon.from_halfplanes(np.array([[1.0, 0.0]]), np.array([0.05]), poly)
    return time.perf_counter() - t0
