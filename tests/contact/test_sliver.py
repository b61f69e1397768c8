"""A sliver element at a weighted contact surface is bad input (issue 27): a 1e-8-wide
element on side A of a mortar interface passed the patch test's checks with a peak σn of
1.3e7 MPa at one pair; the same sliver on side B was caught only by chance. Both sides,
mortar and node to segment, now name the segment and its nodes."""

import numpy as np
import pytest

import contactlcp as cl
from contactlcp.errors import ModelError
from tests.contact.test_mortar_pairs import blocks


def with_sliver(model: cl.ContactModel, body: str, width: float = 1e-8):
    """The column of nodes of ``body`` at its fourth x moved to ``width`` beside the third:
    the elements between them are slivers, on the interface and through the body."""
    mesh = model.model.body(body).mesh
    xs = np.unique(mesh.nodes[:, 0])
    mesh.nodes[np.isclose(mesh.nodes[:, 0], xs[3]), 0] = xs[2] + width
    return model


@pytest.mark.parametrize("side,body", [("A", "upper"), ("B", "lower")])
def test_a_sliver_on_either_side_of_a_mortar_interface_is_named(side, body):
    model = with_sliver(blocks(12, 7, "mortar"), body)
    with pytest.raises(ModelError) as err:
        cl.solve(model)
    text = str(err.value)
    assert f"side {side} (body {body!r}) has a segment of length 1e-08" in text
    assert "a sliver element" in text and "merge the two nodes or remesh" in text


def test_a_sliver_on_side_b_of_node_to_segment_is_named():
    model = with_sliver(blocks(12, 7, "node-to-segment"), "lower")
    with pytest.raises(ModelError, match=r"side B \(body 'lower'\) has a segment of length"):
        cl.solve(model)


def test_a_strongly_graded_surface_is_not_a_sliver():
    """1e-3 of the longest segment (a grading far beyond the bundled Hertz meshes' 0.016)
    is a mesh, not a mistake: it solves and passes the patch test."""
    model = with_sliver(blocks(12, 7, "mortar"), "upper", width=1.4 / 12 * 1e-3)
    res = cl.solve(model)
    assert res.status == "solved"
    assert res.table.x_n.sum() == pytest.approx(1e5 * 1.4, rel=1e-10)
