"""Twin columns passed in (``twins=``), as the contact layer knows them, and found by
random projection in a bare LCP: the same path either way; wrong twins are refused."""

import numpy as np
import pytest

from contactlcp.lcp import lemke, load_path
from contactlcp.lcp.degeneracy import opposite_columns


def _friction_lcp(m=4, f=0.3, seed=3):
    rng = np.random.default_rng(seed)
    K = rng.standard_normal((2 * m, 2 * m))
    R = K @ K.T + 2 * m * np.eye(2 * m)
    rows = np.vstack([R[:m], f * R[:m] + R[m:], f * R[:m] - R[m:]])
    M = np.hstack([rows[:, :m], rows[:, m:], -rows[:, m:]])
    F = rng.standard_normal(2 * m)
    q = np.concatenate([F[:m], f * F[:m] + F[m:], f * F[:m] - F[m:]])
    twins = np.column_stack([m + np.arange(m), 2 * m + np.arange(m)])
    return M, q, twins


def test_projection_finds_exactly_the_twins_the_builder_made():
    M, _, twins = _friction_lcp()
    found = opposite_columns(M, 1e-12)
    expected = np.full(M.shape[0], -1)
    expected[twins[:, 0]], expected[twins[:, 1]] = twins[:, 1], twins[:, 0]
    assert np.array_equal(found, expected)


@pytest.mark.parametrize("solver", ["lemke", "load"])
def test_given_twins_give_the_path_of_found_twins(solver):
    M, q, twins = _friction_lcp()
    if solver == "lemke":
        a, b = lemke(M, q), lemke(M, q, twins=twins)
    else:
        a, b = load_path(M, q), load_path(M, q, twins=twins)
    assert a.status == b.status and a.steps == b.steps
    assert [(s.entering, s.leaving) for s in a.history] == \
        [(s.entering, s.leaving) for s in b.history]


def test_twins_that_are_not_negatives_are_refused():
    M, q, twins = _friction_lcp()
    with pytest.raises(ValueError, match="columns 0 and 4 of M are not exact negatives"):
        lemke(M, q, twins=[[0, 4]])
    with pytest.raises(ValueError, match="must be in 0..11"):
        lemke(M, q, twins=[[0, 40]])
