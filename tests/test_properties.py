"""Property tests over random valid inputs: no exception, consistent verdicts."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import equilibrium as eq

coord = st.floats(-1.0, 1.0, allow_nan=False)
unit_ish = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(0.05, 1)).filter(lambda v: np.linalg.norm(v) > 0.1)


@st.composite
def problems(draw):
    k = draw(st.integers(1, 6))
    pts = np.array([[draw(coord), draw(coord), draw(st.floats(0, 0.5))] for _ in range(k)])
    nrm = np.array([draw(unit_ish) for _ in range(k)])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    mu = draw(st.floats(0.1, 2.0))
    m = draw(st.sampled_from([3, 4, 8]))
    e = draw(st.sampled_from([0.0, 1.0, 20.0]))
    coms = np.array([[draw(coord), draw(coord), 1.0] for _ in range(draw(st.integers(1, 5)))])
    return eq.ContactSet(pts, nrm, mu), m, e, coms


@settings(max_examples=400, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(problems(), st.sampled_from(eq.available_methods()))
def test_is_stable_matches_are_stable_and_lp(case, method):
    contacts, m, e, coms = case
    try:
        test = eq.make_test(method, contacts, mass=30.0, generators=m, e_max=e)
    except eq.NotQuasiFlatError:
        assert not eq.is_quasi_flat(eq.EquilibriumProblem(contacts, mass=30.0, generators=m))
        return
    batch = test.are_stable(coms)
    single = np.array([test.is_stable(c) for c in coms])
    assert batch.dtype == bool and batch.shape == (len(coms),)
    assert np.array_equal(batch, single)
    for c, ok in zip(coms, batch, strict=True):
        f = test.forces(c)
        assert (f is None) == (not ok)
        if f is not None:
            np.testing.assert_allclose(f.sum(0), [0, 0, 30.0 * 9.81], atol=1e-5 * 30 * 9.81)
