"""Rules of the LCP engine that need a contact model to be earned (the bare LCPs are in
tests/lcp/test_rules.py)."""

import numpy as np
import pytest

import contactlcp as cl
from contactlcp.lcp import lcp_error, lemke
from tests.contact.models import block_on_base


def test_rule_5_block_with_friction_above_one_lifts_at_its_edge():
    """Rule 5: the covering (1, max(1, f), max(1, f)) on the (normal, t⁺, t⁻) rows
    (contact/formulation.py: the reserves f x_n ± x_t divided by max(1, f), covering ones).

    The elastic block 2 m × 1 m on a rigid base (tests/contact/models.py), the coarsest
    mesh (2 × 1 elements, 3 pairs, an LCP of 9), f = 2, pressed by P = 1 MN/m and pushed
    by H = 0.9 P along its top: one pair lifts off, one slips, one sticks. The path opens
    a pair when its reserve runs out. Measured on the undivided rows
    (x_n, f x_n + x_t, f x_n - x_t): with the covering (1, f, f) Lemke solves in 4 pivots,
    as with the formulation's rows; with covering ones (the rule deleted) it ends on a
    'ray' after 2 pivots (asserted below), the free slip of the pair, and the analysis
    (compression, confirm=False) reports status 'mechanism': "the pre-compression could
    not be reduced below p = 2.994e+05: no body moves (a degenerate ray)". Every mesh
    from 2 × 1 to 8 × 4 fails so at H = 0.9 P without the rule (at H = 0.5 P from 4 × 2
    on); the coarsest is the smallest."""
    model = block_on_base(H=0.9e6, f=2.0, nx=2, ny=1)
    # confirm=False: the compression algorithm's own verdict (with the rule deleted the
    # analysis would rerun a failed path with the load algorithm, which solves it)
    res = cl.solve(model, algorithm="compression", confirm=False)
    assert res.success, res.message
    assert res.table.counts() == {"open": 1, "stick": 1, "slip": 1}
    assert res.table.x_n.sum() == pytest.approx(1.0e6, rel=1e-10)
    assert res.table.x_t.sum() == pytest.approx(-0.9e6, rel=1e-10)

    lcp = cl.prepare(model).lcp
    assert lcp.M.shape == (9, 9)
    sol = lemke(lcp.M, lcp.q, covering=lcp.covering)
    assert sol.status == "solved" and sol.steps == 4
    assert lcp_error(lcp.M, lcp.q, sol.z) <= 1e-10

    # the same LCP on the undivided reserve rows f x_n ± x_t
    f = lcp.pairs.friction[lcp.pairs.tangential]
    s = np.concatenate([np.ones(lcp.m), np.maximum(1.0, f), np.maximum(1.0, f)])
    M, q = s[:, None] * lcp.M, s * lcp.q
    undivided = lemke(M, q, covering=s)
    assert undivided.status == "solved" and undivided.steps == 4
    assert lcp_error(M, q, undivided.z) <= 1e-10
    assert np.abs(undivided.w / s - sol.w).max() <= 1e-9 * np.abs(lcp.q).max()
    # without the rule: covering ones on those rows
    assert lemke(M, q).status == "ray"
