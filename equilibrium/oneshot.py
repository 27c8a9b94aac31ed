"""The lean path for "new contacts + a few CoMs": raw arrays in, ``lp`` verdicts out.

A planner tests one or two CoMs per new contact set (section VI-B, Test 2 at small k).
There the object path (:class:`ContactSet`, :class:`EquilibriumProblem`, a test) costs
more in Python than the LP costs in machine code. :func:`are_stable` makes one compiled
call that checks the contacts, builds the frames and the span form of the linearised
cones (section II-E, shifted for robustness as in section V-B) and decides the
feasibility LP (8) of every CoM with the certified phase-1 simplex of ``lp``: the same
kernels in the same order, hence the same verdicts to the bit as
``make_test("lp", ContactSet(...), ...).are_stable(coms)``.

Well-formed input (C-contiguous float64 arrays, a float ``mu``) is checked by a few
attribute tests in Python and by the kernel itself (finiteness, unit normals, friction
range, tangents); anything else goes through the library's usual conversions, so a
bad argument still raises a ``ValueError``/``TypeError`` that names it.
"""

from __future__ import annotations

import functools
import types

import numpy as np

from . import _simplex
from ._jit import jit
from ._simplex import feasible
from ._validate import float_rows, positive_float
from .certified import MAX_PIVOTS, packed_cone  # lp's pivot limit of one phase-1 solve (beyond it: the object path)
from .contacts import ContactSet, frame_error, frames
from .contacts import _kernels as _contact_kernels
from .problem import FEASIBILITY_TOLERANCE, GRAVITY, check_generators, check_gravity, span
from .problem import _kernels as _problem_kernels

#: Status of a CoM that is not finite (the contacts' statuses are those of ``contacts``).
_BAD_COM = 6


def decide(points, normals, tangents, given, mu_values, mu0, cone, coms, shift_scale, max_pivots):
    """Kernel: contacts checked, frames, span form, then LP (8) for each CoM.

    ``mu_values`` (k,) per contact, or empty for ``mu0`` everywhere; ``cone`` the
    constants of :func:`problem._cone_constants` packed as ``(sin (m), cos (m), cos(pi/m),
    l1_max)``; ``shift_scale`` is ``e_max / (m g)`` (the scaled apex shift). Returns
    ``(status, index, value, verdicts, undecided)``: a non-zero status names the first
    bad row as :func:`contacts.frames` does (``_BAD_COM``: ``coms[index]``); verdicts
    are those of ``_simplex.feasible`` (1, 0, -1 undecided).
    """
    for i in range(coms.shape[0]):
        for d in range(coms.shape[1]):
            if not np.isfinite(coms[i, d]):
                return _BAD_COM, i, 0.0, np.zeros(0, np.int8), 0
    mu = mu_values if mu_values.shape[0] else np.full(points.shape[0], mu0)
    status, index, value, n, t1, t2 = frames(points, normals, tangents, given, mu)
    if status != 0:
        return status, index, value, np.zeros(0, np.int8), 0
    m = (cone.shape[0] - 2) // 2
    _, V_w, _, origin, unit_shift = span(points, n, t1, t2, mu, cone[:m], cone[m : 2 * m], cone[2 * m], cone[2 * m + 1])
    shift = unit_shift * shift_scale
    verdicts, undecided = feasible(V_w, coms, origin, shift, FEASIBILITY_TOLERANCE, max_pivots)
    return 0, -1, 0.0, verdicts, undecided


@functools.lru_cache(maxsize=1)
def _kernels() -> types.SimpleNamespace:
    helpers = {
        "frames": _contact_kernels().frames,
        "span": _problem_kernels().span,
        "feasible": _simplex.compiled().feasible,
    }
    return jit(globals(), ("decide",), helpers)


_NO_MU = np.zeros(0)


def are_stable(
    points,
    normals,
    mu,
    coms,
    *,
    mass: float,
    generators: int = 4,
    e_max: float = 0.0,
    tangents=None,
    gravity: tuple[float, float, float] = GRAVITY,
) -> np.ndarray:
    """(n,) bool: is each CoM of ``coms`` in (robust) static equilibrium on these contacts?

    The verdicts of the ``lp`` method (the exact LP (8), robust for ``e_max`` > 0 by the
    apex shift of section V-B), from raw arrays in one compiled call.

    Args:
        points: (k, 3) contact positions, m, world frame (z up).
        normals: (k, 3) inward unit normals (norms within ``NORMAL_NORM_TOLERANCE`` of 1).
        mu: friction coefficient, a float or (k,) array, each in (0, ``MAX_FRICTION``].
        coms: (n, 3) CoMs, m (the verdict does not depend on the height, section II-B).
        mass: kg, > 0. generators: per linearised cone, integer >= 3.
        e_max: contact-force error bound, N, >= 0. tangents: optional (k, 3) ``t1``
            (else :func:`contacts.default_tangents`). gravity: m/s^2, along -z.
    """
    points = float_rows("points", points)
    k = points.shape[0]
    normals = float_rows("normals", normals)
    coms = float_rows("coms", coms)
    if k == 0 or normals.shape[0] != k:
        # the contact set's own checks name the argument and the expected shape
        ContactSet(points, normals, mu, tangents=tangents)
    given = tangents is not None
    if given:
        tangents = float_rows("tangents", tangents)
        if tangents.shape[0] != k:
            ContactSet(points, normals, mu, tangents=tangents)  # names the argument and the shape
    else:
        tangents = normals
    # mu's range is checked by the kernel; an array goes through the contact set's checks
    if type(mu) is float:
        mu_values, mu0 = _NO_MU, mu
    else:
        mu_values, mu0 = ContactSet(points, normals, mu, tangents=tangents if given else None).mu, 0.0
    generators = check_generators(generators)
    mass = positive_float("mass", mass)
    e_max = positive_float("e_max", e_max, allow_zero=True)
    gravity, g0 = check_gravity(gravity)
    status, index, value, verdicts, undecided = _kernels().decide(
        points, normals, tangents, given, mu_values, mu0, packed_cone(generators), coms, e_max / (mass * g0), MAX_PIVOTS
    )
    if status == _BAD_COM:
        raise ValueError(f"coms must be finite (no NaN or inf); coms[{index}] is not")
    if status != 0:
        raise frame_error(status, index, value)
    if undecided:  # the phase-1 pivot limit or an uncertified tableau: the object path decides
        from .registry import make_test

        contacts = ContactSet(points, normals, mu, tangents=tangents if given else None)
        test = make_test("lp", contacts, mass=mass, generators=generators, e_max=e_max, gravity=gravity)
        return test.are_stable(coms)
    return verdicts.view(np.bool_)
