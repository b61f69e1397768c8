"""Wrong answers that the checks of a result must see (issue 27): each test changes the
forces of a solved result in one way that a mutant of ``contact/checks.py`` lets pass,
recovers the result again (:func:`~contactlcp.contact.recovery.recover`, as in
test_stiffness_ratio.py) and asserts the check's value. (The displacement field is left
as it was, so a nodal residual check, where there is one, sees these forces too: each
check is asserted on its own, and none of the others named in a test sees the change.)

The model: the stiff block on the soft one of test_stiffness_ratio.py at a modulus ratio
of 1 (upper block 2 m × 1 m, 9 pairs 0.25 m apart at y = 0, pressure P = 1 MPa and shear
S = 0.45 MPa on its top, held only by contact).
"""

import copy
import dataclasses

import numpy as np
import pytest

import contactlcp as cl
from contactlcp.analysis import CHECK_LIMITS
from contactlcp.contact.recovery import recover
from tests.contact.test_stiffness_ratio import P, WIDTH, stiff_on_soft


def _recovered(res, change):
    """``(table, checks)`` of ``res`` recovered with its link forces changed in place by
    ``change(x, m)`` (``x`` the normal forces of the m pairs, then the tangential ones)."""
    basic = copy.copy(res.internals.basic)
    exact = res.internals.basic.scheme_response

    def changed(*args):
        u, rigid, x = exact(*args)
        x = x.copy()
        change(x, res.pairs.m)
        return u, rigid, x

    basic.scheme_response = changed
    lcp = res.internals.lcp_result
    table, _, _, checks = recover(basic, res.internals.lcp, lcp.z, lcp.residual)
    return table, checks


@pytest.fixture(scope="module")
def pressed():
    """The blocks pressed without shear: every pair sticks."""
    res = cl.solve(stiff_on_soft(1.0, shear=0.0))
    assert res.status == "solved" and res.checks_pass
    assert list(res.table.state) == ["stick"] * 9
    return res


def test_a_pressure_moved_along_the_interface_fails_the_moment_balance(pressed):
    """Kills the mutant "moment balance dropped from the checks" (checks.py, the
    ``abs(mz.sum()) / sm`` term of ``_balance``).

    The blocks pressed without shear (every pair sticks); δ = 2e3 N of normal force moved
    from the pair at x = 1.5 m to the one at x = 0.5 m: ΣN is unchanged and every pair
    stays pressed and sticking, but the upper block's moment is off by δ × 1 m. Its
    check: δ × 1 m over Σ|f_y| × size = 2 MN × 2 m, 5e-4 (with the mutant: 2.3e-12, the
    force balance alone, within the limit 1e-8)."""
    x = pressed.pairs.coords[:, 0]
    i, j = int(np.argmin(np.abs(x - 0.5))), int(np.argmin(np.abs(x - 1.5)))
    delta = 2.0e3

    def move(f, m):
        f[i] += delta
        f[j] -= delta

    table, checks = _recovered(pressed, move)
    assert table.x_n.sum() == pytest.approx(P * WIDTH, rel=1e-12)
    assert table.x_n.min() > 0.0 and list(table.state) == ["stick"] * 9
    assert checks["body equilibrium"] == pytest.approx(delta * 1.0 / (P * WIDTH * 2.0),
                                                       rel=1e-9)
    assert checks["body equilibrium"] == pytest.approx(5e-4, rel=1e-9)
    for key in ("equilibrium", "complementarity", "cone violation", "tension"):
        assert checks[key] <= 1e-12, (key, checks[key])


def test_a_shear_on_an_open_rough_pair_fails_the_cone_check():
    """Kills the mutant "rough pairs left out of the cone check" (checks.py, ``coulomb =
    (kind == COULOMB) | (kind == ROUGH)``).

    The same blocks with friction = "rough" (Coulomb, f = 1e4): the corner pair at x = 0
    lifts off (gap 3.9 cm, x_n = 0). δ = 1e-3 of the force scale of tangential force
    moved onto it from the pair at x = 1.25 m (same height: forces and moments still
    balance, and an open pair is in no complementarity condition, so none of those checks
    sees it). The cone check: |x_t| − f x_n = δ, 1e-3 of the force scale (with the mutant:
    0.0)."""
    model = stiff_on_soft(1.0)
    model.interfaces[0] = dataclasses.replace(model.interfaces[0], friction="rough")
    res = cl.solve(model)
    assert res.status == "solved" and res.checks_pass
    assert res.table.state[0] == "open" and res.table.x_n[0] == 0.0
    x = res.pairs.coords[:, 0]
    j = int(np.argmin(np.abs(x - 1.25)))
    assert list(res.pairs.tangential) == list(range(res.pairs.m))   # x[m + k] is pair k's
    delta = 1e-3 * res.table.force_scale

    def shift(f, m):
        f[m + 0] += delta
        f[m + j] -= delta

    table, checks = _recovered(res, shift)
    assert table.x_t[0] == pytest.approx(delta, rel=1e-12) and table.x_n[0] == 0.0
    assert checks["cone violation"] == pytest.approx(1e-3, rel=1e-9)
    for key in ("equilibrium", "body equilibrium", "complementarity", "tension"):
        assert checks[key] <= 1e-12, (key, checks[key])


def test_an_unbalanced_shear_on_an_unsheared_block_is_measured_against_the_floor(pressed):
    """Kills the mutant "the body-check floor 1e-4 → 1e-1 of the load" (checks.py,
    ``floor = max(1e-4 * fscale, …)``).

    The blocks pressed without shear: the upper block carries no load along x, so its x
    balance is measured against the floor, 1e-4 of the force scale F (the loads and the
    reactions). A tangential force 5e-10 F added to one pair (an x imbalance of 2.3e-3 N
    on the upper block) gives 5e-10 F / 1e-4 F = 5e-6, which fails the limit 1e-8 (with the
    mutant: 5e-9, within it)."""
    res = pressed
    F = res.table.force_scale
    extra = 5e-10 * F

    def push(f, m):
        f[m + m // 2] += extra

    table, checks = _recovered(res, push)
    assert table.force_scale == pytest.approx(F, rel=1e-12)
    assert checks["body equilibrium"] == pytest.approx(5e-6, rel=1e-4)
    assert checks["body equilibrium"] > CHECK_LIMITS["body equilibrium"]
    for key in ("equilibrium", "complementarity", "cone violation", "tension"):
        assert checks[key] <= CHECK_LIMITS[key], (key, checks[key])
