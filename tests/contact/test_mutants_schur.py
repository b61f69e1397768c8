"""The fallback of the Schur-complement route (contact/schur.py, issue 27): a pivot node
on the stiffer side of a pair puts that side's stiffness in K''_ww, and the Schur
complement cancels it down to the soft side's, losing eps × the ratio of the two. Beyond
a ratio of 100 the contact stiffness comes from solves instead.

The model: a block 1.4 m × 0.6 m (5 cells) pressed (1e5 Pa) and sheared (2e4 Pa) on a
block 1.4 m × 1 m (7 cells) of E = 2e8 Pa, f = 0.3, linked by mortar, which puts every
pivot on side A (the contact unknowns' side; here the coarser one, so it stays A): the
upper block, here the stiff one."""

import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.contact.schur import schur_engine


def stiff_block_on_mortar(ratio: float) -> cl.ContactModel:
    model = fem.Model()
    model.add(fem.continuum("lower", fem.rectangle(0.0, 1.4, -1.0, 0.0, 7, 3),
                            fem.Material(E=2.0e8, nu=0.3), plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 1.4, 0.0, 0.6, 5, 2),
                            fem.Material(E=2.0e8 * ratio, nu=0.3), plane="strain"))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=1.0e5, shear=-2.0e4))
    return cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", "top",
                                                friction=0.3, method="mortar")])


def test_a_pivot_on_a_side_a_million_times_stiffer_falls_back_to_solves():
    """Kills the mutant "the fallback ratio 1e2 → 1e12" (schur.py, ``chosen > 1e2 *
    other``).

    The upper block 1e6 times stiffer than the lower: every pivot is on it, so R comes
    from solves (route "solves") and the upper block balances to 5e-15 of its load.
    With the mutant the Schur route is taken ("pardiso", or "superlu" without MKL): the
    upper block balances to 2.1e-9 and the whole model to 1.2e-9 (eps × 1e6), under the
    limit 1e-8 of the checks. The loads pass the interface: ΣN = 1.4e5 N, Σx_t = −2.8e4 N."""
    res = cl.solve(stiff_block_on_mortar(1e6))
    assert res.status == "solved", res.message
    assert res.internals.basic.route == "solves"
    assert res.checks["body equilibrium"] <= 1e-12
    assert res.checks["equilibrium"] <= 1e-12
    assert res.table.x_n.sum() == pytest.approx(1.4e5, rel=1e-12)
    assert res.table.x_t.sum() == pytest.approx(-2.8e4, rel=1e-12)


def test_a_pivot_on_a_side_ten_times_stiffer_keeps_the_schur_route():
    """The other side of the same rule: at a ratio of 10 the Schur complement is used
    (the engine of this machine) and loses nothing that matters."""
    res = cl.solve(stiff_block_on_mortar(10.0))
    assert res.status == "solved", res.message
    assert res.internals.basic.route == schur_engine()
    assert res.checks["body equilibrium"] <= 1e-12
