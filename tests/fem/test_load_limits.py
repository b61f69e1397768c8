"""Loads too large to be solved for are bad input (fem/checks.py ``load_limits``, issue
27): the bound comes from the model's own scales (its DOFs, the compliance of its bodies,
its element sizes, its extent), so a model in any consistent units gets its own."""

import math
import sys

import pytest

from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.fem.checks import MARGIN, load_limits
from contactlcp.verify.models import bar_on_base

REALMAX = sys.float_info.max


def bar():
    """The bar of method.md §8, example 1 (16 truss elements, 260 m, EA = 1.83e9 N)."""
    return bar_on_base(16).model


def block(E=30e9, thickness=1.0, load=None):
    """A 2 m × 1 m block of 4 × 2 cells, fixed at its bottom."""
    model = fem.Model()
    model.add(fem.continuum("block", fem.rectangle(0.0, 2.0, 0.0, 1.0, 4, 2),
                            fem.Material(E, 0.2, density=2500.0), thickness=thickness))
    model.fix("block", "bottom", "uv")
    if load is not None:
        model.add_load(load)
    return model


def test_the_largest_force_is_where_the_squared_sums_overflow_with_a_margin():
    model = bar()
    dofs = fem.number_dofs(model)
    lim = load_limits(model, dofs)
    # 17 nodes, 34 DOFs; the bar's end is 260 m from the origin, so its moments bind:
    # sqrt(1.8e308 / 34) / 1e6 / 260
    assert dofs.n_dofs == 34 and MARGIN == 1e6
    assert lim.force == pytest.approx(math.sqrt(REALMAX / 34) / MARGIN / 260.0, rel=1e-12)
    assert f"{lim.force:.3g}" == "8.84e+144"
    assert "moment about the origin" in lim.why_force
    # its square summed over the DOFs, times the margin squared, is still finite
    assert 34 * lim.force ** 2 * MARGIN ** 2 < REALMAX


def test_a_nodal_force_beyond_it_names_the_load_and_the_field():
    model = bar()
    model.load_cases["default"][1] = fem.NodalLoad("bar", "end", fx=1e165)
    with pytest.raises(ModelError, match=(
            r"^nodal load on body 'bar': fx = 1e\+165: its nodal forces reach 1e\+165, more "
            r"than the largest this model can be solved for, 8\.84e\+144 \(its moment about "
            r"the origin, at up to 260 from it, .*check the load and its units")):
        fem.assemble(model)
    # the factor of a combination counts: 243750 N × 1e300
    model = bar()
    model.load_cases = {"pull": [fem.NodalLoad("bar", "end", fx=243750.0)]}
    with pytest.raises(ModelError, match=(
            r"^nodal load on body 'bar': fx = 2\.44e\+05 × the factor 1e\+300 of load case "
            r"'pull': its nodal forces reach 2\.44e\+305")):
        fem.assemble(model, {"pull": 1e300})


def test_a_soft_body_bounds_the_force_by_the_displacement_it_would_get():
    # E t = 1e-150 N/m: a force of 1 N would move it 1e150 m (its square overflows); the
    # pressure of 1 Pa puts 0.25 N on a node from each 0.5 m edge
    model = block(E=1e-150, load=fem.EdgeLoad("block", "top", pressure=1.0))
    lim = load_limits(model, fem.number_dofs(model))
    s = math.sqrt(REALMAX / 30) / MARGIN           # 15 nodes, 30 DOFs
    assert lim.force == pytest.approx(s * 1e-150, rel=1e-12)
    with pytest.raises(ModelError, match=(
            r"^edge load on body 'block': pressure: its nodal forces reach 0\.25, more than "
            r"the largest this model can be solved for, 0\.00245 \(the displacement it "
            r"gives body 'block', about F / \(E t\) = F / 1e-150")):
        fem.assemble(model)


def test_the_bound_follows_the_units_of_the_model():
    # the block in N and Pa, and in µN and µPa (every force and modulus 1e6 larger):
    # the same model, with a bound 1e6 times larger where the stiffness binds it
    lim_n = load_limits(block(), fem.number_dofs(block()))
    lim_mu = load_limits(block(E=30e15), fem.number_dofs(block()))
    assert lim_mu.force == pytest.approx(lim_n.force, rel=1e-12)      # the DOFs bind both
    soft = load_limits(block(E=1e-150), fem.number_dofs(block()))
    softer = load_limits(block(E=1e-156), fem.number_dofs(block()))
    assert soft.force == pytest.approx(1e6 * softer.force, rel=1e-12)
    # gravity of 1e160 m/s² on 2500 kg/m³: named with its density
    model = block(load=fem.Gravity((0.0, -1e160)))
    with pytest.raises(ModelError, match=r"^gravity: g = \(0, -1e\+160\) on the density 2500 "
                                         r"of body 'block': its nodal forces reach"):
        fem.assemble(model)
