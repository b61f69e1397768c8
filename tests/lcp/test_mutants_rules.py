"""Tie-break rules of the pivoting engine that a mutation left unchecked (issue 27):
the lexicographic comparison up to round-off (lcp/kernels.py, ``lex_choose``) and the
friction reserves first in its order (lcp/ratio.py, ``Lexicographic``).

The LCP: one contact pair pulled off its base without shear, the rows of method.md
eq. (8) divided by max(1, f) as contact/formulation.py builds them, the twin columns
(z_t⁺, z_t⁻) given as the builder gives them (which turns the reserves-first order on).
With R = diag(k_n, k_t) and R_F = (−F, 0) the solution is unique in x: the pair opens,
z_n = F / k_n, x = 0 (the slip of an open pair is free; the engine reports 0). The rows
x_n, x_t⁺ / max(1, f), x_t⁻ / max(1, f) are then equal multiples of each other: every
ratio test of the path ties, and which row leaves is the tie-break's decision. The right
one is the normal force (the pair opens); a reserve leaving first is a slip of a pair
that is about to open, undone one pivot later.
"""

import numpy as np
import pytest

from contactlcp.lcp import lcp_error, lemke, load_path
from tests.lcp.reference import friction_lcp

TWINS = np.array([-1, 2, 1])        # z_t⁺ and z_t⁻ are exact negatives of each other
X_N = 0                             # the variable number of w_n = x_n (w_j is j, z_j is n + j)


def pulled_pair(k_n: float, k_t: float, F: float, f: float):
    R = np.diag([k_n, k_t])
    M, q, _ = friction_lcp(R, np.array([-F, 0.0]), np.array([f]))
    s = np.array([1.0, max(1.0, f), max(1.0, f)])
    return M / s[:, None], q / s


def test_the_pair_opens_on_the_first_pivot_when_its_rows_tie_up_to_round_off():
    """Kills the mutant "exact lexicographic comparison" (kernels.py, ``lex_choose``:
    the allowance of each compared entry set to zero, ties decided by round-off).

    k_n = 0.15, k_t = 0.1, F = 0.2, f = 1.5: in exact arithmetic the three rows are
    (0.15 z_n − 0.2, …) alike, but the reserves' constant f F / 1.5 is computed as
    −0.20000000000000004, one unit in the last place beyond the normal row's −0.2. The
    increasing-load path starts with every row at zero: λ enters and all three block at
    once; the tie is exact, so the ε e column, then the order (reserves first) decide:
    x_n leaves, the pair opens, solved in 1 pivot with z = (4/3, 0, 0). With the mutant
    the one-ulp larger denominator of the reserve rows decides: x_t⁻ leaves first and the
    path needs 2 pivots."""
    M, q = pulled_pair(0.15, 0.1, 0.2, 1.5)
    assert q[1] == q[2] != q[0] and abs(q[1] - q[0]) <= 2 * np.finfo(float).eps * abs(q[0])
    res = load_path(M, q, twins=TWINS)
    assert res.status == "solved", res.message
    assert res.steps == 1
    assert res.record.leaving[0] == X_N
    assert res.z == pytest.approx([4.0 / 3.0, 0.0, 0.0], abs=1e-15)
    assert lcp_error(M, q, res.z) <= 1e-15


@pytest.mark.parametrize("solver, steps", [("load_path", 1), ("lemke", 2)])
def test_a_reserve_tied_with_the_normal_force_lets_the_pair_open_first(solver, steps):
    """Kills the mutant "reserves-first order replaced by the natural order"
    (ratio.py, ``Lexicographic``: ``self.order`` = 0, 1, 2, … also with twins).

    k_n = k_t = 1, F = 1, f = 2 (data exact in binary: the ties are exact). For f ≥ 1
    the ε e column ties the normal row with a reserve (Lexicographic's docstring); the
    next column compared is the pair's own reserve first, which lets x_n leave: the
    pair opens at once. load_path: 1 pivot (λ enters, x_n leaves); lemke: 2 (p enters,
    x_n leaves; z_n enters, p leaves). With the natural order the reserve x_t⁻ leaves
    first, z_t⁻ enters on the free slip and x_n leaves after it: 2 and 3 pivots, the same
    solution z = (1, 0, 0)."""
    M, q = pulled_pair(1.0, 1.0, 1.0, 2.0)
    res = (load_path if solver == "load_path" else lemke)(M, q, twins=TWINS)
    assert res.status == "solved", res.message
    assert res.steps == steps
    assert res.record.leaving[0] == X_N
    assert res.z == pytest.approx([1.0, 0.0, 0.0], abs=1e-15)
    assert np.abs(res.w).max() <= 1e-15
