"""What a mortar side A that is not a surface is told (issue 27): a Q8 side that ends on
a midside node, and interior nodes, were told "meet no segment of side B … widen side
B"; they are now named with the reason and the remedy."""

import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.errors import ModelError


def q8_on_q4(ymax: float, xmax: float) -> cl.ContactModel:
    """A Q8 block [0, 1.4] × [0, 0.6] (4 × 3 elements: corner nodes every 0.35 m along
    the bottom, midside nodes between) on a Q4 block; side A the upper block's nodes in
    the box x ≤ xmax, y ≤ ymax."""
    model = fem.Model()
    mat = fem.Material(E=2.0e8, nu=0.3)
    model.add(fem.continuum("lower", fem.rectangle(0, 1.4, -1.0, 0.0, 7, 4), mat,
                            plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0, 1.4, 0.0, 0.6, 4, 3,
                                                   element="quad8"), mat, plane="strain"))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=1e5))
    side = fem.selection.nodes_in_box(model.body("upper"), xmax=xmax, ymax=ymax)
    return cl.ContactModel(model, [cl.Interface("joint", "upper", side, "lower", "top",
                                                friction=0.3, method="mortar")])


def test_a_q8_side_that_ends_on_a_midside_node_says_so():
    with pytest.raises(ModelError) as err:
        cl.solve(q8_on_q4(ymax=1e-9, xmax=0.525 + 1e-9))     # ends at the midside 0.525
    text = str(err.value)
    assert "node 22 (0.525, 0) is the midside node of an edge whose end node 2" in text
    assert "the side ends on a midside node" in text
    assert "widen side B" not in text


def test_interior_nodes_of_side_a_are_named_as_such():
    with pytest.raises(ModelError) as err:
        cl.solve(q8_on_q4(ymax=0.16, xmax=1.4))              # the row y = 0.1 is inside
    text = str(err.value)
    assert "5 node(s) on no edge of the side" in text
    assert "node 23 (0.35, 0.1) is not on the boundary of body 'upper' (an interior node)" in text


def test_the_whole_bottom_solves():
    res = cl.solve(q8_on_q4(ymax=1e-9, xmax=1.4))
    assert res.status == "solved"
    assert res.table.x_n.sum() == pytest.approx(1e5 * 1.4, rel=1e-10)
